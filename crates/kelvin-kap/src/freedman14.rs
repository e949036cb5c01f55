//! `freedman14`: the analytic fit of Freedman et al. (2014), ApJS 214, 25, eqs. (3)–(5), to
//! their gas-phase Rosseland-mean opacity tables.
//!
//! κ = κ_lowP + κ_highP (eq. 3, added linearly), with
//!
//! log10 κ_lowP = c1 atan(log T − c2) − c3/(log P + c4) · exp((log T − c5)²) + c6 [M/H] + c7 (eq. 4)
//!
//! log10 κ_highP = c8 + c9 log T + c10 (log T)² + log P (c11 + c12 log T)
//!   + c13 [M/H] (½ + atan((log T − 2.5)/0.2)/π) (eq. 5)
//!
//! T in K, P in dyn cm⁻², κ in cm² g⁻¹, logs base 10, atan in radians; c8…c12 take one set of
//! values below 800 K and another at and above (the switch is a step of 0.8–4×10⁻³ dex in
//! log κ over the fitted P range, as in the public implementations). Published range: T = 75–4000 K, P = 1–3×10⁸ dyn cm⁻²; gas only,
//! accurate to a few tenths of a dex (`tests/data/freedman2014_fit.md`).
//!
//! The fit is in P and T, but the [`Opacity`] trait gives ρ and T. [`Freedman14::eval_pt`]
//! takes P directly; the trait implementation takes P from an ideal gas of molecular hydrogen,
//! atomic helium and (neglected) metals, P = ρ k_B T / (μ m_u) with 1/μ = X/2 + Y/4, which is
//! what the Freedman (2008) table's own (P, ρ) pairs show below ~2000 K (μ ≈ 2.35 for solar
//! X, Y); above ~2500 K H₂ dissociates and this P is too low by up to ~20% at 4000 K
//! (≲ 0.05 dex in κ).

use crate::{check_input, check_output};
use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, KapError, KapState, Opacity};
use serde::{Deserialize, Serialize};
use std::f64::consts::{LN_10, PI};

/// c1…c13 of eqs. (4)–(5) for T < 800 K (Freedman et al. 2014, coefficient table; copied from
/// `tests/data/freedman2014_fit_coefficients.csv`, checked by `tests/freedman14.rs`).
pub const COEFFS_T_LT_800K: [f64; 13] = [
    10.602, 2.882, 6.09e-15, 2.954, -2.526, 0.843, -5.490, -14.051, 3.055, 0.024, 1.877, -0.445,
    0.8321,
];
/// c1…c13 for T ≥ 800 K (c1…c7 and c13 as below 800 K).
pub const COEFFS_T_GE_800K: [f64; 13] = [
    10.602, 2.882, 6.09e-15, 2.954, -2.526, 0.843, -5.490, 82.241, -55.456, 8.754, 0.7048, -0.0414,
    0.8321,
];
/// c13 of eq. (5) (both branches).
pub const C13: f64 = COEFFS_T_LT_800K[12];
/// The temperature \[K\] at which eq. (5) switches coefficient sets (T ≥ 800 K: warm set).
pub const T_BRANCH_K: f64 = 800.0;

/// Lowest temperature of the fitted tables \[K\] (Freedman et al. 2014).
pub const T_MIN_K: f64 = 75.0;
/// Highest temperature of the fitted tables \[K\].
pub const T_MAX_K: f64 = 4000.0;
/// Lowest pressure of the fitted tables [dyn cm⁻²] (1 μbar).
pub const P_MIN_DYN_CM2: f64 = 1.0;
/// Highest pressure of the fitted tables [dyn cm⁻²] (300 bar).
pub const P_MAX_DYN_CM2: f64 = 3.0e8;

/// Solar Z that the Freedman [M/H] = 0 tables were labelled with in MESA r7623
/// (docs/physics-params.md §5b: Z labels 0.01, 0.02, 0.04, … for [M/H] = −0.3, 0, +0.3, …).
pub const Z_SOLAR_MESA_R7623: f64 = 0.02;
/// Solar Z of the corrected MESA labels (Lodders 2003; MESA PR #993/#994,
/// docs/physics-params.md §5b).
pub const Z_SOLAR_LODDERS03: f64 = 0.0148;

