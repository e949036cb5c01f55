//! Time-step control: the change ratio of a step against the targets, and the limits of Δt
//! for redos and retries.

use crate::controls::Controls;
use crate::model::Model;
use kelvin_api::constants::YEAR_S;

/// Δt at the start of a step at `age_s`: within `dt_max_yr` and `dt_max_age_fraction` of
/// the age (but not below `dt_initial_yr`).
pub(super) fn limit_at_start(c: &Controls, age_s: f64, dt: f64) -> f64 {
    let dt_cap = (c.dt_max_age_fraction * age_s).max(c.dt_initial_yr * YEAR_S);
    dt.min(c.dt_max_yr * YEAR_S).min(dt_cap)
}

/// Δt of a step from `age_s` that neither crosses the age at which mass loss starts (with
/// mass loss on) nor goes beyond the requested age `max_age_s`.
pub(super) fn limit_to_ages(
    c: &Controls,
    age_s: f64,
    max_age_s: f64,
    mass_loss_on: bool,
    mut dt: f64,
) -> f64 {
    // A step does not cross the age at which mass loss starts: the explicit Ṁ of the
    // first mass-loss step is then taken at that age, whatever the step control.
    let t_ml = c.mass_loss_start_yr * YEAR_S;
    if mass_loss_on && age_s < t_ml * (1.0 - 1e-12) && age_s + dt > t_ml {
        dt = t_ml - age_s;
    }
    // Not beyond the requested age.
    let remaining = max_age_s - age_s;
    if dt > remaining {
        dt = remaining;
    }
    dt
}

/// The factor of the next step's Δt after a step with change ratio `ratio`.
pub(super) fn growth(c: &Controls, ratio: f64) -> f64 {
    if ratio > 0.0 {
        (1.0 / ratio).sqrt().clamp(0.3, c.dt_max_growth)
    } else {
        c.dt_max_growth
    }
}

/// A redo whose change ratio stayed above this fraction of the previous redo's, although Δt
/// was cut to less than half, is accepted (the change does not scale with Δt).
pub(super) const REDO_INSENSITIVE_FRACTION: f64 = 0.5;

/// A step that fails at Δt below this fraction of the age is not retried further (the
/// equations are then dominated by round-off in T Δs/Δt).
pub(super) const DT_MIN_AGE_FRACTION: f64 = 1e-12;

/// The largest relative change between two models, in units of the targets (1 = on target).
///
/// ln T is compared at equal *exterior* mass M_p − m (measured from the surface of each
/// model), by linear interpolation in the old model. With mass loss the layers at fixed m
/// (from the centre) decompress as the overburden is removed — a quasi-static response to
/// the explicit Ṁ Δt, already limited by `dt_target_dm_env` — so comparing at fixed m would
/// make the time step track the mass removed, not the thermal evolution (this held Δt near
/// 1e6 yr for the whole mass-loss phase of the benchmark). The outermost 2 % of the
/// envelope mass, where mass removal and remeshing act, is left out.
///
/// The surface-luminosity change is relative to max(|L_old|, `l_floor`): L may pass through
/// zero (net inward heating through the surface under mass loss), where a purely relative
/// change is meaningless; `l_floor` is [`L_CHANGE_FLOOR_IRRADIATION`] of the absorbed
/// stellar luminosity, below which changes of L hardly move the boundary temperature.
pub(super) fn change_ratio(
    c: &Controls,
    old: &Model,
    new: &Model,
    dm_removed: f64,
    l_floor: f64,
) -> f64 {
    // Exterior mass of each zone centre.
    let ext = |m: &Model| -> Vec<f64> {
        let mut q = Vec::with_capacity(m.n());
        let mut acc = 0.0;
        for k in 0..m.n() {
            q.push(acc + 0.5 * m.dm[k]);
            acc += m.dm[k];
        }
        q
    };
    let qo = ext(old);
    let qn = ext(new);
    let q_cut = 2e-2 * new.m_env_g();
    let mut dlnt = 0.0_f64;
    let no = old.n();
    let mut j = 0usize; // old zone index with qo[j] <= q < qo[j+1]
    for k in 0..new.n() {
        let q = qn[k];
        if q < q_cut {
            continue;
        }
        while j + 1 < no && qo[j + 1] <= q {
            j += 1;
        }
        let t_old = if q <= qo[0] {
            old.ln_t[0]
        } else if j + 1 >= no {
            old.ln_t[no - 1]
        } else {
            let w = (q - qo[j]) / (qo[j + 1] - qo[j]);
            old.ln_t[j] + w * (old.ln_t[j + 1] - old.ln_t[j])
        };
        dlnt = dlnt.max((new.ln_t[k] - t_old).abs());
    }
    let dlnr = (old.ln_r[0] - new.ln_r[0]).abs();
    let dl = (old.l[0] - new.l[0]).abs() / old.l[0].abs().max(l_floor).max(1e-30);
    let dmenv = dm_removed / old.m_env_g();
    (dlnt / c.dt_target_dln_t)
        .max(dlnr / c.dt_target_dln_r)
        .max(dl / c.dt_target_dl)
        .max(dmenv / c.dt_target_dm_env)
}

/// Floor of the luminosity scale of the time-step control, as a fraction of the absorbed
/// stellar luminosity 4πR²σT_eq⁴ (see [`change_ratio`]): a change of L by 1 % of it moves
/// T_b⁴ by about 1 % of the irradiation term (Guillot 2010 eq. 49).
pub(super) const L_CHANGE_FLOOR_IRRADIATION: f64 = 1e-2;
