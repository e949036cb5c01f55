//! Mass loss over a step: Ṁ is explicit in the step, taken at its start and averaged over
//! it (the host's forcing by Simpson's rule, the planet's state extrapolated), and the
//! stripping of the last of the envelope.

use super::inputs::Run;
use super::orbit::{f_xuv, Orbit};
use super::state::LoopState;
use super::stop::{StopReason, UnboundReason};
use crate::error::{EngineError, PhysicsError};
use crate::physics::{EscapeInput, EscapeRate, EscapeRegime, Physics};
use kelvin_api::constants::YEAR_S;
use std::ops::ControlFlow;

/// Ṁ of a step, explicit in it: the rate at the start of the step and what its step-mean
/// rate is formed from.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepRate {
    /// The rate at the start of the step.
    pub(super) now: EscapeRate,
    /// The escape model's input at the start of the step (the state Ṁ is explicit in).
    pub(super) input: Option<EscapeInput>,
    /// Ṁ's change from the planet's state over the last step, at fixed forcing [g s⁻²].
    pub(super) raw_slope: f64,
    /// The slope the step extrapolates with (see [`trend_slope`]).
    pub(super) slope: f64,
    /// XUV flux at the start of the step [erg cm⁻² s⁻¹].
    pub(super) f_xuv: f64,
}

impl StepRate {
    /// The mass-loss rate averaged over a step of `dt` [g s⁻¹] (see [`step_mean_rate`]).
    pub(super) fn mean(&self, phys: &Physics, orbit: &Orbit, dt: f64) -> Result<f64, PhysicsError> {
        match self.input {
            Some(input) if self.now.mdot_g_s > 0.0 => {
                step_mean_rate(phys, orbit, &input, self.now.mdot_g_s, self.slope, dt)
            }
            _ => Ok(self.now.mdot_g_s),
        }
    }
}

/// Ṁ at the start of the step from the current state (zero before `mass_loss_start_yr` or
/// without mass loss), or the stop when the escape model reports Roche-lobe overflow.
pub(super) fn rate_at_start(
    run: &Run<'_>,
    state: &LoopState,
    mass_loss_on: bool,
) -> Result<ControlFlow<StopReason, StepRate>, EngineError> {
    let phys = run.phys;
    let c = run.controls;
    let model = &state.model;
    // Mass-loss rate from the current state (explicit in the step).
    let mut rate = EscapeRate {
        mdot_g_s: 0.0,
        regime: EscapeRegime::None,
    };
    let fx = f_xuv(phys, &run.orbit, model.age_s)?;
    // The escape model's input at the start of the step (the state Ṁ is explicit in).
    let mut escape_input: Option<EscapeInput> = None;
    if mass_loss_on && model.age_s >= c.mass_loss_start_yr * YEAR_S * (1.0 - 1e-12) {
        if let Some(esc) = &phys.escape {
            let b = &state.sys.boundary;
            let input = EscapeInput {
                age_s: model.age_s,
                m_p_g: model.m_total_g(),
                r_visible_cm: b.r_visible_cm,
                p_visible: b.p_visible,
                t_visible_k: b.t_visible_k,
                r_photo_cm: b.r_photo_cm,
                f_xuv_erg_cm2_s: fx,
                a_cm: run.orbit.a_cm,
                m_star_g: phys.host.mass_g(),
                l_int_erg_s: model.l[0],
                t_eq_k: b.t_eq_k,
                m_core_g: model.m_core_g,
                r_core_cm: model.r_core_cm,
            };
            escape_input = Some(input);
            rate = match esc.rate(&input) {
                Ok(r) => r,
                Err(PhysicsError::RocheLobeOverflow { .. }) => {
                    return Ok(ControlFlow::Break(StopReason::EnvelopeUnbound {
                        age_yr: model.age_s / YEAR_S,
                        reason: UnboundReason::RocheLobeOverflow,
                    }));
                }
                Err(e) => return Err(e.into()),
            };
            if !(rate.mdot_g_s.is_finite() && rate.mdot_g_s >= 0.0) {
                return Err(PhysicsError::BadValue {
                    component: esc.id(),
                    what: "mass-loss rate",
                    value: rate.mdot_g_s,
                }
                .into());
            }
        }
    }
    // Ṁ's change from the planet's state over the last step, at fixed forcing: the rate
    // of this state at the previous step's age and XUV flux minus that step's rate.
    let raw_slope = match (state.prev_rate, escape_input) {
        (Some((m_old, age_old)), Some(input)) if rate.mdot_g_s > 0.0 && m_old > 0.0 => {
            let m_then = rate_at_age(phys, &run.orbit, &input, age_old)?;
            (m_then - m_old) / (model.age_s - age_old).max(1.0)
        }
        _ => 0.0,
    };
    Ok(ControlFlow::Continue(StepRate {
        now: rate,
        input: escape_input,
        raw_slope,
        slope: trend_slope(raw_slope, state.prev_slope),
        f_xuv: fx,
    }))
}