/// What to do outside the fitted (T, P) range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Freedman14Domain {
    /// `OutOfDomain` error outside T = 75–4000 K, P = 1–3×10⁸ dyn cm⁻² (default).
    #[default]
    Strict,
    /// Evaluate the formula anyway (an extrapolation; κ_lowP grows without bound at high T
    /// and low P). The pole at log P = −c4 is still an error.
    Extrapolate,
}

/// The fit's value and partials at one (P, T).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freedman14Value {
    /// log10 κ [cm² g⁻¹] (eq. 3).
    pub log10_kappa: f64,
    /// ∂ log10 κ / ∂ log10 P at constant T.
    pub d_log10_kappa_d_log10_p: f64,
    /// ∂ log10 κ / ∂ log10 T at constant P.
    pub d_log10_kappa_d_log10_t: f64,
    /// log10 κ_lowP (eq. 4).
    pub log10_kappa_low_p: f64,
    /// log10 κ_highP (eq. 5).
    pub log10_kappa_high_p: f64,
}

/// The Freedman et al. (2014) analytic Rosseland-mean fit (id `freedman14`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Freedman14 {
    /// Out-of-range policy.
    pub domain: Freedman14Domain,
    /// The Z that [M/H] = 0 stands for: [M/H] = log10(Z / z_solar) in the trait
    /// implementation. Default [`Z_SOLAR_MESA_R7623`].
    pub z_solar: f64,
}

impl Default for Freedman14 {
    fn default() -> Self {
        Self {
            domain: Freedman14Domain::Strict,
            z_solar: Z_SOLAR_MESA_R7623,
        }
    }
}

/// The metallicity term of eq. (5) without its [M/H] factor, c13 (½ + atan((log T − 2.5)/0.2)/π),
/// and its derivative in log10 T. Multiplied by [M/H] it is the shift of log10 κ_highP with
/// metallicity (Freedman et al. 2014, eq. 5).
#[inline]
pub fn met_term_high_p(log10_t: f64) -> (f64, f64) {
    let q = (log10_t - 2.5) / 0.2;
    (
        C13 * (0.5 + q.atan() / PI),
        C13 / (PI * 0.2 * (1.0 + q * q)),
    )
}

/// 1/μ = X/2 + Y/4: molecular hydrogen and atomic helium, metals neglected (their share of the
/// particle number is < 1% for Z ≤ 0.04). Mean molecular weight in units of m_u.
pub fn molecular_mu(comp: &Composition) -> f64 {
    1.0 / (comp.x / 2.0 + comp.y / 4.0)
}

impl Freedman14 {
    /// The fit at log10 P [dyn cm⁻²], log10 T \[K\] and [M/H] = `met` (dex), with partials
    /// (Freedman et al. 2014, eqs. 3–5).
    pub fn eval_pt(
        &self,
        log10_p: f64,
        log10_t: f64,
        met: f64,
    ) -> Result<Freedman14Value, KapError> {
        for (what, value) in [("log10_p", log10_p), ("log10_t", log10_t), ("met", met)] {
            if !value.is_finite() {
                return Err(KapError::InvalidInput {
                    kap: "freedman14",
                    what,
                    value,
                });
            }
        }
        let oob = |reason: String| KapError::OutOfDomain {
            kap: "freedman14",
            log10_rho: f64::NAN,
            log10_t,
            reason,
        };
        if self.domain == Freedman14Domain::Strict {
            let (t_k, p) = (10f64.powf(log10_t), 10f64.powf(log10_p));
            if !(T_MIN_K..=T_MAX_K).contains(&t_k) {
                return Err(oob(format!(
                    "T = {t_k:.1} K outside the fitted 75-4000 K (log10 P = {log10_p:.3})"
                )));
            }
            if !(P_MIN_DYN_CM2..=P_MAX_DYN_CM2).contains(&p) {
                return Err(oob(format!(
                    "P = {p:.3e} dyn/cm2 outside the fitted 1-3e8 dyn/cm2"
                )));
            }
        }
        let c = if 10f64.powf(log10_t) < T_BRANCH_K {
            &COEFFS_T_LT_800K
        } else {
            &COEFFS_T_GE_800K
        };
        let [c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, _] = *c;
        let (t, p) = (log10_t, log10_p);
        let denom = p + c4;
        if denom.abs() < 1e-6 {
            return Err(oob(format!(
                "log10 P = {p} at the pole of eq. (4) (log10 P = -c4)"
            )));
        }
        // Eq. (4).
        let e = ((t - c5) * (t - c5)).exp();
        let a = c1 * (t - c2).atan() - c3 / denom * e + c6 * met + c7;
        let a_t = c1 / (1.0 + (t - c2) * (t - c2)) - c3 / denom * e * 2.0 * (t - c5);
        let a_p = c3 / (denom * denom) * e;
        // Eq. (5).
        let (m, m_t) = met_term_high_p(t);
        let b = c8 + c9 * t + c10 * t * t + p * (c11 + c12 * t) + met * m;
        let b_t = c9 + 2.0 * c10 * t + p * c12 + met * m_t;
        let b_p = c11 + c12 * t;
        // Eq. (3): κ = 10^a + 10^b; the partials of log10 κ are the κ-weighted means.
        let hi = a.max(b);
        let (ka, kb) = (10f64.powf(a - hi), 10f64.powf(b - hi));
        let k = ka + kb;
        let f = hi + k.log10();
        if !f.is_finite() {
            return Err(oob(format!("non-finite fit value at log10 P = {p}")));
        }
        Ok(Freedman14Value {
            log10_kappa: f,
            d_log10_kappa_d_log10_p: (ka * a_p + kb * b_p) / k,
            d_log10_kappa_d_log10_t: (ka * a_t + kb * b_t) / k,
            log10_kappa_low_p: a,
            log10_kappa_high_p: b,
        })
    }

