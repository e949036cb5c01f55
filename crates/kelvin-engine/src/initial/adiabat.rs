//! The adiabat s(P, T) = s at given pressures (Newton in ln T).

use super::*;

/// ln T on the adiabat s(ln P, ln T) = s at ln P, by Newton in ln T (c_p > 0).
pub fn ln_t_on_adiabat(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
) -> Result<f64, PhysicsError> {
    adiabat_state(phys, comp, ln_p, s, ln_t_guess).map(|st| st.ln_t)
}

/// The EOS state on the adiabat s at ln P (Newton in ln T to |Δ ln T| < 1e-9).
pub fn adiabat_state(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
) -> Result<kelvin_api::EosState, PhysicsError> {
    adiabat_newton(phys, comp, ln_p, s, ln_t_guess, 1e-9).map(|(st, _)| st)
}

/// Newton steps of [`adiabat_point`] below this end the iteration with a first-order
/// correction of ln T and ln ρ: Newton's next step, and the error of the correction, are
/// then ~(1e-6)² (quadratic convergence), below the 1e-9 of [`adiabat_state`].
pub(super) const ADIABAT_POINT_LAST_STEP: f64 = 1e-6;

/// (ln T, ∇_ad, ln ρ) on the adiabat s at ln P for the shooting guess: as [`adiabat_state`],
/// but the last Newton step is applied to ln T and (through ∂ ln ρ/∂ ln T) to ln ρ instead
/// of confirmed by one more EOS call. ∇_ad is that of the last evaluated state.
pub(super) fn adiabat_point(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
) -> Result<(f64, f64, f64), PhysicsError> {
    let (st, step) = adiabat_newton(phys, comp, ln_p, s, ln_t_guess, ADIABAT_POINT_LAST_STEP)?;
    Ok((
        st.ln_t + step,
        st.grad_ad.val,
        st.ln_rho.val + st.ln_rho.d_ln_t * step,
    ))
}

/// Newton in ln T for s(ln P, ln T) = s until the next step is below `last_step`: the last
/// evaluated state and that (not taken) step.
pub(super) fn adiabat_newton(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
    last_step: f64,
) -> Result<(kelvin_api::EosState, f64), PhysicsError> {
    let mut ln_t = ln_t_guess;
    for _ in 0..40 {
        let st = phys
            .eos
            .eval_pt(comp, ln_p, ln_t)
            .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        let d = st.s.d_ln_t;
        if !(d.is_finite() && d > 0.0) {
            return Err(PhysicsError::BadValue {
                component: "eos",
                what: "ds/dlnT on the adiabat",
                value: d,
            });
        }
        let step = (-(st.s.val - s) / d).clamp(-0.5, 0.5);
        if step.abs() < last_step {
            return Ok((st, step));
        }
        ln_t += step;
    }
    Err(PhysicsError::BadValue {
        component: "eos",
        what: "adiabat temperature (no convergence) at ln P",
        value: ln_p,
    })
}