/// Limits Δt to `dt_target_dm_env` of the envelope at the rate `rate`, and ends the run as
/// [`StopReason::EnvelopeStripped`] when the step, or the endgame of a thin envelope (see
/// [`STRIP_ENDGAME_AGE_FRACTION`]), removes it down to `strip_f_env`.
pub(super) fn strip_within_step(
    run: &Run<'_>,
    state: &mut LoopState,
    rate: &StepRate,
) -> Result<Option<StopReason>, PhysicsError> {
    let c = run.controls;
    let LoopState {
        model,
        dt,
        mass_lost,
        ..
    } = state;
    let mean_rate = |dt: f64| rate.mean(run.phys, &run.orbit, dt);
    let m_env = model.m_env_g();
    if rate.now.mdot_g_s > 0.0 {
        *dt = dt.min(c.dt_target_dm_env * m_env / rate.now.mdot_g_s);
        // Stripping within this step?
        let m_p = model.m_total_g();
        let dm_needed = (m_env - c.strip_f_env * m_p) / (1.0 - c.strip_f_env);
        // The last wisp: a thin envelope that Ṁ removes within
        // STRIP_ENDGAME_AGE_FRACTION of the age is stripped at the age its mean rate
        // gives, instead of in ever smaller steps of `dt_target_dm_env` of what is left.
        let t_left = dm_needed / rate.now.mdot_g_s;
        if m_env < STRIP_ENDGAME_F_ENV_MAX * m_p
            && t_left < STRIP_ENDGAME_AGE_FRACTION * model.age_s
        {
            let mdot_eff = mean_rate(t_left)?;
            *mass_lost += dm_needed;
            return Ok(Some(StopReason::EnvelopeStripped {
                age_yr: (model.age_s + dm_needed / mdot_eff) / YEAR_S,
            }));
        }
        let mdot_eff = mean_rate(*dt)?;
        if mdot_eff * *dt >= dm_needed {
            let t_strip = dm_needed / mdot_eff;
            *mass_lost += dm_needed;
            return Ok(Some(StopReason::EnvelopeStripped {
                age_yr: (model.age_s + t_strip) / YEAR_S,
            }));
        }
    }
    Ok(None)
}

/// A step that cannot be completed although the current Ṁ would strip the envelope (down to
/// `strip_f_env`) within this fraction of the age ends the run as
/// [`StopReason::EnvelopeStripped`] at age + t_strip (the stripping age is then uncertain by
/// at most this fraction of the age).
pub(super) const STRIP_EXTRAPOLATION_AGE_FRACTION: f64 = 0.05;

/// An envelope that the current Ṁ removes (down to `strip_f_env`) within this fraction of
/// the age ends the run as [`StopReason::EnvelopeStripped`] at the age its step-mean rate
/// gives. With Ṁ changing by ~10 % over that time the stripping age is then uncertain by
/// ~0.1 % of the age; the benchmark track (5 M⊕, 2 %, 0.1 AU) took 50 of its ~300 steps,
/// at f_env < 1.4 × 10⁻⁵, for its last 3.5 Myr.
const STRIP_ENDGAME_AGE_FRACTION: f64 = 0.01;

/// The endgame of [`STRIP_ENDGAME_AGE_FRACTION`] applies only to envelopes thinner than this
/// fraction of the planet's mass, where Ṁ is steady. At the onset of mass loss a puffy
/// envelope's Ṁ falls by orders of magnitude as its radius contracts: without this bound 13
/// population planets (4–6 M⊕, f_env 0.10–0.36 at 0.07 AU) were stripped at 10 Myr that
/// the full evolution strips at 38–108 Myr, and so were 26 boil-off planets that it finds
/// unbound.
const STRIP_ENDGAME_F_ENV_MAX: f64 = 1e-3;

/// Bounds of the extrapolated mass-loss rate relative to the rate at the start of the step.
const MDOT_EXTRAPOLATION_BOUNDS: (f64, f64) = (0.5, 1.5);