    /// [M/H] = log10(Z / z_solar) of a composition (error for Z ≤ 0).
    pub fn met_of(&self, comp: &Composition) -> Result<f64, KapError> {
        met_of(self.id(), comp.z, self.z_solar)
    }

    /// log10 P [dyn cm⁻²] of the ideal gas of [`molecular_mu`] at (ln ρ, ln T).
    pub fn log10_p_ideal(comp: &Composition, ln_rho: f64, ln_t: f64) -> f64 {
        (ln_rho + ln_t) / LN_10 + (K_BOLTZMANN_CGS / (molecular_mu(comp) * M_U_CGS)).log10()
    }
}

/// [M/H] = log10(z / z_solar), rejecting z ≤ 0 (no metallicity in dex).
pub(crate) fn met_of(kap: &'static str, z: f64, z_solar: f64) -> Result<f64, KapError> {
    if !(z.is_finite() && z > 0.0) {
        return Err(KapError::InvalidInput {
            kap,
            what: "composition z (a Freedman metallicity needs Z > 0)",
            value: z,
        });
    }
    Ok((z / z_solar).log10())
}

impl Opacity for Freedman14 {
    fn id(&self) -> &'static str {
        "freedman14"
    }

    /// The fit at the ideal-gas pressure of [`molecular_mu`]: ∂ln κ/∂ln ρ|_T =
    /// ∂log κ/∂log P, ∂ln κ/∂ln T|_ρ = ∂log κ/∂log T|_P + ∂log κ/∂log P (since
    /// ∂ln P/∂ln ρ = ∂ln P/∂ln T = 1). `frac_lowt` = 1 (a molecular, low-T opacity).
    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        check_input(self.id(), comp, ln_rho, ln_t)?;
        let met = self.met_of(comp)?;
        let log10_p = Self::log10_p_ideal(comp, ln_rho, ln_t);
        let v = self
            .eval_pt(log10_p, ln_t / LN_10, met)
            .map_err(|e| match e {
                KapError::OutOfDomain {
                    kap,
                    log10_t,
                    reason,
                    ..
                } => KapError::OutOfDomain {
                    kap,
                    log10_rho: ln_rho / LN_10,
                    log10_t,
                    reason,
                },
                other => other,
            })?;
        let s = KapState {
            ln_kappa: v.log10_kappa * LN_10,
            d_ln_kappa_d_ln_rho: v.d_log10_kappa_d_log10_p,
            d_ln_kappa_d_ln_t: v.d_log10_kappa_d_log10_t + v.d_log10_kappa_d_log10_p,
            frac_lowt: 1.0,
        };
        check_output(self.id(), s, ln_rho, ln_t)
    }
}
