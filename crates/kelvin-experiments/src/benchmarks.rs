//! CR16 §3.2 mass-loss benchmarks ("Mass-Loss Evolution Benchmarking"): Murray-Clay et al.
//! (2009), Owen & Wu (2013) and Lopez & Fortney (2013) planets, kelvin's value of each
//! paper's number, and each run's mass bookkeeping.

use crate::common::recorded::{bookkeeping, run_track, Bookkeeping, Track, TrackPoint};
use crate::common::{out_dir, par_map, planet_cfg, ReproduceError};
use crate::report::{figure, pct, stop_counts_line, stop_details, track_csv, write, Outcome};
use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin_plot::{AxisSpec, LegendPosition, LineFigure, Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Jupiter's mass in Earth masses (IAU 2015 nominal GM ratio, 317.83).
pub const M_JUP_MEARTH: f64 = 317.83;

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
    let results = par_map(&cases, jobs, progress, |c| run_benchmark(base, &tables, c))?;
    out_dir(out)?;
    let tracks: Vec<&Track> = results.iter().map(|r| &r.track).collect();
    let stops = stop_counts_line(&tracks);
    let md = summary(&results, &tracks, &stops);
    write(out, "benchmarks.csv", &results_csv(&results))?;
    write(out, "benchmarks_tracks.csv", &track_csv(&tracks))?;
    write(out, "benchmarks_summary.md", &md)?;
    figure(&history_figure(&tracks), out, "benchmarks")?;
    Ok(Outcome {
        markdown: md,
        runs: results.len(),
        stops,
    })
}

/// Initial and final total mass of a run [M⊕] (NaN without models).
fn first_last_mass(t: &Track) -> (f64, f64) {
    (
        t.points.first().map_or(f64::NAN, |p| p.mass_mearth),
        t.last().map_or(f64::NAN, |p| p.mass_mearth),
    )
}

/// `benchmarks.csv`: one row per case, paper against kelvin, with the bookkeeping errors.
fn results_csv(results: &[BenchmarkResult]) -> String {
    let mut csv = String::from(
        "name,mass_mearth,core_mearth,a_au,efficiency,metric,metric_age_gyr,paper,kelvin,rel_diff,radius_kelvin_rearth,radius_paper_rearth,final_mass_mearth,fraction_lost,stop_reason,steps,retries,wall_s,rel_err_ledger,rel_err_sum_mdot_dt,rel_err_trapezoid\n",
    );
    for r in results {
        let c = &r.case;
        let (m0, mf) = first_last_mass(&r.track);
        let bk = r.bookkeeping;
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
    }
    csv
}

/// The compared quantity of a case, and a value of it formatted for the summary.
fn metric_text(c: &BenchmarkCase, x: f64) -> (String, String) {
    let metric = match c.metric {
        BenchmarkMetric::MdotAt => format!("Ṁ at {} Gyr [g/s]", c.metric_age_gyr),
        BenchmarkMetric::FractionLost => format!("mass lost by {} Gyr", c.metric_age_gyr),
        BenchmarkMetric::FinalMass => format!("M at {} Gyr [M⊕]", c.metric_age_gyr),
    };
    let value = match c.metric {
        BenchmarkMetric::MdotAt => format!("{x:.2e}"),
        BenchmarkMetric::FractionLost => format!("{:.3} %", 100.0 * x),
        BenchmarkMetric::FinalMass => format!("{x:.2}"),
    };
    (metric, value)
}

/// `benchmarks_summary.md`: the comparison table, the bookkeeping table and the stops.
fn summary(results: &[BenchmarkResult], tracks: &[&Track], stops: &str) -> String {
    let mut md = String::from(
        "# CR16 §3.2 mass-loss benchmarks: paper vs kelvin\n\nSun-like host (1 L☉, 1 M☉), Earth-like cores, defaults otherwise.\n\n| run | set-up | compared | CR16 | kelvin | difference | R_p (kelvin / CR16) | final M [M⊕] | lost | stop |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in results {
        let c = &r.case;
        let (m0, mf) = first_last_mass(&r.track);
        let (metric, paper) = metric_text(c, c.paper);
        let (_, ours) = metric_text(c, r.value);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.3} / {} | {:.3} | {:.3} % | {} |",
            c.name,
            c.source,
            metric,
            paper,
            ours,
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
    for r in results {
        if let Some(b) = r.bookkeeping {
            bookkeeping_row(&mut md, &r.case.name, &b, &r.track);
        }
    }
    let _ = writeln!(md, "\nStop reasons: {stops}. Other stops:\n");
    md.push_str(&stop_details(tracks));
    md
}

fn bookkeeping_row(md: &mut String, name: &str, b: &Bookkeeping, t: &Track) {
    let _ = writeln!(
        md,
        "| {} | {:.6e} | {:.6e} | {:.1e} | {:.1e} | {:.1e} | {} | {} | {:.2} |",
        name,
        b.delta_mass_g,
        b.ledger_g,
        b.rel_err_ledger,
        b.rel_err_sum,
        b.rel_err_trapezoid,
        t.steps,
        t.retries,
        t.wall_s
    );
}

/// Figure: fraction of the initial mass lost and Ṁ against age.
fn history_figure(tracks: &[&Track]) -> LineFigure {
    let mut lost = Vec::new();
    let mut mdot = Vec::new();
    for t in tracks {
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
    LineFigure::new(
        "CR16 §3.2 mass-loss benchmarks (kelvin)",
        AxisSpec::log10("age [Gyr]"),
        Panel::new(AxisSpec::log10("fraction of initial mass lost"), lost)
            .with_legend(LegendPosition::LowerRight),
    )
    .with_panel(Panel::new(AxisSpec::log10("Ṁ [g/s]"), mdot).with_legend(LegendPosition::Hidden))
    .with_size((1000, 900))
}
