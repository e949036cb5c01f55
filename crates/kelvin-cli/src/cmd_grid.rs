//! `kelvin grid`: a declared grid of runs in parallel; `kelvin grid merge`: join shards.

use clap::{Args, Subcommand};
use kelvin::config::Config;
use kelvin::grid::{merge, parse_shard, run_grid, GridOutput, GridSpec, GridTable, RunOptions};
use kelvin::gridrun::{point_config, run_point, validate_spec};
use kelvin::physics::SharedTables;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `kelvin grid`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct GridArgs {
    #[command(subcommand)]
    pub sub: Option<GridSub>,
    /// Grid file (TOML: [base], [[axis]], [sample]).
    pub grid: Option<PathBuf>,
    /// Parallel runs (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder (grid.csv, grid.parquet).
    #[arg(long, default_value = "runs/grid")]
    pub out: PathBuf,
    /// Run only the runs with run_id % N == K (zero-based "K/N"), for job arrays.
    #[arg(long)]
    pub shard: Option<String>,
    /// Skip the runs already in the output folder.
    #[arg(long)]
    pub resume: bool,
    /// Leave out wall times, so repeated runs give byte-identical files.
    #[arg(long)]
    pub no_timing: bool,
}

/// Subcommands of `kelvin grid`.
#[derive(Subcommand, Debug)]
pub enum GridSub {
    /// Join shard output folders (or grid.csv / grid.parquet files) into one table.
    Merge {
        /// Shard folders or files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs `kelvin grid`.
pub fn run(a: &GridArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(GridSub::Merge { shards, out }) = &a.sub {
        let tables = shards
            .iter()
            .map(|p| GridTable::read_any(p))
            .collect::<Result<Vec<_>, _>>()?;
        let merged = merge(&tables)?;
        GridOutput::create(out)?.finish(&merged)?;
        println!(
            "merged {} shards: {} rows into {}",
            shards.len(),
            merged.rows.len(),
            out.display()
        );
        return Ok(());
    }
    let Some(path) = &a.grid else {
        return Err("give a grid file: kelvin grid GRID.toml [--jobs N] [--out DIR]".into());
    };
    let spec = GridSpec::from_path(path)?;
    validate_spec(&spec)?;
    // One set of tables for every run: the EOS section must be the same for all points.
    let cfgs: Vec<Config> = spec
        .runs()
        .iter()
        .map(point_config)
        .collect::<Result<_, _>>()?;
    let first = cfgs.first().cloned().unwrap_or_default();
    if cfgs
        .iter()
        .any(|c| c.eos != first.eos || c.kap != first.kap)
    {
        return Err(
            "the [eos] and [kap] sections must be the same for every grid point (one set of tables)"
                .into(),
        );
    }
    let tables = SharedTables::load(&first)?;
    let out = GridOutput::create(&a.out)?;
    let opts = RunOptions {
        jobs: a.jobs.unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        }),
        shard: a.shard.as_deref().map(parse_shard).transpose()?,
        resume_from: if a.resume {
            out.load_existing(&spec)?
        } else {
            None
        },
        journal: Some(out.journal_path()),
        progress: std::io::stderr().is_terminal(),
        record_wall_time: !a.no_timing,
        ..RunOptions::default()
    };
    let table = run_grid(&spec, &opts, &|p| run_point(p, &tables))?;
    out.finish(&table)?;
    let failed = table
        .rows
        .iter()
        .filter(|r| matches!(r.status, kelvin::grid::RunStatus::Failed))
        .count();
    println!(
        "{} rows ({} failed) written to {} and {}",
        table.rows.len(),
        failed,
        out.csv_path().display(),
        out.parquet_path().display()
    );
    Ok(())
}
