//! The posterior: pilot tracks, emulator, quadrature on a cell grid, samples, emulator check
//! and the verdict.
//!
//! Parameters: ln M_core, ln f_env (at birth; today's with constant mass) and the age.
//! Priors (stated in `summary.json` and `kelvin infer --help`): log-uniform core mass over
//! [M_lo (1 − f_env,max), M_hi], where [M_lo, M_hi] is the observed mass ± 3.5σ (or the mass
//! prior's ±3σ); log-uniform f_env over [f_env,min, f_env,max]; age uniform over
//! [max(t − 3σ_t, t/10, 0.01 Gyr), min(t + 3σ_t, 14 Gyr)]. Likelihood: Gaussian in radius, in
//! today's mass (when measured) and in age.

use crate::model::{par_map, run_track, track_config, Axis, Emulator};
use crate::rng::SplitMix64 as Rng;
use crate::{core_name, History, InferError, Observation, Options};
use kelvin::config::CoreChoice;
use kelvin::physics::SharedTables;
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

/// The mass term of the likelihood: −½ z².
#[derive(Debug, Clone, Copy)]
enum MassTerm {
    Gaussian { mean: f64, sigma: f64 },
    LogNormal { ln_median: f64, sigma_ln: f64 },
}

impl MassTerm {
    fn from(obs: &Observation) -> Self {
        match obs.mass_mearth {
            Some(m) => Self::Gaussian {
                mean: m.value,
                sigma: m.err,
            },
            None => Self::LogNormal {
                ln_median: weiss_marcy_mass_mearth(obs.radius_rearth.value).ln(),
                sigma_ln: WM14_SIGMA_LN,
            },
        }
    }
    fn z(&self, m: f64) -> f64 {
        match *self {
            Self::Gaussian { mean, sigma } => (m - mean) / sigma,
            Self::LogNormal {
                ln_median,
                sigma_ln,
            } => (m.ln() - ln_median) / sigma_ln,
        }
    }
    /// Total-mass range of the prior [M⊕].
    fn range(&self) -> (f64, f64) {
        match *self {
            Self::Gaussian { mean, sigma } => {
                ((mean - 3.5 * sigma).max(0.25 * mean), mean + 3.5 * sigma)
            }
            Self::LogNormal {
                ln_median,
                sigma_ln,
            } => (
                (ln_median - 3.0 * sigma_ln).exp(),
                (ln_median + 3.0 * sigma_ln).exp(),
            ),
        }
    }
}

/// The fixed parts of the problem.
struct Problem<'a> {
    obs: &'a Observation,
    opts: &'a Options,
    mass: MassTerm,
    t_lo: f64,
    t_hi: f64,
    mc_lo: f64,
    mc_hi: f64,
}

