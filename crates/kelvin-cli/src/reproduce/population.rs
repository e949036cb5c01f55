//! `kelvin reproduce population`: the population synthesis of CR16 §5.5–6.1 (Figs. 6–8).
//! `--seed` (default 2016) and `--count` (planets per orbit, default 1200) set it.

use super::common::{base_config, jobs_or_cores, out_or_default, progress, ReproduceArgs};
use kelvin_experiments::population::{reproduce_population, PopulationSpec};

/// Runs `kelvin reproduce population`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let base = base_config(a)?;
    let jobs = jobs_or_cores(a.jobs);
    let out = out_or_default(a, "population");
    let t0 = std::time::Instant::now();
    let mut spec = PopulationSpec::default();
    if let Some(s) = a.seed {
        spec.seed = s;
    }
    if let Some(n) = a.count {
        if n == 0 {
            return Err(crate::InvalidInput("--count must be at least 1".into()).into());
        }
        spec.n_per_orbit = n;
    }
    let summary = reproduce_population(&spec, &base, &out, jobs, progress())?.summary;
    super::common::print_wall(&summary, t0, &out);
    Ok(())
}
