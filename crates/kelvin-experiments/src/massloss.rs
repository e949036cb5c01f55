//! CR16 §3.2 mass-loss benchmarks, Kepler-36 (CR16 `fig:kepler36`) and the hysteresis
//! experiment (CR16 §4.4, `fig:RvM_samef`).
//!
//! Each experiment runs its planets in memory, compares with the paper's numbers and writes a
//! CSV, a markdown summary and a figure. Every run's stop reason is kept; every mass-losing
//! run's mass bookkeeping is checked (initial − final mass against the engine's ledger ∫Ṁ dt
//! and against the history's Ṁ column).

use super::tables::ReproduceError;
use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use kelvin_api::constants::{M_EARTH_CGS, R_EARTH_CGS, YEAR_S};
use kelvin_engine::{HistoryRow, Observer, Profile};
use kelvin_plot::{
    AxisSpec, LegendPosition, LineFigure, LineStyle, MarkerShape, Panel, Rgb, Series,
};
use std::fmt::Write as _;
use std::path::Path;

/// Jupiter's mass in Earth masses (IAU 2015 nominal GM ratio, 317.83).
pub const M_JUP_MEARTH: f64 = 317.83;

/// One accepted model of a track (the history columns these experiments use).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackPoint {
    /// Age [yr].
    pub age_yr: f64,
    /// Time step that led to this model [yr].
    pub dt_yr: f64,
    /// Total mass [M⊕].
    pub mass_mearth: f64,
    /// Envelope mass fraction.
    pub f_env: f64,
    /// Radius at τ = 2/3 [R⊕].
    pub radius_rearth: f64,
    /// Core radius [R⊕].
    pub core_radius_rearth: f64,
    /// Mass-loss rate applied in the step that led here [g s⁻¹].
    pub mdot_g_s: f64,
    /// The engine's ledger ∫Ṁ dt since the start [g].
    pub mass_lost_g: f64,
    /// Escape regime of the rate.
    pub regime: String,
}

impl TrackPoint {
    fn from_row(r: &HistoryRow) -> Self {
        Self {
            age_yr: r.star_age,
            dt_yr: r.dt,
            mass_mearth: r.mass_mearth,
            f_env: r.f_env,
            radius_rearth: r.radius_rearth,
            core_radius_rearth: r.core_radius_rearth,
            mdot_g_s: r.mdot_g_s,
            mass_lost_g: r.mass_lost_g,
            regime: r.escape_regime.as_str().to_string(),
        }
    }
}

/// One evolution kept in memory.
#[derive(Debug, Clone)]
pub struct Track {
    /// Short name of the run.
    pub label: String,
    /// Stop reason label (`max_age`, `envelope_stripped`, …) or `error: …`.
    pub stop: String,
    /// Stop reason with its details.
    pub stop_detail: String,
    /// Accepted steps.
    pub steps: usize,
    /// Retries.
    pub retries: usize,
    /// Wall time [s].
    pub wall_s: f64,
    /// The engine's final ledger ∫Ṁ dt [g] (from the run summary).
    pub mass_lost_g: f64,
    /// Every accepted model (model 0 first).
    pub points: Vec<TrackPoint>,
    /// Profiles taken at the first model at or after each requested age: (requested age [yr],
    /// profile).
    pub profiles: Vec<(f64, Profile)>,
}

impl Track {
    /// The last model.
    pub fn last(&self) -> Option<&TrackPoint> {
        self.points.last()
    }

    /// Whether the run reached its requested age.
    pub fn reached_max_age(&self) -> bool {
        self.stop == "max_age"
    }

    /// A value at `age_yr`, interpolated linearly in ln(age) between the bracketing models;
    /// `None` if the track does not reach that age.
    pub fn at(&self, age_yr: f64, f: impl Fn(&TrackPoint) -> f64) -> Option<f64> {
        let tol = age_yr * 1e-9;
        let i = self.points.iter().position(|p| p.age_yr >= age_yr - tol)?;
        let p1 = &self.points[i];
        if i == 0 || (p1.age_yr - age_yr).abs() <= tol {
            return Some(f(p1));
        }
        let p0 = &self.points[i - 1];
        if p0.age_yr <= 0.0 {
            return Some(f(p1));
        }
        let w = (age_yr.ln() - p0.age_yr.ln()) / (p1.age_yr.ln() - p0.age_yr.ln());
        Some(f(p0) + w * (f(p1) - f(p0)))
    }
}

/// Keeps every row, and a profile at the first model at or past each requested age.
struct Recorder {
    points: Vec<TrackPoint>,
    profile_ages_yr: Vec<f64>,
    next: usize,
    profiles: Vec<(f64, Profile)>,
}

impl Observer for Recorder {
    fn on_step(&mut self, row: &HistoryRow) {
        self.points.push(TrackPoint::from_row(row));
    }
    /// Decided from the row alone (the engine may ask before on_profile has advanced `next`,
    /// when it buffers events for a restart): the step that led to it crossed an age.
    fn wants_profile(&self, row: &HistoryRow) -> bool {
        let before = row.star_age - row.dt;
        self.profile_ages_yr[self.next.min(self.profile_ages_yr.len())..]
            .iter()
            .any(|&a| row.star_age >= a * (1.0 - 1e-9) && before < a * (1.0 - 1e-9))
    }
    fn on_profile(&mut self, row: &HistoryRow, profile: &Profile) {
        while let Some(&a) = self.profile_ages_yr.get(self.next) {
            if row.star_age >= a * (1.0 - 1e-9) {
                self.profiles.push((a, profile.clone()));
                self.next += 1;
            } else {
                break;
            }
        }
    }
}

/// Runs one evolution in memory; an error of the run becomes the stop reason `error: …`.
pub fn run_track(
    cfg: &Config,
    tables: &SharedTables,
    label: &str,
    profile_ages_yr: &[f64],
) -> Track {
    let mut rec = Recorder {
        points: Vec::new(),
        profile_ages_yr: profile_ages_yr.to_vec(),
        next: 0,
        profiles: Vec::new(),
    };
    let res = evolve_in_memory(cfg, tables, &mut rec);
    let (stop, stop_detail, steps, retries, wall_s, lost) = match res {
        Ok(s) => (
            s.stop.label().to_string(),
            format!("{:?}", s.stop),
            s.steps,
            s.retries,
            s.wall_time_s,
            s.mass_lost_g,
        ),
        Err(e) => (format!("error: {e}"), e.to_string(), 0, 0, 0.0, f64::NAN),
    };
    Track {
        label: label.to_string(),
        stop,
        stop_detail,
        steps,
        retries,
        wall_s,
        mass_lost_g: lost,
        points: rec.points,
        profiles: rec.profiles,
    }
}

