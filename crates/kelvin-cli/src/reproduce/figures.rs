//! `kelvin reproduce massradius|lowdensity|proxy|tauenv`: the figures of CR16 §5 with mass
//! loss (Figs. 1–3 and 5). `--no-giants` skips the gas-giant panel of `massradius`.

use super::common::{
    base_config, jobs_or_cores, out_or_default, progress, Experiment, ReproduceArgs,
};
use kelvin_experiments::figures::{lowdensity, massradius, proxy, tauenv};

/// Runs the figure named in `a`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let base = base_config(a)?;
    let jobs = jobs_or_cores(a.jobs);
    let progress = progress();
    let name = match a.experiment {
        Experiment::Massradius => "massradius",
        Experiment::Lowdensity => "lowdensity",
        Experiment::Proxy => "proxy",
        Experiment::Tauenv => "tauenv",
        other => return Err(format!("`{other:?}` is not a figure of CR16 §5").into()),
    };
    let out = out_or_default(a, name);
    let t0 = std::time::Instant::now();
    let summary = match a.experiment {
        Experiment::Massradius => {
            let giants = !a.no_giants;
            massradius::reproduce_massradius(&base, &out, jobs, progress, giants)?.summary
        }
        Experiment::Lowdensity => {
            lowdensity::reproduce_lowdensity(&base, &out, jobs, progress)?.summary
        }
        Experiment::Proxy => proxy::reproduce_proxy(&base, &out, jobs, progress)?.summary,
        _ => tauenv::reproduce_tauenv(&base, &out, jobs, progress)?.summary,
    };
    super::common::print_wall(&summary, t0, &out);
    Ok(())
}