impl Problem<'_> {
    /// ln likelihood and its radius z at a point, or `None` outside the emulator.
    fn ln_like(&self, em: &Emulator, lm: f64, lf: f64, t: f64) -> Option<(f64, f64, f64)> {
        let e = em.eval(lm, lf, t.ln())?;
        let m_now = lm.exp() / (1.0 - e.f_env);
        let zr = (e.radius_rearth - self.obs.radius_rearth.value) / self.obs.radius_rearth.err;
        let zm = self.mass.z(m_now);
        let zt = (t - self.obs.age_gyr.value) / self.obs.age_gyr.err;
        Some((
            -0.5 * (zr * zr + zm * zm + zt * zt),
            zr,
            zm.abs().max(zt.abs()),
        ))
    }

    fn priors(&self) -> BTreeMap<String, String> {
        let mut p = BTreeMap::new();
        let f_what = match self.opts.history {
            History::ConstantMass => "f_env",
            History::MassLoss => "initial_f_env",
        };
        p.insert(
            f_what.to_string(),
            format!(
                "log-uniform on [{:e}, {}]",
                self.opts.f_env_min, self.opts.f_env_max
            ),
        );
        p.insert(
            "core_mass_mearth".into(),
            format!(
                "log-uniform on [{:.4}, {:.4}] M_earth (observed mass range x (1 - f_env,max) to its top)",
                self.mc_lo, self.mc_hi
            ),
        );
        p.insert(
            "age_gyr".into(),
            format!(
                "uniform on [{:.4}, {:.4}] Gyr, times the Gaussian age measurement",
                self.t_lo, self.t_hi
            ),
        );
        p.insert(
            "mass_mearth".into(),
            match self.mass {
                MassTerm::Gaussian { mean, sigma } => {
                    format!("Gaussian measurement of today's mass: {mean} +/- {sigma} M_earth")
                }
                MassTerm::LogNormal { ln_median, sigma_ln } => format!(
                    "no mass measured: lognormal around the Weiss & Marcy (2014) relation, median {:.3} M_earth, sigma_ln = {sigma_ln}",
                    ln_median.exp()
                ),
            },
        );
        p.insert(
            "core".into(),
            format!(
                "{} (equal prior weights)",
                self.opts
                    .cores
                    .iter()
                    .map(|c| core_name(*c))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
        p.insert(
            "radius_rearth".into(),
            format!(
                "Gaussian measurement: {} +/- {} R_earth (kelvin's tau = 2/3 radius)",
                self.obs.radius_rearth.value, self.obs.radius_rearth.err
            ),
        );
        p
    }
}

/// The f_env bracket that can reach the observed radius, from pilot tracks.
enum Bracket {
    Found { lo: f64, hi: f64 },
    TooDense { r_min: f64, f_at: f64 },
    TooLarge { r_max: f64, f_at: f64 },
    NoTracks { stops: String },
}

fn pilot(
    p: &Problem,
    tables: &SharedTables,
    core: CoreChoice,
) -> Result<(Bracket, usize), InferError> {
    let (m_lo, m_hi) = p.mass.range();
    let m_mid = (m_lo * m_hi).sqrt();
    // 10 f_env values over the prior (fewer at a coarse resolution, for tests).
    let n_f = ((10.0 * p.opts.resolution.min(1.0)).round() as usize).max(6);
    let lf = Axis::new(p.opts.f_env_min.ln(), p.opts.f_env_max.ln(), n_f);
    let ages = [p.t_lo, p.obs.age_gyr.value.clamp(p.t_lo, p.t_hi), p.t_hi];
    let pts: Vec<(f64, f64)> = [m_lo, m_mid, m_hi]
        .iter()
        .flat_map(|&m| lf.nodes().into_iter().map(move |f| (m, f.exp())))
        .collect();
    let reads = par_map(&pts, p.opts.jobs, p.opts.progress.as_deref(), |&(m, f)| {
        let cfg = track_config(
            &p.opts.base,
            p.obs,
            core,
            p.opts.history,
            m * (1.0 - f),
            f,
            p.t_hi * 1.0001,
        );
        run_track(&cfg, tables, &ages)
    })?;
    let r_obs = p.obs.radius_rearth.value;
    let win = 4.0 * p.obs.radius_rearth.err;
    let (mut jlo, mut jhi) = (usize::MAX, 0usize);
    let (mut r_min, mut f_min_at, mut r_max, mut f_max_at) =
        (f64::INFINITY, 0.0, f64::NEG_INFINITY, 0.0);
    for j in 0..n_f - 1 {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for im in 0..3 {
            for jj in [j, j + 1] {
                for r in &reads[im * n_f + jj].radius_rearth {
                    if r.is_finite() {
                        lo = lo.min(*r);
                        hi = hi.max(*r);
                        if *r < r_min {
                            r_min = *r;
                            f_min_at = lf.node(jj).exp();
                        }
                        if *r > r_max {
                            r_max = *r;
                            f_max_at = lf.node(jj).exp();
                        }
                    }
                }
            }
        }
        if lo <= r_obs + win && hi >= r_obs - win {
            jlo = jlo.min(j);
            jhi = jhi.max(j + 1);
        }
    }
    let b = if jlo <= jhi && jlo != usize::MAX {
        Bracket::Found {
            lo: lf.node(jlo).exp(),
            hi: lf.node(jhi).exp(),
        }
    } else if !r_min.is_finite() {
        let mut stops: BTreeMap<&str, usize> = BTreeMap::new();
        for r in &reads {
            *stops.entry(r.stop.as_str()).or_insert(0) += 1;
        }
        Bracket::NoTracks {
            stops: format!("{stops:?}"),
        }
    } else if r_min > r_obs {
        Bracket::TooDense {
            r_min,
            f_at: f_min_at,
        }
    } else {
        Bracket::TooLarge {
            r_max,
            f_at: f_max_at,
        }
    };
    Ok((b, reads.len()))
}

/// Cells of the quadrature: a box in (ln M_core, ln f_env, age) cut into n cells per axis.
#[derive(Debug, Clone, Copy)]
struct CellBox {
    lo: [f64; 3],
    hi: [f64; 3],
    n: [usize; 3],
}

impl CellBox {
    fn width(&self, a: usize) -> f64 {
        (self.hi[a] - self.lo[a]) / self.n[a] as f64
    }
    fn centre(&self, a: usize, i: usize) -> f64 {
        self.lo[a] + (i as f64 + 0.5) * self.width(a)
    }
    fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    fn unflat(&self, c: usize) -> [usize; 3] {
        [
            c / (self.n[1] * self.n[2]),
            (c / self.n[2]) % self.n[1],
            c % self.n[2],
        ]
    }
}

/// ln weights of every cell (−∞ outside the emulator) and the smallest |z_R| among cells
/// whose mass and age are within 3σ.
fn cell_weights(p: &Problem, em: &Emulator, b: &CellBox) -> (Vec<f64>, f64, f64) {
    let mut w = vec![f64::NEG_INFINITY; b.len()];
    let mut best_zr = f64::INFINITY;
    let mut best_zr_signed = f64::NAN;
    for (c, wc) in w.iter_mut().enumerate() {
        let [i, j, k] = b.unflat(c);
        if let Some((l, zr, zmt)) = p.ln_like(em, b.centre(0, i), b.centre(1, j), b.centre(2, k)) {
            *wc = l;
            if zmt <= 3.0 && zr.abs() < best_zr {
                best_zr = zr.abs();
                best_zr_signed = zr;
            }
        }
    }
    (w, best_zr, best_zr_signed)
}

fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return f64::NEG_INFINITY;
    }
    m + v.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