/// Mass bookkeeping of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bookkeeping {
    /// Initial − final total mass [g].
    pub delta_mass_g: f64,
    /// The engine's ledger ∫Ṁ dt [g].
    pub ledger_g: f64,
    /// |ledger − ΔM| / ΔM (should be round-off: the ledger is what was removed).
    pub rel_err_ledger: f64,
    /// Σ Ṁ_k Δt_k over the history rows (Ṁ_k: the mean rate applied over step k) [g].
    pub sum_mdot_dt_g: f64,
    /// |Σ Ṁ_k Δt_k − ΔM| / ΔM.
    pub rel_err_sum: f64,
    /// Trapezoid ∫Ṁ dt over the history rows [g].
    pub trapezoid_g: f64,
    /// |trapezoid − ΔM| / ΔM.
    pub rel_err_trapezoid: f64,
}

/// Relative difference |a − b| / |b| (0 when both vanish).
fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs()
    }
}

/// Checks a track's mass bookkeeping; `None` for a track without models.
pub fn bookkeeping(t: &Track) -> Option<Bookkeeping> {
    let first = t.points.first()?;
    let last = t.points.last()?;
    let delta = (first.mass_mearth - last.mass_mearth) * M_EARTH_CGS;
    let ledger = if t.mass_lost_g.is_finite() {
        t.mass_lost_g
    } else {
        last.mass_lost_g
    };
    let sum: f64 = t
        .points
        .iter()
        .skip(1)
        .map(|p| p.mdot_g_s * p.dt_yr * YEAR_S)
        .sum();
    let trap: f64 = t
        .points
        .windows(2)
        .map(|w| 0.5 * (w[0].mdot_g_s + w[1].mdot_g_s) * (w[1].age_yr - w[0].age_yr) * YEAR_S)
        .sum();
    Some(Bookkeeping {
        delta_mass_g: delta,
        ledger_g: ledger,
        rel_err_ledger: rel(ledger, delta),
        sum_mdot_dt_g: sum,
        rel_err_sum: rel(sum, delta),
        trapezoid_g: trap,
        rel_err_trapezoid: rel(trap, delta),
    })
}

/// Fraction of the envelope's radial extent (R_top − R_core) that is radiative above the
/// outermost convective face of a profile: (R_top − r_rcb) / (R_top − R_core); 1 if no face is
/// convective. CR16 `fig:RvM_samef` (bottom right) plot this "fractional radiative zone depth".
pub fn radiative_depth_fraction(p: &Profile, core_radius_rearth: f64) -> Option<f64> {
    let r_top = *p.radius_cm.first()?;
    let r_core = core_radius_rearth * R_EARTH_CGS;
    let thick = r_top - r_core;
    if thick <= 0.0 {
        return None;
    }
    let rcb = p
        .convective
        .iter()
        .zip(&p.radius_cm)
        .find(|(c, _)| **c)
        .map_or(r_core, |(_, r)| *r);
    Some((r_top - rcb) / thick)
}

fn out_dir(out: &Path) -> Result<(), ReproduceError> {
    std::fs::create_dir_all(out).map_err(|source| {
        ReproduceError::Output(kelvin::io::OutputError::Io {
            path: out.to_path_buf(),
            source,
        })
    })
}

fn stop_counts(tracks: &[&Track]) -> String {
    crate::population::count_labels(tracks.iter().map(|t| t.stop.as_str()))
        .iter()
        .map(|(k, n)| format!("{k}: {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One line per run that stopped other than at its final age or as a stripped core.
fn stop_details(tracks: &[&Track]) -> String {
    let mut s = String::new();
    for t in tracks {
        if t.stop != "max_age" && t.stop != "envelope_stripped" {
            let d: String = t.stop_detail.chars().take(300).collect();
            let age = t.last().map_or(f64::NAN, |p| p.age_yr);
            let _ = writeln!(
                s,
                "- `{}` at {:.4e} yr: {}",
                t.label,
                age,
                d.replace('\n', " ")
            );
        }
    }
    if s.is_empty() {
        s.push_str("- none\n");
    }
    s
}

fn planet_cfg(
    base: &Config,
    mass_mearth: f64,
    f_env: f64,
    a_au: f64,
    age_gyr: f64,
    ml: bool,
) -> Config {
    let mut cfg = base.clone();
    cfg.planet.mass_mearth = Some(mass_mearth);
    cfg.planet.f_env = Some(f_env);
    cfg.planet.a_au = Some(a_au);
    cfg.planet.flux_fearth = None;
    cfg.run.age_gyr = age_gyr;
    cfg.run.mass_loss = ml;
    cfg
}

fn track_csv(tracks: &[&Track]) -> String {
    let mut csv = String::from(
        "run,age_yr,mass_mearth,f_env,radius_rearth,core_radius_rearth,mdot_g_s,mass_lost_g,escape_regime\n",
    );
    for t in tracks {
        for p in &t.points {
            let _ = writeln!(
                csv,
                "{},{:.6e},{:.10},{:.6e},{:.6},{:.6},{:.4e},{:.6e},{}",
                t.label,
                p.age_yr,
                p.mass_mearth,
                p.f_env,
                p.radius_rearth,
                p.core_radius_rearth,
                p.mdot_g_s,
                p.mass_lost_g,
                p.regime
            );
        }
    }
    csv
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1} %", 100.0 * x)
    } else {
        "–".into()
    }
}

// ---------------------------------------------------------------------------------------------
// Benchmarks (CR16 §3.2, "Mass-Loss Evolution Benchmarking")
// ---------------------------------------------------------------------------------------------

/// Which number of a benchmark is compared with the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchmarkMetric {
    /// Ṁ at the stated age [g s⁻¹].
    MdotAt,
    /// Fraction of the initial mass lost by the final age.
    FractionLost,
    /// Final mass [M⊕].
    FinalMass,
}

/// One benchmark planet.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchmarkCase {
    /// Short name.
    pub name: String,
    /// What it reproduces.
    pub source: String,
    /// Initial total mass [M⊕].
    pub mass_mearth: f64,
    /// Core mass [M⊕].
    pub core_mearth: f64,
    /// Semi-major axis [AU] (Sun-like host).
    pub a_au: f64,
    /// Energy-limited efficiency ε.
    pub efficiency: f64,
    /// Final age [Gyr].
    pub age_gyr: f64,
    /// What is compared.
    pub metric: BenchmarkMetric,
    /// Age of the comparison for [`BenchmarkMetric::MdotAt`] [Gyr].
    pub metric_age_gyr: f64,
    /// CR16's value (NaN: none, a sensitivity or orbit-scan run).
    pub paper: f64,
    /// CR16's radius at the comparison age, where quoted [R⊕] (NaN otherwise).
    pub paper_radius_rearth: f64,
}

