//! CR16 §5–6 mass-loss experiments: the mass–radius relations with mass loss (Fig. 1,
//! [`massradius`]), ultra-low-density planets (Fig. 2, [`lowdensity`]), radius as a proxy of
//! the envelope fraction (Fig. 3, [`proxy`]), the envelope lifetime τ_env = M_env/Ṁ (Fig. 5,
//! [`tauenv`]) and the synthetic population at 4.5 Gyr (Figs. 6–8, [`synth`]).
//!
//! Every experiment evolves its planets with mass loss on, samples each track at the ages it
//! needs and writes a CSV, a summary and figures. Shared here: one sampled track
//! ([`run_track`]), the state at an age of a planet that lost its envelope, stop-reason
//! counts and a small seeded random-number generator.

pub mod lowdensity;
pub mod massradius;
pub mod proxy;
pub mod synth;
pub mod tauenv;

use super::tables::ReproduceError;
use kelvin::config::{Config, CoreChoice};
use kelvin::gridrun::Sampler;
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use kelvin_engine::{StopReason, UnboundReason};
use std::fmt::Write as _;
use std::path::Path;

/// The state of a planet at one sampled age.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Total mass [M⊕].
    pub mass_mearth: f64,
    /// Envelope mass fraction M_env/M_p (0 for a bare core).
    pub f_env: f64,
    /// Radius at τ = 2/3 (the core radius for a bare core) [R⊕].
    pub radius_rearth: f64,
    /// Envelope mass [M⊕].
    pub envelope_mass_mearth: f64,
    /// Mass-loss rate [g s⁻¹].
    pub mdot_g_s: f64,
    /// `true` if the planet had lost its envelope by this age (stripped or unbound).
    pub bare_core: bool,
}

/// How a track ended, coarsely: what the experiments tell apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Fate {
    /// Reached the requested age with an envelope.
    Kept,
    /// f_env fell below `controls.strip_f_env` (CR16 §3.1): a bare core.
    Stripped,
    /// The envelope came unbound during the evolution (boil-off, Hill or Roche limit).
    Unbound,
    /// No bound initial model exists (CR16 §5.5: such planets "can be created but unable to
    /// be evolved").
    NoInitialModel,
    /// Any other stop (microphysics domain, numerical failure, step limit, error).
    Failed,
}

impl Fate {
    /// Short label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Self::Kept => "kept",
            Self::Stripped => "stripped",
            Self::Unbound => "unbound",
            Self::NoInitialModel => "no_initial_model",
            Self::Failed => "failed",
        }
    }
    /// `true` for a physical end (the envelope kept, stripped or unbound).
    pub fn is_physical(self) -> bool {
        !matches!(self, Self::Failed)
    }
}

/// One evolution, sampled at the requested ages.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Initial total mass [M⊕].
    pub mass0_mearth: f64,
    /// Initial envelope fraction.
    pub f_env0: f64,
    /// Core mass [M⊕].
    pub core_mass_mearth: f64,
    /// How the track ended.
    pub fate: Fate,
    /// The engine's stop label (or `error: …`).
    pub stop: String,
    /// Age at which the run stopped [Gyr] (NaN without a model).
    pub stop_age_gyr: f64,
    /// The state at each requested age; `None` where it is unknown (the run failed before,
    /// or no initial model). A planet that lost its envelope before an age is a bare core
    /// there (core mass and core radius).
    pub states: Vec<Option<State>>,
    /// Accepted steps.
    pub steps: usize,
    /// Wall time [s].
    pub wall_s: f64,
}

fn value(v: &[(String, f64)], name: &str) -> f64 {
    v.iter().find(|(n, _)| n == name).map_or(f64::NAN, |x| x.1)
}

