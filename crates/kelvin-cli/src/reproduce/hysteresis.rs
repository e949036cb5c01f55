//! `kelvin reproduce hysteresis`: mass-losing against constant-mass planets of the same mass
//! and f_env (CR16 §4.4, fig:RvM_samef).

use super::common::{
    base_config, jobs_or_cores, out_or_default, print_outcome, progress, ReproduceArgs,
};
use kelvin_experiments::hysteresis::reproduce_hysteresis;

/// Runs `kelvin reproduce hysteresis` (`--config` sets the physics; planets are set per run).
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let base = base_config(a)?;
    let out = out_or_default(a, "hysteresis");
    let jobs = jobs_or_cores(a.jobs);
    let t0 = std::time::Instant::now();
    let o = reproduce_hysteresis(&base, &out, jobs, progress())?;
    print_outcome(&o, t0, jobs, &out, "hysteresis");
    Ok(())
}
