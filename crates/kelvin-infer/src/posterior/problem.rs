//! The fixed parts of one inference: the mass term of the likelihood, the prior ranges, the
//! likelihood itself, the priors as stated, and the verdict on a posterior.

use super::{weiss_marcy_mass_mearth, CoreResult, Sample, Verdict, WM14_SIGMA_LN};
use crate::model::Emulator;
use crate::{core_name, History, Observation, Options};
use kelvin::config::CoreChoice;
use std::collections::BTreeMap;

/// The mass term of the likelihood: −½ z².
#[derive(Debug, Clone, Copy)]
pub(super) enum MassTerm {
    Gaussian { mean: f64, sigma: f64 },
    LogNormal { ln_median: f64, sigma_ln: f64 },
}

impl MassTerm {
    pub(super) fn from(obs: &Observation) -> Self {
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
    pub(super) fn z(&self, m: f64) -> f64 {
        match *self {
            Self::Gaussian { mean, sigma } => (m - mean) / sigma,
            Self::LogNormal {
                ln_median,
                sigma_ln,
            } => (m.ln() - ln_median) / sigma_ln,
        }
    }
    /// Total-mass range of the prior [M⊕].
    pub(super) fn range(&self) -> (f64, f64) {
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
pub(super) struct Problem<'a> {
    pub(super) obs: &'a Observation,
    pub(super) opts: &'a Options,
    pub(super) mass: MassTerm,
    pub(super) t_lo: f64,
    pub(super) t_hi: f64,
    pub(super) mc_lo: f64,
    pub(super) mc_hi: f64,
}

impl<'a> Problem<'a> {
    /// The problem of `obs` with `opts`: the mass term and the prior ranges of age and core
    /// mass (module docs).
    pub(super) fn new(obs: &'a Observation, opts: &'a Options) -> Self {
        let mass = MassTerm::from(obs);
        let (m_lo, m_hi) = mass.range();
        let t = obs.age_gyr;
        Problem {
            obs,
            opts,
            mass,
            t_lo: (t.value - 3.0 * t.err)
                .max(0.1 * t.value)
                .max(crate::MIN_AGE_GYR),
            t_hi: (t.value + 3.0 * t.err).min(14.0),
            mc_lo: m_lo * (1.0 - opts.f_env_max),
            mc_hi: m_hi,
        }
    }
}

impl Problem<'_> {
    /// ln likelihood and its radius z at a point, or `None` outside the emulator.
    pub(super) fn ln_like(
        &self,
        em: &Emulator,
        lm: f64,
        lf: f64,
        t: f64,
    ) -> Option<(f64, f64, f64)> {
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

    pub(super) fn priors(&self) -> BTreeMap<String, String> {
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

/// The bare-core radius at the observed mass, if the observed radius is within 3σ of it
/// for one of `cores` (a message), else `None`.
pub(super) fn bare_core_message(p: &Problem, cores: &[CoreChoice]) -> Option<String> {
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
pub(super) fn judge(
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
