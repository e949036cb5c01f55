//! `kelvin reproduce benchmarks`: the CR16 §3.2 mass-loss benchmarks (Murray-Clay et al. 2009,
//! Owen & Wu 2013, Lopez & Fortney 2013), computed and compared with the paper.

use super::common::{
    base_config, jobs_or_cores, out_or_default, print_outcome, progress, ReproduceArgs,
};
use kelvin_experiments::benchmarks::reproduce_benchmarks;

/// Runs `kelvin reproduce benchmarks` (`--config` sets the physics; planets are set per run).
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let base = base_config(a)?;
    let out = out_or_default(a, "benchmarks");
    let jobs = jobs_or_cores(a.jobs);
    let t0 = std::time::Instant::now();
    let o = reproduce_benchmarks(&base, &out, jobs, progress())?;
    print_outcome(&o, t0, jobs, &out, "benchmarks");
    Ok(())
}
