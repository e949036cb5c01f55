//! CR16 Table 1: radii of gas giants with 50/50 ice–rock cores (CR16 §3.1, after Fortney,
//! Marley & Barnes 2007).
//!
//! The grid: total masses 0.0535–11.31 M_J, core masses 0/10/25/50/100 M⊕, orbits
//! 0.02/0.045/0.1/1 AU around the Sun (1 L☉, constant), no mass loss and no core luminosity
//! (`planet.core_luminosity = false`: L_core = 0, neither radiogenic heat nor the
//! −c_v M_core dT/dt term of CR16 eq. 4), radii at τ = 2/3 at 0.3, 1 and 4.5 Gyr. One track
//! per (mass, core, orbit) runs to the oldest age and is sampled at every age of the
//! reference (interpolated in ln age between the bracketing steps).
//!
//! **Coreless planets.** The engine's inner boundary is a core of positive mass, so the
//! "0 M⊕" column is computed with an inert core of [`CORELESS_CORE_MEARTH`] = 0.02 M⊕
//! (5 × 10⁻⁵ of the lightest coreless planet with a paper value, 0.406 M_J; the 50/50 radius
//! relation is defined from 0.01 M⊕ up). With L_core = 0 such a core is only a small hard
//! sphere at the centre (0.3 R⊕); the radius does not depend on it (tested: 0.02 vs
//! 0.06 M⊕ within 0.2 % at 4.5 Gyr). The engine's cap of a bound initial model at
//! `controls.initial_max_core_radii` core radii is lifted for these tracks
//! ([`CORELESS_MAX_CORE_RADII`]); the Hill- and Bondi-radius caps remain.
//!
//! **Hot starts.** The engine's hottest-bound search can settle on a cold envelope for
//! close-in giants; each track is tried with raised lower ends of that search
//! ([`INITIAL_S_MIN_LADDER_KB`]) and the first run reaching the last age is kept.
//!
//! Cells the paper left blank (`nan`) are computed and written too; the statistics are over
//! the cells the paper has a value for.

use crate::common::{par_map, ReproduceError};
use crate::reference::ReferenceSource;
use crate::report::count_labels;
use crate::tables::{percentile, read_numeric_csv};
use kelvin::api::constants::{M_EARTH_CGS, M_JUPITER_CGS};
use kelvin::config::{Config, CoreChoice};
use kelvin::gridrun::Sampler;
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Stand-in core mass [M⊕] of the paper's coreless (0 M⊕) planets: the engine needs a core
/// of positive mass as its inner boundary.
pub const CORELESS_CORE_MEARTH: f64 = 0.02;

/// The header of the reference CSV.
pub const TABLE1_HEADER: &str = "age_gyr,a_au,core_mass_mearth,mass_mjup,radius_rearth";

/// One Jupiter mass in Earth masses (ratio of the GM values of `kelvin::api::constants`).
pub fn mjup_in_mearth() -> f64 {
    M_JUPITER_CGS / M_EARTH_CGS
}

/// One cell of CR16 Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table1Cell {
    /// Planet age [Gyr].
    pub age_gyr: f64,
    /// Orbit around the Sun [AU].
    pub a_au: f64,
    /// Core mass [M⊕] (0 = coreless).
    pub core_mass_mearth: f64,
    /// Total planet mass [M_J].
    pub mass_mjup: f64,
    /// The paper's radius at τ = 2/3 [R⊕] (NaN where the paper has no model).
    pub radius_rearth: f64,
}

/// Reads the Table 1 CSV ([`TABLE1_HEADER`]); lines starting with `#` are comments.
/// Malformed input is refused with the 1-based line named.
pub fn read_table1(path: &Path) -> Result<Vec<Table1Cell>, ReproduceError> {
    read_table1_from(&ReferenceSource::File(path.to_path_buf()))
}

