//! Residuals, analytic Jacobian and Newton iteration of the Henyey scheme (ENGINE.md).
//!
//! Unknowns per zone k (surface k = 0): x_k = (ln r_k, L_k / L_s, ln P_k, ln T_k).
//! Equations per zone (rows of block k):
//! 0. mass conservation of zone k: 4πρ_k (r_k³ − r_{k+1}³) / (3 dm_k) − 1 = 0
//!    (Kippenhahn, Weigert & Weiss 2012, eq. 1.6 / 2.4 in mass form);
//! 1. energy of zone k: [L_k − L_{k+1} + dm_k T_k (s_k − s_k⁰)/Δt] / L_s = 0, backward Euler of
//!    ∂L/∂m = −T ∂s/∂t (KWW eq. 4.26 without nuclear terms);
//! 2. hydrostatic equilibrium at face k ≥ 1: P_{k−1}/P_k − 1 + G m_k d̄m_k / (4π r_k⁴ P_k) = 0
//!    (KWW eq. 2.17 differenced, d̄m_k = (dm_{k−1} + dm_k)/2);
//!    at k = 0: ln P_0 = ln(P_b + G M dm_0 / (8π r_0⁴)) (the half zone below the boundary);
//! 3. transport at face k ≥ 1: ln T_{k−1} − ln T_k − ∇_k (ln P_{k−1} − ln P_k) = 0 with
//!    ∇ = min(∇_rad, ∇_ad) (Schwarzschild), ∇_rad = 3κLP / (16π a c G m T⁴) (KWW eq. 5.28);
//!    at k = 0: ln T_0 = ln T_b.
//!
//! Inner boundary: r = R_core below zone n−1 and L = L_core = −c_v M_core (T_{n−1} − T⁰)/Δt +
//! L_radio (CR16 eq. 4, implicit).

use crate::blocktri::{self, Block, ZERO};
use crate::error::PhysicsError;
use crate::model::Model;
use crate::physics::{Boundary, BoundaryInput, Physics};
use kelvin_api::constants::{A_RAD_CGS, C_LIGHT_CGS, G_CGS, K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::Composition;
use std::f64::consts::PI;

/// Specific entropy unit k_B / m_u [erg g⁻¹ K⁻¹]: s_kb = s · m_u / k_B.
pub const S_UNIT: f64 = K_BOLTZMANN_CGS / M_U_CGS;

/// Thermodynamic and opacity state of one zone with partials in (ln P, ln T).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ZoneState {
    /// ln ρ.
    pub ln_rho: f64,
    /// ∂ ln ρ / ∂ ln P.
    pub dlnrho_dlnp: f64,
    /// ∂ ln ρ / ∂ ln T.
    pub dlnrho_dlnt: f64,
    /// s [erg g⁻¹ K⁻¹].
    pub s: f64,
    /// ∂ s / ∂ ln P.
    pub ds_dlnp: f64,
    /// ∂ s / ∂ ln T.
    pub ds_dlnt: f64,
    /// ∇_ad.
    pub grad_ad: f64,
    /// ∂ ∇_ad / ∂ ln P.
    pub dgad_dlnp: f64,
    /// ∂ ∇_ad / ∂ ln T.
    pub dgad_dlnt: f64,
    /// ln κ.
    pub ln_kap: f64,
    /// ∂ ln κ / ∂ ln P at constant T.
    pub dlnk_dlnp: f64,
    /// ∂ ln κ / ∂ ln T at constant P.
    pub dlnk_dlnt: f64,
    /// Specific internal energy u [erg g⁻¹].
    pub u: f64,
}

