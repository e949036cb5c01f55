//! CR16 §5.1 (Fig. 1): mass–radius–composition relations with mass loss. Planets of
//! 2–20 M⊕ with initial envelope fractions 0.05–25 % at 0.05, 0.075, 0.1 and 1 AU, rocky and
//! ice–rock cores, radii and compositions recorded at 1 and 10 Gyr; plus gas giants at
//! 0.1 AU on cores of 0 (a 0.01 M⊕ core), 5, 10, 25, 50 and 100 M⊕ (CR16 Fig. 1 top).

use crate::common::sampled::Track;
use crate::common::{core_name, out_dir, run_points, GridPoint, Orbit, ReproduceError};
use crate::report::{failures_text, fate_counts, num, stop_counts_text, write};
use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use kelvin_plot::{AxisSpec, LineFigure, LineStyle, Marker, MarkerShape, Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Initial masses [M⊕] (a coarse version of CR16's 2–20 M⊕ range).
pub const MASSES_MEARTH: [f64; 9] = [2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 13.0, 17.0, 20.0];
/// CR16 §5.1's initial envelope fractions.
pub const F_ENVS: [f64; 10] = [
    0.0005, 0.001, 0.005, 0.01, 0.02, 0.05, 0.10, 0.15, 0.20, 0.25,
];
/// CR16 §5.1's orbits [AU].
pub const ORBITS_AU: [f64; 4] = [0.05, 0.075, 0.1, 1.0];
/// Sample ages [Gyr].
pub const AGES_GYR: [f64; 2] = [1.0, 10.0];
/// Gas-giant panel: core masses [M⊕] (0 stands for Table 1's 0.02 M⊕ stand-in core).
pub const GIANT_CORES_MEARTH: [f64; 6] = [
    crate::table1::CORELESS_CORE_MEARTH,
    5.0,
    10.0,
    25.0,
    50.0,
    100.0,
];
/// Gas-giant panel: total masses [M⊕].
pub const GIANT_MASSES_MEARTH: [f64; 10] = [
    20.0, 30.0, 50.0, 75.0, 100.0, 150.0, 200.0, 300.0, 500.0, 1000.0,
];

/// Outcome.
#[derive(Debug, Clone)]
pub struct MassRadiusOutcome {
    /// Sub-Neptune grid points and tracks.
    pub tracks: Vec<(GridPoint, Track)>,
    /// Gas-giant points and tracks.
    pub giants: Vec<(GridPoint, Track)>,
    /// Wall time [s].
    pub wall_s: f64,
    /// Summary text.
    pub summary: String,
}

/// Runs the grid; writes `massradius.csv`, `massradius_giants.csv`,
/// `massradius_summary.txt` and figures `massradius_<core>_<age>gyr` and
/// `massradius_giants` into `out`. `giants = false` skips the gas-giant panel.
pub fn reproduce_massradius(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
    giants: bool,
) -> Result<MassRadiusOutcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let (points, giant_points) = grid(giants);
    let t0 = std::time::Instant::now();
    let tracks = run_points(&points, &AGES_GYR, base, &tables, jobs, progress)?;
    // Giants: the cap of an initial model at `controls.initial_max_core_radii` core radii is
    // lifted as for CR16 Table 1 (for a light core it would forbid any giant); the Hill and
    // Bondi caps remain.
    let mut giant_base = base.clone();
    giant_base.controls.initial_max_core_radii = crate::table1::CORELESS_MAX_CORE_RADII;
    let giant_tracks = run_points(
        &giant_points,
        &AGES_GYR,
        &giant_base,
        &tables,
        jobs,
        progress,
    )?;
    let wall_s = t0.elapsed().as_secs_f64();
    let tracks: Vec<(GridPoint, Track)> = points.into_iter().zip(tracks).collect();
    let giants: Vec<(GridPoint, Track)> = giant_points.into_iter().zip(giant_tracks).collect();
    out_dir(out)?;
    write(out, "massradius.csv", &csv(&tracks))?;
    if !giants.is_empty() {
        write(out, "massradius_giants.csv", &csv(&giants))?;
    }
    let text = summary(&tracks, &giants, wall_s, jobs);
    write(out, "massradius_summary.txt", &text)?;
    for core in [CoreChoice::Rocky, CoreChoice::Icerock] {
        for (i, &age) in AGES_GYR.iter().enumerate() {
            if let Some(f) = age_figure(&tracks, core, i, age) {
                let f = f.with_size((900, 1400));
                kelvin_plot::plot_lines(
                    &f,
                    &out.join(format!("massradius_{}_{}gyr", core_name(core), age)),
                )?;
            }
        }
    }
    if let Some(f) = giants_figure(&giants) {
        kelvin_plot::plot_lines(&f, &out.join("massradius_giants"))?;
    }
    Ok(MassRadiusOutcome {
        tracks,
        giants,
        wall_s,
        summary: text,
    })
}

/// The sub-Neptune grid (both cores, every orbit, f_env0 and mass) and, with `giants`, the
/// gas giants at 0.1 AU (every core mass, the masses above 1.15 times it).
fn grid(giants: bool) -> (Vec<GridPoint>, Vec<GridPoint>) {
    let mut points = Vec::new();
    for core in [CoreChoice::Rocky, CoreChoice::Icerock] {
        for &a in &ORBITS_AU {
            for &f in &F_ENVS {
                for &m in &MASSES_MEARTH {
                    points.push(GridPoint {
                        mass_mearth: m,
                        f_env: f,
                        orbit: Orbit::Au(a),
                        core,
                        age_gyr: 10.0,
                    });
                }
            }
        }
    }
    let mut giant_points = Vec::new();
    if giants {
        for &c in &GIANT_CORES_MEARTH {
            for &m in GIANT_MASSES_MEARTH.iter().filter(|&&m| m > 1.15 * c) {
                giant_points.push(GridPoint {
                    mass_mearth: m,
                    f_env: 1.0 - c / m,
                    orbit: Orbit::Au(0.1),
                    core: CoreChoice::Icerock5050,
                    age_gyr: 10.0,
                });
            }
        }
    }
    (points, giant_points)
}

/// `massradius_summary.txt`: stops, failures, fates and survivors per core and orbit, the
/// giants' radii at 10 Gyr.
fn summary(
    tracks: &[(GridPoint, Track)],
    giants: &[(GridPoint, Track)],
    wall_s: f64,
    jobs: usize,
) -> String {
    let mut text = format!(
        "CR16 Fig. 1: mass-radius relations with mass loss\n{} sub-Neptune tracks + {} gas giants in {wall_s:.1} s on {jobs} threads\n",
        tracks.len(),
        giants.len()
    );
    let every: Vec<&Track> = tracks.iter().chain(giants).map(|x| &x.1).collect();
    let _ = writeln!(text, "stop reasons:\n{}", stop_counts_text(&every));
    let fails = failures_text(&every);
    if !fails.is_empty() {
        let _ = writeln!(text, "runs without a physical end:\n{fails}");
    }
    for core in [CoreChoice::Rocky, CoreChoice::Icerock] {
        for &a in &ORBITS_AU {
            let sel: Vec<&Track> = tracks
                .iter()
                .filter(|(p, _)| p.core == core && p.orbit == Orbit::Au(a))
                .map(|x| &x.1)
                .collect();
            let _ = writeln!(
                text,
                "{} cores, {a} AU: {}",
                core_name(core),
                fate_counts(&sel)
            );
            for (i, age) in AGES_GYR.iter().enumerate() {
                let kept: Vec<(f64, f64)> = tracks
                    .iter()
                    .filter(|(p, _)| p.core == core && p.orbit == Orbit::Au(a))
                    .filter_map(|(p, t)| {
                        t.states[i]
                            .filter(|s| !s.bare_core)
                            .map(|s| (p.f_env, s.radius_rearth))
                    })
                    .collect();
                let rmax = kept.iter().map(|x| x.1).fold(f64::NAN, f64::max);
                let _ = writeln!(
                    text,
                    "  {age} Gyr: {} of {} planets keep an envelope; largest radius {rmax:.2} R_earth",
                    kept.len(),
                    sel.len()
                );
            }
        }
    }
    if !giants.is_empty() {
        let g: Vec<&Track> = giants.iter().map(|x| &x.1).collect();
        let _ = writeln!(
            text,
            "gas giants (0.1 AU, 50/50 ice-rock cores): {}",
            fate_counts(&g)
        );
        for &c in &GIANT_CORES_MEARTH {
            let line: Vec<String> = giants
                .iter()
                .filter(|(p, _)| (p.mass_mearth * (1.0 - p.f_env) - c).abs() < 1e-6 * c.max(1.0))
                .map(|(p, t)| {
                    format!(
                        "{}:{}",
                        p.mass_mearth,
                        t.states[1].map_or("-".into(), |s| format!("{:.2}", s.radius_rearth))
                    )
                })
                .collect();
            let _ = writeln!(
                text,
                "  core {c} M_earth, R(10 Gyr) by M_p: {}",
                line.join(" ")
            );
        }
    }
    text
}

/// Figure of one core at one age (state index `i`): R_p against M_p, one panel per orbit,
/// one curve per f_env0, bare cores as points.
fn age_figure(
    tracks: &[(GridPoint, Track)],
    core: CoreChoice,
    i: usize,
    age: f64,
) -> Option<LineFigure> {
    let mut fig: Option<LineFigure> = None;
    for &a in &ORBITS_AU {
        let mut series = Vec::new();
        let mut bare = (Vec::new(), Vec::new());
        for (k, &f) in F_ENVS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = tracks
                .iter()
                .filter(|(p, _)| p.core == core && p.orbit == Orbit::Au(a) && p.f_env == f)
                .filter_map(|(_, t)| t.states[i])
                .filter_map(|s| {
                    if s.bare_core {
                        bare.0.push(s.mass_mearth);
                        bare.1.push(s.radius_rearth);
                        None
                    } else {
                        Some((s.mass_mearth, s.radius_rearth))
                    }
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            series.push(
                Series::line(
                    format!("f_env,0 = {} %", 100.0 * f),
                    pts.iter().map(|x| x.0).collect(),
                    pts.iter().map(|x| x.1).collect(),
                )
                .with_marker(Marker::filled(MarkerShape::Circle))
                .with_color(kelvin_plot::viridis(k as f64 / (F_ENVS.len() - 1) as f64)),
            );
        }
        if !bare.0.is_empty() {
            series.push(
                Series::points("bare cores", bare.0, bare.1, MarkerShape::Plus)
                    .with_color(kelvin_plot::Rgb::BLACK),
            );
        }
        if series.is_empty() {
            series.push(Series::points(
                "nothing survived",
                vec![],
                vec![],
                MarkerShape::Plus,
            ));
        }
        let panel = Panel::new(AxisSpec::linear(format!("R_p at {a} AU [R⊕]")), series)
            .with_legend(if a == ORBITS_AU[0] {
                kelvin_plot::LegendPosition::UpperRight
            } else {
                kelvin_plot::LegendPosition::Hidden
            });
        fig = Some(match fig {
            None => LineFigure::new(
                format!(
                    "CR16 Fig. 1 with mass loss: {} cores at {age} Gyr",
                    core_name(core)
                ),
                AxisSpec::log10("M_p [M⊕]").with_range(1.0, 21.0),
                panel,
            ),
            Some(f) => f.with_panel(panel),
        });
    }
    fig
}

/// Figure of the gas giants at 10 Gyr, one curve per core mass.
fn giants_figure(giants: &[(GridPoint, Track)]) -> Option<LineFigure> {
    let mut series = Vec::new();
    for (k, &c) in GIANT_CORES_MEARTH.iter().enumerate() {
        let pts: Vec<(f64, f64)> = giants
            .iter()
            .filter(|(p, _)| (p.mass_mearth * (1.0 - p.f_env) - c).abs() < 1e-6 * c.max(1.0))
            .filter_map(|(_, t)| t.states[1].filter(|s| !s.bare_core))
            .map(|s| (s.mass_mearth, s.radius_rearth))
            .collect();
        if pts.is_empty() {
            continue;
        }
        series.push(
            Series::line(
                format!("M_core = {} M⊕", if c < 0.1 { 0.0 } else { c }),
                pts.iter().map(|x| x.0).collect(),
                pts.iter().map(|x| x.1).collect(),
            )
            .with_marker(Marker::filled(MarkerShape::Circle))
            .with_color(kelvin_plot::palette_color(k))
            .with_line(LineStyle::Solid),
        );
    }
    if series.is_empty() {
        return None;
    }
    Some(LineFigure::new(
        "CR16 Fig. 1 (top) with mass loss: gas giants at 0.1 AU, 10 Gyr",
        AxisSpec::log10("M_p [M⊕]"),
        Panel::new(AxisSpec::linear("R_p [R⊕]"), series),
    ))
}

fn csv(rows: &[(GridPoint, Track)]) -> String {
    let mut s = String::from(
        "core,a_au,mass0_mearth,f_env0,fate,stop_reason,stop_age_gyr,mass_1gyr_mearth,f_env_1gyr,radius_1gyr_rearth,bare_1gyr,mass_10gyr_mearth,f_env_10gyr,radius_10gyr_rearth,bare_10gyr\n",
    );
    for (p, t) in rows {
        let a = match p.orbit {
            Orbit::Au(a) => a,
            Orbit::Flux(_) => f64::NAN,
        };
        let _ = write!(
            s,
            "{},{a},{},{},{},{},{}",
            core_name(p.core),
            p.mass_mearth,
            p.f_env,
            t.fate.label(),
            t.stop.replace([',', '\n'], ";"),
            num(Some(t.stop_age_gyr))
        );
        for st in &t.states {
            let _ = write!(
                s,
                ",{},{},{},{}",
                num(st.map(|x| x.mass_mearth)),
                num(st.map(|x| x.f_env)),
                num(st.map(|x| x.radius_rearth)),
                st.map_or(String::new(), |x| x.bare_core.to_string())
            );
        }
        s.push('\n');
    }
    s
}