/// Reads the Table 1 CSV from a file or the embedded copy (see [`read_table1`]).
pub fn read_table1_from(source: &ReferenceSource) -> Result<Vec<Table1Cell>, ReproduceError> {
    let path = source.label();
    let bad = |line: usize, reason: String| ReproduceError::Reference {
        path: path.clone(),
        line,
        reason,
    };
    let mut cells = Vec::new();
    for (line, v) in read_numeric_csv(source, TABLE1_HEADER)? {
        let [age_gyr, a_au, core_mass_mearth, mass_mjup, radius_rearth] = v[..] else {
            return Err(bad(line, format!("expected 5 columns, got {}", v.len())));
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(age_gyr) {
            return Err(bad(line, format!("age_gyr = {age_gyr} must be positive")));
        }
        if !positive(a_au) {
            return Err(bad(line, format!("a_au = {a_au} must be positive")));
        }
        if !positive(mass_mjup) {
            return Err(bad(
                line,
                format!("mass_mjup = {mass_mjup} must be positive"),
            ));
        }
        if !(core_mass_mearth.is_finite() && core_mass_mearth >= 0.0) {
            return Err(bad(
                line,
                format!("core_mass_mearth = {core_mass_mearth} must be >= 0"),
            ));
        }
        if core_mass_mearth >= mass_mjup * mjup_in_mearth() && !radius_rearth.is_nan() {
            return Err(bad(
                line,
                format!(
                    "core of {core_mass_mearth} M_earth is not lighter than the planet ({mass_mjup} M_J) but a radius is given"
                ),
            ));
        }
        if !(radius_rearth.is_nan() || positive(radius_rearth)) {
            return Err(bad(
                line,
                format!("radius_rearth = {radius_rearth} must be positive or nan"),
            ));
        }
        cells.push(Table1Cell {
            age_gyr,
            a_au,
            core_mass_mearth,
            mass_mjup,
            radius_rearth,
        });
    }
    Ok(cells)
}

/// One evolution track of the grid: a planet at an orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table1Track {
    /// Orbit [AU].
    pub a_au: f64,
    /// Core mass [M⊕] as in the table (0 = coreless).
    pub core_mass_mearth: f64,
    /// Total mass [M_J].
    pub mass_mjup: f64,
}

impl Table1Track {
    /// Whether the planet has an envelope (core lighter than the total mass); the paper's
    /// grid has blank cells where it has none (e.g. a 25 M⊕ core in 0.0535 M_J = 17 M⊕).
    pub fn has_envelope(&self) -> bool {
        self.core_mass_mearth < self.mass_mjup * mjup_in_mearth()
    }

    /// The track of a cell.
    pub fn of(c: &Table1Cell) -> Self {
        Self {
            a_au: c.a_au,
            core_mass_mearth: c.core_mass_mearth,
            mass_mjup: c.mass_mjup,
        }
    }

    /// The core mass the engine is given [M⊕]: the table's, or `coreless_core_mearth` for a
    /// coreless planet.
    pub fn engine_core_mearth(&self, coreless_core_mearth: f64) -> f64 {
        if self.core_mass_mearth > 0.0 {
            self.core_mass_mearth
        } else {
            coreless_core_mearth
        }
    }
}

/// The distinct tracks of a set of cells with an envelope, in order of first appearance.
pub fn tracks_of(cells: &[Table1Cell]) -> Vec<Table1Track> {
    let mut out: Vec<Table1Track> = Vec::new();
    for c in cells {
        let t = Table1Track::of(c);
        if t.has_envelope() && !out.contains(&t) {
            out.push(t);
        }
    }
    out
}

/// The distinct ages of a set of cells [Gyr], ascending.
pub fn ages_of(cells: &[Table1Cell]) -> Vec<f64> {
    let mut ages: Vec<f64> = Vec::new();
    for c in cells {
        if !ages.contains(&c.age_gyr) {
            ages.push(c.age_gyr);
        }
    }
    ages.sort_by(f64::total_cmp);
    ages
}