/// Evaluates EOS and opacity at one (ln P, ln T).
pub fn zone_state(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    ln_t: f64,
    zone: usize,
) -> Result<ZoneState, PhysicsError> {
    let st = phys
        .eos
        .eval_pt(comp, ln_p, ln_t)
        .map_err(|source| PhysicsError::Eos { zone, source })?;
    let kap = phys
        .opacity
        .kappa(comp, st.ln_rho.val, ln_t)
        .map_err(|source| PhysicsError::Opacity { zone, source })?;
    let z = ZoneState {
        ln_rho: st.ln_rho.val,
        dlnrho_dlnp: st.ln_rho.d_ln_p,
        dlnrho_dlnt: st.ln_rho.d_ln_t,
        s: st.s.val,
        ds_dlnp: st.s.d_ln_p,
        ds_dlnt: st.s.d_ln_t,
        grad_ad: st.grad_ad.val,
        dgad_dlnp: st.grad_ad.d_ln_p,
        dgad_dlnt: st.grad_ad.d_ln_t,
        ln_kap: kap.ln_kappa,
        dlnk_dlnp: kap.d_ln_kappa_d_ln_rho * st.ln_rho.d_ln_p,
        dlnk_dlnt: kap.d_ln_kappa_d_ln_t + kap.d_ln_kappa_d_ln_rho * st.ln_rho.d_ln_t,
        u: st.u.val,
    };
    let vals = [
        ("ln_rho", z.ln_rho),
        ("s", z.s),
        ("grad_ad", z.grad_ad),
        ("ln_kappa", z.ln_kap),
        ("d_ln_rho_d_ln_p", z.dlnrho_dlnp),
        ("d_s_d_ln_t", z.ds_dlnt),
    ];
    for (what, value) in vals {
        if !value.is_finite() {
            return Err(PhysicsError::BadValue {
                component: "eos/opacity",
                what,
                value,
            });
        }
    }
    Ok(z)
}

/// What the energy row of the base zone and the time derivative mean.
#[derive(Debug, Clone, Copy)]
pub enum Mode<'a> {
    /// Backward-Euler evolution step.
    Evolve {
        /// Δt [s].
        dt_s: f64,
        /// s⁰ of each zone at the start of the step.
        s_prev: &'a [f64],
        /// T of the base zone at the start of the step [K].
        t_base_prev: f64,
        /// c_v M_core [erg K⁻¹].
        cv_mcore: f64,
        /// L_radio at the end of the step [erg s⁻¹].
        l_radio: f64,
    },
    /// Static model with uniform L and the base-zone entropy fixed [erg g⁻¹ K⁻¹].
    StaticEntropy(f64),
    /// Static model with uniform L fixed [erg s⁻¹].
    StaticLuminosity(f64),
}

/// Everything fixed during one Newton solve.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    /// The physics.
    pub phys: &'a Physics,
    /// Envelope composition.
    pub comp: &'a Composition,
    /// Age at the end of the step [s].
    pub age_s: f64,
    /// Bolometric flux at the planet [erg cm⁻² s⁻¹].
    pub f_bol: f64,
    /// Bond albedo.
    pub albedo: f64,
    /// Luminosity scale L_s [erg s⁻¹].
    pub l_scale: f64,
    /// Equation mode.
    pub mode: Mode<'a>,
    /// Starting point (ln P_b, ln T_b) for the boundary solve.
    pub boundary_guess: Option<(f64, f64)>,
}

/// Per-face transport information (face k = top of zone k; face 0 = boundary).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FaceTransport {
    /// ∇_rad at the face.
    pub grad_rad: f64,
    /// ∇_ad at the face.
    pub grad_ad: f64,
    /// ∇ used.
    pub grad: f64,
    /// Convective (∇_rad > ∇_ad).
    pub convective: bool,
}

/// Residuals and Jacobian blocks of the whole system at one state.
pub struct System {
    /// Residuals per zone.
    pub f: Vec<[f64; 4]>,
    /// ∂F_k / ∂x_{k−1}.
    pub a: Vec<Block>,
    /// ∂F_k / ∂x_k.
    pub b: Vec<Block>,
    /// ∂F_k / ∂x_{k+1}.
    pub c: Vec<Block>,
    /// Zone states.
    pub zones: Vec<ZoneState>,
    /// Face transport (face 0 copies zone 0's gradients).
    pub faces: Vec<FaceTransport>,
    /// The outer boundary at this state.
    pub boundary: Boundary,
    /// L_core at this state [erg s⁻¹] (0 in static modes).
    pub l_core: f64,
}

