//! `kelvin grid`: a declared grid of runs in parallel; `kelvin grid merge`: join shards.

use clap::{Args, Subcommand};
use kelvin::config::Config;
use kelvin::grid::{
    check_complete, merge, parse_shard, run_grid, GridOutput, GridSpec, GridTable, RunOptions,
    RunStatus,
};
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
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Replace the grid already in the output folder (default: refuse it before any work).
    #[arg(long)]
    pub overwrite: bool,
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
        /// Merge even if runs of the grid are missing (a shard not given or unfinished).
        #[arg(long)]
        allow_partial: bool,
    },
}

/// `grid.json`, written beside `grid.csv`: what the folder holds, so that `merge` can tell a
/// complete set of shards.
const MANIFEST: &str = "grid.json";

/// The number of runs of the whole grid recorded in a shard folder's manifest.
fn manifest_runs(path: &std::path::Path) -> Result<Option<u64>, Box<dyn std::error::Error>> {
    let m = path.join(MANIFEST);
    if !path.is_dir() || !m.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&m).map_err(|e| format!("{}: {e}", m.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: not valid JSON: {e}", m.display()))?;
    v.get("grid_runs")
        .and_then(serde_json::Value::as_u64)
        .map(Some)
        .ok_or_else(|| format!("{}: no `grid_runs` number", m.display()).into())
}

/// Runs `kelvin grid`.
pub fn run(a: &GridArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(GridSub::Merge {
        shards,
        out,
        allow_partial,
    }) = &a.sub
    {
        let tables = shards
            .iter()
            .map(|p| GridTable::read_any(p))
            .collect::<Result<Vec<_>, _>>()?;
        let merged = merge(&tables)?;
        let mut sizes = Vec::new();
        for p in shards {
            sizes.push(manifest_runs(p)?);
        }
        let expected = match sizes.iter().copied().collect::<Option<Vec<u64>>>() {
            Some(v) if v.windows(2).all(|w| w[0] == w[1]) => v.first().copied(),
            Some(_) => {
                return Err(crate::InvalidInput(
                    "merge: the shards' grid.json disagree on the grid's size (shards of \
                     different grids?)"
                        .into(),
                )
                .into())
            }
            None => None,
        };
        let complete = match check_complete(&merged, expected) {
            Err(e) if !allow_partial => return Err(e.into()),
            Err(e) => {
                eprintln!("warning: {e}");
                false
            }
            Ok(()) => true,
        };
        GridOutput::create(out)?.finish(&merged)?;
        write_manifest(out, expected, None)?;
        println!(
            "merged {} shards: {} rows into {}{}",
            shards.len(),
            merged.rows.len(),
            out.display(),
            if complete { "" } else { " (partial)" }
        );
        return Ok(());
    }
    let Some(path) = &a.grid else {
        return Err(crate::InvalidInput(
            "give a grid file: kelvin grid GRID.toml [--jobs N] [--out DIR]".into(),
        )
        .into());
    };
    let spec = GridSpec::from_path(path)?;
    let existing = GridOutput::new(&a.out);
    if !a.resume
        && !a.overwrite
        && (existing.csv_path().exists() || existing.journal_path().exists())
    {
        return Err(crate::OutputRefused(format!(
            "{} already holds a grid (grid.csv or an unfinished journal); pass --resume to \
             continue it or --overwrite to replace it",
            a.out.display()
        ))
        .into());
    }
    if spec.n_runs() >= 10_000 {
        // ≈ 50 µs a point: say what the wait is for.
        eprintln!(
            "checking the configurations of {} runs before the first one …",
            spec.n_runs()
        );
    }
    validate_spec(&spec)?;
    // One set of tables for every run: the [eos] and [kap] sections must be the same for all
    // points, which only an axis over one of their keys can break.
    let first = match spec.run(0) {
        Some(p) => point_config(&p)?,
        None => Config::default(),
    };
    let varies_tables = spec
        .axis_keys()
        .iter()
        .any(|k| k.starts_with("eos.") || k.starts_with("kap."));
    if varies_tables {
        for id in 1..spec.n_runs() {
            let Some(p) = spec.run(id) else { continue };
            let c = point_config(&p)?;
            if c.eos != first.eos || c.kap != first.kap {
                return Err(crate::InvalidInput(format!(
                    "the [eos] and [kap] sections must be the same for every grid point (one \
                     set of tables); run {id} differs from run 0"
                ))
                .into());
            }
        }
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
    let shard = opts.shard;
    let table = run_grid(&spec, &opts, &|p| Ok(run_point(p, &tables)?))?;
    out.finish(&table)?;
    write_manifest(&a.out, Some(spec.n_runs()), shard)?;
    let by_run = table.by_run();
    let failed = by_run
        .values()
        .filter(|rows| rows.iter().any(|r| r.status == RunStatus::Failed))
        .count();
    println!(
        "{} runs, {} rows ({} runs failed) written to {} and {}",
        by_run.len(),
        table.rows.len(),
        failed,
        out.csv_path().display(),
        out.parquet_path().display()
    );
    if !by_run.is_empty() && failed == by_run.len() {
        return Err(crate::NothingProduced(format!(
            "every run of the grid failed (see the `error` column of {})",
            out.csv_path().display()
        ))
        .into());
    }
    Ok(())
}

/// Writes `DIR/grid.json`: the whole grid's run count and this folder's shard.
fn write_manifest(
    dir: &std::path::Path,
    grid_runs: Option<u64>,
    shard: Option<(u64, u64)>,
) -> Result<(), Box<dyn std::error::Error>> {
    let v = serde_json::json!({
        "grid_runs": grid_runs,
        "shard": shard.map(|(k, n)| format!("{k}/{n}")),
    });
    kelvin::grid::write_atomic(&dir.join(MANIFEST), format!("{v:#}\n").as_bytes())?;
    Ok(())
}
