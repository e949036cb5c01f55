//! CR16 §5.4 (Fig. 5): the envelope lifetime τ_env = M_env/Ṁ at 100 Myr at 0.1 AU against
//! f_env, for 4–20 M⊕, rocky and ice–rock cores. CR16: τ_env peaks at f_env = 1–5 % (rocky;
//! 1 % below 12 M⊕, 5–6 % above) and at ≳ 5 % for ice–rock cores.

use crate::common::sampled::Track;
use crate::common::{core_name, out_dir, run_points, GridPoint, Orbit, ReproduceError};
use crate::report::{failures_text, num, stop_counts_text, write};
use kelvin::api::constants::{M_EARTH_CGS, YEAR_S};
use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use kelvin_plot::{AxisSpec, CurveFamily, LegendPosition, Marker, MarkerShape, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Initial masses [M⊕] (CR16 Fig. 5).
pub const MASSES_MEARTH: [f64; 6] = [4.0, 6.0, 8.0, 13.0, 17.0, 20.0];
/// Initial envelope fractions.
pub const F_ENVS: [f64; 14] = [
    0.0005, 0.001, 0.002, 0.005, 0.01, 0.015, 0.02, 0.03, 0.05, 0.07, 0.10, 0.15, 0.20, 0.25,
];
/// Sample age [Gyr].
pub const AGE_GYR: f64 = 0.1;
/// Orbit [AU].
pub const ORBIT_AU: f64 = 0.1;

/// One τ_env value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TauPoint {
    /// Core.
    pub core: CoreChoice,
    /// Initial mass [M⊕].
    pub mass0_mearth: f64,
    /// Initial f_env.
    pub f_env0: f64,
    /// f_env at 100 Myr.
    pub f_env: f64,
    /// τ_env = M_env/Ṁ at 100 Myr [yr].
    pub tau_env_yr: f64,
}

/// Outcome.
#[derive(Debug, Clone)]
pub struct TauEnvOutcome {
    /// Every computed τ_env.
    pub points: Vec<TauPoint>,
    /// Per core and mass: the f_env at 100 Myr that maximises τ_env.
    pub maxima: Vec<(CoreChoice, f64, f64)>,
    /// Tracks.
    pub tracks: Vec<(GridPoint, Track)>,
    /// Summary text.
    pub summary: String,
}

/// Runs the grid; writes `tauenv.csv`, `tauenv_summary.txt` and figures
/// `tauenv_<core>` into `out`.
pub fn reproduce_tauenv(
    base: &Config,
    out: &Path,
    jobs: usize,
    progress: bool,
) -> Result<TauEnvOutcome, ReproduceError> {
    let tables = SharedTables::load(base)?;
    let cores = [CoreChoice::Rocky, CoreChoice::Icerock];
    let gp = grid(&cores);
    let t0 = std::time::Instant::now();
    let tr = run_points(&gp, &[AGE_GYR], base, &tables, jobs, progress)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let tracks: Vec<(GridPoint, Track)> = gp.into_iter().zip(tr).collect();
    let (csv, points) = tabulate(&tracks);
    out_dir(out)?;
    write(out, "tauenv.csv", &csv)?;
    let mut text = format!(
        "CR16 Fig. 5: tau_env = M_env/Mdot at {} Myr, {ORBIT_AU} AU\n{} tracks in {wall_s:.1} s on {jobs} threads\n",
        AGE_GYR * 1e3,
        tracks.len()
    );
    let all: Vec<&Track> = tracks.iter().map(|x| &x.1).collect();
    let _ = writeln!(text, "stop reasons:\n{}", stop_counts_text(&all));
    let fails = failures_text(&all);
    if !fails.is_empty() {
        let _ = writeln!(text, "runs without a physical end:\n{fails}");
    }
    let mut maxima = Vec::new();
    for core in cores {
        core_summary(&points, core, &mut text, &mut maxima, out)?;
    }
    write(out, "tauenv_summary.txt", &text)?;
    Ok(TauEnvOutcome {
        points,
        maxima,
        tracks,
        summary: text,
    })
}

/// The grid: both cores, every mass and f_env0, at [`ORBIT_AU`].
fn grid(cores: &[CoreChoice]) -> Vec<GridPoint> {
    let mut gp = Vec::new();
    for &core in cores {
        for &m in &MASSES_MEARTH {
            for &f in &F_ENVS {
                gp.push(GridPoint {
                    mass_mearth: m,
                    f_env: f,
                    orbit: Orbit::Au(ORBIT_AU),
                    core,
                    // A little past 100 Myr so that the sample age is bracketed.
                    age_gyr: AGE_GYR * 1.01,
                });
            }
        }
    }
    gp
}