/// The box of the cells whose ln weight is within `ln_drop` of the largest, one cell wider
/// on each side.
fn shrink(b: &CellBox, w: &[f64], ln_drop: f64) -> CellBox {
    let m = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut lo = [usize::MAX; 3];
    let mut hi = [0usize; 3];
    for (c, &x) in w.iter().enumerate() {
        if x > m - ln_drop {
            let ijk = b.unflat(c);
            for a in 0..3 {
                lo[a] = lo[a].min(ijk[a]);
                hi[a] = hi[a].max(ijk[a]);
            }
        }
    }
    let mut out = *b;
    for a in 0..3 {
        let l = lo[a].saturating_sub(1);
        let h = (hi[a] + 1).min(b.n[a] - 1);
        out.lo[a] = b.lo[a] + l as f64 * b.width(a);
        out.hi[a] = b.lo[a] + (h + 1) as f64 * b.width(a);
    }
    out
}

/// One core's posterior on its cell grid.
struct CorePosterior {
    em: Emulator,
    /// `em` without the stripping refinement and the linear rule, with the refinement only,
    /// with the linear rule only ([`Emulator::variant`]).
    em_variants: [Emulator; 3],
    cells: CellBox,
    ln_w: Vec<f64>,
    /// ln of ∫ L dV / V_prior (up to the constant shared by every core).
    ln_z: f64,
}