/// The benchmark planets of CR16 §3.2 (all on Earth-like cores around a Sun-like host; core
/// masses and orbits CR16 do not state are assumptions, marked in `source`).
pub fn benchmark_cases() -> Vec<BenchmarkCase> {
    let rj_in_re = 11.209; // Jupiter equatorial radius 71 492 km / 6378.1 km (IAU 2015)
    let mut v = Vec::new();
    let mut case = |name: &str,
                    source: &str,
                    m: f64,
                    core: f64,
                    a: f64,
                    eps: f64,
                    metric: BenchmarkMetric,
                    age_metric: f64,
                    paper: f64,
                    paper_r: f64| {
        v.push(BenchmarkCase {
            name: name.into(),
            source: source.into(),
            mass_mearth: m,
            core_mearth: core,
            a_au: a,
            efficiency: eps,
            age_gyr: 10.0,
            metric,
            metric_age_gyr: age_metric,
            paper,
            paper_radius_rearth: paper_r,
        });
    };
    let mj07 = 0.7 * M_JUP_MEARTH;
    case(
        "mc09_core10",
        "Murray-Clay+09 hot Jupiter, 0.7 M_J at 0.05 AU; core 10 M_E assumed (CR16 give none)",
        mj07,
        10.0,
        0.05,
        0.1,
        BenchmarkMetric::MdotAt,
        4.5,
        5.5e10,
        1.2 * rj_in_re,
    );
    case(
        "mc09_core0.2",
        "sensitivity: the same with a 0.2 M_E core (kelvin needs a core; ~coreless)",
        mj07,
        0.2,
        0.05,
        0.1,
        BenchmarkMetric::MdotAt,
        4.5,
        5.5e10,
        1.2 * rj_in_re,
    );
    case(
        "ow13_hj_eps0.1",
        "Owen & Wu 13: 318 M_E, 15 M_E core, 0.025 AU, eps = 0.1",
        318.0,
        15.0,
        0.025,
        0.1,
        BenchmarkMetric::FractionLost,
        10.0,
        0.0181,
        f64::NAN,
    );
    case(
        "ow13_hj_eps0.01",
        "Owen & Wu 13: the same with eps = 0.01",
        318.0,
        15.0,
        0.025,
        0.01,
        BenchmarkMetric::FractionLost,
        10.0,
        0.0057,
        f64::NAN,
    );
    case(
        "lf13_hj",
        "Lopez & Fortney 13: 320 M_E, 64 M_E core, 0.033 AU",
        320.0,
        64.0,
        0.033,
        0.1,
        BenchmarkMetric::FractionLost,
        10.0,
        0.011,
        f64::NAN,
    );
    for a in [0.05, 0.075, 0.1, 0.15] {
        case(
            &format!("ow13_fig3_{a}au"),
            &format!("Owen & Wu 13 Fig. 3: 20 M_E, 12 M_E core; orbit unknown, {a} AU assumed"),
            20.0,
            12.0,
            a,
            0.1,
            BenchmarkMetric::FinalMass,
            10.0,
            13.45,
            f64::NAN,
        );
    }
    v
}

/// kelvin's result for one benchmark.
#[derive(Debug, Clone)]
pub struct BenchmarkResult {
    /// The case.
    pub case: BenchmarkCase,
    /// The run.
    pub track: Track,
    /// kelvin's value of the metric.
    pub value: f64,
    /// kelvin's radius at the comparison age [R⊕].
    pub radius_rearth: f64,
    /// Mass bookkeeping.
    pub bookkeeping: Option<Bookkeeping>,
}

/// Outcome of an experiment: its summary text (markdown) and the files written.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Markdown summary.
    pub markdown: String,
    /// Runs made.
    pub runs: usize,
    /// Stop-reason counts.
    pub stops: String,
}

fn benchmark_config(base: &Config, c: &BenchmarkCase) -> Config {
    let mut cfg = planet_cfg(
        base,
        c.mass_mearth,
        1.0 - c.core_mearth / c.mass_mearth,
        c.a_au,
        c.age_gyr,
        true,
    );
    cfg.host.luminosity_lsun = 1.0;
    cfg.host.mass_msun = 1.0;
    cfg.escape.efficiency = c.efficiency;
    cfg
}

/// Runs one benchmark case.
pub fn run_benchmark(base: &Config, tables: &SharedTables, c: &BenchmarkCase) -> BenchmarkResult {
    let cfg = benchmark_config(base, c);
    let track = run_track(&cfg, tables, &c.name, &[]);
    let age = c.metric_age_gyr * 1e9;
    let m0 = track.points.first().map_or(f64::NAN, |p| p.mass_mearth);
    let value = match c.metric {
        BenchmarkMetric::MdotAt => track.at(age, |p| p.mdot_g_s),
        BenchmarkMetric::FractionLost => track.at(age, |p| 1.0 - p.mass_mearth / m0),
        BenchmarkMetric::FinalMass => track.at(age, |p| p.mass_mearth),
    }
    .unwrap_or(f64::NAN);
    let radius = track.at(age, |p| p.radius_rearth).unwrap_or(f64::NAN);
    let bk = bookkeeping(&track);
    BenchmarkResult {
        case: c.clone(),
        track,
        value,
        radius_rearth: radius,
        bookkeeping: bk,
    }
}

