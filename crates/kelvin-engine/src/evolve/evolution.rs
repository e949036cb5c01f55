//! The evolution loop of one attempt: from its start (a static model or a saved state)
//! through accepted steps, with retries and redos, to a stop.

use super::history::{make_row, total_energy, StepStats};
use super::inputs::Run;
use super::massloss::{
    rate_at_age, step_mean_rate, trend_slope, STRIP_ENDGAME_AGE_FRACTION, STRIP_ENDGAME_F_ENV_MAX,
    STRIP_EXTRAPOLATION_AGE_FRACTION,
};
use super::observer::{emit, Observer, Tape};
use super::orbit::{bondi_radius_cm, f_bol, f_xuv};
use super::state::LoopState;
use super::step::attempt_step;
use super::stop::{RunSummary, StopReason, UnboundReason};
use super::timestep::{DT_MIN_AGE_FRACTION, REDO_INSENSITIVE_FRACTION};
use crate::checkpoint::Checkpoint;
use crate::controls::TimeIntegrator;
use crate::error::{EngineError, PhysicsError};
use crate::initial::StaticModel;
use crate::model::Model;
use crate::physics::{EscapeInput, EscapeRate, EscapeRegime};
use crate::solver::{NewtonSettings, System};
use kelvin_api::constants::YEAR_S;
use std::time::Instant;

/// Which attempt of the cooler-restart loop runs: restarts before it and its start entropy.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AttemptId {
    pub(crate) restarts: usize,
    pub(crate) s_kb: f64,
}

/// Where an attempt starts.
pub(super) enum Start {
    /// From a static model (its row is the attempt's model 0).
    Fresh(Box<StaticModel>),
    /// From a saved loop state.
    Resumed(Box<LoopState>),
}

/// How checkpoints are taken in one attempt.
pub(crate) struct Plan {
    /// Accepted steps between checkpoints (0 = none).
    pub(crate) every_steps: usize,
    /// The attempt running.
    pub(crate) attempt: AttemptId,
}

/// A run whose retries are exhausted within this many accepted steps of a
/// microphysics-domain failure stops as [`StopReason::OutsideMicrophysicsDomain`].
const DOMAIN_MEMORY_STEPS: usize = 20;

/// The initial state of the loop at a static model; emits its row (model 0).
fn initial_state(
    run: &Run<'_>,
    sm: StaticModel,
    observer: &mut dyn Observer,
) -> Result<LoopState, EngineError> {
    let phys = run.phys;
    let c = run.controls;
    let model = sm.model;
    let mut sys = sm.system;
    let s_prev: Vec<f64> = sys.zones.iter().map(|z| z.s).collect();
    let l_radio0 = phys.core.l_radio_erg_s(model.m_core_g, 0.0)?;
    let e0 = total_energy(&model, &sys, run.cv_mcore);
    let stats = StepStats {
        mdot: EscapeRate {
            mdot_g_s: 0.0,
            regime: EscapeRegime::None,
        },
        f_xuv: f_xuv(phys, &run.orbit, 0.0)?,
        f_bol: f_bol(phys, &run.orbit, 0.0)?,
        l_radio: l_radio0,
        iterations: sm.iterations,
        retries: 0,
    };
    sys.l_core = l_radio0;
    let row0 = make_row(run, &model, &sys, 0, 0.0, &stats, 0.0, e0, 0.0);
    emit(observer, c, &row0, &model, &sys);
    Ok(LoopState {
        model,
        sys,
        ds_prev: vec![0.0; s_prev.len()],
        s_prev,
        previous: None,
        dt: c.dt_initial_yr * YEAR_S,
        steps: 0,
        total_retries: 0,
        total_iters: sm.iterations,
        mass_lost: 0.0,
        e0,
        e_out: 0.0,
        e_scale: 0.0,
        last_row: row0,
        prev_rate: None,
        prev_slope: 0.0,
        last_domain_failure: None,
    })
}

