//! The hysteresis experiment (CR16 §4.4, `fig:RvM_samef`): planets that lost mass against
//! constant-mass twins of the same mass and f_env at the same age; their radius difference
//! and the depth of the twins' radiative zone.

use crate::common::recorded::{bookkeeping, radiative_depth_fraction, run_track, Track};
use crate::common::{out_dir, par_map, planet_cfg, ReproduceError};
use crate::report::{stop_counts_line, stop_details, write, Outcome};
use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin_plot::{AxisSpec, LegendPosition, LineFigure, Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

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

/// A planet of the grid: orbit [AU], initial mass [M⊕], initial f_env.
type GridPlanet = (f64, f64, f64);
/// A constant-mass twin: (grid index, age index, mass [M⊕], f_env).
type Twin = (usize, usize, f64, f64);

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
    let grid = grid();
    let ages_yr: Vec<f64> = HYST_AGES_GYR.iter().map(|a| a * 1e9).collect();
    let ml: Vec<Track> = par_map(&grid, jobs, progress, |&(a, m, f)| {
        let cfg = planet_cfg(base, m, f, a, 10.0, true);
        run_track(&cfg, &tables, &format!("ml_{a}au_{m}me_{f}"), &ages_yr)
    })?;
    let twins = twins_of(&ml, &ages_yr);
    let twin_tracks: Vec<Track> = par_map(&twins, jobs, progress, |&(i, j, m, f)| {
        let (a, ..) = grid[i];
        let cfg = planet_cfg(base, m, f, a, HYST_AGES_GYR[j], false);
        run_track(&cfg, &tables, &format!("const_{i}_{j}"), &[ages_yr[j]])
    })?;
    let rows = tabulate(&grid, &ml, &twins, &twin_tracks, &ages_yr);
    out_dir(out)?;
    let all: Vec<&Track> = ml.iter().chain(twin_tracks.iter()).collect();
    let stops = stop_counts_line(&all);
    let md = summary(&rows, &ml, &twin_tracks);
    write(out, "hysteresis.csv", &rows_csv(&rows))?;
    write(out, "hysteresis_summary.md", &md)?;
    if let Some(f) = rel_diff_figure(&rows) {
        kelvin_plot::plot_lines(&f.with_size((1000, 1100)), &out.join("hysteresis"))?;
    }
    if let Some(f) = radzone_figure(&rows) {
        kelvin_plot::plot_lines(&f, &out.join("hysteresis_radzone"))?;
    }
    Ok(Outcome {
        markdown: md,
        runs: all.len(),
        stops,
    })
}

/// The mass-losing planets: every orbit × mass × f_env0.
fn grid() -> Vec<GridPlanet> {
    let mut grid = Vec::new();
    for &a in &HYST_A_AU {
        for &m in &HYST_MASSES_MEARTH {
            for &f in &HYST_F_ENVS {
                grid.push((a, m, f));
            }
        }
    }
    grid
}

/// A twin for each mass-losing run and each age it reached: its mass and f_env there.
fn twins_of(ml: &[Track], ages_yr: &[f64]) -> Vec<Twin> {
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
    twins
}

/// One row per mass-losing run and age, with its twin's radius and radiative depth.
fn tabulate(
    grid: &[GridPlanet],
    ml: &[Track],
    twins: &[Twin],
    twin_tracks: &[Track],
    ages_yr: &[f64],
) -> Vec<HysteresisRow> {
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
    rows
}

/// `hysteresis.csv`.
fn rows_csv(rows: &[HysteresisRow]) -> String {
    let mut csv = String::from(
        "a_au,mass0_mearth,f_env0,age_gyr,mass_mearth,f_env,radius_massloss_rearth,radius_constant_rearth,rel_diff,rad_depth_frac_constant,rad_depth_frac_massloss,stop_massloss,stop_constant\n",
    );
    for r in rows {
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
    csv
}

/// `hysteresis_summary.md`: ΔR/R per orbit and age, the twins' radiative depth at 1 Gyr and
/// 0.1 AU, the stops and the mass bookkeeping.
fn summary(rows: &[HysteresisRow], ml: &[Track], twin_tracks: &[Track]) -> String {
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
    rel_diff_table(&mut md, rows);
    md.push_str("\nCR16: up to 2.5 % at 0.05 AU and 1 Gyr (15 M⊕, 25 %), ≈ 1 % at 0.1 AU, never more than 0.5 % below 10 % initial f_env, 0.2–0.5 % at 10 Gyr.\n\n");
    radzone_table(&mut md, rows);
    stops_and_bookkeeping(&mut md, ml, twin_tracks);
    md
}

/// ΔR/R per orbit and age: largest, median, largest below and above 10 % f_env0.
fn rel_diff_table(md: &mut String, rows: &[HysteresisRow]) {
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
}

/// The twins' radiative depth fraction at 1 Gyr and 0.1 AU, f_env0 × mass.
fn radzone_table(md: &mut String, rows: &[HysteresisRow]) {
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
}

fn stops_and_bookkeeping(md: &mut String, ml: &[Track], twin_tracks: &[Track]) {
    let all: Vec<&Track> = ml.iter().chain(twin_tracks.iter()).collect();
    let ml_refs: Vec<&Track> = ml.iter().collect();
    let tw_refs: Vec<&Track> = twin_tracks.iter().collect();
    let _ = writeln!(
        md,
        "\nStop reasons: mass-losing runs: {}; constant-mass twins: {}.",
        stop_counts_line(&ml_refs),
        stop_counts_line(&tw_refs)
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
}

/// Figure: ΔR/R against current mass, one curve per f_env0, three panels.
fn rel_diff_figure(rows: &[HysteresisRow]) -> Option<LineFigure> {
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
    fig
}

/// Figure: the twins' radiative depth fraction at 1 Gyr and 0.1 AU against mass.
fn radzone_figure(rows: &[HysteresisRow]) -> Option<LineFigure> {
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
    if series.is_empty() {
        return None;
    }
    Some(LineFigure::new(
        "Radiative zone depth / envelope thickness, 1 Gyr, 0.1 AU (kelvin)",
        AxisSpec::log10("M_p [M⊕]"),
        Panel::new(AxisSpec::linear("radiative depth fraction"), series)
            .with_legend(LegendPosition::LowerRight),
    ))
}
