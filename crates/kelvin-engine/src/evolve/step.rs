//! One attempt at a step: mass removal, remeshing, Newton's start (the predictor), the
//! BDF2 (or backward-Euler) time derivative and the Newton solve.

use super::inputs::Run;
use super::orbit::f_bol;
use super::stop::StopReason;
use super::timestep::{change_ratio, L_CHANGE_FLOOR_IRRADIATION};
use crate::controls::TimeIntegrator;
use crate::error::PhysicsError;
use crate::model::Model;
use crate::physics::EscapeRate;
use crate::remesh;
use crate::solver::{self, Context, Mode, NewtonFailure, NewtonSettings, PlanetPhysics, System};
use kelvin_api::constants::SIGMA_SB_CGS;
use kelvin_api::irradiation::Irradiation;
use std::f64::consts::PI;

/// The outcome of one attempted step (MESA's protocol).
#[derive(Debug)]
pub enum StepOutcome {
    /// Accepted; go on.
    KeepGoing,
    /// Newton failed or a physics call failed: retry with a smaller dt.
    Retry(String),
    /// Converged but the changes were too large: redo with a smaller dt.
    Redo(f64),
    /// Stop.
    Terminate(StopReason),
}

/// An accepted attempt: the model, its structure, Newton iterations, mass removed, change
/// ratio, and the start-of-step entropies s⁰ mapped onto the new zones.
pub(super) type Attempt = (Model, System, usize, f64, f64, Vec<f64>);

/// Why an attempted step failed.
#[derive(Debug)]
pub(super) struct StepFailure {
    /// Description with the numbers.
    pub(super) msg: String,
    /// The failure was a microphysics component leaving its domain (EOS or opacity
    /// out of its tables, or the atmosphere integration failing), not the solver.
    pub(super) domain: bool,
}

impl StepFailure {
    fn numerical(msg: String) -> Self {
        Self { msg, domain: false }
    }

    fn physics(what: &str, e: &PhysicsError) -> Self {
        let domain = matches!(
            e,
            PhysicsError::Eos {
                source: kelvin_api::EosError::OutOfDomain { .. },
                ..
            } | PhysicsError::Opacity {
                source: kelvin_api::KapError::OutOfDomain { .. },
                ..
            } | PhysicsError::Boundary { .. }
        );
        Self {
            msg: format!("{what}: {e}"),
            domain,
        }
    }
}

/// Largest relative change of a face's L that [`predict`] extrapolates.
const PREDICTOR_MAX_DL_FRACTION: f64 = 0.3;

/// Largest Δt ratio over which [`predict`] extrapolates.
const PREDICTOR_MAX_DT_RATIO: f64 = 2.0;

/// Newton's start for a step without mass removal (with it, see
/// [`remesh::remap_to_exterior_mass`]): the change over the last accepted step (`before` →
/// `model`), scaled by the ratio of the time steps, added to the trial state (linear
/// extrapolation in time of ln r, ln T, L and ln P). Only where the remeshed
/// trial has as many zones as both models (zone k is then taken as the same zone; a remesh
/// that split and merged equally many is not told apart). Newton's converged result does
/// not depend on the guess, only its iteration count.
fn predict(trial: &mut Model, model: &Model, before: &Model, dt_ratio: f64) {
    let n = trial.n();
    if model.n() != n || before.n() != n || !(dt_ratio.is_finite() && dt_ratio > 0.0) {
        return;
    }
    let f = dt_ratio.min(PREDICTOR_MAX_DT_RATIO);
    for k in 0..n {
        trial.ln_r[k] += f * (model.ln_r[k] - before.ln_r[k]);
        trial.ln_t[k] += f * (model.ln_t[k] - before.ln_t[k]);
        // L only where it changes slowly: where it does not (the first years, L near zero
        // in an isothermal layer, where Newton's corrections of L are near-null directions),
        // an extrapolated L led Newton to states it accepted but could not continue from.
        let dl = f * (model.l[k] - before.l[k]);
        if dl.abs() < PREDICTOR_MAX_DL_FRACTION * model.l[k].abs() {
            trial.l[k] += dl;
        }
        trial.ln_p[k] += f * (model.ln_p[k] - before.ln_p[k]);
    }
}

