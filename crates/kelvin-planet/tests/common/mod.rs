//! Simple stand-in microphysics for the atmosphere tests: an ideal gas and power-law /
//! constant opacities, so the tests do not depend on kelvin-eos / kelvin-kap.
#![allow(dead_code, missing_docs)]

use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::{Composition, Dpt, Eos, EosError, EosState, KapError, KapState, Opacity};

/// Ideal gas P = ρ k T / (μ m_u) with fixed μ.
pub struct IdealGas {
    pub mu: f64,
}

impl Eos for IdealGas {
    fn id(&self) -> &'static str {
        "test_ideal"
    }
    fn eval_pt(&self, _c: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        if !(ln_p.is_finite() && ln_t.is_finite()) {
            return Err(EosError::InvalidInput {
                eos: "test_ideal",
                what: "ln_p/ln_t",
                value: ln_p,
            });
        }
        let ln_rho = ln_p - ln_t + (self.mu * M_U_CGS / K_BOLTZMANN_CGS).ln();
        Ok(EosState {
            ln_p,
            ln_t,
            ln_rho: Dpt {
                val: ln_rho,
                d_ln_p: 1.0,
                d_ln_t: -1.0,
            },
            chi_rho: 1.0,
            chi_t: 1.0,
            mu: self.mu,
            frac_table: 0.0,
            ..EosState::default()
        })
    }
}

/// κ = κ₀ P^a T^b written in (ρ, T) for an ideal gas of the same μ
/// (Rogers & Seager 2010 fit to Freedman et al. 2008: κ₀ = 10^−7.32, a = 0.68, b = 0.45;
/// docs/physics-params.md §2d).
pub struct PowerLawKappa {
    pub log10_kappa0: f64,
    pub a: f64,
    pub b: f64,
    pub mu: f64,
}

impl PowerLawKappa {
    pub fn rogers_seager10(mu: f64) -> Self {
        Self {
            log10_kappa0: -7.32,
            a: 0.68,
            b: 0.45,
            mu,
        }
    }
}

impl Opacity for PowerLawKappa {
    fn id(&self) -> &'static str {
        "test_power_law"
    }
    fn kappa(&self, _c: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        let ln_p = ln_rho + ln_t + (K_BOLTZMANN_CGS / (self.mu * M_U_CGS)).ln();
        Ok(KapState {
            ln_kappa: self.log10_kappa0 * std::f64::consts::LN_10 + self.a * ln_p + self.b * ln_t,
            d_ln_kappa_d_ln_rho: self.a,
            d_ln_kappa_d_ln_t: self.a + self.b,
            frac_lowt: 1.0,
        })
    }
}

/// Constant κ.
pub struct ConstKappa(pub f64);

impl Opacity for ConstKappa {
    fn id(&self) -> &'static str {
        "test_const"
    }
    fn kappa(&self, _c: &Composition, _ln_rho: f64, _ln_t: f64) -> Result<KapState, KapError> {
        Ok(KapState {
            ln_kappa: self.0.ln(),
            d_ln_kappa_d_ln_rho: 0.0,
            d_ln_kappa_d_ln_t: 0.0,
            frac_lowt: 1.0,
        })
    }
}

/// An opacity that always fails (to test error propagation).
pub struct FailingKappa;

impl Opacity for FailingKappa {
    fn id(&self) -> &'static str {
        "test_failing"
    }
    fn kappa(&self, _c: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError> {
        Err(KapError::OutOfDomain {
            kap: "test_failing",
            log10_rho: ln_rho / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            reason: "always".into(),
        })
    }
}