/// Evaluates the outer boundary for a model state.
pub fn eval_boundary(
    ctx: &Context<'_>,
    l0: f64,
    r0: f64,
    m_total: f64,
) -> Result<Boundary, PhysicsError> {
    let bid = ctx.phys.boundary.id();
    if !(l0.is_finite() && l0 > 0.0) {
        return Err(PhysicsError::BadValue {
            component: bid,
            what: "surface luminosity L_1 (must be > 0 for the atmosphere)",
            value: l0,
        });
    }
    let input = BoundaryInput {
        l_erg_s: l0,
        r_cm: r0,
        m_g: m_total,
        age_s: ctx.age_s,
        f_bol_erg_cm2_s: ctx.f_bol,
        bond_albedo: ctx.albedo,
        guess: ctx.boundary_guess,
    };
    let b = ctx.phys.boundary.eval(
        &input,
        ctx.phys.eos.as_ref(),
        ctx.phys.opacity.as_ref(),
        ctx.comp,
    )?;
    for (what, value) in [
        ("ln_p", b.ln_p),
        ("ln_t", b.ln_t),
        ("d_ln_p_d_ln_l", b.d_ln_p_d_ln_l),
        ("d_ln_p_d_ln_r", b.d_ln_p_d_ln_r),
        ("d_ln_t_d_ln_l", b.d_ln_t_d_ln_l),
        ("d_ln_t_d_ln_r", b.d_ln_t_d_ln_r),
    ] {
        if !value.is_finite() {
            return Err(PhysicsError::BadValue {
                component: bid,
                what,
                value,
            });
        }
    }
    Ok(b)
}

/// Fills the photospheric levels (τ = 2/3, τ_v = 1) of a converged system's boundary.
pub fn fill_photospheres(
    ctx: &Context<'_>,
    model: &Model,
    sys: &mut System,
) -> Result<(), PhysicsError> {
    let input = BoundaryInput {
        l_erg_s: model.l[0],
        r_cm: model.ln_r[0].exp(),
        m_g: model.m_total_g(),
        age_s: ctx.age_s,
        f_bol_erg_cm2_s: ctx.f_bol,
        bond_albedo: ctx.albedo,
        guess: Some((sys.boundary.ln_p, sys.boundary.ln_t)),
    };
    let b = ctx.phys.boundary.photospheres(
        &input,
        &sys.boundary,
        ctx.phys.eos.as_ref(),
        ctx.phys.opacity.as_ref(),
        ctx.comp,
    )?;
    for (what, value) in [
        ("r_photo_cm", b.r_photo_cm),
        ("r_visible_cm", b.r_visible_cm),
        ("p_visible", b.p_visible),
        ("t_visible_k", b.t_visible_k),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(PhysicsError::BadValue {
                component: ctx.phys.boundary.id(),
                what,
                value,
            });
        }
    }
    sys.boundary = b;
    Ok(())
}

