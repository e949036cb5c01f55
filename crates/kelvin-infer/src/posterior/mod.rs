//! The posterior: pilot tracks, emulator, quadrature on a cell grid, samples, emulator check
//! and the verdict.
//!
//! Parameters: ln M_core, ln f_env (at birth; today's with constant mass) and the age.
//! Priors (stated in `summary.json` and `kelvin infer --help`): log-uniform core mass over
//! [M_lo (1 − f_env,max), M_hi], where [M_lo, M_hi] is the observed mass ± 3.5σ (or the mass
//! prior's ±3σ); log-uniform f_env over [f_env,min, f_env,max]; age uniform over
//! [max(t − 3σ_t, t/10, 0.01 Gyr), min(t + 3σ_t, 14 Gyr)]. Likelihood: Gaussian in radius, in
//! today's mass (when measured) and in age.

mod cells;
mod fit;
mod pilot;
mod problem;

use crate::model::par_map;
use crate::{core_name, History, InferError, Observation, Options};
use cells::{draw, CorePosterior};
use kelvin::config::CoreChoice;
use kelvin::physics::SharedTables;
use problem::{bare_core_message, judge, Problem};
use serde::Serialize;
use std::collections::BTreeMap;
use std::time::Instant;

/// Median and central 68 % and 95 % intervals of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Median.
    pub median: f64,
    /// 16th percentile.
    pub lo68: f64,
    /// 84th percentile.
    pub hi68: f64,
    /// 2.5th percentile.
    pub lo95: f64,
    /// 97.5th percentile.
    pub hi95: f64,
}

impl Interval {
    /// From samples (NaNs ignored); `None` if there are none.
    pub fn from_samples(v: &[f64]) -> Option<Self> {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if s.is_empty() {
            return None;
        }
        s.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (s.len() - 1) as f64;
            let i = x.floor() as usize;
            let j = (i + 1).min(s.len() - 1);
            s[i] + (x - i as f64) * (s[j] - s[i])
        };
        Some(Self {
            median: q(0.5),
            lo68: q(0.158_655),
            hi68: q(0.841_345),
            lo95: q(0.025),
            hi95: q(0.975),
        })
    }
    /// Whether `x` is inside the 68 % interval.
    pub fn covers68(&self, x: f64) -> bool {
        x >= self.lo68 && x <= self.hi68
    }
    /// Whether `x` is inside the 95 % interval.
    pub fn covers95(&self, x: f64) -> bool {
        x >= self.lo95 && x <= self.hi95
    }
}

/// One posterior sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Core composition.
    #[serde(serialize_with = "ser_core")]
    pub core: CoreChoice,
    /// Core mass [M⊕].
    pub core_mass_mearth: f64,
    /// Age [Gyr].
    pub age_gyr: f64,
    /// f_env today.
    pub f_env: f64,
    /// Mass today [M⊕].
    pub mass_mearth: f64,
    /// f_env at birth (= f_env with constant mass).
    pub initial_f_env: f64,
    /// Mass at birth [M⊕].
    pub initial_mass_mearth: f64,
    /// Model radius today [R⊕] (emulator).
    pub radius_rearth: f64,
}

fn ser_core<S: serde::Serializer>(c: &CoreChoice, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(core_name(*c))
}

/// A posterior draw re-run with a full track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The draw.
    pub sample: Sample,
    /// The track's radius at the draw's age [R⊕] (NaN if the track failed).
    pub radius_track_rearth: f64,
    /// The track's f_env today.
    pub f_env_track: f64,
    /// Emulator / track − 1 in radius.
    pub rel_err_radius: f64,
    /// The same for the emulator without the stripping refinement and with cubics across
    /// the stripping boundary (as before them): equal to `rel_err_radius` with constant mass.
    pub rel_err_radius_plain: f64,
    /// Diagnostics (not written): the radius error with the refinement but cubics across the
    /// boundary, and without the refinement but linear across it.
    #[serde(skip)]
    pub rel_err_radius_variants: [f64; 2],
    /// The track's stop reason.
    pub stop: String,
}