/// One attempt: the loop from `start` to a stop. Returns the summary and, with checkpoints
/// on, the final loop state.
#[allow(clippy::too_many_lines)]
pub(super) fn evolve_from(
    run: &Run<'_>,
    start: Start,
    tape: &mut Tape<'_>,
    plan: &Plan,
    t0: Instant,
) -> Result<(RunSummary, Option<LoopState>), EngineError> {
    let phys = run.phys;
    let c = run.controls;
    let comp = run.spec.composition;
    let state = match start {
        Start::Fresh(sm) => initial_state(run, *sm, tape)?,
        Start::Resumed(state) => *state,
    };
    let LoopState {
        mut model,
        mut sys,
        mut s_prev,
        mut ds_prev,
        mut previous,
        mut dt,
        mut steps,
        mut total_retries,
        mut total_iters,
        mut mass_lost,
        e0,
        mut e_out,
        mut e_scale,
        mut last_row,
        mut prev_rate,
        mut prev_slope,
        mut last_domain_failure,
    } = state;
    let settings = NewtonSettings {
        max_iterations: c.newton_max_iterations,
        tol_correction: c.newton_tol_correction,
        tol_residual: c.newton_tol_residual,
        max_dln: c.newton_max_dln,
    };
    let mass_loss_on = run.spec.mass_loss && phys.escape.is_some();
    // The system of the step before, whose vectors the next step's first assembly refills.
    let mut spare_sys: Option<System> = None;
    // The loop state as it stands (cloned: only when a checkpoint is taken).
    macro_rules! snapshot {
        () => {
            LoopState {
                model: model.clone(),
                sys: sys.clone(),
                s_prev: s_prev.clone(),
                ds_prev: ds_prev.clone(),
                previous: previous.clone(),
                dt,
                steps,
                total_retries,
                total_iters,
                mass_lost,
                e0,
                e_out,
                e_scale,
                last_row: last_row.clone(),
                prev_rate,
                prev_slope,
                last_domain_failure: last_domain_failure.clone(),
            }
        };
    }
    let stop = loop {
        if model.age_s >= run.max_age_s * (1.0 - 1e-12) {
            break StopReason::MaxAge;
        }
        if steps >= c.max_steps {
            break StopReason::MaxSteps;
        }
        // dt limits.
        let dt_cap = (c.dt_max_age_fraction * model.age_s).max(c.dt_initial_yr * YEAR_S);
        dt = dt.min(c.dt_max_yr * YEAR_S).min(dt_cap);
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
                let b = &sys.boundary;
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
                };
                escape_input = Some(input);
                rate = match esc.rate(&input) {
                    Ok(r) => r,
                    Err(PhysicsError::RocheLobeOverflow { .. }) => {
                        break StopReason::EnvelopeUnbound {
                            age_yr: model.age_s / YEAR_S,
                            reason: UnboundReason::RocheLobeOverflow,
                        };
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
        let m_env = model.m_env_g();
        // Ṁ's change from the planet's state over the last step, at fixed forcing: the rate
        // of this state at the previous step's age and XUV flux minus that step's rate.
        let raw_slope = match (prev_rate, escape_input) {
            (Some((m_old, age_old)), Some(input)) if rate.mdot_g_s > 0.0 && m_old > 0.0 => {
                let m_then = rate_at_age(phys, &run.orbit, &input, age_old)?;
                (m_then - m_old) / (model.age_s - age_old).max(1.0)
            }
            _ => 0.0,
        };
        let slope = trend_slope(raw_slope, prev_slope);
        let rate_now = rate;
        let mean_rate = |dt: f64| -> Result<f64, PhysicsError> {
            match escape_input {
                Some(input) if rate_now.mdot_g_s > 0.0 => {
                    step_mean_rate(phys, &run.orbit, &input, rate_now.mdot_g_s, slope, dt)
                }
                _ => Ok(rate_now.mdot_g_s),
            }
        };
        if rate.mdot_g_s > 0.0 {
            dt = dt.min(c.dt_target_dm_env * m_env / rate.mdot_g_s);
            // Stripping within this step?
            let m_p = model.m_total_g();
            let dm_needed = (m_env - c.strip_f_env * m_p) / (1.0 - c.strip_f_env);
            // The last wisp: a thin envelope that Ṁ removes within
            // STRIP_ENDGAME_AGE_FRACTION of the age is stripped at the age its mean rate
            // gives, instead of in ever smaller steps of `dt_target_dm_env` of what is left.
            let t_left = dm_needed / rate.mdot_g_s;
            if m_env < STRIP_ENDGAME_F_ENV_MAX * m_p
                && t_left < STRIP_ENDGAME_AGE_FRACTION * model.age_s
            {
                let mdot_eff = mean_rate(t_left)?;
                mass_lost += dm_needed;
                break StopReason::EnvelopeStripped {
                    age_yr: (model.age_s + dm_needed / mdot_eff) / YEAR_S,
                };
            }
            let mdot_eff = mean_rate(dt)?;
            if mdot_eff * dt >= dm_needed {
                let t_strip = dm_needed / mdot_eff;
                mass_lost += dm_needed;
                break StopReason::EnvelopeStripped {
                    age_yr: (model.age_s + t_strip) / YEAR_S,
                };
            }
        }
        // A step does not cross the age at which mass loss starts: the explicit Ṁ of the
        // first mass-loss step is then taken at that age, whatever the step control.
        let t_ml = c.mass_loss_start_yr * YEAR_S;
        if mass_loss_on && model.age_s < t_ml * (1.0 - 1e-12) && model.age_s + dt > t_ml {
            dt = t_ml - model.age_s;
        }
        // Not beyond the requested age.
        let remaining = run.max_age_s - model.age_s;
        if dt > remaining {
            dt = remaining;
        }
        // Attempt the step, retrying with smaller dt.
        let mut retries_here = 0usize;
        let mut iters_here = 0usize;
        // The first microphysics-domain failure of this step, if any.
        let mut domain_failure: Option<String> = None;
        // Δt and change ratio of the last redo of this step.
        let mut last_redo: Option<(f64, f64)> = None;
        // Whether the attempts of this step start Newton from the extrapolated state (or,
        // with mass removal, from the remapped one); off after an attempt with it failed.
        let mut use_predictor = previous.is_some();
        let outcome = loop {
            rate = EscapeRate {
                mdot_g_s: mean_rate(dt)?,
                ..rate_now
            };
            let res = attempt_step(
                run,
                &model,
                (&s_prev, &ds_prev),
                previous.as_ref(),
                &sys,
                dt,
                rate,
                &comp,
                &settings,
                use_predictor,
                spare_sys.take(),
            );
            match res {
                Ok((trial, trial_sys, it, dm_removed, ratio, s_before)) => {
                    iters_here += it;
                    // A change that did not shrink when Δt was cut (to under half) is not a
                    // time-discretisation error (e.g. the response of the outer layers to the
                    // mass removed, or remeshing): accept it instead of redoing further.
                    let insensitive = last_redo.is_some_and(|(dt_r, ratio_r): (f64, f64)| {
                        dt < 0.5 * dt_r && ratio > REDO_INSENSITIVE_FRACTION * ratio_r
                    });
                    if ratio > c.dt_redo_ratio && dt > 1e-6 * YEAR_S && !insensitive {
                        last_redo = Some((dt, ratio));
                        retries_here += 1;
                        total_retries += 1;
                        dt *= (0.8 / ratio).max(0.1);
                        if retries_here > c.max_retries_per_step
                            || total_retries > c.max_retries_total
                        {
                            break Err(format!("redo budget exhausted (change ratio {ratio:.3})"));
                        }
                        spare_sys = Some(trial_sys);
                        continue;
                    }
                    break Ok((trial, trial_sys, dm_removed, ratio, s_before));
                }
                Err(fail) => {
                    if fail.domain {
                        if domain_failure.is_none() {
                            domain_failure = Some(fail.msg.clone());
                        }
                        last_domain_failure = Some((steps, fail.msg.clone()));
                    }
                    let msg = fail.msg;
                    iters_here += c.newton_max_iterations;
                    if use_predictor {
                        // Try the same Δt once more from the unextrapolated state (the
                        // extrapolation may leave a table or Newton's basin).
                        use_predictor = false;
                        continue;
                    }
                    retries_here += 1;
                    total_retries += 1;
                    if retries_here > c.max_retries_per_step
                        || total_retries > c.max_retries_total
                        || dt < DT_MIN_AGE_FRACTION * model.age_s
                    {
                        break Err(msg);
                    }
                    dt *= c.dt_retry_factor;
                }
            }
        };
        total_iters += iters_here;
        let (trial, trial_sys, dm_removed, ratio, s_before) = match outcome {
            Ok(x) => x,
            Err(reason) => {
                // Classify the failure (ENGINE decisions: every stop carries a reason).
                // 1. An envelope that the current Ṁ removes within a small fraction of the
                //    age is stripped: the step failed on the last wisp of gas.
                if rate_now.mdot_g_s > 0.0 {
                    let m_p = model.m_total_g();
                    let dm_needed = (model.m_env_g() - c.strip_f_env * m_p) / (1.0 - c.strip_f_env);
                    let t_strip = dm_needed.max(0.0) / rate_now.mdot_g_s;
                    if t_strip < STRIP_EXTRAPOLATION_AGE_FRACTION * model.age_s {
                        mass_lost += dm_needed.max(0.0);
                        break StopReason::EnvelopeStripped {
                            age_yr: (model.age_s + t_strip) / YEAR_S,
                        };
                    }
                }
                // 2. The structure left the domain of a microphysics table in this step, or
                //    in one of the last DOMAIN_MEMORY_STEPS steps (which then only went on
                //    at ever smaller Δt along the table's edge).
                let recent = last_domain_failure
                    .as_ref()
                    .filter(|(at, _)| steps.saturating_sub(*at) <= DOMAIN_MEMORY_STEPS)
                    .map(|(_, m)| m.clone());
                if let Some(detail) = domain_failure.or(recent) {
                    break StopReason::OutsideMicrophysicsDomain {
                        age_yr: model.age_s / YEAR_S,
                        detail,
                    };
                }
                break StopReason::NumericalFailure {
                    age_yr: model.age_s / YEAR_S,
                    dt_yr: dt / YEAR_S,
                    reason,
                };
            }
        };
        // Accept.
        prev_rate = Some((rate_now.mdot_g_s, model.age_s));
        prev_slope = raw_slope;
        let out_before = model.l[0] - stats_l_radio(run, &model)?;
        let l_before = model.l[0];
        previous = Some((std::mem::replace(&mut model, trial), dt));
        spare_sys = Some(std::mem::replace(&mut sys, trial_sys));
        s_prev = sys.zones.iter().map(|z| z.s).collect();
        ds_prev = s_prev.iter().zip(&s_before).map(|(s, s0)| s - s0).collect();
        mass_lost += dm_removed;
        steps += 1;
        // The step's energy loss in the integrator's order: end-of-step luminosities for
        // backward Euler, the trapezoid for BDF2.
        let out_now = model.l[0] - stats_l_radio(run, &model)?;
        match c.time_integrator {
            TimeIntegrator::BackwardEuler => {
                e_out += out_now * dt;
                e_scale += model.l[0].abs() * dt;
            }
            TimeIntegrator::Bdf2 => {
                e_out += 0.5 * (out_now + out_before) * dt;
                e_scale += 0.5 * (model.l[0].abs() + l_before.abs()) * dt;
            }
        }
        let stats = StepStats {
            mdot: rate,
            f_xuv: fx,
            f_bol: f_bol(phys, &run.orbit, model.age_s)?,
            l_radio: stats_l_radio(run, &model)?,
            iterations: iters_here,
            retries: retries_here,
        };
        let e_now = total_energy(&model, &sys, run.cv_mcore);
        let rel = if e_scale > 0.0 {
            (e_now - e0 + e_out) / e_scale
        } else {
            0.0
        };
        let row = make_row(run, &model, &sys, steps, dt, &stats, mass_lost, e_now, rel);
        emit(tape, c, &row, &model, &sys);
        last_row = row;
        // Next dt.
        let grow = if ratio > 0.0 {
            (1.0 / ratio).sqrt().clamp(0.3, c.dt_max_growth)
        } else {
            c.dt_max_growth
        };
        dt *= grow;
        // Stops after the step.
        let f_env = model.m_env_g() / model.m_total_g();
        if f_env < c.strip_f_env {
            break StopReason::EnvelopeStripped {
                age_yr: model.age_s / YEAR_S,
            };
        }
        if sys.boundary.r_photo_cm > c.unbound_hill_fraction * run.orbit.r_hill_cm {
            break StopReason::EnvelopeUnbound {
                age_yr: model.age_s / YEAR_S,
                reason: UnboundReason::BeyondHillRadius,
            };
        }
        let r_bondi = bondi_radius_cm(model.m_total_g(), sys.boundary.t_eq_k);
        if sys.boundary.r_photo_cm > c.unbound_bondi_fraction * r_bondi {
            break StopReason::EnvelopeUnbound {
                age_yr: model.age_s / YEAR_S,
                reason: UnboundReason::BeyondBondiRadius,
            };
        }
        if plan.every_steps > 0 && steps.is_multiple_of(plan.every_steps) {
            let ck = Checkpoint::new(
                run,
                plan,
                snapshot!(),
                tape.events.clone(),
                t0.elapsed().as_secs_f64(),
                None,
            );
            tape.inner.on_checkpoint(&ck);
        }
    };
    let kept = (plan.every_steps > 0).then(|| snapshot!());
    let state = LoopState {
        model,
        sys,
        s_prev,
        ds_prev,
        previous,
        dt,
        steps,
        total_retries,
        total_iters,
        mass_lost,
        e0,
        e_out,
        e_scale,
        last_row,
        prev_rate,
        prev_slope,
        last_domain_failure,
    };
    let summary = state.into_summary(stop, plan.attempt.s_kb, t0.elapsed().as_secs_f64());
    Ok((summary, kept))
}

fn stats_l_radio(run: &Run<'_>, model: &Model) -> Result<f64, PhysicsError> {
    run.phys.core.l_radio_erg_s(model.m_core_g, model.age_s)
}