/// Assembles residuals and (if `jac`) the Jacobian at the model's state.
pub fn assemble(ctx: &Context<'_>, model: &Model, jac: bool) -> Result<System, PhysicsError> {
    let n = model.n();
    let m_face = model.m_face();
    let m_total = m_face[0];
    let ls = ctx.l_scale;
    let mut zones = Vec::with_capacity(n);
    for k in 0..n {
        zones.push(zone_state(
            ctx.phys,
            ctx.comp,
            model.ln_p[k],
            model.ln_t[k],
            k + 1,
        )?);
    }
    let r0 = model.ln_r[0].exp();
    let bnd = eval_boundary(ctx, model.l[0], r0, m_total)?;

    let mut f = vec![[0.0; 4]; n];
    let (mut a, mut b, mut c) = if jac {
        (vec![ZERO; n], vec![ZERO; n], vec![ZERO; n])
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let mut faces = vec![FaceTransport::default(); n];
    let ln_rc = model.r_core_cm.ln();
    let mut l_core = 0.0;

    for k in 0..n {
        let z = &zones[k];
        let rho = z.ln_rho.exp();
        let t = model.ln_t[k].exp();
        let dm = model.dm[k];

        // 0. Mass conservation.
        let ln_rb = if k + 1 < n { model.ln_r[k + 1] } else { ln_rc };
        let rb3 = (3.0 * ln_rb).exp();
        let rk3 = (3.0 * model.ln_r[k]).exp();
        let vol = rb3 * (3.0 * (model.ln_r[k] - ln_rb)).exp_m1();
        let x = 4.0 * PI * rho / (3.0 * dm);
        let f0 = x * vol - 1.0;
        f[k][0] = f0;
        if jac {
            b[k][0][0] = x * 3.0 * rk3;
            if k + 1 < n {
                c[k][0][0] = -x * 3.0 * rb3;
            }
            b[k][0][2] = (f0 + 1.0) * z.dlnrho_dlnp;
            b[k][0][3] = (f0 + 1.0) * z.dlnrho_dlnt;
        }

        // 1. Energy.
        match ctx.mode {
            Mode::Evolve {
                dt_s,
                s_prev,
                t_base_prev,
                cv_mcore,
                l_radio,
            } => {
                let l_below = if k + 1 < n {
                    model.l[k + 1]
                } else {
                    l_core = -cv_mcore * (t - t_base_prev) / dt_s + l_radio;
                    l_core
                };
                let ds = z.s - s_prev[k];
                f[k][1] = (model.l[k] - l_below + dm * t * ds / dt_s) / ls;
                if jac {
                    b[k][1][1] = 1.0;
                    if k + 1 < n {
                        c[k][1][1] = -1.0;
                    } else {
                        b[k][1][3] += cv_mcore * t / dt_s / ls;
                    }
                    b[k][1][2] = dm * t * z.ds_dlnp / dt_s / ls;
                    b[k][1][3] += dm * t * (ds + z.ds_dlnt) / dt_s / ls;
                }
            }
            Mode::StaticEntropy(s_target) => {
                if k + 1 < n {
                    f[k][1] = (model.l[k] - model.l[k + 1]) / ls;
                    if jac {
                        b[k][1][1] = 1.0;
                        c[k][1][1] = -1.0;
                    }
                } else {
                    f[k][1] = (z.s - s_target) / S_UNIT;
                    if jac {
                        b[k][1][2] = z.ds_dlnp / S_UNIT;
                        b[k][1][3] = z.ds_dlnt / S_UNIT;
                    }
                }
            }
            Mode::StaticLuminosity(l_target) => {
                if k + 1 < n {
                    f[k][1] = (model.l[k] - model.l[k + 1]) / ls;
                    if jac {
                        b[k][1][1] = 1.0;
                        c[k][1][1] = -1.0;
                    }
                } else {
                    f[k][1] = (model.l[k] - l_target) / ls;
                    if jac {
                        b[k][1][1] = 1.0;
                    }
                }
            }
        }

        let rk = model.ln_r[k].exp();
        if k == 0 {
            // 2. Outer boundary, pressure.
            let p_b = bnd.ln_p.exp();
            let dph = G_CGS * m_total * dm / (8.0 * PI * rk.powi(4));
            let xp = p_b + dph;
            f[0][2] = model.ln_p[0] - xp.ln();
            // 3. Outer boundary, temperature.
            f[0][3] = model.ln_t[0] - bnd.ln_t;
            if jac {
                b[0][2][2] = 1.0;
                b[0][2][1] = -(p_b / xp) * bnd.d_ln_p_d_ln_l * ls / model.l[0];
                b[0][2][0] = -(p_b * bnd.d_ln_p_d_ln_r - 4.0 * dph) / xp;
                b[0][3][3] = 1.0;
                b[0][3][1] = -bnd.d_ln_t_d_ln_l * ls / model.l[0];
                b[0][3][0] = -bnd.d_ln_t_d_ln_r;
            }
            faces[0] = FaceTransport {
                grad_rad: f64::NAN,
                grad_ad: z.grad_ad,
                grad: f64::NAN,
                convective: false,
            };
        } else {
            let zu = &zones[k - 1];
            // 2. Hydrostatic equilibrium at face k.
            let ratio = (model.ln_p[k - 1] - model.ln_p[k]).exp();
            let pk = model.ln_p[k].exp();
            let dmbar = 0.5 * (model.dm[k - 1] + dm);
            let grav = G_CGS * m_face[k] * dmbar / (4.0 * PI * rk.powi(4) * pk);
            f[k][2] = ratio - 1.0 + grav;
            if jac {
                a[k][2][2] = ratio;
                b[k][2][2] = -ratio - grav;
                b[k][2][0] = -4.0 * grav;
            }
            // 3. Transport at face k.
            let ln_p_f = 0.5 * (model.ln_p[k - 1] + model.ln_p[k]);
            let ln_t_f = 0.5 * (model.ln_t[k - 1] + model.ln_t[k]);
            let ln_k_f = 0.5 * (zu.ln_kap + z.ln_kap);
            let c_rad = 3.0 * (ln_k_f + ln_p_f - 4.0 * ln_t_f).exp()
                / (16.0 * PI * A_RAD_CGS * C_LIGHT_CGS * G_CGS * m_face[k]);
            let grad_rad = c_rad * model.l[k];
            let gad = 0.5 * (zu.grad_ad + z.grad_ad);
            let dlnp = model.ln_p[k - 1] - model.ln_p[k];
            let convective = grad_rad > gad;
            // Partials of ∇ with respect to (ln P_{k−1}, ln T_{k−1}, ln P_k, ln T_k, L_k/L_s).
            let (grad, g_pu, g_tu, g_p, g_t, g_l) = if convective {
                (
                    gad,
                    0.5 * zu.dgad_dlnp,
                    0.5 * zu.dgad_dlnt,
                    0.5 * z.dgad_dlnp,
                    0.5 * z.dgad_dlnt,
                    0.0,
                )
            } else {
                (
                    grad_rad,
                    grad_rad * 0.5 * (zu.dlnk_dlnp + 1.0),
                    grad_rad * 0.5 * (zu.dlnk_dlnt - 4.0),
                    grad_rad * 0.5 * (z.dlnk_dlnp + 1.0),
                    grad_rad * 0.5 * (z.dlnk_dlnt - 4.0),
                    c_rad * ls,
                )
            };
            f[k][3] = model.ln_t[k - 1] - model.ln_t[k] - grad * dlnp;
            if jac {
                a[k][3][3] = 1.0 - g_tu * dlnp;
                a[k][3][2] = -grad - g_pu * dlnp;
                b[k][3][3] = -1.0 - g_t * dlnp;
                b[k][3][2] = grad - g_p * dlnp;
                b[k][3][1] = -g_l * dlnp;
            }
            faces[k] = FaceTransport {
                grad_rad,
                grad_ad: gad,
                grad,
                convective,
            };
        }
    }
    Ok(System {
        f,
        a,
        b,
        c,
        zones,
        faces,
        boundary: bnd,
        l_core,
    })
}

/// Why a Newton solve did not converge.
#[derive(Debug)]
pub enum NewtonFailure {
    /// A physics component failed at a trial state.
    Physics(PhysicsError),
    /// The Jacobian had a singular pivot block at this zone.
    Singular(usize),
    /// No convergence within the iteration budget.
    NotConverged {
        /// Largest residual at the last iteration.
        residual: f64,
        /// Largest correction at the last iteration.
        correction: f64,
    },
    /// A non-finite correction.
    NonFinite,
}

/// Result of a converged Newton solve.
pub struct NewtonResult {
    /// Iterations used.
    pub iterations: usize,
    /// The system at the converged state.
    pub system: System,
}

/// Newton tolerances and limits.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// Largest iterations.
    pub max_iterations: usize,
    /// Correction tolerance.
    pub tol_correction: f64,
    /// Residual tolerance.
    pub tol_residual: f64,
    /// Largest Δ ln per iteration.
    pub max_dln: f64,
}