/// `kelvin reproduce benchmarks`: runs [`benchmark_cases`], writes `benchmarks.csv`,
/// `benchmarks_tracks.csv`, `benchmarks_summary.md` and `benchmarks.{svg,png}` into `out`.
pub fn reproduce_benchmarks(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<Outcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let cases = benchmark_cases();
    let results = super::par_map(&cases, jobs, progress, |c| run_benchmark(base, &tables, c))?;
    out_dir(out)?;
    let mut csv = String::from(
        "name,mass_mearth,core_mearth,a_au,efficiency,metric,metric_age_gyr,paper,kelvin,rel_diff,radius_kelvin_rearth,radius_paper_rearth,final_mass_mearth,fraction_lost,stop_reason,steps,retries,wall_s,rel_err_ledger,rel_err_sum_mdot_dt,rel_err_trapezoid\n",
    );
    let mut md = String::from(
        "# CR16 §3.2 mass-loss benchmarks: paper vs kelvin\n\nSun-like host (1 L☉, 1 M☉), Earth-like cores, defaults otherwise.\n\n| run | set-up | compared | CR16 | kelvin | difference | R_p (kelvin / CR16) | final M [M⊕] | lost | stop |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &results {
        let c = &r.case;
        let last = r.track.last();
        let m0 = r.track.points.first().map_or(f64::NAN, |p| p.mass_mearth);
        let mf = last.map_or(f64::NAN, |p| p.mass_mearth);
        let bk = r.bookkeeping;
        let metric = match c.metric {
            BenchmarkMetric::MdotAt => format!("Ṁ at {} Gyr [g/s]", c.metric_age_gyr),
            BenchmarkMetric::FractionLost => format!("mass lost by {} Gyr", c.metric_age_gyr),
            BenchmarkMetric::FinalMass => format!("M at {} Gyr [M⊕]", c.metric_age_gyr),
        };
        let fmt = |x: f64| match c.metric {
            BenchmarkMetric::MdotAt => format!("{x:.2e}"),
            BenchmarkMetric::FractionLost => format!("{:.3} %", 100.0 * x),
            BenchmarkMetric::FinalMass => format!("{x:.2}"),
        };
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{:?},{},{},{},{},{},{},{},{},{},{},{},{:.3},{:.3e},{:.3e},{:.3e}",
            c.name,
            c.mass_mearth,
            c.core_mearth,
            c.a_au,
            c.efficiency,
            c.metric,
            c.metric_age_gyr,
            c.paper,
            r.value,
            r.value / c.paper - 1.0,
            r.radius_rearth,
            c.paper_radius_rearth,
            mf,
            1.0 - mf / m0,
            r.track.stop.replace(',', ";"),
            r.track.steps,
            r.track.retries,
            r.track.wall_s,
            bk.map_or(f64::NAN, |b| b.rel_err_ledger),
            bk.map_or(f64::NAN, |b| b.rel_err_sum),
            bk.map_or(f64::NAN, |b| b.rel_err_trapezoid),
        );
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.3} / {} | {:.3} | {:.3} % | {} |",
            c.name,
            c.source,
            metric,
            fmt(c.paper),
            fmt(r.value),
            pct(r.value / c.paper - 1.0),
            r.radius_rearth,
            if c.paper_radius_rearth.is_finite() {
                format!("{:.2}", c.paper_radius_rearth)
            } else {
                "–".into()
            },
            mf,
            100.0 * (1.0 - mf / m0),
            r.track.stop
        );
    }
    md.push_str("\n## Mass bookkeeping\n\n| run | ΔM = M₀ − M_f [g] | ledger ∫Ṁdt [g] | rel. err. ledger | Σ Ṁ_k Δt_k rel. err. | trapezoid rel. err. | steps | retries | wall [s] |\n|---|---|---|---|---|---|---|---|---|\n");
    for r in &results {
        if let Some(b) = r.bookkeeping {
            let _ = writeln!(
                md,
                "| {} | {:.6e} | {:.6e} | {:.1e} | {:.1e} | {:.1e} | {} | {} | {:.2} |",
                r.case.name,
                b.delta_mass_g,
                b.ledger_g,
                b.rel_err_ledger,
                b.rel_err_sum,
                b.rel_err_trapezoid,
                r.track.steps,
                r.track.retries,
                r.track.wall_s
            );
        }
    }
    let tracks: Vec<&Track> = results.iter().map(|r| &r.track).collect();
    let stops = stop_counts(&tracks);
    let _ = writeln!(md, "\nStop reasons: {stops}. Other stops:\n");
    md.push_str(&stop_details(&tracks));
    kelvin::io::write_atomic(&out.join("benchmarks.csv"), &csv)?;
    kelvin::io::write_atomic(&out.join("benchmarks_tracks.csv"), &track_csv(&tracks))?;
    kelvin::io::write_atomic(&out.join("benchmarks_summary.md"), &md)?;
    // Figure: fraction of the initial mass lost and Ṁ against age.
    let mut lost = Vec::new();
    let mut mdot = Vec::new();
    for t in &tracks {
        let m0 = t.points.first().map_or(f64::NAN, |p| p.mass_mearth);
        let pts: Vec<&TrackPoint> = t.points.iter().filter(|p| p.mdot_g_s > 0.0).collect();
        let x: Vec<f64> = pts.iter().map(|p| p.age_yr / 1e9).collect();
        lost.push(Series::line(
            t.label.clone(),
            x.clone(),
            pts.iter().map(|p| 1.0 - p.mass_mearth / m0).collect(),
        ));
        mdot.push(Series::line(
            t.label.clone(),
            x,
            pts.iter().map(|p| p.mdot_g_s).collect(),
        ));
    }
    let fig = LineFigure::new(
        "CR16 §3.2 mass-loss benchmarks (kelvin)",
        AxisSpec::log10("age [Gyr]"),
        Panel::new(AxisSpec::log10("fraction of initial mass lost"), lost)
            .with_legend(LegendPosition::LowerRight),
    )
    .with_panel(Panel::new(AxisSpec::log10("Ṁ [g/s]"), mdot).with_legend(LegendPosition::Hidden))
    .with_size((1000, 900));
    kelvin_plot::plot_lines(&fig, &out.join("benchmarks"))?;
    Ok(Outcome {
        markdown: md,
        runs: results.len(),
        stops,
    })
}

// ---------------------------------------------------------------------------------------------
// Kepler-36 (CR16 §3.2, fig:kepler36; §4.4 for the constant-mass comparison)
// ---------------------------------------------------------------------------------------------

/// Kepler-36 host (Carter et al. 2012): mass [M☉].
pub const K36_M_STAR_MSUN: f64 = 1.071;
/// Kepler-36 host luminosity R²(T_eff/5772 K)⁴ from Carter et al. (2012) [L☉].
pub const K36_L_STAR_LSUN: f64 = 2.91;
/// Kepler-36b semi-major axis [AU].
pub const K36B_A_AU: f64 = 0.1153;
/// Kepler-36c semi-major axis [AU].
pub const K36C_A_AU: f64 = 0.1283;

/// A configuration for a Kepler-36 planet: 22 % envelope (or as given), Earth-like core,
/// Carter et al. (2012) host, to 10 Gyr.
pub fn kepler36_config(
    base: &Config,
    mass_mearth: f64,
    f_env: f64,
    a_au: f64,
    mass_loss: bool,
) -> Config {
    let mut cfg = planet_cfg(base, mass_mearth, f_env, a_au, 10.0, mass_loss);
    cfg.planet.core = kelvin::config::CoreChoice::Rocky;
    cfg.host.luminosity_lsun = K36_L_STAR_LSUN;
    cfg.host.mass_msun = K36_M_STAR_MSUN;
    cfg
}

/// One Kepler-36 run with its role.
#[derive(Debug, Clone)]
pub struct K36Run {
    /// Name.
    pub name: String,
    /// What it tests.
    pub what: String,
    /// Planet (b or c).
    pub planet: char,
    /// The run.
    pub track: Track,
}

fn density_g_cc(mass_mearth: f64, radius_rearth: f64) -> f64 {
    mass_mearth * M_EARTH_CGS
        / (4.0 / 3.0 * std::f64::consts::PI * (radius_rearth * R_EARTH_CGS).powi(3))
}

