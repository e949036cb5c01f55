//! The static model at a given base entropy: the guess solved by Newton (module doc, step 2).

use super::*;

/// A static model and what it took.
pub struct StaticModel {
    /// The model (age 0).
    pub model: Model,
    /// The converged system at the model.
    pub system: System,
    /// Newton iterations of the static solve.
    pub iterations: usize,
}

/// Builds the mesh and interpolates a shooting profile onto it.
pub(super) fn model_from_profile(
    set: &Setup<'_>,
    shot: &Shot,
    r_surf: f64,
    l: f64,
) -> Option<Model> {
    let n = set.controls.num_zones;
    let m_p = set.m_core_g + set.m_env_g;
    let m_atm = 4.0 * PI * r_surf.powi(4) * shot.ln_p_b.exp() / (G_CGS * m_p);
    let q0 = (set.controls.mesh_top_column_fraction * m_atm / set.m_env_g).clamp(1e-14, 1e-2);
    let mesh = MeshFunction::new(q0, set.controls.mesh_uniform_weight);
    let q = mesh.faces(n);
    let prof = &shot.profile;
    if prof.len() < 2 {
        return None;
    }
    let interp = |m_ext: f64| -> (f64, f64, f64) {
        let i = prof
            .partition_point(|p| p.m_ext < m_ext)
            .clamp(1, prof.len() - 1);
        let (a, b) = (&prof[i - 1], &prof[i]);
        let w = if b.m_ext > a.m_ext {
            ((m_ext - a.m_ext) / (b.m_ext - a.m_ext)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (
            a.r + w * (b.r - a.r),
            a.ln_p + w * (b.ln_p - a.ln_p),
            a.ln_t + w * (b.ln_t - a.ln_t),
        )
    };
    let mut dm = Vec::with_capacity(n);
    let mut ln_r = Vec::with_capacity(n);
    let mut ln_p = Vec::with_capacity(n);
    let mut ln_t = Vec::with_capacity(n);
    for k in 0..n {
        dm.push((q[k + 1] - q[k]) * set.m_env_g);
        let (rf, _, _) = interp(q[k] * set.m_env_g);
        ln_r.push(rf.max(set.r_core_cm * 1.0001).ln());
        let (_, lp, lt) = interp(0.5 * (q[k] + q[k + 1]) * set.m_env_g);
        ln_p.push(lp);
        ln_t.push(lt);
    }
    // Radii strictly decreasing inwards.
    for k in (0..n - 1).rev() {
        if ln_r[k] <= ln_r[k + 1] {
            ln_r[k] = ln_r[k + 1] + 1e-9;
        }
    }
    // dm must sum to M_env exactly; put the rounding into the deepest zone.
    let sum: f64 = dm.iter().sum();
    dm[n - 1] += set.m_env_g - sum;
    Some(Model {
        m_core_g: set.m_core_g,
        r_core_cm: set.r_core_cm,
        dm,
        ln_r,
        l: vec![l; n],
        ln_p,
        ln_t,
        age_s: 0.0,
    })
}

pub(super) fn static_settings(c: &Controls) -> NewtonSettings {
    NewtonSettings {
        max_iterations: c.static_max_iterations,
        tol_correction: c.newton_tol_correction,
        tol_residual: c.newton_tol_residual,
        max_dln: c.newton_max_dln,
    }
}

/// Why a static model at a given entropy does not exist.
#[derive(Debug)]
pub enum StaticFailure {
    /// No compact hydrostatic envelope below the radius limit (too hot or unbound).
    Unbound {
        /// The entropy tried [k_B/baryon].
        s_kb: f64,
    },
    /// The guess existed but Newton did not converge.
    NotConverged {
        /// The entropy tried [k_B/baryon].
        s_kb: f64,
        /// Description.
        reason: String,
    },
    /// A physics failure.
    Physics(PhysicsError),
}

/// The static model with base-zone entropy `s_kb` [k_B/baryon].
pub fn static_model_at_entropy(set: &Setup<'_>, s_kb: f64) -> Result<StaticModel, StaticFailure> {
    static_model_search(set, s_kb, None).0
}

/// [`static_model_at_entropy`] with the scan of the first shooting search started at
/// `hint` (see [`Start::CoreAbove`]). Also returns the radius found by that first search
/// (at the fixed first luminosity guess), a hint for hotter envelopes.
pub(super) fn static_model_search(
    set: &Setup<'_>,
    s_kb: f64,
    hint: Option<f64>,
) -> (Result<StaticModel, StaticFailure>, Option<f64>) {
    let mut r0 = None;
    let res = static_model_inner(set, s_kb, hint, &mut r0);
    (res, r0)
}

pub(super) fn static_model_inner(
    set: &Setup<'_>,
    s_kb: f64,
    hint: Option<f64>,
    r0: &mut Option<f64>,
) -> Result<StaticModel, StaticFailure> {
    let s_c = s_kb * S_UNIT;
    // Search radii up to the Hill limit; the tighter cap r_max_cm is applied by the
    // hottest-bound search to the converged model.
    let r_max = set.controls.initial_max_hill_fraction * set.r_hill_cm;
    // Luminosity guess: T_int = 100 K at twice the core radius, refined from the RCB.
    let mut l =
        4.0 * PI * (2.0 * set.r_core_cm).powi(2) * kelvin_api::constants::SIGMA_SB_CGS * 1e8;
    let mut r = f64::NAN;
    let mut shot = None;
    for it in 0..6 {
        let start = match (it, hint) {
            (0, None) => Start::Core,
            (0, Some(h)) => Start::CoreAbove(h),
            _ => Start::Near(r),
        };
        let found = find_radius(set, l, s_c, r_max, start).map_err(StaticFailure::Physics)?;
        let Some((rr, s)) = found else {
            return Err(StaticFailure::Unbound { s_kb });
        };
        if it == 0 {
            *r0 = Some(rr);
        }
        r = rr;
        let l_new = if s.l_rcb.is_finite() && s.l_rcb > 0.0 {
            s.l_rcb
        } else {
            l
        };
        let dl = (l_new / l).ln().clamp(-3.0, 3.0);
        shot = Some(s);
        if dl.abs() < 0.1 {
            break;
        }
        l *= dl.exp();
    }
    let Some(shot) = shot else {
        return Err(StaticFailure::Unbound { s_kb });
    };
    let model = model_from_profile(set, &shot, r, l).ok_or(StaticFailure::NotConverged {
        s_kb,
        reason: "shooting profile too short".into(),
    })?;
    solve_static(set, model, s_kb, s_c, l)
}

/// The photospheric (τ = 2/3) radius of a converged static model [cm].
pub fn photo_radius(sm: &StaticModel) -> f64 {
    sm.system.boundary.r_photo_cm
}