/// What was done for one core.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoreResult {
    /// The core.
    #[serde(serialize_with = "ser_core")]
    pub core: CoreChoice,
    /// Posterior probability of this core (equal prior weights).
    pub probability: f64,
    /// ln of the evidence (the likelihood's prior mean, up to a constant shared by all cores).
    pub ln_evidence: f64,
    /// Pilot tracks run.
    pub pilot_tracks: usize,
    /// Emulator tracks run.
    pub grid_tracks: usize,
    /// Emulator tracks missing some age (no bound envelope, failure).
    pub grid_incomplete_tracks: usize,
    /// Stop reasons of the emulator's tracks.
    pub grid_stops: BTreeMap<String, usize>,
    /// The f_env (at birth) range the pilot tracks bracket (the stage-1 emulator's).
    pub f_env_range: (f64, f64),
    /// The core-mass range [M⊕].
    pub core_mass_range_mearth: (f64, f64),
    /// Stage-2 emulator nodes (core mass, f_env, age).
    pub grid_nodes: (usize, usize, usize),
    /// Tracks of the refinement next to the stripping boundary (mass loss), in `grid_tracks`.
    pub refined_tracks: usize,
    /// The f_env (at birth) range of that refinement, if any.
    pub refined_f_env_range: Option<(f64, f64)>,
    /// Why this core explains nothing, if so.
    pub excluded: Option<String>,
}

/// How well the data are explained.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Verdict {
    /// A posterior inside the prior.
    Explained,
    /// Consistent with a bare core: the envelope is below the smallest one modelled, f_env <
    /// f_env,min (constant mass).
    NoEnvelope {
        /// The explanation, with the numbers.
        message: String,
    },
}

/// Wall times [s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Timing {
    /// Pilot tracks.
    pub pilot_s: f64,
    /// Emulator tracks.
    pub grid_s: f64,
    /// Quadrature and sampling.
    pub posterior_s: f64,
    /// Check tracks.
    pub check_s: f64,
    /// Everything.
    pub total_s: f64,
}

/// The result of an inference.
#[derive(Debug, Clone, Serialize)]
pub struct Inference {
    /// The assumed history.
    pub history: History,
    /// The observation.
    pub observation: Observation,
    /// The priors, in words.
    pub priors: BTreeMap<String, String>,
    /// Per core.
    pub cores: Vec<CoreResult>,
    /// Posterior samples (equal weight).
    #[serde(skip)]
    pub samples: Vec<Sample>,
    /// Median and intervals by quantity name (`f_env`, `mass_mearth`, …).
    pub quantities: BTreeMap<String, Interval>,
    /// Full-track checks at posterior draws.
    pub checks: Vec<Check>,
    /// The verdict.
    pub verdict: Verdict,
    /// Warnings (a posterior against a prior edge, …).
    pub warnings: Vec<String>,
    /// Wall times.
    pub timing: Timing,
    /// Seed used.
    pub seed: u64,
}

impl Inference {
    /// The emulator's largest |radius error| at the checked draws.
    pub fn max_check_error(&self) -> Option<f64> {
        self.checks
            .iter()
            .map(|c| c.rel_err_radius.abs())
            .filter(|x| x.is_finite())
            .max_by(f64::total_cmp)
    }
}

/// Weiss & Marcy (2014) mass–radius relation, eqs. 2–3: M = 2.69 R^0.93 for 1.5 ≤ R < 4 R⊕,
/// ρ = 2.43 + 3.39 R g cm⁻³ below 1.5 R⊕. Returns the median mass [M⊕].
pub fn weiss_marcy_mass_mearth(radius_rearth: f64) -> f64 {
    if radius_rearth >= 1.5 {
        2.69 * radius_rearth.powf(0.93)
    } else {
        let rho = 2.43 + 3.39 * radius_rearth;
        rho / 5.513 * radius_rearth.powi(3)
    }
}