/// `kelvin reproduce kepler36`: Kepler-36 b (both readings of CR16's 4.45 M⊕) and c with
/// mass loss, the constant-mass twin of c, and the variants that locate kelvin's difference
/// from CR16 (XUV law, XUV scaling, the rr-limited guard); writes `kepler36.csv`,
/// `kepler36_tracks.csv`, `kepler36_summary.md`, `kepler36.{svg,png}`.
pub fn reproduce_kepler36(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<Outcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let b_core_total = 4.45 / (1.0 - 0.22);
    type Spec = (&'static str, &'static str, char, Config);
    let c_cfg = kepler36_config(base, 9.41, 0.22, K36C_A_AU, true);
    let mut specs: Vec<Spec> = vec![
        ("c", "CR16: 9.41 M⊕, 22 %, mass loss", 'c', c_cfg.clone()),
        (
            "b_total4.45",
            "b read literally: 4.45 M⊕ total, 22 %",
            'b',
            kepler36_config(base, 4.45, 0.22, K36B_A_AU, true),
        ),
        (
            "b_core4.45",
            "b read as a 4.45 M⊕ core: 5.71 M⊕ total, 22 %",
            'b',
            kepler36_config(base, b_core_total, 0.22, K36B_A_AU, true),
        ),
        (
            "c_const_cr16",
            "c at CR16's final state, 8.01 M⊕, 8.2 %, no mass loss",
            'c',
            kepler36_config(base, 8.01, 0.082, K36C_A_AU, false),
        ),
    ];
    let mut v = c_cfg.clone();
    v.host.xuv_scaling = kelvin::planet::XuvScaling::WithBolometric;
    specs.push((
        "c_xuv_bolometric",
        "c with host.xuv_scaling = bolometric (×2.91)",
        'c',
        v,
    ));
    let mut v = c_cfg.clone();
    v.escape.rr_requires_sonic_point_above_base = false;
    specs.push((
        "c_cr16_literal_lesser",
        "c with the rr-limited guard off (CR16 literally)",
        'c',
        v,
    ));
    let mut v = c_cfg.clone();
    v.escape.regime = kelvin::planet::EscapeMode::EnergyLimited;
    specs.push(("c_energy_limited", "c energy-limited throughout", 'c', v));
    let mut runs: Vec<K36Run> = super::par_map(&specs, jobs, progress, |(n, w, p, cfg)| K36Run {
        name: (*n).into(),
        what: (*w).into(),
        planet: *p,
        track: run_track(cfg, &tables, n, &[]),
    })?;
    // Constant-mass twins of every mass-losing c run, started at its 10 Gyr mass and f_env.
    let twins: Vec<(String, String, Config)> = runs
        .iter()
        .filter(|r| r.planet == 'c' && !r.name.starts_with("c_const") && r.track.reached_max_age())
        .filter_map(|r| {
            let l = r.track.last()?;
            let mut cfg = kepler36_config(base, l.mass_mearth, l.f_env, K36C_A_AU, false);
            cfg.escape = c_cfg.escape.clone();
            Some((
                format!("{}_twin", r.name),
                format!(
                    "no mass loss from {}'s 10 Gyr state ({:.3} M⊕, {:.2} %)",
                    r.name,
                    l.mass_mearth,
                    100.0 * l.f_env
                ),
                cfg,
            ))
        })
        .collect();
    let twin_runs: Vec<K36Run> = super::par_map(&twins, jobs, progress, |(n, w, cfg)| K36Run {
        name: n.clone(),
        what: w.clone(),
        planet: 'c',
        track: run_track(cfg, &tables, n, &[]),
    })?;
    runs.extend(twin_runs);
    out_dir(out)?;
    let mut csv = String::from(
        "run,planet,initial_mass_mearth,initial_f_env,final_age_yr,final_mass_mearth,final_f_env,final_radius_rearth,core_radius_rearth,density_g_cm3,stop_reason,steps,retries,wall_s,rel_err_ledger\n",
    );
    let mut md = String::from(
        "# Kepler-36 (CR16 §3.2, fig:kepler36): paper vs kelvin\n\nHost 1.071 M☉, 2.91 L☉ (Carter et al. 2012); Earth-like cores; b at 0.1153 AU (219 F⊕), c at 0.1283 AU (177 F⊕); 10 Gyr.\n\n| run | what | final age [Gyr] | M [M⊕] | f_env | R [R⊕] | ρ [g/cm³] | stop |\n|---|---|---|---|---|---|---|---|\n",
    );
    let dens = |t: &Track| -> f64 {
        t.last().map_or(f64::NAN, |l| {
            // A stripped planet is its bare core.
            let r = if t.stop == "envelope_stripped" {
                l.core_radius_rearth
            } else {
                l.radius_rearth
            };
            density_g_cc(
                l.mass_mearth
                    * if t.stop == "envelope_stripped" {
                        1.0 - l.f_env
                    } else {
                        1.0
                    },
                r,
            )
        })
    };
    for r in &runs {
        let t = &r.track;
        let f = t.points.first();
        let l = t.last();
        let g = |x: Option<&TrackPoint>, h: fn(&TrackPoint) -> f64| x.map_or(f64::NAN, h);
        let bk = bookkeeping(t);
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.6e},{},{},{},{},{},{},{},{},{:.3},{:.3e}",
            r.name,
            r.planet,
            g(f, |p| p.mass_mearth),
            g(f, |p| p.f_env),
            g(l, |p| p.age_yr),
            g(l, |p| p.mass_mearth),
            g(l, |p| p.f_env),
            g(l, |p| p.radius_rearth),
            g(l, |p| p.core_radius_rearth),
            dens(t),
            t.stop.replace(',', ";"),
            t.steps,
            t.retries,
            t.wall_s,
            bk.map_or(f64::NAN, |b| b.rel_err_ledger)
        );
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.3} | {:.2} % | {:.3} | {:.2} | {} |",
            r.name,
            r.what,
            g(l, |p| p.age_yr) / 1e9,
            g(l, |p| p.mass_mearth),
            100.0 * g(l, |p| p.f_env),
            g(l, |p| p.radius_rearth),
            dens(t),
            t.stop
        );
    }
    let find = |n: &str| runs.iter().find(|r| r.name == n).map(|r| &r.track);
    md.push_str("\n## Against CR16\n\n");
    if let Some(c) = find("c").and_then(|t| t.last()) {
        let _ = writeln!(
            md,
            "- 36c at 10 Gyr: R = {:.3} R⊕ (CR16 3.75, {}), f_env = {:.2} % (CR16 8.2 %, {}), M = {:.3} M⊕ (CR16 8.01, {}); observed 3.679 R⊕, 8.08 M⊕.",
            c.radius_rearth,
            pct(c.radius_rearth / 3.75 - 1.0),
            100.0 * c.f_env,
            pct(c.f_env / 0.082 - 1.0),
            c.mass_mearth,
            pct(c.mass_mearth / 8.01 - 1.0)
        );
    }
    if let (Some(c), Some(tw)) = (find("c"), find("c_twin")) {
        if let (Some(a), Some(b)) = (c.last(), tw.last()) {
            let _ = writeln!(
                md,
                "- Hysteresis: the constant-mass twin of 36c ends at {:.3} R⊕, {} vs the mass-losing run (CR16: 3.51 vs 3.65 R⊕; their text says ≈ 1.35 %, the two radii differ by 3.8 %).",
                b.radius_rearth,
                pct(b.radius_rearth / a.radius_rearth - 1.0)
            );
        }
    }
    if let Some(t) = find("c_const_cr16").and_then(|t| t.last()) {
        let _ = writeln!(
            md,
            "- An 8.01 M⊕, 8.2 % planet at 177 F⊕ without mass loss ends at {:.3} R⊕ (CR16's constant-mass track: 3.51 R⊕; their mass-losing one 3.65–3.75 R⊕).",
            t.radius_rearth
        );
    }
    for (n, obs) in [("b_total4.45", "literal"), ("b_core4.45", "core")] {
        if let (Some(b), Some(c)) = (find(n), find("c")) {
            let _ = writeln!(
                md,
                "- 36b ({obs} reading) stops `{}` at {:.3} Gyr with {:.3} M⊕; density ratio b/c = {:.1} (CR16 ≈ 8; observed 7.48/0.895 = 8.4).",
                b.stop,
                b.last().map_or(f64::NAN, |p| p.age_yr / 1e9),
                b.last().map_or(f64::NAN, |p| p.mass_mearth * if b.stop == "envelope_stripped" { 1.0 - p.f_env } else { 1.0 }),
                dens(b) / dens(c)
            );
        }
    }
    let all: Vec<&Track> = runs.iter().map(|r| &r.track).collect();
    let stops = stop_counts(&all);
    let _ = writeln!(md, "\nStop reasons: {stops}. Other stops:\n");
    md.push_str(&stop_details(&all));
    kelvin::io::write_atomic(&out.join("kepler36.csv"), &csv)?;
    kelvin::io::write_atomic(&out.join("kepler36_tracks.csv"), &track_csv(&all))?;
    kelvin::io::write_atomic(&out.join("kepler36_summary.md"), &md)?;
    // Figure: radius and f_env against age for the nominal runs.
    let mut rs = Vec::new();
    let mut fs = Vec::new();
    let styles = [
        ("c", LineStyle::Dashed, Rgb(31, 119, 180)),
        ("c_twin", LineStyle::Solid, Rgb(31, 119, 180)),
        ("b_total4.45", LineStyle::Dotted, Rgb(214, 39, 40)),
        ("b_core4.45", LineStyle::Dashed, Rgb(214, 39, 40)),
    ];
    for (n, ls, col) in styles {
        if let Some(t) = find(n) {
            let pts: Vec<&TrackPoint> = t.points.iter().filter(|p| p.age_yr >= 1e5).collect();
            let x: Vec<f64> = pts.iter().map(|p| p.age_yr / 1e9).collect();
            rs.push(
                Series::line(n, x.clone(), pts.iter().map(|p| p.radius_rearth).collect())
                    .with_line(ls)
                    .with_color(col),
            );
            fs.push(
                Series::line(n, x, pts.iter().map(|p| 100.0 * p.f_env).collect())
                    .with_line(ls)
                    .with_color(col),
            );
        }
    }
    rs.push(Series::points(
        "observed (6.8 Gyr)",
        vec![6.8, 6.8],
        vec![3.679, 1.486],
        MarkerShape::Circle,
    ));
    rs.push(Series::points(
        "CR16 36c at 10 Gyr",
        vec![10.0],
        vec![3.75],
        MarkerShape::Square,
    ));
    fs.push(Series::points(
        "CR16 36c at 10 Gyr",
        vec![10.0],
        vec![8.2],
        MarkerShape::Square,
    ));
    let fig = LineFigure::new(
        "Kepler-36 b and c (kelvin; CR16 fig:kepler36)",
        AxisSpec::log10("age [Gyr]"),
        Panel::new(AxisSpec::log10("R_p [R⊕]"), rs),
    )
    .with_panel(Panel::new(AxisSpec::log10("f_env [%]"), fs).with_legend(LegendPosition::LowerLeft))
    .with_size((1000, 900));
    kelvin_plot::plot_lines(&fig, &out.join("kepler36"))?;
    Ok(Outcome {
        markdown: md,
        runs: runs.len(),
        stops,
    })
}

