//! CR16 Tables 2 and 3: radii at 10 Gyr of planets with Earth-like (Table 2) or ice–rock
//! (Table 3) cores, 1–20 M⊕, f_env 0.01–20 %, at 0.1, 10 and 1000 F⊕, without mass loss.

use crate::common::{par_map, ReproduceError};
use crate::reference::ReferenceSource;
use crate::report::count_labels;
use kelvin::config::{Config, CoreChoice};
use kelvin::engine::NullObserver;
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use std::fmt::Write as _;
use std::path::Path;

/// One cell of a radius table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadiusCell {
    /// Flux [F⊕].
    pub flux_fearth: f64,
    /// Total mass [M⊕].
    pub mass_mearth: f64,
    /// Envelope mass fraction.
    pub f_env: f64,
    /// The paper's radius at 10 Gyr [R⊕] (NaN where the paper left the cell blank).
    pub radius_rearth: f64,
}

/// The rows of a numeric reference CSV: lines starting with `#` and blank lines skipped, the
/// first other line must equal `header`, every row holds as many numbers as the header names.
/// Returns (1-based line, values) per row; malformed input is refused with the line named.
pub(crate) fn read_numeric_csv(
    source: &ReferenceSource,
    header: &str,
) -> Result<Vec<(usize, Vec<f64>)>, ReproduceError> {
    let text = source.text()?;
    let path = source.label();
    let bad = |line: usize, reason: String| ReproduceError::Reference {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'));
    let (hline, found) = lines
        .next()
        .map(|(i, l)| (i + 1, l.trim()))
        .unwrap_or((1, ""));
    if found != header {
        return Err(bad(
            hline,
            format!("unexpected header `{found}` (expected `{header}`)"),
        ));
    }
    let ncols = header.split(',').count();
    let mut rows = Vec::new();
    for (i, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = l
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| bad(i + 1, format!("not a number: {e}")))?;
        if v.len() != ncols {
            return Err(bad(
                i + 1,
                format!("expected {ncols} columns, got {}", v.len()),
            ));
        }
        rows.push((i + 1, v));
    }
    if rows.is_empty() {
        return Err(bad(hline, "no rows".into()));
    }
    Ok(rows)
}

/// Reads a Table 2/3 CSV file (`flux_fearth,mass_mearth,f_env,radius_rearth`).
pub fn read_radius_table(path: &Path) -> Result<Vec<RadiusCell>, ReproduceError> {
    read_radius_table_from(&ReferenceSource::File(path.to_path_buf()))
}

/// Reads a Table 2/3 CSV from a file or the embedded copy (see [`read_radius_table`]).
pub fn read_radius_table_from(source: &ReferenceSource) -> Result<Vec<RadiusCell>, ReproduceError> {
    Ok(
        read_numeric_csv(source, "flux_fearth,mass_mearth,f_env,radius_rearth")?
            .into_iter()
            .map(|(_, v)| RadiusCell {
                flux_fearth: v[0],
                mass_mearth: v[1],
                f_env: v[2],
                radius_rearth: v[3],
            })
            .collect(),
    )
}

/// kelvin's result for one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResult {
    /// The cell.
    pub cell: RadiusCell,
    /// kelvin's radius at the age [R⊕] (NaN if the run did not reach it).
    pub radius_rearth: f64,
    /// The run's stop reason (or the error).
    pub stop: String,
    /// Steps taken.
    pub steps: usize,
    /// Wall time [s].
    pub wall_s: f64,
    /// Entropy of the initial model [k_B/baryon] (NaN when none was built).
    pub initial_entropy_kb: f64,
    /// Whether the initial model sits at the floor of the initial-model entropy search
    /// (`controls.initial_s_min_kb`, or 0.5 below CR16's s_max when that is lower): the
    /// search found no hotter bound start.
    pub floor_start: bool,
}

/// Summary numbers of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Cells the paper has a value for.
    pub paper_cells: usize,
    /// Of those, cells kelvin computed.
    pub computed: usize,
    /// Median |ΔR/R|.
    pub median_abs_rel: f64,
    /// 95th percentile |ΔR/R|.
    pub p95_abs_rel: f64,
    /// Mean ΔR/R (signed).
    pub mean_rel: f64,
    /// Largest |ΔR/R| and its cell.
    pub worst: Option<(f64, RadiusCell)>,
    /// Runs (of every cell, with or without a paper value) that started at the entropy
    /// search's floor.
    pub floor_starts: usize,
}

/// The q-quantile of ascending `sorted` (linear interpolation between order statistics; NaN
/// when empty).
pub(crate) fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (i, w) = (pos.floor() as usize, pos.fract());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] * (1.0 - w) + sorted[j] * w
}

/// Summarises paper vs kelvin over the cells the paper has a value for.
pub fn summarize(results: &[CellResult]) -> Summary {
    let with_paper: Vec<&CellResult> = results
        .iter()
        .filter(|r| r.cell.radius_rearth.is_finite())
        .collect();
    let rel: Vec<(f64, RadiusCell)> = with_paper
        .iter()
        .filter(|r| r.radius_rearth.is_finite())
        .map(|r| (r.radius_rearth / r.cell.radius_rearth - 1.0, r.cell))
        .collect();
    let mut abs: Vec<f64> = rel.iter().map(|(d, _)| d.abs()).collect();
    abs.sort_by(f64::total_cmp);
    Summary {
        paper_cells: with_paper.len(),
        computed: rel.len(),
        median_abs_rel: percentile(&abs, 0.5),
        p95_abs_rel: percentile(&abs, 0.95),
        mean_rel: rel.iter().map(|(d, _)| d).sum::<f64>() / rel.len().max(1) as f64,
        worst: rel
            .iter()
            .copied()
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs())),
        floor_starts: results.iter().filter(|r| r.floor_start).count(),
    }
}