/// Lognormal width of the mass prior without a measured mass (Weiss & Marcy's rms scatter
/// of 4.3 M⊕ at the 7 M⊕ typical of their 1.5–4 R⊕ planets).
pub const WM14_SIGMA_LN: f64 = 0.6;

/// Runs the inference (inputs already validated): a checked base configuration, each core's
/// posterior ([`fit::fit_core`]), the core probabilities, the samples, the verdict and the
/// emulator check.
pub fn run(obs: &Observation, opts: &Options) -> Result<Inference, InferError> {
    let t0 = Instant::now();
    let mut timing = Timing::default();
    let base = checked_base(obs, opts)?;
    let tables = SharedTables::load(&base)?;
    let opts = &Options {
        base,
        ..opts.clone()
    };
    let p = Problem::new(obs, opts);
    let say = |s: String| {
        if opts.verbose {
            eprintln!("{s}");
        }
    };
    let mut fits = Vec::new();
    for &core in &opts.cores {
        fits.push(fit::fit_core(&p, &tables, core, &mut timing, &say)?);
    }
    let dense_cores: Vec<CoreChoice> = fits
        .iter()
        .filter(|f| matches!(f.excluded, Some((_, true))))
        .map(|f| f.result.core)
        .collect();
    let (mut results, posts): (Vec<CoreResult>, Vec<Option<CorePosterior>>) =
        fits.into_iter().map(|f| (f.result, f.posterior)).unzip();
    if !core_probabilities(&mut results, &posts) {
        return Err(unexplained(&p, &results, &dense_cores));
    }
    let tq = Instant::now();
    let samples = draw_samples(&p, &results, &posts);
    timing.posterior_s += tq.elapsed().as_secs_f64();
    let quantities = summarise(&samples, opts.history);
    let (verdict, warnings) = judge(&p, &samples, &results, &dense_cores);
    // Emulator check: full tracks at the first n_check draws.
    let tc = Instant::now();
    let n_check = opts.n_check.min(samples.len());
    let checks = par_map(
        &samples[..n_check],
        opts.jobs,
        opts.progress.as_deref(),
        |s| fit::check_sample(&p, &tables, &posts, s),
    )?;
    timing.check_s = tc.elapsed().as_secs_f64();
    timing.total_s = t0.elapsed().as_secs_f64();
    Ok(Inference {
        history: opts.history,
        observation: obs.clone(),
        priors: p.priors(),
        cores: results,
        samples,
        quantities,
        checks,
        verdict,
        warnings,
        timing,
        seed: opts.seed,
    })
}

/// The base configuration with the observed orbit and host and a valid planet for the checks
/// that need one (every track replaces it), checked.
fn checked_base(obs: &Observation, opts: &Options) -> Result<kelvin::config::Config, InferError> {
    let mut base = opts.base.clone();
    base.planet.mass_mearth = Some(5.0);
    base.planet.f_env = Some(0.01);
    base.planet.a_au = obs.a_au;
    base.planet.flux_fearth = obs.flux_fearth;
    base.host.luminosity_lsun = obs.host_lsun;
    base.host.mass_msun = obs.host_msun;
    base.check()?;
    Ok(base)
}

/// Each fitted core's probability, its evidence over the sum of all; `false` if no core has
/// a finite evidence.
fn core_probabilities(results: &mut [CoreResult], posts: &[Option<CorePosterior>]) -> bool {
    let z_max = posts
        .iter()
        .flatten()
        .map(|c| c.ln_z)
        .fold(f64::NEG_INFINITY, f64::max);
    if !z_max.is_finite() {
        return false;
    }
    let z_sum: f64 = posts.iter().flatten().map(|c| (c.ln_z - z_max).exp()).sum();
    for (cr, post) in results.iter_mut().zip(posts) {
        if let Some(c) = post {
            cr.probability = (c.ln_z - z_max).exp() / z_sum;
        }
    }
    true
}

