//! CR16 §5.3 (Fig. 3): radius as a proxy of the envelope fraction at 0.1 AU: mass–radius
//! contours of constant initial and constant final f_env at 300 Myr and 1 Gyr. CR16: at
//! 1 Gyr, over 5–20 M⊕, the 1 % curve varies by ≤ 0.5 R⊕ and the 15 % curve by ≤ 0.1 R⊕.

use crate::common::sampled::Track;
use crate::common::{interp, out_dir, run_points, GridPoint, Orbit, ReproduceError};
use crate::report::{failures_text, num, stop_counts_text, write};
use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use kelvin_plot::{AxisSpec, LineFigure, Marker, MarkerShape, Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Initial masses [M⊕].
pub const MASSES_MEARTH: [f64; 12] = [
    2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 13.0, 17.0, 20.0, 25.0, 30.0,
];
/// Initial envelope fractions.
pub const F_ENVS: [f64; 15] = [
    0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.075, 0.10, 0.15, 0.20, 0.25, 0.30, 0.40,
];
/// Final envelope fractions of the constant-final contours.
pub const FINAL_F_ENVS: [f64; 8] = [0.001, 0.005, 0.01, 0.02, 0.05, 0.10, 0.15, 0.20];
/// Sample ages [Gyr] (CR16 Fig. 3 panels).
pub const AGES_GYR: [f64; 2] = [0.3, 1.0];
/// Orbit [AU].
pub const ORBIT_AU: f64 = 0.1;

/// A contour of constant final f_env at one age: (current mass [M⊕], radius [R⊕]) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The final f_env.
    pub f_env: f64,
    /// Age [Gyr].
    pub age_gyr: f64,
    /// Points, by initial mass.
    pub points: Vec<(f64, f64)>,
}

impl Contour {
    /// Largest minus smallest radius over points with `lo ≤ M ≤ hi` [R⊕] (NaN with fewer
    /// than two points).
    pub fn radius_spread(&self, lo: f64, hi: f64) -> (f64, usize) {
        let r: Vec<f64> = self
            .points
            .iter()
            .filter(|(m, _)| *m >= lo && *m <= hi)
            .map(|x| x.1)
            .collect();
        if r.len() < 2 {
            return (f64::NAN, r.len());
        }
        let max = r.iter().copied().fold(f64::MIN, f64::max);
        let min = r.iter().copied().fold(f64::MAX, f64::min);
        (max - min, r.len())
    }
}

/// The constant-final contours: for each initial mass, the tracks that still hold an
/// envelope at the age, ordered by initial f_env; where their f_env at the age brackets the
/// target, mass and radius are interpolated linearly in log f_env.
pub fn final_contours(tracks: &[(GridPoint, Track)], age_index: usize) -> Vec<Contour> {
    let mut out = Vec::new();
    for &target in &FINAL_F_ENVS {
        let mut points = Vec::new();
        for &m in &MASSES_MEARTH {
            let mut seq: Vec<(f64, f64, f64)> = tracks
                .iter()
                .filter(|(p, _)| p.mass_mearth == m)
                .filter_map(|(p, t)| t.states[age_index].map(|s| (p.f_env, s)))
                .filter(|(_, s)| !s.bare_core && s.f_env > 0.0)
                .map(|(_, s)| (s.f_env.log10(), s.mass_mearth, s.radius_rearth))
                .collect();
            seq.sort_by(|a, b| a.0.total_cmp(&b.0));
            let lf: Vec<f64> = seq.iter().map(|x| x.0).collect();
            let mm: Vec<f64> = seq.iter().map(|x| x.1).collect();
            let rr: Vec<f64> = seq.iter().map(|x| x.2).collect();
            if let (Some(mass), Some(r)) = (
                interp(&lf, &mm, target.log10()),
                interp(&lf, &rr, target.log10()),
            ) {
                points.push((mass, r));
            }
        }
        out.push(Contour {
            f_env: target,
            age_gyr: AGES_GYR[age_index],
            points,
        });
    }
    out
}

/// Outcome.
#[derive(Debug, Clone)]
pub struct ProxyOutcome {
    /// Points and tracks.
    pub tracks: Vec<(GridPoint, Track)>,
    /// Constant-final contours at each age.
    pub contours: Vec<Contour>,
    /// Summary text.
    pub summary: String,
}

/// Runs the grid; writes `proxy.csv`, `proxy_contours.csv`, `proxy_summary.txt` and the
/// figure `proxy` into `out`.
pub fn reproduce_proxy(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<ProxyOutcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let points = grid();
    let t0 = std::time::Instant::now();
    let tr = run_points(&points, &AGES_GYR, base, &tables, jobs, progress)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let tracks: Vec<(GridPoint, Track)> = points.into_iter().zip(tr).collect();
    out_dir(out)?;
    write(out, "proxy.csv", &csv(&tracks))?;
    let mut contours = Vec::new();
    for i in 0..AGES_GYR.len() {
        contours.extend(final_contours(&tracks, i));
    }
    write(out, "proxy_contours.csv", &contours_csv(&contours))?;
    let text = summary(&tracks, &contours, wall_s, jobs);
    write(out, "proxy_summary.txt", &text)?;
    if let Some(f) = figure(&tracks, &contours) {
        kelvin_plot::plot_lines(&f.with_size((900, 1100)), &out.join("proxy"))?;
    }
    Ok(ProxyOutcome {
        tracks,
        contours,
        summary: text,
    })
}

