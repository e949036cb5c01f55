//! `kelvin reproduce kepler36`: Kepler-36 b and c with mass loss (CR16 §3.2, fig:kepler36)
//! and the constant-mass twin of c, computed and compared with the paper.

use super::common::{
    base_config, jobs_or_cores, out_or_default, print_outcome, progress, ReproduceArgs,
};
use kelvin_experiments::kepler36::reproduce_kepler36;

/// Runs `kelvin reproduce kepler36` (`--config` sets the physics; planets are set per run).
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let base = base_config(a)?;
    let out = out_or_default(a, "kepler36");
    let jobs = jobs_or_cores(a.jobs);
    let t0 = std::time::Instant::now();
    let o = reproduce_kepler36(&base, &out, jobs, progress())?;
    print_outcome(&o, t0, jobs, &out, "kepler36");
    Ok(())
}