/// `tauenv.csv` and the points with an envelope and a positive Ṁ at 100 Myr.
fn tabulate(tracks: &[(GridPoint, Track)]) -> (String, Vec<TauPoint>) {
    let mut points = Vec::new();
    let mut csv = String::from(
        "core,mass0_mearth,f_env0,fate,stop_reason,stop_age_gyr,f_env_100myr,envelope_mass_100myr_mearth,mdot_100myr_g_s,tau_env_100myr_yr\n",
    );
    for (p, t) in tracks {
        let s = t.states[0].filter(|s| !s.bare_core);
        let tau = s
            .filter(|s| s.mdot_g_s > 0.0)
            .map(|s| s.envelope_mass_mearth * M_EARTH_CGS / s.mdot_g_s / YEAR_S);
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{}",
            core_name(p.core),
            p.mass_mearth,
            p.f_env,
            t.fate.label(),
            t.stop.replace([',', '\n'], ";"),
            num(Some(t.stop_age_gyr)),
            num(s.map(|s| s.f_env)),
            num(s.map(|s| s.envelope_mass_mearth)),
            num(s.map(|s| s.mdot_g_s)),
            num(tau)
        );
        if let (Some(s), Some(tau)) = (s, tau) {
            points.push(TauPoint {
                core: p.core,
                mass0_mearth: p.mass_mearth,
                f_env0: p.f_env,
                f_env: s.f_env,
                tau_env_yr: tau,
            });
        }
    }
    (csv, points)
}

/// One core: the largest τ_env per mass (appended to `text` and `maxima`, CR16 §5.4) and
/// the figure `tauenv_<core>`.
fn core_summary(
    points: &[TauPoint],
    core: CoreChoice,
    text: &mut String,
    maxima: &mut Vec<(CoreChoice, f64, f64)>,
    out: &Path,
) -> Result<(), ReproduceError> {
    let _ = writeln!(
        text,
        "{} cores (CR16: maximum at {}):",
        core_name(core),
        if core == CoreChoice::Rocky {
            "1-2 % below 12 M_earth, 5-6 % above"
        } else {
            ">~ 5 % for M_p >~ 5 M_earth, ~15 % above 13 M_earth"
        }
    );
    let mut curves = Vec::new();
    for (k, &m) in MASSES_MEARTH.iter().enumerate() {
        let pts: Vec<&TauPoint> = points
            .iter()
            .filter(|p| p.core == core && p.mass0_mearth == m)
            .collect();
        if let Some(best) = pts
            .iter()
            .max_by(|a, b| a.tau_env_yr.total_cmp(&b.tau_env_yr))
        {
            maxima.push((core, m, best.f_env));
            let _ = writeln!(
                text,
                "  {m:>4} M_earth: max tau_env = {:.3e} yr at f_env(100 Myr) = {:.4} (f_env0 = {}); {} of {} tracks evaluated",
                best.tau_env_yr,
                best.f_env,
                best.f_env0,
                pts.len(),
                F_ENVS.len()
            );
        }
        if !pts.is_empty() {
            curves.push(
                Series::line(
                    format!("{m} M⊕"),
                    pts.iter().map(|p| p.f_env).collect(),
                    pts.iter().map(|p| p.tau_env_yr).collect(),
                )
                .with_marker(Marker::filled(MarkerShape::Circle))
                .with_color(kelvin_plot::viridis(
                    k as f64 / (MASSES_MEARTH.len() - 1) as f64,
                )),
            );
        }
    }
    if !curves.is_empty() {
        let fam = CurveFamily {
            title: format!(
                "CR16 Fig. 5: tau_env at 100 Myr, {ORBIT_AU} AU, {} cores",
                core_name(core)
            ),
            x_axis: AxisSpec::log10("f_env at 100 Myr"),
            y_axis: AxisSpec::log10("tau_env = M_env / Mdot [yr]"),
            curves,
            reference: vec![],
            legend: LegendPosition::LowerRight,
            size_px: kelvin_plot::DEFAULT_SIZE_PX,
        };
        kelvin_plot::plot_grid_lines(&fam, &out.join(format!("tauenv_{}", core_name(core))))?;
    }
    Ok(())
}