// ---------------------------------------------------------------------------------------------
// Hysteresis (CR16 §4.4, fig:RvM_samef)
// ---------------------------------------------------------------------------------------------

/// Initial masses of the hysteresis grid [M⊕] (within CR16's 2–20 M⊕ of §4.1).
pub const HYST_MASSES_MEARTH: [f64; 4] = [4.0, 8.0, 15.0, 20.0];
/// CR16 §4.4's initial envelope fractions: 25, 20, 15, 10, 5, 2, 1, 0.05, 0.01 %.
pub const HYST_F_ENVS: [f64; 9] = [0.25, 0.20, 0.15, 0.10, 0.05, 0.02, 0.01, 0.0005, 0.0001];
/// Orbits [AU] (Sun-like host).
pub const HYST_A_AU: [f64; 2] = [0.1, 0.05];
/// Comparison ages [Gyr].
pub const HYST_AGES_GYR: [f64; 2] = [1.0, 10.0];

/// One comparison of the hysteresis experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct HysteresisRow {
    /// Orbit [AU].
    pub a_au: f64,
    /// Initial mass of the mass-losing run [M⊕].
    pub mass0_mearth: f64,
    /// Its initial envelope fraction.
    pub f_env0: f64,
    /// Comparison age [Gyr].
    pub age_gyr: f64,
    /// Mass of the mass-losing run at the age [M⊕] (the twin's constant mass).
    pub mass_mearth: f64,
    /// Its envelope fraction there (the twin's).
    pub f_env: f64,
    /// Radius of the mass-losing run at the age [R⊕].
    pub radius_ml_rearth: f64,
    /// Radius of the constant-mass twin at the age [R⊕].
    pub radius_const_rearth: f64,
    /// Radiative depth fraction of the twin's envelope at the age.
    pub rad_frac_const: f64,
    /// Radiative depth fraction of the mass-losing run at its first model at or past the age.
    pub rad_frac_ml: f64,
    /// Stop reason of the mass-losing run.
    pub stop_ml: String,
    /// Stop reason of the twin ("" if none was run).
    pub stop_const: String,
}