/// The escape rate of the state `input` at another age, with the host's XUV flux of that age
/// [g s⁻¹].
fn rate_at_age(
    phys: &Physics,
    orbit: &Orbit,
    input: &EscapeInput,
    age_s: f64,
) -> Result<f64, PhysicsError> {
    let Some(esc) = &phys.escape else {
        return Ok(0.0);
    };
    let at = EscapeInput {
        age_s,
        f_xuv_erg_cm2_s: f_xuv(phys, orbit, age_s)?,
        ..*input
    };
    Ok(esc.rate(&at)?.mdot_g_s)
}

/// The mass-loss rate averaged over a step of length `dt` [g s⁻¹]: the forcing's part (the
/// host's XUV flux and the age, at the state of the start of the step) by Simpson's rule
/// over the step, plus the state's part extrapolated linearly with `state_slope` (the
/// change of Ṁ from the planet's state over the previous step, see [`extrapolated_rate`]).
/// The forcing is known at any age, so it is integrated rather than extrapolated: a linear
/// extrapolation of the whole Ṁ from the step before misses the curvature of F_XUV ∝ t^−1.23
/// by 4 % of Ṁ at Δt = 0.15 t and 16 % at 0.3 t.
fn step_mean_rate(
    phys: &Physics,
    orbit: &Orbit,
    input: &EscapeInput,
    mdot_now: f64,
    state_slope: f64,
    dt: f64,
) -> Result<f64, PhysicsError> {
    let t = input.age_s;
    let mid = rate_at_age(phys, orbit, input, t + 0.5 * dt)?;
    let end = rate_at_age(phys, orbit, input, t + dt)?;
    let forcing_mean = (mdot_now + 4.0 * mid + end) / 6.0;
    Ok(extrapolated_rate(forcing_mean, state_slope, dt))
}

/// The mass-loss rate averaged over a step of length `dt`, extrapolated linearly from the
/// rate at the start of the step and its slope over the previous step (second-order
/// Adams–Bashforth for dM/dt = −Ṁ(t): Ṁ_eff = Ṁ_n + ½ Δt dṀ/dt), kept within
/// [`MDOT_EXTRAPOLATION_BOUNDS`] of Ṁ_n. Forward Euler (Ṁ_eff = Ṁ_n) over-removes mass while
/// Ṁ is falling with the XUV flux (∝ t^−1.23 after saturation, Ribas et al. 2005); at the
/// 5 % envelope-mass step limit that error moved the benchmark's stripping age by ~20 %.
fn extrapolated_rate(mdot_now: f64, slope: f64, dt: f64) -> f64 {
    let (lo, hi) = MDOT_EXTRAPOLATION_BOUNDS;
    (mdot_now + 0.5 * dt * slope).clamp(lo * mdot_now, hi * mdot_now)
}

/// The slope used to extrapolate Ṁ over a step: the last one (`slope`) while it has the sign
/// of the one before (`prev`), else 0 (forward Euler). The second-order extrapolation is for
/// a rate that follows a trend, as the XUV decline; when Ṁ alternates from step to step (a
/// boil-off planet, where Ṁ is very sensitive to R_EUV near the Hill radius) extrapolating
/// each jump amplifies the next one: a 7.6 M⊕, f_env 0.67 planet at 0.25 AU alternated
/// between Ṁ = 7e15 and 1.7e16 g/s, the time-step control held Δt at 1–10 yr and the run
/// ended at max_steps (5000); with forward Euler in such steps it overflows its Roche lobe
/// in 395 steps.
fn trend_slope(slope: f64, prev: f64) -> f64 {
    if slope * prev > 0.0 {
        slope
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_trend_extrapolates_only_a_steady_trend() {
        assert_eq!(trend_slope(-2.0, -1.0), -2.0);
        assert_eq!(trend_slope(3.0, 1.0), 3.0);
        assert_eq!(trend_slope(-2.0, 1.0), 0.0);
        assert_eq!(trend_slope(2.0, -1.0), 0.0);
        assert_eq!(trend_slope(2.0, 0.0), 0.0);
    }

    #[test]
    fn extrapolated_rate_is_linear_and_bounded() {
        // Constant rate: unchanged.
        assert_eq!(extrapolated_rate(2.0, 0.0, 10.0), 2.0);
        // Linear: Ṁ_n + ½ Δt dṀ/dt, the mean of a linear Ṁ(t) over the step.
        assert!((extrapolated_rate(2.0, -0.01, 10.0) - 1.95).abs() < 1e-12);
        // Bounded by [0.5, 1.5] Ṁ_n.
        assert_eq!(extrapolated_rate(2.0, -1.0, 10.0), 1.0);
        assert_eq!(extrapolated_rate(2.0, 1.0, 10.0), 3.0);
    }
}
