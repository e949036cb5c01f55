//! `kelvin reproduce table2|table3`: CR16 Tables 2 and 3 (radii at 10 Gyr without mass
//! loss, rocky and ice–rock cores), computed and compared with the paper.

use super::common::{
    base_config, jobs_or_cores, out_or_default, progress, Experiment, ReproduceArgs,
};
use kelvin::config::CoreChoice;
use kelvin_experiments::reference::{ReferenceSource, TABLE2_FILE, TABLE3_FILE};
use kelvin_experiments::tables::{read_radius_table_from, run_cells, write_outputs};

/// Runs `kelvin reproduce table2` or `table3`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let (name, file, core, title) = match a.experiment {
        Experiment::Table2 => (
            "table2",
            TABLE2_FILE,
            CoreChoice::Rocky,
            "CR16 Table 2 (rocky cores, 10 Gyr): paper vs kelvin",
        ),
        Experiment::Table3 => (
            "table3",
            TABLE3_FILE,
            CoreChoice::Icerock,
            "CR16 Table 3 (ice-rock cores, 10 Gyr): paper vs kelvin",
        ),
        other => return Err(format!("`{other:?}` is not CR16 Table 2 or 3").into()),
    };
    let reference = ReferenceSource::or_embedded(a.reference.as_deref(), file);
    let cells = read_radius_table_from(&reference)?;
    let base = base_config(a)?;
    let jobs = jobs_or_cores(a.jobs);
    let out = out_or_default(a, name);
    let t0 = std::time::Instant::now();
    let results = run_cells(&cells, core, 10.0, &base, jobs, progress())?;
    let wall = t0.elapsed().as_secs_f64();
    let s = write_outputs(name, title, &results, &out)?;
    println!("{title}");
    println!(
        "{} runs in {wall:.1} s on {jobs} threads; {} of {} paper cells computed",
        results.len(),
        s.computed,
        s.paper_cells
    );
    println!(
        "median |dR/R| = {:.2} %, 95th percentile = {:.2} %, mean dR/R = {:+.2} %",
        100.0 * s.median_abs_rel,
        100.0 * s.p95_abs_rel,
        100.0 * s.mean_rel
    );
    println!(
        "written: {0}/{name}.csv, {0}/{name}_summary.txt, {0}/{name}.svg, {0}/{name}.png",
        out.display()
    );
    Ok(())
}