/// Attempts the step of `dt` from `model` with the mass-loss rate `rate`: the new model, or
/// why it failed.
#[allow(clippy::too_many_arguments)]
pub(super) fn attempt_step(
    run: &Run<'_>,
    model: &Model,
    (s_prev, ds_prev): (&[f64], &[f64]),
    before: Option<&(Model, f64)>,
    sys: &System,
    dt: f64,
    rate: EscapeRate,
    comp: &kelvin_api::Composition,
    settings: &NewtonSettings,
    use_predictor: bool,
    spare: Option<System>,
) -> Result<Attempt, StepFailure> {
    // Newton starts from the extrapolated (or, after mass removal, the remapped) state
    // unless an attempt from it failed.
    let predictor = before.filter(|_| use_predictor);
    let c = run.controls;
    let phys = run.phys;
    let mut trial = model.clone();
    let mut sp = s_prev.to_vec();
    let mut dsp = ds_prev.to_vec();
    let mut removed = 0.0;
    if rate.mdot_g_s > 0.0 {
        removed = remesh::remove_mass(&mut trial, (&mut sp, &mut dsp), rate.mdot_g_s * dt);
        remesh::rebalance_pressure(&mut trial, sys.boundary.ln_p.exp());
    }
    remesh::remesh(
        &mut trial,
        (&mut sp, &mut dsp),
        phys,
        comp,
        sys.boundary.ln_p,
        sys.boundary.ln_t,
        c,
    );

    if removed > 0.0 && use_predictor {
        // The layers under the removed gas decompress: start from the old structure at
        // the same exterior mass, with radii that match its densities (a failed attempt
        // is retried from the zones' own states, as one from the predictor is).
        remesh::remap_to_exterior_mass(&mut trial, model);
        if let Some((before, dt_before)) = predictor {
            // And the last step's change at fixed exterior mass, extrapolated: 13–24 %
            // fewer Newton iterations for mass-losing tracks, the same histories to 1e-8.
            remesh::extrapolate_at_exterior_mass(
                &mut trial,
                model,
                before,
                (dt / *dt_before).min(PREDICTOR_MAX_DT_RATIO),
                PREDICTOR_MAX_DL_FRACTION,
            );
        }
        remesh::radii_from_densities(&mut trial, phys, comp);
    } else if let Some((before, dt_before)) = predictor {
        predict(&mut trial, model, before, dt / *dt_before);
    }
    let n = trial.n();
    trial.age_s = model.age_s + dt;
    let l_radio = phys
        .core
        .l_radio_erg_s(trial.m_core_g, trial.age_s)
        .map_err(|e| StepFailure::physics("core", &e))?;
    let fb = f_bol(phys, &run.orbit, trial.age_s).map_err(|e| StepFailure::physics("host", &e))?;
    let t_base_prev = model.ln_t[model.n() - 1].exp();
    // The time derivative, dy/dt ≈ (y − y*)/Δt_eff: y* = y⁰ and Δt_eff = Δt for backward
    // Euler; for variable-step BDF2 with ω = Δt/Δt⁻¹ (Hairer & Wanner 1996, §III.5),
    // dy/dt ≈ [(1+2ω)/(1+ω) (y − y⁰) − ω²/(1+ω) (y⁰ − y⁻¹)]/Δt, i.e.
    // y* = y⁰ + ω²/(1+2ω) (y⁰ − y⁻¹) and Δt_eff = Δt (1+ω)/(1+2ω).
    let (dt_eff, s_star, t_base_star) = match (c.time_integrator, before) {
        (TimeIntegrator::Bdf2, Some((old, dt_old))) => {
            let w = dt / dt_old;
            let a = w * w / (1.0 + 2.0 * w);
            let t_old = old.ln_t[old.n() - 1].exp();
            let s_star: Vec<f64> = sp.iter().zip(&dsp).map(|(s, d)| s + a * d).collect();
            (
                dt * (1.0 + w) / (1.0 + 2.0 * w),
                s_star,
                t_base_prev + a * (t_base_prev - t_old),
            )
        }
        _ => (dt, sp.clone(), t_base_prev),
    };
    let l_scale = model.l[0]
        .abs()
        .max(sys.l_core.abs())
        .max(l_radio.abs())
        .max(1e15);
    let ctx = Context {
        planet: PlanetPhysics {
            phys,
            comp,
            irradiation: Irradiation {
                f_bol_erg_cm2_s: fb,
                bond_albedo: run.spec.bond_albedo,
            },
        },
        age_s: trial.age_s,
        l_scale,
        mode: Mode::Evolve {
            dt_s: dt_eff,
            s_prev: &s_star,
            t_base_prev: t_base_star,
            cv_mcore: run.cv_mcore,
            l_radio,
        },
        boundary_guess: Some((sys.boundary.ln_p, sys.boundary.ln_t)),
    };
    debug_assert_eq!(sp.len(), n);
    match solver::newton_reusing(
        &ctx,
        &crate::mlt::Transport::from_controls(c),
        &mut trial,
        settings,
        spare,
    ) {
        Ok(mut res) => {
            solver::fill_photospheres(&ctx, &trial, &mut res.system)
                .map_err(|e| StepFailure::physics("photospheres", &e))?;
            // 4πR²σT_eq⁴: the stellar luminosity the planet absorbs and re-emits.
            let r = trial.r_surface_cm();
            let l_irr = 4.0 * PI * r * r * SIGMA_SB_CGS * res.system.boundary.t_eq_k.powi(4);
            let ratio = change_ratio(
                c,
                model,
                &trial,
                removed,
                L_CHANGE_FLOOR_IRRADIATION * l_irr,
            );
            Ok((trial, res.system, res.iterations, removed, ratio, sp))
        }
        Err(NewtonFailure::Physics(e)) => Err(StepFailure::physics("physics", &e)),
        Err(NewtonFailure::Singular(k)) => Err(StepFailure::numerical(format!(
            "singular Jacobian block at zone {}",
            k + 1
        ))),
        Err(NewtonFailure::NotConverged {
            residual,
            correction,
        }) => Err(StepFailure::numerical(format!(
            "Newton not converged (residual {residual:.3e}, correction {correction:.3e})"
        ))),
        Err(NewtonFailure::NonFinite) => Err(StepFailure::numerical(
            "non-finite Newton correction".into(),
        )),
    }
}