/// Solves the system for `model` in place by damped Newton iteration. On failure the model
/// holds the last iterate (callers keep their own copy to retry from).
pub fn newton(
    ctx: &Context<'_>,
    model: &mut Model,
    set: &NewtonSettings,
) -> Result<NewtonResult, NewtonFailure> {
    let n = model.n();
    let ls = ctx.l_scale;
    let mut last_corr = f64::INFINITY;
    let mut last_res = f64::INFINITY;
    for iter in 0..=set.max_iterations {
        let sys = assemble(ctx, model, true).map_err(NewtonFailure::Physics)?;
        let res = sys
            .f
            .iter()
            .flat_map(|r| r.iter())
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        if !res.is_finite() {
            return Err(NewtonFailure::NonFinite);
        }
        // Converged: both small; or one small and the other within its square root (the
        // quadratic phase); or both within their square roots while the residual no longer
        // decreases (the round-off floor of the tables, e.g. T Δs/Δt at tiny Δt).
        let floor = iter >= 2
            && res < set.tol_residual.sqrt()
            && last_corr < set.tol_correction.sqrt()
            && res > 0.5 * last_res;
        if (res < set.tol_residual && last_corr < set.tol_correction.sqrt())
            || (last_corr < set.tol_correction && res < set.tol_residual.sqrt())
            || floor
        {
            return Ok(NewtonResult {
                iterations: iter,
                system: sys,
            });
        }
        if iter == set.max_iterations {
            break;
        }
        last_res = res;
        let mut d: Vec<[f64; 4]> = sys.f.iter().map(|r| [-r[0], -r[1], -r[2], -r[3]]).collect();
        blocktri::solve(&sys.a, &sys.b, &sys.c, &mut d).map_err(NewtonFailure::Singular)?;
        // Damping: keep every log correction within max_dln, and L changes within half of
        // max(|L|, L_s).
        let mut alpha: f64 = 1.0;
        let mut corr = 0.0_f64;
        for k in 0..n {
            for (i, dv) in d[k].iter().enumerate() {
                if !dv.is_finite() {
                    return Err(NewtonFailure::NonFinite);
                }
                let lim = if i == 1 {
                    0.5 * (model.l[k].abs() / ls).max(1.0)
                } else {
                    set.max_dln
                };
                let mag = if i == 1 {
                    dv.abs() / (model.l[k].abs() / ls).max(1e-3)
                } else {
                    dv.abs()
                };
                corr = corr.max(if i == 1 { dv.abs() } else { mag });
                if dv.abs() > lim {
                    alpha = alpha.min(lim / dv.abs());
                }
            }
        }
        for k in 0..n {
            model.ln_r[k] += alpha * d[k][0];
            model.l[k] += alpha * d[k][1] * ls;
            model.ln_p[k] += alpha * d[k][2];
            model.ln_t[k] += alpha * d[k][3];
        }
        last_corr = corr;
        // Radii must stay ordered above the core.
        if model.ln_r[n - 1] <= model.r_core_cm.ln() {
            return Err(NewtonFailure::NotConverged {
                residual: res,
                correction: corr,
            });
        }
    }
    Err(NewtonFailure::NotConverged {
        residual: last_res,
        correction: last_corr,
    })
}
