//! The Guillot (2010) irradiated grey temperature profile T(τ).
//!
//! Guillot (2010), A&A 520, A27, Eq. (49) — the isotropically averaged irradiation
//! (as implemented in MESA `atm/private/atm_irradiated.f90`, "cf. eq. 6 of Guillot & Havel
//! 2011, A&A 527, A20"; the transcription checked against both):
//!
//! T⁴(τ) = ¾ T_int⁴ (⅔ + τ)
//!       + ¾ T_eq⁴ [⅔ + (2/(3γ)) (1 + (γτ/2 − 1) e^(−γτ)) + (2γ/3) (1 − τ²/2) E₂(γτ)],
//!
//! with τ the thermal (infrared) optical depth, γ = κ_v / κ_th, T_int⁴ = L / (4πσR²) and
//! T_eq the planet-averaged equilibrium temperature (full redistribution).

use super::expint::e1_e2_emx;
use super::AtmError;

/// T(τ) and its logarithmic partials at one optical depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuillotT {
    /// Temperature T \[K\].
    pub t_k: f64,
    /// ln T⁴ [ln K⁴].
    pub ln_t4: f64,
    /// ∂ ln T⁴ / ∂ ln τ at fixed γ, T_int, T_eq.
    pub d_ln_t4_d_ln_tau: f64,
    /// ∂ ln T⁴ / ∂ ln γ at fixed τ, T_int, T_eq.
    pub d_ln_t4_d_ln_gamma: f64,
    /// ∂ ln T⁴ / ∂ ln(T_int⁴) = share of T⁴ carried by the intrinsic term (negative when
    /// T_int⁴ < 0, a net inward flux).
    pub d_ln_t4_d_ln_t_int4: f64,
    /// ∂ ln T⁴ / ∂ T_int⁴ \[K⁻⁴\] = ¾ (⅔ + τ) / T⁴: regular at T_int⁴ = 0, where the
    /// logarithmic partial above carries no information about the slope.
    pub d_ln_t4_d_t_int4: f64,
    /// ∂ ln T⁴ / ∂ ln(T_eq⁴) = share of T⁴ carried by the irradiation term.
    pub d_ln_t4_d_ln_t_eq4: f64,
}

/// The irradiation bracket B(τ, γ) of Eq. (49) and its partials ∂B/∂τ, ∂B/∂γ.
///
/// B = ⅔ + (2/(3γ)) a(x) + (2γ/3)(1 − τ²/2) E₂(x), x = γτ, with
/// a(x) = 1 + (x/2 − 1) e^(−x), written −expm1(−x) + (x/2) e^(−x) to avoid cancellation
/// at small x; a'(x) = e^(−x)(3/2 − x/2); dE₂/dx = −E₁ (A&S eq. 5.1.26).
fn bracket(tau: f64, gamma: f64) -> Option<(f64, f64, f64)> {
    let x = gamma * tau;
    let (e1, e2, emx) = e1_e2_emx(x)?;
    let a = -(-x).exp_m1() + 0.5 * x * emx;
    let da_dx = emx * (1.5 - 0.5 * x);
    let w = 1.0 - 0.5 * tau * tau;
    let b = 2.0 / 3.0 + 2.0 / (3.0 * gamma) * a + 2.0 * gamma / 3.0 * w * e2;
    // ∂/∂τ: (2/(3γ)) a'(x) γ + (2γ/3)[−τ E₂ − w E₁ γ]
    let db_dtau = 2.0 / 3.0 * da_dx + 2.0 * gamma / 3.0 * (-tau * e2 - w * e1 * gamma);
    // ∂/∂γ: (2/(3γ²))(x a' − a) + (2/3) w E₂ − (2γ/3) w E₁ τ
    let db_dgamma = 2.0 / (3.0 * gamma * gamma) * (x * da_dx - a) + 2.0 / 3.0 * w * e2
        - 2.0 * gamma / 3.0 * w * e1 * tau;
    Some((b, db_dtau, db_dgamma))
}

/// T(τ) of Guillot (2010) Eq. (49) (isotropic form, see the module doc) with partials.
///
/// Inputs: `tau` thermal optical depth (> 0; τ = 0 is allowed only without irradiation),
/// `gamma` = κ_v/κ_th (> 0), `t_int_k` ≥ 0, `t_eq_k` ≥ 0 \[K\], not both zero.
/// Output temperature in K.
pub fn temperature(tau: f64, gamma: f64, t_int_k: f64, t_eq_k: f64) -> Result<GuillotT, AtmError> {
    let tau = super::check("tau", tau, crate::Req::NonNegative)?;
    let gamma = super::check("gamma", gamma, crate::Req::Positive)?;
    let t_int_k = super::check("t_int_k", t_int_k, crate::Req::NonNegative)?;
    let t_eq_k = super::check("t_eq_k", t_eq_k, crate::Req::NonNegative)?;
    let t_int4 = t_int_k.powi(4);
    let t_eq4 = t_eq_k.powi(4);
    temperature_t4(tau, gamma, t_int4, t_eq4)
}

/// As [`temperature`], but taking T_int⁴ and T_eq⁴ \[K⁴\] (inputs assumed checked).
///
/// T_int⁴ = F_int/σ may be negative (a net inward flux at the surface: the irradiated outer
/// layers heating an envelope that decompresses as it loses mass): Eq. (49) is linear in
/// T_int⁴, so the profile is defined wherever the total T⁴ stays positive, i.e. where the
/// irradiation term outweighs the (negative) intrinsic one. T⁴ ≤ 0 is
/// [`AtmError::NoTemperature`].
pub(crate) fn temperature_t4(
    tau: f64,
    gamma: f64,
    t_int4: f64,
    t_eq4: f64,
) -> Result<GuillotT, AtmError> {
    if t_eq4 > 0.0 && tau <= 0.0 {
        // ∂B/∂τ diverges logarithmically at τ = 0 (E₁(0) = ∞).
        return Err(AtmError::InvalidInput {
            what: "tau",
            value: tau,
            requirement: "must be > 0 when irradiated (T_eq > 0)",
        });
    }
    let (b, db_dtau, db_dgamma) = if t_eq4 > 0.0 {
        bracket(tau, gamma).ok_or(AtmError::InvalidInput {
            what: "gamma * tau",
            value: gamma * tau,
            requirement: crate::Req::NonNegative.describe(),
        })?
    } else {
        (0.0, 0.0, 0.0)
    };
    let int_term = 0.75 * t_int4 * (2.0 / 3.0 + tau);
    let irr_term = 0.75 * t_eq4 * b;
    let t4 = int_term + irr_term;
    if !(t4.is_finite() && t4 > 0.0) {
        return Err(AtmError::NoTemperature {
            tau,
            gamma,
            t_int4,
            t_eq4,
        });
    }
    let d_t4_d_tau = 0.75 * t_int4 + 0.75 * t_eq4 * db_dtau;
    let d_t4_d_gamma = 0.75 * t_eq4 * db_dgamma;
    Ok(GuillotT {
        t_k: t4.sqrt().sqrt(),
        ln_t4: t4.ln(),
        d_ln_t4_d_ln_tau: tau * d_t4_d_tau / t4,
        d_ln_t4_d_ln_gamma: gamma * d_t4_d_gamma / t4,
        d_ln_t4_d_ln_t_int4: int_term / t4,
        d_ln_t4_d_t_int4: 0.75 * (2.0 / 3.0 + tau) / t4,
        d_ln_t4_d_ln_t_eq4: irr_term / t4,
    })
}
