//! What every experiment shares: one thread pool map ([`par_map`]), one seeded generator
//! ([`SplitMix64`]), the error type, the output folder, the planet configurations and the
//! two in-memory tracks: [`sampled`] (states at chosen ages, CR16 §5–6) and [`recorded`]
//! (every model and chosen profiles, CR16 §3.2 and §4.4).

pub mod recorded;
pub mod sampled;

use indicatif::{ProgressBar, ProgressStyle};
use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of a table reproduction.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReproduceError {
    /// The reference file could not be read.
    #[error("cannot read reference table {path}: {source}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The reference file is malformed.
    #[error("{path}:{line}: {reason}")]
    Reference {
        /// Path.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Physics could not be built.
    #[error(transparent)]
    Physics(#[from] kelvin::physics::PhysicsError),
    /// Output could not be written.
    #[error(transparent)]
    Output(#[from] kelvin::io::OutputError),
    /// The figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] kelvin_plot::PlotError),
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Pool(String),
}

/// Maps `f` over `items` on a pool of `jobs` threads, in input order, with a progress bar
/// (done / total, ETA) when `progress` is set.
pub(crate) fn par_map<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    progress: bool,
    f: impl Fn(&T) -> R + Sync + Send,
) -> Result<Vec<R>, ReproduceError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| ReproduceError::Pool(e.to_string()))?;
    let bar = progress.then(|| {
        let b = ProgressBar::new(items.len() as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let out = pool.install(|| {
        items
            .par_iter()
            .map(|x| {
                let r = f(x);
                if let Some(b) = &bar {
                    b.inc(1);
                }
                r
            })
            .collect()
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(out)
}

/// The workspace's one generator (initial conditions of populations and the valley).
pub use kelvin::api::math::rng::SplitMix64;

/// Creates the output folder `out` (and its parents).
pub(crate) fn out_dir(out: &Path) -> Result<(), ReproduceError> {
    std::fs::create_dir_all(out).map_err(|source| {
        ReproduceError::Output(kelvin::io::OutputError::Io {
            path: out.to_path_buf(),
            source,
        })
    })
}

/// A configuration of `base` for one planet with mass loss on.
pub fn planet_config(
    base: &Config,
    mass_mearth: f64,
    f_env: f64,
    orbit: Orbit,
    core: CoreChoice,
    age_gyr: f64,
) -> Config {
    let mut cfg = base.clone();
    cfg.planet.mass_mearth = Some(mass_mearth);
    cfg.planet.f_env = Some(f_env);
    match orbit {
        Orbit::Au(a) => {
            cfg.planet.a_au = Some(a);
            cfg.planet.flux_fearth = None;
        }
        Orbit::Flux(s) => {
            cfg.planet.a_au = None;
            cfg.planet.flux_fearth = Some(s);
        }
    }
    cfg.planet.core = core;
    cfg.run.age_gyr = age_gyr;
    cfg.run.mass_loss = true;
    cfg
}

/// A configuration of `base` for one planet at `a_au` around the configured host, its core
/// as in `base`, with mass loss `ml`.
pub(crate) fn planet_cfg(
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

/// Where a planet orbits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orbit {
    /// Semi-major axis around the configured host [AU].
    Au(f64),
    /// Bolometric flux [F⊕].
    Flux(f64),
}

/// Bolometric flux [F⊕] of a zero-albedo, fully redistributing planet of equilibrium
/// temperature `t_eq_k`: T_eq⁴ = F/(4σ) (Guillot 2010 with A = 0, as `atm.bond_albedo`
/// defaults to).
pub fn flux_for_teq_fearth(t_eq_k: f64) -> f64 {
    use kelvin::api::constants::{F_EARTH_CGS, SIGMA_SB_CGS};
    4.0 * SIGMA_SB_CGS * t_eq_k.powi(4) / F_EARTH_CGS
}

/// One planet of an experiment grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Initial total mass [M⊕].
    pub mass_mearth: f64,
    /// Initial envelope fraction.
    pub f_env: f64,
    /// Orbit.
    pub orbit: Orbit,
    /// Core composition.
    pub core: CoreChoice,
    /// Run age [Gyr].
    pub age_gyr: f64,
}

/// Evolves every point with mass loss on `jobs` threads and samples it at `ages_gyr`;
/// tracks in input order.
pub fn run_points(
    points: &[GridPoint],
    ages_gyr: &[f64],
    base: &Config,
    tables: &SharedTables,
    jobs: usize,
    progress: bool,
) -> Result<Vec<sampled::Track>, ReproduceError> {
    par_map(points, jobs, progress, |p| {
        let cfg = planet_config(base, p.mass_mearth, p.f_env, p.orbit, p.core, p.age_gyr);
        sampled::run_track(&cfg, tables, ages_gyr)
    })
}

/// Short name of a core choice for file names and tables.
pub fn core_name(core: CoreChoice) -> &'static str {
    match core {
        CoreChoice::Rocky => "rocky",
        CoreChoice::Icerock => "icerock",
        CoreChoice::Icerock5050 => "icerock5050",
    }
}

/// Linear interpolation of `y` at `x` on increasing `xs`; `None` outside.
pub(crate) fn interp(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    for i in 1..xs.len() {
        let (x0, x1) = (xs[i - 1], xs[i]);
        if (x0 <= x && x <= x1) || (x1 <= x && x <= x0) {
            let w = if x1 != x0 { (x - x0) / (x1 - x0) } else { 0.0 };
            return Some(ys[i - 1] + w * (ys[i] - ys[i - 1]));
        }
    }
    None
}