/// The error of a planet no core explains: every core's reason, and the bare core when the
/// planet is denser than any envelope of the constant-mass model.
fn unexplained(p: &Problem, results: &[CoreResult], dense_cores: &[CoreChoice]) -> InferError {
    let opts = p.opts;
    let model = format!(
        "kelvin tracks ({}, core {})",
        opts.history.as_str(),
        opts.cores
            .iter()
            .map(|c| core_name(*c))
            .collect::<Vec<_>>()
            .join(" or ")
    );
    let reasons: Vec<&str> = results
        .iter()
        .filter_map(|r| r.excluded.as_deref())
        .collect();
    let bare = bare_core_message(p, dense_cores);
    let reason = match bare {
        Some(b) if matches!(opts.history, History::ConstantMass) => format!(
            "{}; {b}: the planet needs less envelope than f_env = {:e}, the smallest modelled (try --history mass-loss, whose stripped tracks end as bare cores, or a smaller --f-env-min)",
            reasons.join("; "),
            opts.f_env_min
        ),
        _ => reasons.join("; "),
    };
    InferError::Unexplained { model, reason }
}

/// Samples, core by core in proportion to the core probabilities, shuffled (Fisher–Yates)
/// so that any prefix is a fair subsample.
fn draw_samples(
    p: &Problem,
    results: &[CoreResult],
    posts: &[Option<CorePosterior>],
) -> Vec<Sample> {
    let opts = p.opts;
    let mut rng = crate::rng::seeded(opts.seed);
    let mut samples = Vec::with_capacity(opts.n_samples);
    for (cr, post) in results.iter().zip(posts) {
        let Some(c) = post else { continue };
        let n = (cr.probability * opts.n_samples as f64).round() as usize;
        samples.extend(draw(p, c, n, &mut rng));
    }
    for i in (1..samples.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        samples.swap(i, j);
    }
    samples
}

/// The quantities summarised, by name.
pub fn quantity_names(history: History) -> &'static [&'static str] {
    match history {
        History::ConstantMass => &[
            "f_env",
            "mass_mearth",
            "core_mass_mearth",
            "age_gyr",
            "radius_rearth",
        ],
        History::MassLoss => &[
            "f_env",
            "mass_mearth",
            "initial_f_env",
            "initial_mass_mearth",
            "core_mass_mearth",
            "age_gyr",
            "radius_rearth",
        ],
    }
}

/// A sample's value of a named quantity.
pub fn value(s: &Sample, name: &str) -> f64 {
    match name {
        "f_env" => s.f_env,
        "mass_mearth" => s.mass_mearth,
        "initial_f_env" => s.initial_f_env,
        "initial_mass_mearth" => s.initial_mass_mearth,
        "core_mass_mearth" => s.core_mass_mearth,
        "age_gyr" => s.age_gyr,
        "radius_rearth" => s.radius_rearth,
        _ => f64::NAN,
    }
}

fn summarise(samples: &[Sample], history: History) -> BTreeMap<String, Interval> {
    let mut q = BTreeMap::new();
    for &name in quantity_names(history) {
        let v: Vec<f64> = samples.iter().map(|s| value(s, name)).collect();
        if let Some(iv) = Interval::from_samples(&v) {
            q.insert(name.to_string(), iv);
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_are_percentiles() {
        let v: Vec<f64> = (0..=1000).map(f64::from).collect();
        let iv = Interval::from_samples(&v).unwrap();
        assert!((iv.median - 500.0).abs() < 1e-9);
        assert!((iv.lo95 - 25.0).abs() < 1e-9 && (iv.hi95 - 975.0).abs() < 1e-9);
        assert!((iv.lo68 - 158.655).abs() < 1e-6);
        assert!(iv.covers68(500.0) && !iv.covers68(100.0) && iv.covers95(100.0));
        assert!(Interval::from_samples(&[f64::NAN]).is_none());
    }

    /// Weiss & Marcy (2014) eq. 3 at 2 R⊕: 2.69 × 2^0.93 = 5.13 M⊕.
    #[test]
    fn weiss_marcy_relation() {
        assert!((weiss_marcy_mass_mearth(2.0) - 5.128).abs() < 0.01);
    }
}