/// Runs every cell (no mass loss) to `age_gyr` and returns kelvin's radii, in input order.
pub fn run_cells(
    cells: &[RadiusCell],
    core: CoreChoice,
    age_gyr: f64,
    base: &Config,
    jobs: usize,
    progress: bool,
) -> Result<Vec<CellResult>, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let results = par_map(cells, jobs, progress, |c| {
        let mut cfg = base.clone();
        cfg.planet.mass_mearth = Some(c.mass_mearth);
        cfg.planet.f_env = Some(c.f_env);
        cfg.planet.flux_fearth = Some(c.flux_fearth);
        cfg.planet.a_au = None;
        cfg.planet.core = core;
        cfg.run.age_gyr = age_gyr;
        cfg.run.mass_loss = false;
        let s_floor = cfg
            .controls
            .initial_s_min_kb
            .min(kelvin::engine::cr16_s_max_kb(c.mass_mearth) - 0.5);
        let r = match evolve_in_memory(&cfg, &tables, &mut NullObserver) {
            Ok(s) => {
                let reached = matches!(s.stop, kelvin::engine::StopReason::MaxAge);
                let radius = s
                    .final_row
                    .as_ref()
                    .filter(|_| reached)
                    .map_or(f64::NAN, |r| r.radius_rearth);
                CellResult {
                    cell: *c,
                    radius_rearth: radius,
                    stop: s.stop.label().into(),
                    steps: s.steps,
                    wall_s: s.wall_time_s,
                    initial_entropy_kb: s.initial_entropy_kb,
                    floor_start: (s.initial_entropy_kb - s_floor).abs() < 1e-6,
                }
            }
            Err(e) => CellResult {
                cell: *c,
                radius_rearth: f64::NAN,
                stop: format!("error: {e}"),
                steps: 0,
                wall_s: 0.0,
                initial_entropy_kb: f64::NAN,
                floor_start: false,
            },
        };
        r
    })?;
    Ok(results)
}

/// Writes `DIR/NAME.csv`, `DIR/NAME_summary.txt`, `DIR/NAME.svg` and `DIR/NAME.png`.
pub fn write_outputs(
    name: &str,
    title: &str,
    results: &[CellResult],
    out: &Path,
) -> Result<Summary, ReproduceError> {
    std::fs::create_dir_all(out).map_err(|source| kelvin::io::OutputError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let mut csv = String::from(
        "flux_fearth,mass_mearth,f_env,radius_paper_rearth,radius_kelvin_rearth,rel_diff,stop_reason,steps,wall_s,initial_entropy_kb,floor_start\n",
    );
    for r in results {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{:.3},{:.4},{}",
            r.cell.flux_fearth,
            r.cell.mass_mearth,
            r.cell.f_env,
            r.cell.radius_rearth,
            r.radius_rearth,
            r.radius_rearth / r.cell.radius_rearth - 1.0,
            r.stop.replace(',', ";"),
            r.steps,
            r.wall_s,
            r.initial_entropy_kb,
            r.floor_start
        );
    }
    kelvin::io::write_atomic(&out.join(format!("{name}.csv")), &csv)?;
    let s = summarize(results);
    let mut text = format!(
        "{title}\npaper cells: {}\ncomputed by kelvin: {}\nmedian |dR/R|: {:.2} %\n95th percentile |dR/R|: {:.2} %\nmean dR/R: {:+.2} %\n",
        s.paper_cells,
        s.computed,
        100.0 * s.median_abs_rel,
        100.0 * s.p95_abs_rel,
        100.0 * s.mean_rel
    );
    let _ = writeln!(
        text,
        "runs starting at the entropy search's floor: {}",
        s.floor_starts
    );
    if let Some((d, c)) = s.worst {
        let _ = writeln!(
            text,
            "worst cell: {:+.2} % at {} F_earth, {} M_earth, f_env {}",
            100.0 * d,
            c.flux_fearth,
            c.mass_mearth,
            c.f_env
        );
    }
    let stops = count_labels(results.iter().map(|r| r.stop.as_str()));
    for (k, n) in &stops {
        let _ = writeln!(text, "runs ending {k}: {n}");
    }
    kelvin::io::write_atomic(&out.join(format!("{name}_summary.txt")), &text)?;
    let points: Vec<kelvin_plot::ComparisonPoint> = results
        .iter()
        .filter(|r| r.cell.radius_rearth.is_finite() && r.radius_rearth.is_finite())
        .map(|r| kelvin_plot::ComparisonPoint {
            group: format!("{} F⊕", r.cell.flux_fearth),
            reference: r.cell.radius_rearth,
            model: r.radius_rearth,
            x: r.cell.mass_mearth,
        })
        .collect();
    if !points.is_empty() {
        let fig = kelvin_plot::ComparisonFigure::new(
            title,
            "R_p at 10 Gyr [R⊕]",
            kelvin_plot::Scale::Log10,
            kelvin_plot::AxisSpec::log10("M_p [M⊕]"),
            points,
        );
        kelvin_plot::plot_comparison(&fig, &out.join(name))?;
    }
    Ok(s)
}
