//! One track run warm for a profiler: the tables are loaded and the track run once (building
//! the pre-mixed EOS tiles it needs), then `measured_runs` evolves it again `n` times.
//! Under callgrind, `--toggle-collect=*measured_runs*` counts only the warm runs:
//!
//! ```text
//! cargo build --release -p kelvin --example profile_track
//! valgrind --tool=callgrind --toggle-collect='*measured_runs*' \
//!     target/release/examples/profile_track benchmark 1
//! ```
//!
//! The first argument is `kepler36c`, `benchmark` (5 M⊕, 2 %, 0.1 AU, mass loss, 10 Gyr) or
//! the path of a configuration file; the second the number of warm runs (default 1).
#![allow(missing_docs)]

use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use kelvin_engine::NullObserver;

const KEPLER36C: &str = include_str!("../../../examples/kepler36c.toml");
const BENCHMARK_TRACK: &str = "[planet]\nmass_mearth = 5.0\nf_env = 0.02\na_au = 0.1\n\
                               [run]\nage_gyr = 10.0\nmass_loss = true\n";

type Error = Box<dyn std::error::Error>;

#[inline(never)]
fn measured_runs(cfg: &Config, tables: &SharedTables, n: usize) -> Result<usize, Error> {
    let mut steps = 0;
    for _ in 0..n {
        steps += evolve_in_memory(cfg, tables, &mut NullObserver)?.steps;
    }
    Ok(steps)
}

fn main() -> Result<(), Error> {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "benchmark".into());
    let n: usize = match args.next() {
        None => 1,
        Some(s) => s.parse().ok().filter(|&n| n > 0).ok_or_else(|| {
            format!("the number of warm runs must be a positive integer, not {s:?}")
        })?,
    };
    let text = match which.as_str() {
        "kepler36c" => KEPLER36C.to_string(),
        "benchmark" => BENCHMARK_TRACK.to_string(),
        path => std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?,
    };
    let cfg = Config::from_toml_str(&text, &which)?;
    let tables = SharedTables::load(&cfg)?;
    let s = evolve_in_memory(&cfg, &tables, &mut NullObserver)?;
    let t = std::time::Instant::now();
    let steps = measured_runs(&cfg, &tables, n)?;
    let dt = t.elapsed().as_secs_f64() / n as f64;
    eprintln!(
        "{which}: {} steps, {} Newton iterations; {n} warm runs, {:.1} ms each ({steps} steps)",
        s.steps,
        s.newton_iterations,
        dt * 1e3
    );
    Ok(())
}