/// Runs the inference (inputs already validated).
pub fn run(obs: &Observation, opts: &Options) -> Result<Inference, InferError> {
    let t0 = Instant::now();
    let mut timing = Timing::default();
    let mut base = opts.base.clone();
    // A valid planet for the checks that need one (replaced by every track).
    base.planet.mass_mearth = Some(5.0);
    base.planet.f_env = Some(0.01);
    base.planet.a_au = obs.a_au;
    base.planet.flux_fearth = obs.flux_fearth;
    base.host.luminosity_lsun = obs.host_lsun;
    base.host.mass_msun = obs.host_msun;
    base.check()?;
    let tables = SharedTables::load(&base)?;
    let opts = &Options {
        base,
        ..opts.clone()
    };
    let mass = MassTerm::from(obs);
    let (m_lo, m_hi) = mass.range();
    let t = obs.age_gyr;
    let p = Problem {
        obs,
        opts,
        mass,
        t_lo: (t.value - 3.0 * t.err).max(0.1 * t.value).max(0.01),
        t_hi: (t.value + 3.0 * t.err).min(14.0),
        mc_lo: m_lo * (1.0 - opts.f_env_max),
        mc_hi: m_hi,
    };
    let model = format!(
        "kelvin tracks ({}, core {})",
        opts.history.as_str(),
        opts.cores
            .iter()
            .map(|c| core_name(*c))
            .collect::<Vec<_>>()
            .join(" or ")
    );
    let say = |s: String| {
        if opts.verbose {
            eprintln!("{s}");
        }
    };
    let res = opts.resolution;
    let mut results: Vec<CoreResult> = Vec::new();
    let mut posts: Vec<Option<CorePosterior>> = Vec::new();
    let mut reasons: Vec<String> = Vec::new();
    let mut dense_cores = Vec::new();
    for &core in &opts.cores {
        let tp = Instant::now();
        let (bracket, n_pilot) = pilot(&p, &tables, core)?;
        timing.pilot_s += tp.elapsed().as_secs_f64();
        let mut cr = CoreResult {
            core,
            probability: 0.0,
            ln_evidence: f64::NEG_INFINITY,
            pilot_tracks: n_pilot,
            grid_tracks: 0,
            grid_incomplete_tracks: 0,
            grid_stops: BTreeMap::new(),
            f_env_range: (f64::NAN, f64::NAN),
            core_mass_range_mearth: (p.mc_lo, p.mc_hi),
            grid_nodes: (0, 0, 0),
            refined_tracks: 0,
            refined_f_env_range: None,
            excluded: None,
        };
        let (f_lo, f_hi) = match bracket {
            Bracket::Found { lo, hi } => (lo, hi),
            Bracket::TooDense { r_min, f_at } => {
                let why = format!(
                    "{} core: the smallest radius of any track is {r_min:.3} R_earth (f_env = {f_at:.2e}), more than 4 sigma above the observed {} R_earth",
                    core_name(core), obs.radius_rearth.value
                );
                dense_cores.push(core);
                reasons.push(why.clone());
                cr.excluded = Some(why);
                results.push(cr);
                posts.push(None);
                continue;
            }
            Bracket::TooLarge { r_max, f_at } => {
                let why = format!(
                    "{} core: the largest bound envelope (f_env = {f_at:.3} at the given orbit) gives at most {r_max:.3} R_earth, more than 4 sigma below the observed {} R_earth",
                    core_name(core), obs.radius_rearth.value
                );
                reasons.push(why.clone());
                cr.excluded = Some(why);
                results.push(cr);
                posts.push(None);
                continue;
            }
            Bracket::NoTracks { stops } => {
                let why = format!(
                    "{} core: no pilot track evolved (stop reasons {stops})",
                    core_name(core)
                );
                reasons.push(why.clone());
                cr.excluded = Some(why);
                results.push(cr);
                posts.push(None);
                continue;
            }
        };
        // Stage-1 emulator: ≤ 0.2 dex in f_env and in core mass, 40 ages.
        let dex_f = (f_hi / f_lo).log10();
        let n_f = (((dex_f / 0.2) * res).ceil() as usize + 1).clamp(5, 24);
        let dex_m = (p.mc_hi / p.mc_lo).log10();
        let n_m = (((dex_m / 0.2) * res).ceil() as usize + 1).clamp(4, 12);
        let n_t = ((40.0 * res) as usize).max(12);
        let ln_mc = Axis::new(p.mc_lo.ln(), p.mc_hi.ln(), n_m);
        let ln_f = Axis::new(f_lo.ln(), f_hi.ln(), n_f);
        let ln_t = Axis::new(p.t_lo.ln(), p.t_hi.ln(), n_t);
        say(format!(
            "{}: {} pilot tracks; emulator f_env {:.2e}..{:.2e}, {} x {} tracks",
            core_name(core),
            n_pilot,
            f_lo,
            f_hi,
            n_m,
            n_f
        ));
        let tg = Instant::now();
        let em = Emulator::build(
            &opts.base,
            &tables,
            obs,
            core,
            opts.history,
            ln_mc,
            ln_f,
            ln_t,
            opts.jobs,
            opts.progress.as_deref(),
        )?;
        timing.grid_s += tg.elapsed().as_secs_f64();
        cr.grid_tracks = em.tracks;
        cr.grid_incomplete_tracks = em.incomplete_tracks;
        cr.grid_stops = em.stops.clone();
        cr.f_env_range = (f_lo, f_hi);
        cr.grid_nodes = (n_m, n_f, n_t);
        let tq = Instant::now();
        let nq = [
            ((40.0 * res) as usize).max(12),
            ((80.0 * res) as usize).max(24),
            ((24.0 * res) as usize).max(8),
        ];
        let full = CellBox {
            lo: [ln_mc.lo, ln_f.lo, p.t_lo],
            hi: [ln_mc.hi(), ln_f.hi(), p.t_hi],
            n: nq,
        };
        let (w1, best_zr, best_zr_signed) = cell_weights(&p, &em, &full);
        // NaN (no valid cell) counts as unexplained.
        if best_zr.is_nan() || best_zr > 3.0 {
            let why = if best_zr_signed > 0.0 || !best_zr.is_finite() {
                dense_cores.push(core);
                format!(
                    "{} core: every model within 3 sigma of the mass and age is at least {best_zr:.1} sigma larger than the observed radius",
                    core_name(core)
                )
            } else {
                format!(
                    "{} core: every model within 3 sigma of the mass and age, up to the largest bound envelope, is at least {best_zr:.1} sigma smaller than the observed radius",
                    core_name(core)
                )
            };
            reasons.push(why.clone());
            cr.excluded = Some(why);
            results.push(cr);
            posts.push(None);
            timing.posterior_s += tq.elapsed().as_secs_f64();
            continue;
        }
        // Stage 2: a finer tensor grid of tracks over the region that holds the posterior
        // (cells within e^-12.5 of the peak).
        let zoom = shrink(&full, &w1, 12.5);
        let (n_m2, n_f2) = match opts.history {
            History::ConstantMass => (7.0, 9.0),
            History::MassLoss => (9.0, 12.0),
        };
        let ln_mc2 = Axis::new(zoom.lo[0], zoom.hi[0], ((n_m2 * res) as usize).max(4));
        let ln_f2 = Axis::new(zoom.lo[1], zoom.hi[1], ((n_f2 * res) as usize).max(4));
        timing.posterior_s += tq.elapsed().as_secs_f64();
        let tg = Instant::now();
        let mut em = Emulator::build(
            &opts.base,
            &tables,
            obs,
            core,
            opts.history,
            ln_mc2,
            ln_f2,
            ln_t,
            opts.jobs,
            opts.progress.as_deref(),
        )?;
        // With mass loss, the radius drops to the bare core's at the stripping boundary
        // (CR16 §3.1), which a cubic between nodes cannot follow: a grid 3 times finer in
        // f_env over the intervals that hold it.
        if matches!(opts.history, History::MassLoss) {
            let factor = ((3.0 * res).round() as usize).max(2);
            cr.refined_tracks = em.refine_stripping(
                &opts.base,
                &tables,
                obs,
                opts.history,
                factor,
                opts.jobs,
                opts.progress.as_deref(),
            )?;
            cr.refined_f_env_range = em
                .refined
                .as_ref()
                .map(|r| (r.ln_f.lo.exp(), r.ln_f.hi().exp()));
        }
        timing.grid_s += tg.elapsed().as_secs_f64();
        let tq = Instant::now();
        cr.grid_tracks += em.tracks;
        cr.grid_incomplete_tracks += em.incomplete_tracks;
        for (k, v) in &em.stops {
            *cr.grid_stops.entry(k.clone()).or_insert(0) += v;
        }
        cr.grid_nodes = (ln_mc2.n, ln_f2.n, ln_t.n);
        let zoom = CellBox { n: nq, ..zoom };
        let (w2, _, _) = cell_weights(&p, &em, &zoom);
        let cells = shrink(&zoom, &w2, 21.0);
        let (ln_w, _, _) = cell_weights(&p, &em, &cells);
        let dv = cells.width(0) * cells.width(1) * cells.width(2);
        let v_prior =
            (p.mc_hi / p.mc_lo).ln() * (opts.f_env_max / opts.f_env_min).ln() * (p.t_hi - p.t_lo);
        let ln_z = log_sum_exp(&ln_w) + (dv / v_prior).ln();
        timing.posterior_s += tq.elapsed().as_secs_f64();
        cr.ln_evidence = ln_z;
        results.push(cr);
        posts.push(Some(CorePosterior {
            em_variants: [
                em.variant(false, false),
                em.variant(true, false),
                em.variant(false, true),
            ],
            em,
            cells,
            ln_w,
            ln_z,
        }));
    }
    let z_max = posts
        .iter()
        .flatten()
        .map(|c| c.ln_z)
        .fold(f64::NEG_INFINITY, f64::max);
    if !z_max.is_finite() {
        let bare = bare_core_message(&p, &dense_cores);
        let reason = match bare {
            Some(b) if matches!(opts.history, History::ConstantMass) => format!(
                "{}; {b}: the planet needs less envelope than f_env = {:e}, the smallest modelled (try --history mass-loss, whose stripped tracks end as bare cores, or a smaller --f-env-min)",
                reasons.join("; "),
                opts.f_env_min
            ),
            _ => reasons.join("; "),
        };
        return Err(InferError::Unexplained { model, reason });
    }
    let z_sum: f64 = posts.iter().flatten().map(|c| (c.ln_z - z_max).exp()).sum();
    for (cr, post) in results.iter_mut().zip(&posts) {
        if let Some(c) = post {
            cr.probability = (c.ln_z - z_max).exp() / z_sum;
        }
    }
    // Samples, core by core in proportion to the core probabilities.
    let tq = Instant::now();
    let mut rng = crate::rng::seeded(opts.seed);
    let mut samples = Vec::with_capacity(opts.n_samples);
    for (cr, post) in results.iter().zip(&posts) {
        let Some(c) = post else { continue };
        let n = (cr.probability * opts.n_samples as f64).round() as usize;
        samples.extend(draw(&p, c, n, &mut rng));
    }
    // Shuffle (Fisher–Yates) so that any prefix is a fair subsample.
    for i in (1..samples.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        samples.swap(i, j);
    }
    timing.posterior_s += tq.elapsed().as_secs_f64();
    let quantities = summarise(&samples, opts.history);
    let (verdict, warnings) = judge(&p, &samples, &results, &dense_cores);
    // Emulator check: full tracks at the first n_check draws.
    let tc = Instant::now();
    let n_check = opts.n_check.min(samples.len());
    let to_check: Vec<Sample> = samples[..n_check].to_vec();
    let checks = par_map(&to_check, opts.jobs, opts.progress.as_deref(), |s| {
        let cfg = track_config(
            &opts.base,
            obs,
            s.core,
            opts.history,
            s.core_mass_mearth,
            s.initial_f_env,
            s.age_gyr * 1.0001,
        );
        let r = run_track(&cfg, &tables, &[s.age_gyr]);
        let rt = r.radius_rearth[0];
        let post = posts.iter().flatten().find(|c| c.em.core == s.core);
        let err = |v: usize| {
            post.and_then(|c| {
                c.em_variants[v].eval(
                    s.core_mass_mearth.ln(),
                    s.initial_f_env.ln(),
                    s.age_gyr.ln(),
                )
            })
            .map_or(f64::NAN, |e| e.radius_rearth / rt - 1.0)
        };
        Check {
            sample: *s,
            radius_track_rearth: rt,
            f_env_track: r.f_env[0],
            rel_err_radius: s.radius_rearth / rt - 1.0,
            rel_err_radius_plain: err(0),
            rel_err_radius_variants: [err(1), err(2)],
            stop: r.stop,
        }
    })?;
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

/// Draws `n` samples from one core's cells: a cell by weight, a point uniform in it.
fn draw(p: &Problem, c: &CorePosterior, n: usize, rng: &mut Rng) -> Vec<Sample> {
    let m = c.ln_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut cum = Vec::with_capacity(c.ln_w.len());
    let mut acc = 0.0;
    for &x in &c.ln_w {
        acc += (x - m).exp();
        cum.push(acc);
    }
    let mut out = Vec::with_capacity(n);
    let mut tries = 0;
    while out.len() < n && tries < 20 * n + 100 {
        tries += 1;
        let u = rng.next_f64() * acc;
        let cell = cum.partition_point(|&x| x < u).min(cum.len() - 1);
        let [i, j, k] = c.cells.unflat(cell);
        let x = [
            c.cells.lo[0] + (i as f64 + rng.next_f64()) * c.cells.width(0),
            c.cells.lo[1] + (j as f64 + rng.next_f64()) * c.cells.width(1),
            c.cells.lo[2] + (k as f64 + rng.next_f64()) * c.cells.width(2),
        ];
        let Some(e) = c.em.eval(x[0], x[1], x[2].ln()) else {
            continue;
        };
        let mc = x[0].exp();
        let f0 = x[1].exp();
        out.push(Sample {
            core: c.em.core,
            core_mass_mearth: mc,
            age_gyr: x[2],
            f_env: match p.opts.history {
                History::ConstantMass => f0,
                History::MassLoss => e.f_env,
            },
            mass_mearth: match p.opts.history {
                History::ConstantMass => mc / (1.0 - f0),
                History::MassLoss => mc / (1.0 - e.f_env),
            },
            initial_f_env: f0,
            initial_mass_mearth: mc / (1.0 - f0),
            radius_rearth: e.radius_rearth,
        });
    }
    out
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

/// The bare-core radius at the observed mass, if the observed radius is within 3σ of it
/// for one of `cores` (a message), else `None`.
fn bare_core_message(p: &Problem, cores: &[CoreChoice]) -> Option<String> {
    let m = match p.mass {
        MassTerm::Gaussian { mean, sigma } => (mean, sigma / mean),
        MassTerm::LogNormal {
            ln_median,
            sigma_ln,
        } => (ln_median.exp(), sigma_ln),
    };
    let r = p.obs.radius_rearth;
    let mut msgs = Vec::new();
    let mut consistent = false;
    for &core in cores {
        let mut cfg = p.opts.base.clone();
        cfg.planet.core = core;
        let Ok(rc) = kelvin::physics::core_radius_rearth(&cfg, m.0) else {
            continue;
        };
        // R_core ∝ M^~0.27 (CR16 §2.1): its spread from the mass error.
        let s = (r.err.powi(2) + (0.27 * m.1 * rc).powi(2)).sqrt();
        let z = (r.value - rc) / s;
        consistent |= z.abs() <= 3.0;
        msgs.push(format!(
            "a bare {} core of {:.3} M_earth has R = {rc:.3} R_earth ({z:+.1} sigma)",
            core_name(core),
            m.0
        ));
    }
    if msgs.is_empty() {
        return None;
    }
    let verdict = if consistent {
        "consistent with a bare core"
    } else {
        "denser than a bare core"
    };
    Some(format!("{verdict}: {}", msgs.join("; ")))
}

/// The verdict and warnings on a posterior.
fn judge(
    p: &Problem,
    samples: &[Sample],
    results: &[CoreResult],
    dense_cores: &[CoreChoice],
) -> (Verdict, Vec<String>) {
    let mut warnings = Vec::new();
    let n = samples.len().max(1) as f64;
    let near = |x: f64, edge: f64| (x / edge).ln().abs() < 0.05 * std::f64::consts::LN_10;
    let at_min = samples
        .iter()
        .filter(|s| near(s.initial_f_env, p.opts.f_env_min))
        .count() as f64
        / n;
    let at_max = samples
        .iter()
        .filter(|s| near(s.initial_f_env, p.opts.f_env_max))
        .count() as f64
        / n;
    let what = match p.opts.history {
        History::ConstantMass => "f_env",
        History::MassLoss => "initial_f_env",
    };
    if at_max > 0.02 {
        warnings.push(format!(
            "{:.0} % of the posterior lies within 0.05 dex of the upper edge of the {what} prior ({}): the upper bound is set by the prior",
            100.0 * at_max,
            p.opts.f_env_max
        ));
    }
    for cr in results {
        if let Some(e) = &cr.excluded {
            warnings.push(format!("excluded: {e}"));
        }
    }
    if at_min > 0.02 {
        let msg = format!(
            "{:.0} % of the posterior lies within 0.05 dex of the lower edge of the {what} prior ({:e}): {what} is an upper limit",
            100.0 * at_min,
            p.opts.f_env_min
        );
        if matches!(p.opts.history, History::ConstantMass) && at_min > 0.2 {
            let cores: Vec<CoreChoice> = if dense_cores.is_empty() {
                p.opts.cores.clone()
            } else {
                dense_cores.to_vec()
            };
            let bare = bare_core_message(p, &cores).unwrap_or_default();
            return (
                Verdict::NoEnvelope {
                    message: format!("{msg}; {bare}"),
                },
                warnings,
            );
        }
        warnings.push(msg);
    }
    (Verdict::Explained, warnings)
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