impl HysteresisRow {
    /// (R_ml − R_const) / R_const.
    pub fn rel_diff(&self) -> f64 {
        self.radius_ml_rearth / self.radius_const_rearth - 1.0
    }
}

/// `kelvin reproduce hysteresis`: mass-losing runs over [`HYST_MASSES_MEARTH`] ×
/// [`HYST_F_ENVS`] × [`HYST_A_AU`] to 10 Gyr, and for each age of [`HYST_AGES_GYR`] a
/// constant-mass twin started at the mass-losing run's mass and f_env at that age, run to
/// that age; writes `hysteresis.csv`, `hysteresis_summary.md`, `hysteresis.{svg,png}` and
/// `hysteresis_radzone.{svg,png}`.
pub fn reproduce_hysteresis(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<Outcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let mut grid = Vec::new();
    for &a in &HYST_A_AU {
        for &m in &HYST_MASSES_MEARTH {
            for &f in &HYST_F_ENVS {
                grid.push((a, m, f));
            }
        }
    }
    let ages_yr: Vec<f64> = HYST_AGES_GYR.iter().map(|a| a * 1e9).collect();
    let ml: Vec<Track> = super::par_map(&grid, jobs, progress, |&(a, m, f)| {
        let cfg = planet_cfg(base, m, f, a, 10.0, true);
        run_track(&cfg, &tables, &format!("ml_{a}au_{m}me_{f}"), &ages_yr)
    })?;
    // Twins: (grid index, age index, mass, f_env).
    let mut twins = Vec::new();
    for (i, t) in ml.iter().enumerate() {
        for (j, &age) in ages_yr.iter().enumerate() {
            let ok_here =
                t.reached_max_age() || t.last().is_some_and(|l| l.age_yr >= age * (1.0 - 1e-9));
            if !ok_here {
                continue;
            }
            if let (Some(m), Some(f)) = (t.at(age, |p| p.mass_mearth), t.at(age, |p| p.f_env)) {
                twins.push((i, j, m, f));
            }
        }
    }
    let twin_tracks: Vec<Track> = super::par_map(&twins, jobs, progress, |&(i, j, m, f)| {
        let (a, ..) = grid[i];
        let cfg = planet_cfg(base, m, f, a, HYST_AGES_GYR[j], false);
        run_track(&cfg, &tables, &format!("const_{i}_{j}"), &[ages_yr[j]])
    })?;
    let mut rows = Vec::new();
    for (i, t) in ml.iter().enumerate() {
        let (a, m0, f0) = grid[i];
        for (j, &age) in ages_yr.iter().enumerate() {
            let tw = twins
                .iter()
                .position(|&(ti, tj, ..)| ti == i && tj == j)
                .and_then(|k| twin_tracks.get(k).map(|tt| (twins[k], tt)));
            let core_r = t.points.first().map_or(f64::NAN, |p| p.core_radius_rearth);
            let rad_ml = t
                .profiles
                .iter()
                .find(|(pa, _)| (*pa - age).abs() < 1.0)
                .and_then(|(_, p)| radiative_depth_fraction(p, core_r))
                .unwrap_or(f64::NAN);
            let (m, f, r_const, rad_c, stop_c) = match tw {
                Some(((_, _, m, f), tt)) => {
                    let r = if tt.reached_max_age() {
                        tt.last().map_or(f64::NAN, |l| l.radius_rearth)
                    } else {
                        f64::NAN
                    };
                    let rc = tt
                        .profiles
                        .last()
                        .and_then(|(_, p)| radiative_depth_fraction(p, core_r))
                        .unwrap_or(f64::NAN);
                    (m, f, r, rc, tt.stop.clone())
                }
                None => (f64::NAN, f64::NAN, f64::NAN, f64::NAN, String::new()),
            };
            rows.push(HysteresisRow {
                a_au: a,
                mass0_mearth: m0,
                f_env0: f0,
                age_gyr: HYST_AGES_GYR[j],
                mass_mearth: m,
                f_env: f,
                radius_ml_rearth: t.at(age, |p| p.radius_rearth).unwrap_or(f64::NAN),
                radius_const_rearth: r_const,
                rad_frac_const: rad_c,
                rad_frac_ml: rad_ml,
                stop_ml: t.stop.clone(),
                stop_const: stop_c,
            });
        }
    }
    out_dir(out)?;
    let mut csv = String::from(
        "a_au,mass0_mearth,f_env0,age_gyr,mass_mearth,f_env,radius_massloss_rearth,radius_constant_rearth,rel_diff,rad_depth_frac_constant,rad_depth_frac_massloss,stop_massloss,stop_constant\n",
    );
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.6},{:.6e},{:.6},{:.6},{:.6e},{:.4},{:.4},{},{}",
            r.a_au,
            r.mass0_mearth,
            r.f_env0,
            r.age_gyr,
            r.mass_mearth,
            r.f_env,
            r.radius_ml_rearth,
            r.radius_const_rearth,
            r.rel_diff(),
            r.rad_frac_const,
            r.rad_frac_ml,
            r.stop_ml.replace(',', ";"),
            r.stop_const.replace(',', ";")
        );
    }
    let mut md = String::from(
        "# Hysteresis (CR16 §4.4, fig:RvM_samef): mass-losing vs constant-mass planets\n\nΔR/R = R(mass loss) / R(constant mass, same mass and f_env at that age) − 1. Sun-like host, Earth-like cores.\n\n",
    );
    let _ = writeln!(
        md,
        "Grid: initial masses {:?} M⊕ × f_env0 {:?} × {:?} AU; {} mass-losing runs, {} constant-mass twins.\n",
        HYST_MASSES_MEARTH,
        HYST_F_ENVS,
        HYST_A_AU,
        ml.len(),
        twin_tracks.len()
    );
    md.push_str("| a [AU] | age [Gyr] | pairs | max ΔR/R | at (M₀, f_env0) | median ΔR/R | max ΔR/R for f_env0 < 10 % | max ΔR/R for f_env0 ≥ 10 % |\n|---|---|---|---|---|---|---|---|\n");
    for &a in &HYST_A_AU {
        for &age in &HYST_AGES_GYR {
            let sel: Vec<&HysteresisRow> = rows
                .iter()
                .filter(|r| r.a_au == a && r.age_gyr == age && r.rel_diff().is_finite())
                .collect();
            let worst = sel
                .iter()
                .max_by(|x, y| x.rel_diff().abs().total_cmp(&y.rel_diff().abs()));
            let mut d: Vec<f64> = sel.iter().map(|r| r.rel_diff()).collect();
            d.sort_by(f64::total_cmp);
            let med = d.get(d.len() / 2).copied().unwrap_or(f64::NAN);
            let mx = |lo: bool| {
                sel.iter()
                    .filter(|r| (r.f_env0 < 0.1) == lo)
                    .map(|r| r.rel_diff())
                    .max_by(|x, y| x.abs().total_cmp(&y.abs()))
                    .unwrap_or(f64::NAN)
            };
            let _ = writeln!(
                md,
                "| {a} | {age} | {} | {} | {} | {:+.2} % | {:+.2} % | {:+.2} % |",
                sel.len(),
                worst.map_or_else(
                    || "–".to_string(),
                    |w| format!("{:+.2} %", 100.0 * w.rel_diff())
                ),
                worst.map_or_else(
                    || "–".to_string(),
                    |w| format!("{} M⊕, {} %", w.mass0_mearth, 100.0 * w.f_env0)
                ),
                100.0 * med,
                100.0 * mx(true),
                100.0 * mx(false),
            );
        }
    }
    md.push_str("\nCR16: up to 2.5 % at 0.05 AU and 1 Gyr (15 M⊕, 25 %), ≈ 1 % at 0.1 AU, never more than 0.5 % below 10 % initial f_env, 0.2–0.5 % at 10 Gyr.\n\n");
    md.push_str("## Radiative zone depth at 1 Gyr, 0.1 AU (constant-mass twins)\n\nFraction of the envelope's radial extent above the outermost convective face.\n\n| f_env0 | ");
    for m in HYST_MASSES_MEARTH {
        let _ = write!(md, "{m} M⊕ | ");
    }
    md.push_str("\n|---|");
    for _ in HYST_MASSES_MEARTH {
        md.push_str("---|");
    }
    md.push('\n');
    for f in HYST_F_ENVS {
        let _ = write!(md, "| {} % | ", 100.0 * f);
        for m in HYST_MASSES_MEARTH {
            let v = rows
                .iter()
                .find(|r| r.a_au == 0.1 && r.age_gyr == 1.0 && r.mass0_mearth == m && r.f_env0 == f)
                .map_or(f64::NAN, |r| r.rad_frac_const);
            let _ = write!(
                md,
                "{} | ",
                if v.is_finite() {
                    format!("{v:.2}")
                } else {
                    "–".into()
                }
            );
        }
        md.push('\n');
    }
    let all: Vec<&Track> = ml.iter().chain(twin_tracks.iter()).collect();
    let stops = stop_counts(&all);
    let ml_refs: Vec<&Track> = ml.iter().collect();
    let tw_refs: Vec<&Track> = twin_tracks.iter().collect();
    let _ = writeln!(
        md,
        "\nStop reasons: mass-losing runs: {}; constant-mass twins: {}.",
        stop_counts(&ml_refs),
        stop_counts(&tw_refs)
    );
    md.push_str("Other stops:\n\n");
    md.push_str(&stop_details(&all));
    let worst_bk = |stop: &str| {
        ml.iter()
            .filter(|t| t.stop == stop)
            .filter_map(bookkeeping)
            .filter(|b| b.delta_mass_g > 0.0)
            .map(|b| b.rel_err_ledger)
            .fold(0.0_f64, f64::max)
    };
    let _ = writeln!(
        md,
        "\nLargest mass-bookkeeping error |ledger − (M₀ − M_f)| / (M₀ − M_f): {:.1e} over the runs that reached 10 Gyr; {:.1e} over the stripped runs (their last step's loss is extrapolated to the stripping age and counted in the ledger, not in the last model).",
        worst_bk("max_age"),
        worst_bk("envelope_stripped")
    );
    kelvin::io::write_atomic(&out.join("hysteresis.csv"), &csv)?;
    kelvin::io::write_atomic(&out.join("hysteresis_summary.md"), &md)?;
    // Figure: ΔR/R against current mass, one curve per f_env0, three panels.
    let mut fig: Option<LineFigure> = None;
    for (a, age) in [(0.1, 1.0), (0.05, 1.0), (0.1, 10.0)] {
        let mut series = Vec::new();
        for (k, &f) in HYST_F_ENVS.iter().enumerate() {
            let sel: Vec<&HysteresisRow> = rows
                .iter()
                .filter(|r| {
                    r.a_au == a && r.age_gyr == age && r.f_env0 == f && r.rel_diff().is_finite()
                })
                .collect();
            if sel.is_empty() {
                continue;
            }
            series.push(
                Series::line(
                    format!("f_env0 {} %", 100.0 * f),
                    sel.iter().map(|r| r.mass_mearth).collect(),
                    sel.iter().map(|r| 100.0 * r.rel_diff()).collect(),
                )
                .with_marker(kelvin_plot::Marker::filled(
                    kelvin_plot::MARKER_CYCLE[k % 5],
                )),
            );
        }
        if series.is_empty() {
            continue;
        }
        let panel = Panel::new(
            AxisSpec::linear(format!("ΔR/R [%], {a} AU, {age} Gyr")),
            series,
        )
        .with_legend(if fig.is_none() {
            LegendPosition::UpperRight
        } else {
            LegendPosition::Hidden
        });
        fig = Some(match fig {
            None => LineFigure::new(
                "Hysteresis: R(mass loss) / R(constant mass) − 1 (kelvin; CR16 fig:RvM_samef)",
                AxisSpec::log10("M_p at that age [M⊕]"),
                panel,
            ),
            Some(f) => f.with_panel(panel),
        });
    }
    if let Some(f) = fig {
        kelvin_plot::plot_lines(&f.with_size((1000, 1100)), &out.join("hysteresis"))?;
    }
    let mut series = Vec::new();
    for (k, &f) in HYST_F_ENVS.iter().enumerate() {
        let sel: Vec<&HysteresisRow> = rows
            .iter()
            .filter(|r| {
                r.a_au == 0.1 && r.age_gyr == 1.0 && r.f_env0 == f && r.rad_frac_const.is_finite()
            })
            .collect();
        if !sel.is_empty() {
            series.push(
                Series::line(
                    format!("f_env0 {} %", 100.0 * f),
                    sel.iter().map(|r| r.mass_mearth).collect(),
                    sel.iter().map(|r| r.rad_frac_const).collect(),
                )
                .with_marker(kelvin_plot::Marker::filled(
                    kelvin_plot::MARKER_CYCLE[k % 5],
                )),
            );
        }
    }
    if !series.is_empty() {
        let f = LineFigure::new(
            "Radiative zone depth / envelope thickness, 1 Gyr, 0.1 AU (kelvin)",
            AxisSpec::log10("M_p [M⊕]"),
            Panel::new(AxisSpec::linear("radiative depth fraction"), series)
                .with_legend(LegendPosition::LowerRight),
        );
        kelvin_plot::plot_lines(&f, &out.join("hysteresis_radzone"))?;
    }
    Ok(Outcome {
        markdown: md,
        runs: all.len(),
        stops,
    })
}
