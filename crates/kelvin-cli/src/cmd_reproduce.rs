//! `kelvin reproduce NAME`: one result of Chen & Rogers (2016), computed and compared.

use clap::{Args, ValueEnum};
use kelvin::config::{Config, CoreChoice};
use kelvin::experiments::tables::{read_radius_table, run_cells, write_outputs};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Which result.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Experiment {
    /// CR16 Table 2: rocky cores, radii at 10 Gyr, no mass loss.
    Table2,
    /// CR16 Table 3: ice–rock cores, radii at 10 Gyr, no mass loss.
    Table3,
    /// CR16 Table 4: refit the radius model to kelvin's grid (rocky and ice–rock).
    Table4,
}

/// Arguments of `kelvin reproduce`.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// The result to reproduce.
    #[arg(value_enum)]
    pub experiment: Experiment,
    /// The paper's values (CSV); default: the project's copy in reference/.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Base configuration for physics and controls (planet keys are set per cell).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parallel runs (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
}

/// Runs `kelvin reproduce`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Experiment::Table4 = a.experiment {
        return run_table4(a);
    }
    let (name, file, core, title) = match a.experiment {
        Experiment::Table2 => (
            "table2",
            "table2_rocky_10gyr_radii.csv",
            CoreChoice::Rocky,
            "CR16 Table 2 (rocky cores, 10 Gyr): paper vs kelvin",
        ),
        Experiment::Table3 | Experiment::Table4 => (
            "table3",
            "table3_icerock_10gyr_radii.csv",
            CoreChoice::Icerock,
            "CR16 Table 3 (ice-rock cores, 10 Gyr): paper vs kelvin",
        ),
    };
    let reference = a
        .reference
        .clone()
        .unwrap_or_else(|| PathBuf::from("reference").join(file));
    let cells = read_radius_table(&reference)?;
    let base = match &a.config {
        Some(p) => Config::from_file(p)?,
        None => Config::default(),
    };
    let jobs = jobs_or_cores(a.jobs);
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(name));
    let t0 = std::time::Instant::now();
    let results = run_cells(
        &cells,
        core,
        10.0,
        &base,
        jobs,
        std::io::stderr().is_terminal(),
    )?;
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

fn jobs_or_cores(jobs: Option<usize>) -> usize {
    jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}

fn run_table4(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    use kelvin::experiments::table4::reproduce_table4;
    let reference = a
        .reference
        .clone()
        .unwrap_or_else(|| PathBuf::from("reference/table4_fit_coefficients.csv"));
    let base = match &a.config {
        Some(p) => Config::from_file(p)?,
        None => Config::default(),
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs/table4"));
    let jobs = jobs_or_cores(a.jobs);
    for core in [CoreChoice::Rocky, CoreChoice::Icerock] {
        let t0 = std::time::Instant::now();
        let o = reproduce_table4(
            core,
            &reference,
            &base,
            &out,
            jobs,
            std::io::stderr().is_terminal(),
        )?;
        println!(
            "{:?} cores: {} tracks ({} reached 10 Gyr) in {:.1} s; {} samples fitted",
            core,
            o.tracks,
            o.tracks_complete,
            t0.elapsed().as_secs_f64(),
            o.fit.n_used
        );
        println!("{}", o.markdown);
    }
    println!(
        "written: {}/table4_{{rocky,icerock}}.{{csv,md,svg,png}}",
        out.display()
    );
    Ok(())
}