/// The configuration of one Table 1 track on top of `base` (whose physics and controls are
/// kept): 50/50 ice–rock core, orbit around a 1 L☉ host, no mass loss, L_core = 0.
pub fn track_config(
    base: &Config,
    t: &Table1Track,
    coreless_core_mearth: f64,
    age_gyr: f64,
) -> Config {
    let m_mearth = t.mass_mjup * mjup_in_mearth();
    let core = t.engine_core_mearth(coreless_core_mearth);
    let mut cfg = base.clone();
    cfg.planet.mass_mearth = Some(m_mearth);
    cfg.planet.f_env = Some(1.0 - core / m_mearth);
    cfg.planet.a_au = Some(t.a_au);
    cfg.planet.flux_fearth = None;
    cfg.planet.core = CoreChoice::Icerock5050;
    cfg.planet.core_luminosity = false;
    cfg.run.age_gyr = age_gyr;
    cfg.run.mass_loss = false;
    if t.core_mass_mearth <= 0.0 {
        // The engine caps a bound initial model at `initial_max_core_radii` core radii; for
        // the stand-in core (0.3 R⊕) that cap would be a few R⊕, far below any giant. The
        // Hill- and Bondi-radius caps still apply.
        cfg.controls.initial_max_core_radii = CORELESS_MAX_CORE_RADII;
    }
    cfg
}

/// `controls.initial_max_core_radii` of the coreless tracks (no cap in core radii).
pub const CORELESS_MAX_CORE_RADII: f64 = 1.0e6;

/// Lower ends [k_B/baryon] of the engine's hottest-bound search (`controls.initial_s_min_kb`)
/// tried in turn, before the base configuration's own value: the first whose track reaches
/// the last age is kept.
///
/// Why: the engine scans down from CR16's s_max law for the first envelope its shooting can
/// build and falls back to a continuation in flux only when none is found. For close-in
/// giants the direct shooting fails at the hot entropies and can succeed at a cold one
/// (s ≈ 5.5–7.5 k_B/baryon), which would start a Jupiter colder than it is at 0.3 Gyr and
/// keep it small at every age. Raising the lower end lets the continuation find the hot
/// start; radii at ≥ 0.3 Gyr do not depend on which hot start (s₀ = 9.6 vs 10.1 for 1 M_J at
/// 0.045 AU: 0.01 % at 0.3 Gyr).
pub const INITIAL_S_MIN_LADDER_KB: [f64; 4] = [9.0, 8.5, 8.0, 7.0];

/// kelvin's result for one track.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackResult {
    /// The track.
    pub track: Table1Track,
    /// Radius at τ = 2/3 [R⊕] at each requested age (NaN where the run did not reach it).
    pub radii_rearth: Vec<f64>,
    /// The run's stop reason (or the error).
    pub stop: String,
    /// Initial base entropy of the kept run [k_B/baryon] (NaN if none started).
    pub initial_entropy_kb: f64,
    /// Runs tried (see [`INITIAL_S_MIN_LADDER_KB`]).
    pub attempts: usize,
    /// Steps taken by the kept run.
    pub steps: usize,
    /// Wall time of all attempts [s].
    pub wall_s: f64,
}

/// Evolves one track to the last of `ages_gyr` (ascending) and samples its radius at each.
pub fn run_track(
    base: &Config,
    tables: &SharedTables,
    t: &Table1Track,
    ages_gyr: &[f64],
    coreless_core_mearth: f64,
) -> TrackResult {
    let last = ages_gyr.last().copied().unwrap_or(f64::NAN);
    let cfg0 = track_config(base, t, coreless_core_mearth, last);
    let radius_at = |smp: &Sampler, i: usize| {
        smp.values_at(i)
            .and_then(|v| v.iter().find(|(n, _)| n == "radius_rearth").map(|x| x.1))
            .unwrap_or(f64::NAN)
    };
    let ladder: Vec<f64> = INITIAL_S_MIN_LADDER_KB
        .iter()
        .copied()
        .filter(|&s| s > base.controls.initial_s_min_kb)
        .chain(std::iter::once(base.controls.initial_s_min_kb))
        .collect();
    let mut wall_s = 0.0;
    let mut out = TrackResult {
        track: *t,
        radii_rearth: vec![f64::NAN; ages_gyr.len()],
        stop: "not run".into(),
        initial_entropy_kb: f64::NAN,
        attempts: 0,
        steps: 0,
        wall_s: 0.0,
    };
    for (k, &s_min) in ladder.iter().enumerate() {
        let mut cfg = cfg0.clone();
        cfg.controls.initial_s_min_kb = s_min;
        let mut smp = Sampler::new(ages_gyr.iter().map(|a| a * 1.0e9).collect());
        let t0 = std::time::Instant::now();
        let r = evolve_in_memory(&cfg, tables, &mut smp);
        wall_s += t0.elapsed().as_secs_f64();
        let done = match r {
            Ok(s) => {
                let reached = matches!(s.stop, kelvin::engine::StopReason::MaxAge);
                // Keep the first run that reaches the last age, or the last attempt.
                if reached || k + 1 == ladder.len() || out.steps == 0 {
                    out.radii_rearth = (0..ages_gyr.len()).map(|i| radius_at(&smp, i)).collect();
                    out.stop = s.stop.label().into();
                    out.initial_entropy_kb = s.initial_entropy_kb;
                    out.steps = s.steps;
                }
                reached
            }
            Err(e) => {
                if out.steps == 0 {
                    out.stop = format!("error: {e}");
                }
                false
            }
        };
        out.attempts = k + 1;
        if done {
            break;
        }
    }
    out.wall_s = wall_s;
    out
}