/// The grid: every initial f_env and mass at [`ORBIT_AU`], rocky cores, to 1 Gyr.
fn grid() -> Vec<GridPoint> {
    let mut points = Vec::new();
    for &f in &F_ENVS {
        for &m in &MASSES_MEARTH {
            points.push(GridPoint {
                mass_mearth: m,
                f_env: f,
                orbit: Orbit::Au(ORBIT_AU),
                core: CoreChoice::Rocky,
                age_gyr: AGES_GYR[1],
            });
        }
    }
    points
}

/// `proxy.csv`: each track's state at 0.3 and 1 Gyr (empty for a bare core).
fn csv(tracks: &[(GridPoint, Track)]) -> String {
    let mut csv = String::from(
        "mass0_mearth,f_env0,fate,stop_reason,stop_age_gyr,mass_0p3gyr_mearth,f_env_0p3gyr,radius_0p3gyr_rearth,mass_1gyr_mearth,f_env_1gyr,radius_1gyr_rearth\n",
    );
    for (p, t) in tracks {
        let _ = write!(
            csv,
            "{},{},{},{},{}",
            p.mass_mearth,
            p.f_env,
            t.fate.label(),
            t.stop.replace([',', '\n'], ";"),
            num(Some(t.stop_age_gyr))
        );
        for s in &t.states {
            let s = s.filter(|s| !s.bare_core);
            let _ = write!(
                csv,
                ",{},{},{}",
                num(s.map(|x| x.mass_mearth)),
                num(s.map(|x| x.f_env)),
                num(s.map(|x| x.radius_rearth))
            );
        }
        csv.push('\n');
    }
    csv
}

/// `proxy_contours.csv`.
fn contours_csv(contours: &[Contour]) -> String {
    let mut ccsv = String::from("age_gyr,final_f_env,mass_mearth,radius_rearth\n");
    for c in contours {
        for (m, r) in &c.points {
            let _ = writeln!(ccsv, "{},{},{m},{r}", c.age_gyr, c.f_env);
        }
    }
    ccsv
}

/// `proxy_summary.txt`: stops, failures and the radius spread of each contour (CR16 §5.3).
fn summary(
    tracks: &[(GridPoint, Track)],
    contours: &[Contour],
    wall_s: f64,
    jobs: usize,
) -> String {
    let mut text = format!(
        "CR16 Fig. 3: radius as a proxy of f_env at {ORBIT_AU} AU\n{} tracks in {wall_s:.1} s on {jobs} threads\n",
        tracks.len()
    );
    let all: Vec<&Track> = tracks.iter().map(|x| &x.1).collect();
    let _ = writeln!(text, "stop reasons:\n{}", stop_counts_text(&all));
    let fails = failures_text(&all);
    if !fails.is_empty() {
        let _ = writeln!(text, "runs without a physical end:\n{fails}");
    }
    let _ = writeln!(
        text,
        "radius spread of constant-final-f_env contours over current masses 5-20 M_earth:"
    );
    for c in contours {
        let (d, n) = c.radius_spread(5.0, 20.0);
        let claim = match (c.age_gyr == 1.0, c.f_env) {
            (true, f) if (f - 0.01).abs() < 1e-9 => " (CR16: <= 0.5 R_earth)",
            (true, f) if (f - 0.15).abs() < 1e-9 => " (CR16: <= 0.1 R_earth)",
            _ => "",
        };
        let _ = writeln!(
            text,
            "  {} Gyr, f_env = {:5.1} %: {d:.3} R_earth over {n} points{claim}",
            c.age_gyr,
            100.0 * c.f_env
        );
    }
    text
}

/// Figure: one panel per age, the contours of constant final f_env (lines) and of constant
/// initial f_env (squares).
fn figure(tracks: &[(GridPoint, Track)], contours: &[Contour]) -> Option<LineFigure> {
    let mut fig: Option<LineFigure> = None;
    for (i, age) in AGES_GYR.iter().enumerate() {
        let mut series = Vec::new();
        for (k, c) in contours.iter().filter(|c| c.age_gyr == *age).enumerate() {
            if c.points.is_empty() {
                continue;
            }
            series.push(
                Series::line(
                    format!("final f_env = {} %", 100.0 * c.f_env),
                    c.points.iter().map(|x| x.0).collect(),
                    c.points.iter().map(|x| x.1).collect(),
                )
                .with_color(kelvin_plot::viridis(
                    k as f64 / (FINAL_F_ENVS.len() - 1) as f64,
                )),
            );
        }
        for (k, &f) in F_ENVS.iter().enumerate() {
            let pts: Vec<(f64, f64)> = tracks
                .iter()
                .filter(|(p, _)| p.f_env == f)
                .filter_map(|(_, t)| t.states[i].filter(|s| !s.bare_core))
                .map(|s| (s.mass_mearth, s.radius_rearth))
                .collect();
            if pts.is_empty() {
                continue;
            }
            series.push(
                Series::points(
                    if k == 0 {
                        "constant initial f_env (squares)".to_string()
                    } else {
                        String::new()
                    },
                    pts.iter().map(|x| x.0).collect(),
                    pts.iter().map(|x| x.1).collect(),
                    MarkerShape::Square,
                )
                .with_marker(Marker::open(MarkerShape::Square))
                .with_color(kelvin_plot::Rgb::GREY),
            );
        }
        let panel = Panel::new(AxisSpec::linear(format!("R_p at {age} Gyr [R⊕]")), series);
        fig = Some(match fig {
            None => LineFigure::new(
                format!("CR16 Fig. 3: constant final (lines) and initial (squares) f_env, {ORBIT_AU} AU"),
                AxisSpec::log10("M_p [M⊕]").with_range(1.5, 31.0),
                panel,
            ),
            Some(f) => f.with_panel(panel),
        });
    }
    fig
}