/// Evolves `cfg` (mass loss as set there) to `cfg.run.age_gyr` and samples it at `ages_gyr`
/// (each ≤ the run age). A planet whose envelope is stripped or comes unbound after the
/// start is recorded as a bare core (core mass, core radius of its last model) at the later
/// ages.
pub fn run_track(cfg: &Config, tables: &SharedTables, ages_gyr: &[f64]) -> Track {
    let mass0 = cfg.planet.mass_mearth.unwrap_or(f64::NAN);
    let f0 = cfg.planet.f_env.unwrap_or(f64::NAN);
    let mut smp = Sampler::new(ages_gyr.iter().map(|a| a * 1.0e9).collect());
    let mut track = Track {
        mass0_mearth: mass0,
        f_env0: f0,
        core_mass_mearth: mass0 * (1.0 - f0),
        fate: Fate::Failed,
        stop: String::new(),
        stop_age_gyr: f64::NAN,
        states: vec![None; ages_gyr.len()],
        steps: 0,
        wall_s: 0.0,
    };
    let s = match evolve_in_memory(cfg, tables, &mut smp) {
        Ok(s) => s,
        Err(e) => {
            track.stop = format!("error: {e}");
            return track;
        }
    };
    track.stop = s.stop.label().to_string();
    track.steps = s.steps;
    track.wall_s = s.wall_time_s;
    track.fate = match &s.stop {
        StopReason::MaxAge => Fate::Kept,
        StopReason::EnvelopeStripped { .. } => Fate::Stripped,
        StopReason::EnvelopeUnbound {
            reason: UnboundReason::NoStaticModel | UnboundReason::NoBoundStart(_),
            ..
        } => Fate::NoInitialModel,
        StopReason::EnvelopeUnbound { .. } => Fate::Unbound,
        _ => Fate::Failed,
    };
    let last = s.final_row.as_ref();
    track.stop_age_gyr = last.map_or(f64::NAN, |r| r.star_age / 1.0e9);
    if let Some(r) = last {
        track.core_mass_mearth = r.core_mass_mearth;
    }
    for (i, &age) in ages_gyr.iter().enumerate() {
        track.states[i] = match smp.values_at(i) {
            Some(v) => Some(State {
                mass_mearth: value(&v, "mass_mearth"),
                f_env: value(&v, "f_env"),
                radius_rearth: value(&v, "radius_rearth"),
                envelope_mass_mearth: value(&v, "envelope_mass_mearth"),
                mdot_g_s: value(&v, "mdot_g_s"),
                bare_core: false,
            }),
            None => match (track.fate, last) {
                (Fate::Stripped | Fate::Unbound, Some(r)) if track.stop_age_gyr <= age => {
                    Some(State {
                        mass_mearth: r.core_mass_mearth,
                        f_env: 0.0,
                        radius_rearth: r.core_radius_rearth,
                        envelope_mass_mearth: 0.0,
                        mdot_g_s: 0.0,
                        bare_core: true,
                    })
                }
                _ => None,
            },
        };
    }
    track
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
    use kelvin_api::constants::{F_EARTH_CGS, SIGMA_SB_CGS};
    4.0 * SIGMA_SB_CGS * t_eq_k.powi(4) / F_EARTH_CGS
}

/// Counts of stop labels by their kind (the text before the first ':'), in first-seen order:
/// the one stop count of every experiment's summary.
pub fn count_labels<'a>(labels: impl IntoIterator<Item = &'a str>) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for l in labels {
        let key = l.split(':').next().unwrap_or("").to_string();
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, n)) => *n += 1,
            None => out.push((key, 1)),
        }
    }
    out
}

/// `stop reason: count` lines of a set of tracks.
pub fn stop_counts_text(tracks: &[&Track]) -> String {
    let mut t = String::new();
    for (k, n) in count_labels(tracks.iter().map(|t| t.stop.as_str())) {
        let _ = writeln!(t, "  {k}: {n}");
    }
    t
}

/// The tracks that ended for a reason other than a physical one, one line each.
pub fn failures_text(tracks: &[&Track]) -> String {
    let mut t = String::new();
    for tr in tracks.iter().filter(|t| !t.fate.is_physical()) {
        let _ = writeln!(
            t,
            "  M0 = {:.4} M_earth, f_env0 = {:.5}: {} at {:.4e} Gyr",
            tr.mass0_mearth, tr.f_env0, tr.stop, tr.stop_age_gyr
        );
    }
    t
}

pub(crate) fn create_dir(out: &Path) -> Result<(), ReproduceError> {
    std::fs::create_dir_all(out).map_err(|source| {
        ReproduceError::Output(kelvin::io::OutputError::Io {
            path: out.to_path_buf(),
            source,
        })
    })
}

pub(crate) fn write(out: &Path, name: &str, text: &str) -> Result<(), ReproduceError> {
    kelvin::io::write_atomic(&out.join(name), text)?;
    Ok(())
}

/// A CSV cell of an optional number.
pub(crate) fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v}"),
        _ => String::new(),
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

/// The workspace's one generator (initial conditions of populations and the valley).
pub use kelvin_api::math::rng::SplitMix64;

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
) -> Result<Vec<Track>, ReproduceError> {
    super::par_map(points, jobs, progress, |p| {
        let cfg = planet_config(base, p.mass_mearth, p.f_env, p.orbit, p.core, p.age_gyr);
        run_track(&cfg, tables, ages_gyr)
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

/// Fate counts of `tracks` as `kept 12, stripped 3, …`.
pub fn fate_counts(tracks: &[&Track]) -> String {
    let mut v: Vec<(Fate, usize)> = Vec::new();
    for t in tracks {
        match v.iter_mut().find(|(f, _)| *f == t.fate) {
            Some((_, n)) => *n += 1,
            None => v.push((t.fate, 1)),
        }
    }
    v.sort();
    v.iter()
        .map(|(f, n)| format!("{} {n}", f.label()))
        .collect::<Vec<_>>()
        .join(", ")
}