/// Runs every track of `tracks` on `jobs` threads (input order kept).
pub fn run_tracks(
    tracks: &[Table1Track],
    ages_gyr: &[f64],
    base: &Config,
    coreless_core_mearth: f64,
    jobs: usize,
    progress: bool,
) -> Result<Vec<TrackResult>, ReproduceError> {
    let tables = SharedTables::load(base)?;
    par_map(tracks, jobs, progress, |t| {
        run_track(base, &tables, t, ages_gyr, coreless_core_mearth)
    })
}

/// Paper vs kelvin for one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellComparison {
    /// The cell.
    pub cell: Table1Cell,
    /// kelvin's radius [R⊕] (NaN if not computed).
    pub radius_kelvin_rearth: f64,
    /// The stop reason of the cell's track.
    pub stop: String,
}

impl CellComparison {
    /// kelvin / paper − 1 (NaN where either is missing).
    pub fn rel_diff(&self) -> f64 {
        self.radius_kelvin_rearth / self.cell.radius_rearth - 1.0
    }
}

/// Matches every cell with its track's radius at the cell's age.
pub fn compare(
    cells: &[Table1Cell],
    ages_gyr: &[f64],
    results: &[TrackResult],
) -> Vec<CellComparison> {
    cells
        .iter()
        .map(|c| {
            let t = Table1Track::of(c);
            let r = results.iter().find(|r| r.track == t);
            let i = ages_gyr.iter().position(|&a| a == c.age_gyr);
            let radius = match (r, i) {
                (Some(r), Some(i)) => r.radii_rearth.get(i).copied().unwrap_or(f64::NAN),
                _ => f64::NAN,
            };
            CellComparison {
                cell: *c,
                radius_kelvin_rearth: radius,
                stop: match r {
                    Some(r) => r.stop.clone(),
                    None if !t.has_envelope() => {
                        "no envelope (core not lighter than planet)".into()
                    }
                    None => "not run".into(),
                },
            }
        })
        .collect()
}

/// Statistics of |ΔR/R| over the paper's cells of one age (or of all ages).
#[derive(Debug, Clone, PartialEq)]
pub struct AgeSummary {
    /// The age [Gyr]; NaN for the summary over every age.
    pub age_gyr: f64,
    /// Cells the paper has a value for.
    pub paper_cells: usize,
    /// Of those, cells kelvin computed.
    pub computed: usize,
    /// Cells the paper left blank that kelvin computed.
    pub computed_blank: usize,
    /// Median |ΔR/R|.
    pub median_abs_rel: f64,
    /// 95th percentile |ΔR/R| (linear interpolation between order statistics).
    pub p95_abs_rel: f64,
    /// Mean ΔR/R (signed).
    pub mean_rel: f64,
    /// Largest |ΔR/R| and its cell.
    pub worst: Option<(f64, Table1Cell)>,
}

