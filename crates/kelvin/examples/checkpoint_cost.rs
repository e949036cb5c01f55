//! What checkpoints cost: the size and (de)serialisation time of a 200-zone checkpoint, and
//! the engine time of the Kepler-36c track of `examples/kepler36c.toml` (CR16 §3.2) with checkpoints every 50 steps vs none.
//! Profiles at model 0 and at every decade of age, as the facade writes them.
//! Usage: checkpoint_cost [repeats (default 7)]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use kelvin::config::Config;
use kelvin::engine::*;
use kelvin::physics::{build_run, SharedTables};
use std::time::Instant;

#[derive(Default)]
struct Obs {
    /// 0: ignore checkpoints; 1: serialise each; 2: keep them.
    mode: u8,
    bytes: usize,
    kept: Vec<Checkpoint>,
}

impl Observer for Obs {
    fn on_step(&mut self, _row: &HistoryRow) {}
    fn wants_profile(&self, row: &HistoryRow) -> bool {
        let before = row.star_age - row.dt;
        row.model_number == 0
            || (before > 0.0 && before.log10().floor() < row.star_age.log10().floor())
    }
    fn on_checkpoint(&mut self, ck: &Checkpoint) {
        match self.mode {
            1 => self.bytes += ck.to_bytes().len(),
            2 => self.kept.push(ck.clone()),
            _ => {}
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .map_or(7, |s| s.parse().expect("repeats"));
    // The Kepler-36c of the README, as `kelvin evolve examples/kepler36c.toml` runs it.
    let text = include_str!("../../../examples/kepler36c.toml");
    let cfg = Config::from_toml_str(text, "kepler36c.toml").unwrap();
    let run = build_run(&cfg, &SharedTables::load(&cfg).unwrap()).unwrap();
    let (spec, phys) = (run.spec, run.physics);
    let controls = Controls::default();

    // Warm-up (builds the pre-mixed EOS tiles) and the checkpoints for the size numbers.
    let mut obs = Obs {
        mode: 2,
        ..Obs::default()
    };
    let s = evolve_with_checkpoints(&spec, &phys, &controls, &mut obs, 50).unwrap();
    let f = s.final_row.as_ref().unwrap();
    println!(
        "track: {:?}, {} steps, {} retries, {} Newton iterations, R = {:.4} R⊕, M = {:.4} M⊕, \
         {} zones",
        s.stop,
        s.steps,
        s.retries,
        s.newton_iterations,
        f.radius_rearth,
        f.mass_mearth,
        f.num_zones
    );
    for ck in [&obs.kept[0], obs.kept.last().unwrap()] {
        let rows = ck.rows().count();
        let row_bytes: usize = ck
            .rows()
            .map(|r| postcard::to_allocvec(r).unwrap().len())
            .sum();
        let profiles = ck.profiles().count();
        let profile_bytes: usize = ck
            .profiles()
            .map(|p| postcard::to_allocvec(p).unwrap().len())
            .sum();
        let b = ck.to_bytes();
        let n = 200;
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(ck.to_bytes());
        }
        let t_ser = t.elapsed().as_secs_f64() / n as f64;
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(Checkpoint::from_bytes(&b).unwrap());
        }
        let t_de = t.elapsed().as_secs_f64() / n as f64;
        println!(
            "checkpoint at step {:>3} (complete {}): {} zones, {} bytes ({} rows: {} bytes, \
             {} profiles: {} bytes, the rest {} bytes); to_bytes {:.3} ms, from_bytes {:.3} ms",
            ck.steps(),
            ck.is_complete(),
            ck.model().n(),
            b.len(),
            rows,
            row_bytes,
            profiles,
            profile_bytes,
            b.len() - row_bytes - profile_bytes,
            1e3 * t_ser,
            1e3 * t_de
        );
    }

    // Engine time: interleaved runs of each variant.
    let mut t_none = Vec::new();
    let mut t_ignored = Vec::new();
    let mut t_bytes = Vec::new();
    let mut total_bytes = 0;
    for _ in 0..repeats {
        for (mode, every, out) in [
            (0u8, 0usize, &mut t_none),
            (0, 50, &mut t_ignored),
            (1, 50, &mut t_bytes),
        ] {
            let mut o = Obs {
                mode,
                ..Obs::default()
            };
            let t = Instant::now();
            let s2 = evolve_with_checkpoints(&spec, &phys, &controls, &mut o, every).unwrap();
            out.push(t.elapsed().as_secs_f64());
            assert_eq!(s2.steps, s.steps);
            if mode == 1 {
                total_bytes = o.bytes;
            }
        }
    }
    let (a, b, c) = (
        median(&mut t_none),
        median(&mut t_ignored),
        median(&mut t_bytes),
    );
    println!(
        "engine time, median of {repeats}: no checkpoints {:.1} ms; every 50 steps, ignored \
         {:.1} ms ({:+.2} %); every 50 steps, each serialised {:.1} ms ({:+.2} %, {} \
         checkpoints, {} bytes in all)",
        1e3 * a,
        1e3 * b,
        100.0 * (b / a - 1.0),
        1e3 * c,
        100.0 * (c / a - 1.0),
        obs.kept.len(),
        total_bytes
    );
    println!(
        "min: {:.1} / {:.1} / {:.1} ms",
        1e3 * t_none[0],
        1e3 * t_ignored[0],
        1e3 * t_bytes[0]
    );
}
