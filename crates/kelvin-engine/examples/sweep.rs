//! The robustness sweep over the domain with the CR16 physics: one line per run, then the
//! outcome table (overall and per mass) as markdown.
//!
//! Usage: `sweep [--threads N] [--masses 1,3,10] [--f-env 1e-3,0.1] [--fluxes 10,1000]`
//! (defaults: [`SweepGrid::default`], threads from rayon's default).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]
use kelvin_engine::adapters::Cr16Tables;
use kelvin_engine::*;
use std::collections::BTreeMap;

/// A comma-separated list of numbers after `flag`.
fn list(flag: &str, v: &str) -> Result<Vec<f64>, String> {
    v.split(',')
        .map(|x| {
            x.trim()
                .parse()
                .map_err(|_| format!("{flag}: `{x}` is not a number (expected e.g. 1,3,10)"))
        })
        .collect()
}

/// The grid and thread count from the command line.
fn parse_args(args: &[String]) -> Result<(SweepGrid, Option<usize>), String> {
    let mut grid = SweepGrid::default();
    let mut threads: Option<usize> = None;
    let mut i = 1;
    while i < args.len() {
        let flag = args[i].as_str();
        let val = args
            .get(i + 1)
            .ok_or_else(|| format!("{flag} needs a value"))?;
        match flag {
            "--threads" => {
                threads = Some(
                    val.parse()
                        .map_err(|_| format!("--threads: `{val}` is not a thread count"))?,
                )
            }
            "--masses" => grid.mass_mearth = list(flag, val)?,
            "--f-env" => grid.f_env = list(flag, val)?,
            "--fluxes" => grid.flux_fearth = list(flag, val)?,
            other => {
                return Err(format!(
                    "unknown argument {other} (--threads, --masses, --f-env, --fluxes)"
                ))
            }
        }
        i += 2;
    }
    Ok((grid, threads))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (grid, threads) = match parse_args(&args) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("sweep: {e}");
            std::process::exit(2);
        }
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().unwrap_or_else(|e| {
        eprintln!("sweep: thread pool: {e}");
        std::process::exit(1);
    });
    let tables = Cr16Tables::load().unwrap_or_else(|e| {
        eprintln!("sweep: tables: {e}");
        std::process::exit(1);
    });
    let t = std::time::Instant::now();
    let rep = pool.install(|| sweep(&grid, &Controls::default(), |p| tables.physics_for(p)));
    let wall = t.elapsed().as_secs_f64();
    for p in &rep.points {
        let (steps, retries, r, w) = p.summary.as_ref().map_or((0, 0, f64::NAN, 0.0), |s| {
            (
                s.steps,
                s.retries,
                s.final_row.as_ref().map_or(f64::NAN, |r| r.radius_rearth),
                s.wall_time_s,
            )
        });
        println!(
            "M {:>6} f {:>7} F {:>7} {:?}: {} steps {} retries {} R {:.3} wall {:.2} s {}",
            p.planet.mass_mearth.unwrap(),
            p.planet.f_env.unwrap(),
            p.planet.flux_fearth.unwrap(),
            p.planet.core_kind,
            p.outcome,
            steps,
            retries,
            r,
            w,
            match (&p.error, p.summary.as_ref().map(|s| &s.stop)) {
                (Some(e), _) => e.clone(),
                (None, Some(StopReason::NumericalFailure { reason, age_yr, .. })) =>
                    format!("{age_yr:.3e} yr: {reason}"),
                (None, Some(StopReason::OutsideMicrophysicsDomain { detail, age_yr })) =>
                    format!("{age_yr:.3e} yr: {detail}"),
                (None, Some(StopReason::EnvelopeStripped { age_yr })) => format!("{age_yr:.3e} yr"),
                (None, Some(StopReason::EnvelopeUnbound { age_yr, reason })) =>
                    format!("{age_yr:.3e} yr: {reason:?}"),
                _ => String::new(),
            }
        );
    }
    // Markdown: counts overall, then per total mass.
    let labels: Vec<&String> = rep.counts.keys().collect();
    println!();
    println!(
        "{} runs, {:.1} s wall on {} threads",
        rep.points.len(),
        wall,
        pool.current_num_threads()
    );
    println!();
    println!("| outcome | runs |");
    println!("|---|---:|");
    for (k, v) in &rep.counts {
        println!("| {k} | {v} |");
    }
    println!();
    let mut per_mass: BTreeMap<u64, BTreeMap<&str, usize>> = BTreeMap::new();
    for p in &rep.points {
        let m = p.planet.mass_mearth.unwrap_or(f64::NAN);
        *per_mass
            .entry(m.to_bits())
            .or_default()
            .entry(p.outcome.as_str())
            .or_insert(0) += 1;
    }
    let mut masses: Vec<f64> = per_mass.keys().map(|b| f64::from_bits(*b)).collect();
    masses.sort_by(f64::total_cmp);
    print!("| M [M⊕] |");
    for l in &labels {
        print!(" {l} |");
    }
    println!();
    print!("|---:|");
    for _ in &labels {
        print!("---:|");
    }
    println!();
    for m in masses {
        let row = &per_mass[&m.to_bits()];
        print!("| {m} |");
        for l in &labels {
            print!(" {} |", row.get(l.as_str()).copied().unwrap_or(0));
        }
        println!();
    }
}