/// Summarises the comparisons whose age is `age_gyr` (all of them for `None`).
pub fn summarize(cmp: &[CellComparison], age_gyr: Option<f64>) -> AgeSummary {
    let sel: Vec<&CellComparison> = cmp
        .iter()
        .filter(|c| age_gyr.is_none_or(|a| c.cell.age_gyr == a))
        .collect();
    let paper: Vec<&&CellComparison> = sel
        .iter()
        .filter(|c| c.cell.radius_rearth.is_finite())
        .collect();
    let rel: Vec<(f64, Table1Cell)> = paper
        .iter()
        .filter(|c| c.radius_kelvin_rearth.is_finite())
        .map(|c| (c.rel_diff(), c.cell))
        .collect();
    let mut abs: Vec<f64> = rel.iter().map(|(d, _)| d.abs()).collect();
    abs.sort_by(f64::total_cmp);
    AgeSummary {
        age_gyr: age_gyr.unwrap_or(f64::NAN),
        paper_cells: paper.len(),
        computed: rel.len(),
        computed_blank: sel
            .iter()
            .filter(|c| !c.cell.radius_rearth.is_finite() && c.radius_kelvin_rearth.is_finite())
            .count(),
        median_abs_rel: percentile(&abs, 0.5),
        p95_abs_rel: percentile(&abs, 0.95),
        mean_rel: rel.iter().map(|(d, _)| d).sum::<f64>() / rel.len().max(1) as f64,
        worst: rel
            .iter()
            .copied()
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs())),
    }
}

/// What `kelvin reproduce table1` produced.
#[derive(Debug, Clone)]
pub struct Table1Outcome {
    /// Tracks run.
    pub tracks: Vec<TrackResult>,
    /// Every cell, paper vs kelvin.
    pub cells: Vec<CellComparison>,
    /// One summary per age, ascending.
    pub per_age: Vec<AgeSummary>,
    /// The summary over every age.
    pub overall: AgeSummary,
    /// The summary text written to `table1_summary.txt`.
    pub text: String,
    /// Wall time of the runs [s].
    pub wall_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn pct(x: f64) -> f64 {
    100.0 * x
}

fn summary_line(s: &AgeSummary) -> String {
    let age = if s.age_gyr.is_finite() {
        format!("{} Gyr", s.age_gyr)
    } else {
        "all ages".to_string()
    };
    format!(
        "{age}: {} of {} paper cells computed; median |dR/R| = {:.2} %, 95th percentile = {:.2} %, mean dR/R = {:+.2} %",
        s.computed,
        s.paper_cells,
        pct(s.median_abs_rel),
        pct(s.p95_abs_rel),
        pct(s.mean_rel)
    )
}

/// The summary text of a comparison.
pub fn summary_text(
    per_age: &[AgeSummary],
    overall: &AgeSummary,
    tracks: &[TrackResult],
    wall_s: f64,
    jobs: usize,
    coreless_core_mearth: f64,
) -> String {
    let mut t = String::from(
        "CR16 Table 1 (gas giants, 50/50 ice-rock cores, L_core = 0, no mass loss): paper vs kelvin\n",
    );
    let _ = writeln!(
        t,
        "{} tracks in {wall_s:.1} s on {jobs} threads; coreless planets with a {coreless_core_mearth} M_earth inert core",
        tracks.len()
    );
    for s in per_age.iter().chain(std::iter::once(overall)) {
        let _ = writeln!(t, "{}", summary_line(s));
        if let Some((d, c)) = s.worst {
            let _ = writeln!(
                t,
                "  worst: {:+.2} % at {} Gyr, {} AU, core {} M_earth, {} M_J (paper {} R_earth)",
                pct(d),
                c.age_gyr,
                c.a_au,
                c.core_mass_mearth,
                c.mass_mjup,
                c.radius_rearth
            );
        }
    }
    let _ = writeln!(
        t,
        "cells the paper left blank that kelvin computed: {}",
        overall.computed_blank
    );
    let stops = count_labels(tracks.iter().map(|r| r.stop.as_str()));
    for (k, n) in &stops {
        let _ = writeln!(t, "tracks ending {k}: {n}");
    }
    t
}

/// Writes `DIR/table1.csv` (one row per cell), `DIR/table1_tracks.csv`,
/// `DIR/table1_summary.txt` and the figure `DIR/table1.{svg,png}` (paper vs kelvin coloured
/// by age, residuals against total mass).
pub fn write_outputs(
    out: &Path,
    cmp: &[CellComparison],
    tracks: &[TrackResult],
    ages_gyr: &[f64],
    text: &str,
) -> Result<Vec<PathBuf>, ReproduceError> {
    std::fs::create_dir_all(out).map_err(|source| kelvin::io::OutputError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let mut files = Vec::new();
    let mut csv = String::from(
        "age_gyr,a_au,core_mass_mearth,mass_mjup,radius_paper_rearth,radius_kelvin_rearth,rel_diff,stop_reason\n",
    );
    for c in cmp {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            c.cell.age_gyr,
            c.cell.a_au,
            c.cell.core_mass_mearth,
            c.cell.mass_mjup,
            c.cell.radius_rearth,
            c.radius_kelvin_rearth,
            c.rel_diff(),
            c.stop.replace(',', ";")
        );
    }
    let p = out.join("table1.csv");
    kelvin::io::write_atomic(&p, &csv)?;
    files.push(p);
    let mut tcsv = String::from("a_au,core_mass_mearth,mass_mjup");
    for a in ages_gyr {
        let _ = write!(tcsv, ",radius_rearth_{a}gyr");
    }
    tcsv.push_str(",stop_reason,initial_entropy_kb,attempts,steps,wall_s\n");
    for r in tracks {
        let _ = write!(
            tcsv,
            "{},{},{}",
            r.track.a_au, r.track.core_mass_mearth, r.track.mass_mjup
        );
        for x in &r.radii_rearth {
            let _ = write!(tcsv, ",{x}");
        }
        let _ = writeln!(
            tcsv,
            ",{},{},{},{},{:.3}",
            r.stop.replace(',', ";"),
            r.initial_entropy_kb,
            r.attempts,
            r.steps,
            r.wall_s
        );
    }
    let p = out.join("table1_tracks.csv");
    kelvin::io::write_atomic(&p, &tcsv)?;
    files.push(p);
    let p = out.join("table1_summary.txt");
    kelvin::io::write_atomic(&p, text)?;
    files.push(p);
    let points: Vec<kelvin_plot::ComparisonPoint> = cmp
        .iter()
        .filter(|c| c.cell.radius_rearth.is_finite() && c.radius_kelvin_rearth.is_finite())
        .map(|c| kelvin_plot::ComparisonPoint {
            group: format!("{} Gyr", c.cell.age_gyr),
            reference: c.cell.radius_rearth,
            model: c.radius_kelvin_rearth,
            x: c.cell.mass_mjup,
        })
        .collect();
    if !points.is_empty() {
        let fig = kelvin_plot::ComparisonFigure::new(
            "CR16 Table 1 (gas giants, 50/50 ice-rock cores, L_core = 0): paper vs kelvin",
            "R_p [R⊕]",
            kelvin_plot::Scale::Log10,
            kelvin_plot::AxisSpec::log10("M_p [M_J]"),
            points,
        );
        let s = kelvin_plot::plot_comparison(&fig, &out.join("table1"))?;
        files.extend(s.files);
    }
    Ok(files)
}

/// Runs CR16 Table 1 against the reference CSV and writes the outputs to `out`.
pub fn reproduce_table1(
    reference: &ReferenceSource,
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<Table1Outcome, ReproduceError> {
    let cells = read_table1_from(reference)?;
    let ages = ages_of(&cells);
    let tracks = tracks_of(&cells);
    let t0 = std::time::Instant::now();
    let results = run_tracks(&tracks, &ages, base, CORELESS_CORE_MEARTH, jobs, progress)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let cmp = compare(&cells, &ages, &results);
    let per_age: Vec<AgeSummary> = ages.iter().map(|&a| summarize(&cmp, Some(a))).collect();
    let overall = summarize(&cmp, None);
    let text = summary_text(
        &per_age,
        &overall,
        &results,
        wall_s,
        jobs,
        CORELESS_CORE_MEARTH,
    );
    let files = write_outputs(out, &cmp, &results, &ages, &text)?;
    Ok(Table1Outcome {
        tracks: results,
        cells: cmp,
        per_age,
        overall,
        text,
        wall_s,
        files,
    })
}
