//! Residuals, analytic Jacobian and Newton iteration of the Henyey scheme (Henyey, Forbes &
//! Gould 1964; Kippenhahn, Weigert & Weiss 2012, ch. 12).
//!
//! Unknowns per zone k (surface k = 0): x_k = (ln r_k, L_k / L_s, ln P_k, ln T_k).
//! Equations per zone (rows of block k):
//! 0. mass conservation of zone k: 4πρ_k (r_k³ − r_{k+1}³) / (3 dm_k) − 1 = 0
//!    (Kippenhahn, Weigert & Weiss 2012, eq. 1.6 / 2.4 in mass form);
//! 1. energy of zone k: [L_k − L_{k+1} + dm_k T_k (s_k − s_k*)/Δt_eff] / L_s = 0, the time
//!    discretisation of ∂L/∂m = −T ∂s/∂t (KWW eq. 4.26 without nuclear terms): backward
//!    Euler (s* = s⁰, Δt_eff = Δt) or variable-step BDF2 (s*, Δt_eff from the last two
//!    steps, see `evolve::attempt_step`);
//! 2. hydrostatic equilibrium at face k ≥ 1: P_{k−1}/P_k − 1 + G m_k d̄m_k / (4π r_k⁴ P_k) = 0
//!    (KWW eq. 2.17 differenced, d̄m_k = (dm_{k−1} + dm_k)/2);
//!    at k = 0: ln P_0 = ln(P_b + G M dm_0 / (8π r_0⁴)) (the half zone below the boundary);
//! 3. transport at face k ≥ 1: ln T_{k−1} − ln T_k − ∇_k (ln P_{k−1} − ln P_k) = 0 with
//!    ∇ = min(∇_rad, ∇_ad) (Schwarzschild), ∇_rad = 3κLP / (16π a c G m T⁴) (KWW eq. 5.28);
//!    at k = 0: ln T_0 = ln T_b. With [`Convection::Mlt`] the convective ∇ comes from
//!    mixing-length theory instead ([`crate::mlt`], KWW eq. 7.18), through [`assemble_with`]
//!    and [`newton_with`].
//!
//! Inner boundary: r = R_core below zone n−1 and L = L_core = −c_v M_core (T_{n−1} − T⁰)/Δt +
//! L_radio (CR16 eq. 4, implicit).

use crate::blocktri::{self, Block, ZERO};
use crate::error::PhysicsError;
use crate::mlt::{self, Convection, Transport};
use crate::model::Model;
use crate::physics::{Boundary, BoundaryInput, Physics};
use kelvin_api::constants::{A_RAD_CGS, C_LIGHT_CGS, G_CGS, K_BOLTZMANN_CGS, M_U_CGS};
use kelvin_api::irradiation::Irradiation;
use kelvin_api::Composition;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Specific entropy unit k_B / m_u [erg g⁻¹ K⁻¹]: s_kb = s · m_u / k_B.
pub const S_UNIT: f64 = K_BOLTZMANN_CGS / M_U_CGS;

/// Thermodynamic and opacity state of one zone with partials in (ln P, ln T).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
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
    /// Specific heat at constant pressure c_P [erg g⁻¹ K⁻¹] (the EOS value; no partials).
    pub cp: f64,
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
        .kappa_without_fraction(comp, st.ln_rho.val, ln_t)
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
        cp: st.cp,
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
    /// Evolution step with dy/dt ≈ (y − y*)/Δt_eff: backward Euler (y* = y⁰, Δt_eff = Δt), or
    /// BDF2 through its effective start and step (`evolve::attempt_step`).
    Evolve {
        /// Δt_eff [s].
        dt_s: f64,
        /// The effective start s* of each zone (s⁰ for backward Euler).
        s_prev: &'a [f64],
        /// The effective start T* of the base zone (its T⁰ for backward Euler) [K].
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
    /// Bolometric flux at the planet and Bond albedo.
    pub irradiation: Irradiation,
    /// Luminosity scale L_s [erg s⁻¹].
    pub l_scale: f64,
    /// Equation mode.
    pub mode: Mode<'a>,
    /// Starting point (ln P_b, ln T_b) for the boundary solve.
    pub boundary_guess: Option<(f64, f64)>,
}

/// Per-face transport information (face k = top of zone k; face 0 = boundary).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct FaceTransport {
    /// ∇_rad at the face.
    pub grad_rad: f64,
    /// ∇_ad at the face.
    pub grad_ad: f64,
    /// ∇ used.
    pub grad: f64,
    /// Convective (∇_rad > ∇_ad).
    pub convective: bool,
    /// ∂∇_rad/∂L at the face [(erg s⁻¹)⁻¹] (∇_rad = this × L; KWW eq. 5.28). 0 at face 0.
    pub grad_rad_per_l: f64,
    /// The MLT efficiency parameter U of KWW eq. 7.12 at a convective face with
    /// [`Convection::Mlt`]; 0 otherwise.
    pub u_mlt: f64,
}

/// Residuals and Jacobian blocks of the whole system at one state.
///
/// Serialised (for [`crate::Checkpoint`]) without the residuals, the Jacobian and the
/// energy floor (`f`, `a`, `b`, `c`, `e_floor`), which every assembly recomputes: a
/// deserialised system has them empty.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct System {
    /// Residuals per zone.
    #[serde(skip)]
    pub f: Vec<[f64; 4]>,
    /// ∂F_k / ∂x_{k−1}.
    #[serde(skip)]
    pub a: Vec<Block>,
    /// ∂F_k / ∂x_k.
    #[serde(skip)]
    pub b: Vec<Block>,
    /// ∂F_k / ∂x_{k+1}.
    #[serde(skip)]
    pub c: Vec<Block>,
    /// Zone states.
    pub zones: Vec<ZoneState>,
    /// Face transport (face 0 copies zone 0's gradients).
    pub faces: Vec<FaceTransport>,
    /// The outer boundary at this state.
    pub boundary: Boundary,
    /// L_core at this state [erg s⁻¹] (0 in static modes).
    pub l_core: f64,
    /// Round-off floor of each zone's energy residual (row 1), in the residual's units:
    /// [`ENERGY_FLOOR_ULPS`] · ε · (|L_k| + |L_{k+1}| + dm T (|s| + |∂s/∂ln T| |ln T| +
    /// |∂s/∂ln P| |ln P|)/Δt [+ c_v M_core T |ln T|/Δt at the base]) / L_s. At small Δt the
    /// energy row is a small difference of terms ∝ 1/Δt, and no iterate can
    /// bring it below this; Newton's convergence test discounts it (empty in static modes).
    #[serde(skip)]
    pub e_floor: Vec<f64>,
}

/// Multiple of the double-precision ε in the energy-row round-off floor
/// ([`System::e_floor`]): the row sums a handful of terms, each evaluated through table
/// interpolation that loses a few bits.
pub const ENERGY_FLOOR_ULPS: f64 = 64.0;

/// Evaluates the outer boundary for a model state.
pub fn eval_boundary(
    ctx: &Context<'_>,
    l0: f64,
    r0: f64,
    m_total: f64,
) -> Result<Boundary, PhysicsError> {
    let bid = ctx.phys.boundary.id();
    // L_1 may be of either sign: L_1 < 0 is a net inward flux through the surface (see
    // `BoundaryInput::l_erg_s`); the boundary reports where T⁴ ≤ 0 makes that impossible.
    if !l0.is_finite() {
        return Err(PhysicsError::BadValue {
            component: bid,
            what: "surface luminosity L_1",
            value: l0,
        });
    }
    let input = BoundaryInput {
        l_erg_s: l0,
        r_cm: r0,
        m_g: m_total,
        age_s: ctx.age_s,
        irradiation: ctx.irradiation,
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
        ("d_ln_p_d_l", b.d_ln_p_d_l),
        ("d_ln_p_d_ln_r", b.d_ln_p_d_ln_r),
        ("d_ln_t_d_l", b.d_ln_t_d_l),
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
        irradiation: ctx.irradiation,
        guess: Some((sys.boundary.ln_p, sys.boundary.ln_t)),
    };
    let mut b = ctx.phys.boundary.photospheres(
        &input,
        &sys.boundary,
        ctx.phys.eos.as_ref(),
        ctx.phys.opacity.as_ref(),
        ctx.comp,
    )?;
    if (b.r_visible_cm.is_nan() || b.t_visible_k.is_nan()) && b.p_visible > b.ln_p.exp() {
        if let Some((r, t)) = interior_level(model, b.ln_p, b.ln_t, b.p_visible.ln()) {
            b.r_visible_cm = r;
            b.t_visible_k = t;
        }
    }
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

/// Radius [cm] and temperature [K] of the envelope model at pressure `ln_p_target` below
/// the boundary (ln P_b, ln T_b at r = R): linear in ln P between the boundary and the zone
/// centres (radius of a zone centre: the cube-root mean of its faces' r³). `None` beyond
/// the base zone's centre.
fn interior_level(model: &Model, ln_p_b: f64, ln_t_b: f64, ln_p_target: f64) -> Option<(f64, f64)> {
    let n = model.n();
    let r_centre = |k: usize| -> f64 {
        let top = (3.0 * model.ln_r[k]).exp();
        let bot = if k + 1 < n {
            (3.0 * model.ln_r[k + 1]).exp()
        } else {
            model.r_core_cm.powi(3)
        };
        (0.5 * (top + bot)).cbrt()
    };
    let (mut p0, mut r0, mut t0) = (ln_p_b, model.ln_r[0].exp(), ln_t_b);
    for k in 0..n {
        let (p1, r1, t1) = (model.ln_p[k], r_centre(k), model.ln_t[k]);
        if ln_p_target <= p1 && p1 > p0 {
            let w = ((ln_p_target - p0) / (p1 - p0)).clamp(0.0, 1.0);
            return Some((r0 + w * (r1 - r0), (t0 + w * (t1 - t0)).exp()));
        }
        (p0, r0, t0) = (p1, r1, t1);
    }
    None
}

/// Assembles residuals and (if `jac`) the Jacobian at the model's state, with the default
/// transport ([`Transport::default`]: adiabatic convection).
pub fn assemble(ctx: &Context<'_>, model: &Model, jac: bool) -> Result<System, PhysicsError> {
    assemble_with(ctx, &Transport::default(), model, jac)
}

/// Relative step in ln P and ln T of the central differences that give the partials of
/// ln c_P and ln δ for the MLT parameter U (the EOS carries c_P and δ = −∂ln ρ/∂ln T
/// without their own partials). The tables are bicubic Hermite (C¹), so c_P and δ are
/// continuous and piecewise smooth; 1e-4 keeps the truncation error ~1e-8 of a cell
/// (cells are ≥ 0.05 dex wide) while far above round-off.
pub const MLT_FD_STEP: f64 = 1e-4;

/// ln(c_P δ^{1/2}) at (ln P, ln T), or `None` where c_P or δ is not positive.
fn ln_cp_sqrt_delta(ctx: &Context<'_>, ln_p: f64, ln_t: f64) -> Option<f64> {
    let st = ctx.phys.eos.eval_pt(ctx.comp, ln_p, ln_t).ok()?;
    let delta = -st.ln_rho.d_ln_t;
    if st.cp > 0.0 && delta > 0.0 && st.cp.is_finite() && delta.is_finite() {
        Some(st.cp.ln() + 0.5 * delta.ln())
    } else {
        None
    }
}

/// Below this size of the U-term of a transport row's Jacobian, |∂∇/∂U · U · Δln P|, the
/// partials of ln(c_P δ^{1/2}) (four extra EOS calls per zone) are not computed and taken
/// as 0: the row's Jacobian entries (of order 1) then err by less than this times
/// |∂ ln(c_P δ^{1/2})/∂ ln(P, T)| (order 1), which slows Newton's quadratic convergence by
/// a contraction of that size per iteration and never changes the solution. With U ≪ 1,
/// ∂∇/∂U · U ≈ (2/3)(∇ − ∇_ad): that is the efficiently convecting interior, which in
/// sub-Neptune envelopes is nearly all of it (∇ − ∇_ad ~ 1e-8–1e-7 below the RCB).
pub const MLT_FD_MIN_SENSITIVITY: f64 = 1e-6;

/// ln(c_P δ^{1/2}) of a zone (`None` where c_P or δ is not positive).
fn mlt_zone_q(z: &ZoneState) -> Option<f64> {
    let delta = -z.dlnrho_dlnt;
    if z.cp > 0.0 && delta > 0.0 && z.cp.is_finite() && delta.is_finite() {
        Some(z.cp.ln() + 0.5 * delta.ln())
    } else {
        None
    }
}

/// Partials of ln(c_P δ^{1/2}) = `q` in (ln P, ln T) at a zone by central differences of
/// [`MLT_FD_STEP`] (one-sided where a neighbour point is off the table; 0 if both are).
fn mlt_zone_dq(ctx: &Context<'_>, q: f64, ln_p: f64, ln_t: f64) -> (f64, f64) {
    let h = MLT_FD_STEP;
    let diff = |plus: Option<f64>, minus: Option<f64>| -> f64 {
        match (plus, minus) {
            (Some(a), Some(b)) => (a - b) / (2.0 * h),
            (Some(a), None) => (a - q) / h,
            (None, Some(b)) => (q - b) / h,
            (None, None) => 0.0,
        }
    };
    let dq_dlnp = diff(
        ln_cp_sqrt_delta(ctx, ln_p + h, ln_t),
        ln_cp_sqrt_delta(ctx, ln_p - h, ln_t),
    );
    let dq_dlnt = diff(
        ln_cp_sqrt_delta(ctx, ln_p, ln_t + h),
        ln_cp_sqrt_delta(ctx, ln_p, ln_t - h),
    );
    (dq_dlnp, dq_dlnt)
}

/// Assembles residuals and (if `jac`) the Jacobian at the model's state with the given
/// transport prescription.
pub fn assemble_with(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &Model,
    jac: bool,
) -> Result<System, PhysicsError> {
    assemble_reusing(ctx, transport, model, jac, None)
}

/// A vector of `n` copies of `fill`, in `spare`'s allocation when there is one.
fn refill<T: Clone>(spare: Option<&mut Vec<T>>, n: usize, fill: T) -> Vec<T> {
    match spare {
        Some(v) => {
            let mut v = std::mem::take(v);
            v.clear();
            v.resize(n, fill);
            v
        }
        None => vec![fill; n],
    }
}

/// [`assemble_with`], filling the vectors of a previous system (`spare`, e.g. the last
/// Newton iterate's) instead of allocating new ones: the same numbers, without the
/// allocation, zeroing and page faults of five model-sized vectors per iteration.
pub fn assemble_reusing(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &Model,
    jac: bool,
    mut spare: Option<System>,
) -> Result<System, PhysicsError> {
    let n = model.n();
    let m_face = model.m_face();
    let m_total = m_face[0];
    let ls = ctx.l_scale;
    let mut zones = match spare.as_mut() {
        Some(sp) => {
            let mut z = std::mem::take(&mut sp.zones);
            z.clear();
            z
        }
        None => Vec::with_capacity(n),
    };
    for k in 0..n {
        zones.push(zone_state(
            ctx.phys,
            ctx.comp,
            model.ln_p[k],
            model.ln_t[k],
            k + 1,
        )?);
    }
    // MLT: ln(c_P δ^{1/2}) per zone (None: U is taken as 0 at its faces, i.e. efficient
    // convection, where the EOS gives no positive c_P or δ); its partials are computed
    // where a face needs them (see `MLT_FD_MIN_SENSITIVITY`) and cached.
    let mlt_on = transport.convection == Convection::Mlt;
    let mlt_q: Vec<Option<f64>> = if mlt_on {
        zones.iter().map(mlt_zone_q).collect()
    } else {
        Vec::new()
    };
    let mut mlt_dq: Vec<Option<(f64, f64)>> = vec![None; mlt_q.len()];
    let ln_u_const = mlt::ln_u_constant(transport.mlt_alpha);
    let r0 = model.ln_r[0].exp();
    let bnd = eval_boundary(ctx, model.l[0], r0, m_total)?;

    let mut f = refill(spare.as_mut().map(|sp| &mut sp.f), n, [0.0; 4]);
    let (mut a, mut b, mut c) = if jac {
        (
            refill(spare.as_mut().map(|sp| &mut sp.a), n, ZERO),
            refill(spare.as_mut().map(|sp| &mut sp.b), n, ZERO),
            refill(spare.as_mut().map(|sp| &mut sp.c), n, ZERO),
        )
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let mut faces = refill(
        spare.as_mut().map(|sp| &mut sp.faces),
        n,
        FaceTransport::default(),
    );
    let ln_rc = model.r_core_cm.ln();
    let mut l_core = 0.0;
    let mut e_floor = refill(spare.as_mut().map(|sp| &mut sp.e_floor), 0, 0.0);

    // r of face k, carried from the zone above (the bottom face of zone k is the top of k+1).
    let mut rk = model.ln_r[0].exp();
    for k in 0..n {
        let z = &zones[k];
        let rho = z.ln_rho.exp();
        let t = model.ln_t[k].exp();
        let dm = model.dm[k];

        // 0. Mass conservation.
        let ln_rb = if k + 1 < n { model.ln_r[k + 1] } else { ln_rc };
        let rb = ln_rb.exp();
        let rb3 = rb * rb * rb;
        let rk3 = rk * rk * rk;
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
                let mut big = model.l[k].abs()
                    + l_below.abs()
                    + dm * t
                        * (z.s.abs()
                            + z.ds_dlnt.abs() * model.ln_t[k].abs()
                            + z.ds_dlnp.abs() * model.ln_p[k].abs())
                        / dt_s;
                if k + 1 == n {
                    big += cv_mcore * t * (1.0 + model.ln_t[k].abs()) / dt_s;
                }
                e_floor.push(ENERGY_FLOOR_ULPS * f64::EPSILON * big / ls);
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
                // Unknown 1 is L_0/L_s: ∂/∂(L_0/L_s) = L_s ∂/∂L (regular at L_0 = 0).
                b[0][2][1] = -(p_b / xp) * bnd.d_ln_p_d_l * ls;
                b[0][2][0] = -(p_b * bnd.d_ln_p_d_ln_r - 4.0 * dph) / xp;
                b[0][3][3] = 1.0;
                b[0][3][1] = -bnd.d_ln_t_d_l * ls;
                b[0][3][0] = -bnd.d_ln_t_d_ln_r;
            }
            faces[0] = FaceTransport {
                grad_rad: f64::NAN,
                grad_ad: z.grad_ad,
                grad: f64::NAN,
                convective: false,
                grad_rad_per_l: 0.0,
                u_mlt: 0.0,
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
            // Partials of ∇ with respect to (ln P_{k−1}, ln T_{k−1}, ln P_k, ln T_k, L_k/L_s):
            // of ∇_ad …
            let p_ad = [
                0.5 * zu.dgad_dlnp,
                0.5 * zu.dgad_dlnt,
                0.5 * z.dgad_dlnp,
                0.5 * z.dgad_dlnt,
                0.0,
            ];
            // … and of ∇_rad (KWW eq. 5.28: ∇_rad ∝ κ L P / (m T⁴)).
            let p_rad = [
                grad_rad * 0.5 * (zu.dlnk_dlnp + 1.0),
                grad_rad * 0.5 * (zu.dlnk_dlnt - 4.0),
                grad_rad * 0.5 * (z.dlnk_dlnp + 1.0),
                grad_rad * 0.5 * (z.dlnk_dlnt - 4.0),
                c_rad * ls,
            ];
            let mut u_mlt = 0.0;
            let (grad, dg) = if mlt_on {
                // ∇ also depends on ln r_k, through g in U (the sixth partial).
                let p_rad6 = [p_rad[0], p_rad[1], p_rad[2], p_rad[3], p_rad[4], 0.0];
                if !convective {
                    (grad_rad, p_rad6)
                } else {
                    // U of KWW eq. 7.12 at the face: ln U = ln(3√8 ac/α²) + 3 ln T + ln g
                    // − ln κ − ½ ln ρ − (3/2) ln P − ln(c_P δ^{1/2}), g = G m_k / r_k²,
                    // every face quantity the mean of its zones' logarithms.
                    let (ln_u, mut dln_u) = match (mlt_q[k - 1], mlt_q[k]) {
                        (Some(qu), Some(q)) => {
                            let ln_rho_f = 0.5 * (zu.ln_rho + z.ln_rho);
                            let ln_g = (G_CGS * m_face[k]).ln() - 2.0 * model.ln_r[k];
                            let ln_u = ln_u_const + 3.0 * ln_t_f + ln_g
                                - ln_k_f
                                - 0.5 * ln_rho_f
                                - 1.5 * ln_p_f
                                - 0.5 * (qu + q);
                            // Without the ln(c_P δ^{1/2}) partials (added below).
                            let d = [
                                0.5 * (-zu.dlnk_dlnp - 0.5 * zu.dlnrho_dlnp - 1.5),
                                0.5 * (3.0 - zu.dlnk_dlnt - 0.5 * zu.dlnrho_dlnt),
                                0.5 * (-z.dlnk_dlnp - 0.5 * z.dlnrho_dlnp - 1.5),
                                0.5 * (3.0 - z.dlnk_dlnt - 0.5 * z.dlnrho_dlnt),
                                0.0,
                                -2.0,
                            ];
                            (ln_u, d)
                        }
                        _ => (f64::NEG_INFINITY, [0.0; 6]),
                    };
                    let u = ln_u.exp();
                    u_mlt = u;
                    let sol = mlt::mlt_gradient(gad, grad_rad - gad, u);
                    if jac && (sol.dgrad_du * u * dlnp).abs() > MLT_FD_MIN_SENSITIVITY {
                        for zone in [k - 1, k] {
                            if let (Some(q), None) = (mlt_q[zone], mlt_dq[zone]) {
                                mlt_dq[zone] =
                                    Some(mlt_zone_dq(ctx, q, model.ln_p[zone], model.ln_t[zone]));
                            }
                        }
                        for (j, zone) in [(0, k - 1), (2, k)] {
                            if let Some((dq_p, dq_t)) = mlt_dq[zone] {
                                dln_u[j] -= 0.5 * dq_p;
                                dln_u[j + 1] -= 0.5 * dq_t;
                            }
                        }
                    }
                    let mut d = [0.0; 6];
                    for i in 0..6 {
                        let pa = if i < 5 { p_ad[i] } else { 0.0 };
                        // d∇ = d∇_ad + (∂∇/∂W)(d∇_rad − d∇_ad) + (∂∇/∂U) U d ln U.
                        d[i] = pa + sol.dgrad_dw * (p_rad6[i] - pa) + sol.dgrad_du * u * dln_u[i];
                    }
                    (sol.grad, d)
                }
            } else {
                let (g, d5) = schwarzschild_gradient(grad_rad, gad, &p_rad, &p_ad);
                (g, [d5[0], d5[1], d5[2], d5[3], d5[4], 0.0])
            };
            let [g_pu, g_tu, g_p, g_t, g_l, g_r] = dg;
            f[k][3] = model.ln_t[k - 1] - model.ln_t[k] - grad * dlnp;
            if jac {
                a[k][3][3] = 1.0 - g_tu * dlnp;
                a[k][3][2] = -grad - g_pu * dlnp;
                b[k][3][3] = -1.0 - g_t * dlnp;
                b[k][3][2] = grad - g_p * dlnp;
                b[k][3][1] = -g_l * dlnp;
                b[k][3][0] = -g_r * dlnp;
            }
            faces[k] = FaceTransport {
                grad_rad,
                grad_ad: gad,
                grad,
                convective,
                grad_rad_per_l: c_rad,
                u_mlt,
            };
        }
        rk = rb;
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
        e_floor,
    })
}

/// Largest change of a face luminosity L_k in one Newton iteration, in units of
/// max(|L_k|, L_s) (the correction vector is scaled down to respect it). L enters the
/// residuals almost linearly (energy rows; ∇_rad ∝ L; Guillot 2010 eq. 49 is linear in
/// T_int⁴ ∝ L) and may change sign (net inward heating through the surface), so the limit
/// only guards against wild first iterates. At 0.5 (and still at 2) a start whose L must
/// move by tens to hundreds of L_s (the first step with mass loss, where the surface flux
/// turns inward) needed more iterations than allowed while the step-length control shrank
/// every other correction with it.
pub const NEWTON_L_MAX_CHANGE: f64 = 10.0;

/// Largest step of a negative radiative gradient ∇_rad = c L in one Newton iteration (see
/// the interior-flux limiter in [`newton`]).
pub const NEWTON_NEGATIVE_GRAD_STEP: f64 = 0.5;

/// A Newton iteration whose residual is above this fraction of the previous one made no
/// progress (see the step-length control in [`newton`]).
pub const NEWTON_NO_PROGRESS: f64 = 0.9;
/// Smallest step-length factor of the Newton step-length control.
pub const NEWTON_MIN_TRUST: f64 = 1.0 / 64.0;

/// A Newton iterate whose scaled residual is below this fraction of `tol_residual` and no
/// longer decreasing is accepted whatever the size of the correction (see [`newton`]).
pub const STALLED_RESIDUAL_FRACTION: f64 = 0.1;

/// The largest residual, with each energy row's round-off floor ([`System::e_floor`])
/// subtracted from its magnitude.
pub fn scaled_residual(sys: &System) -> f64 {
    let mut res = 0.0_f64;
    for (k, r) in sys.f.iter().enumerate() {
        let floor = sys.e_floor.get(k).copied().unwrap_or(0.0);
        for (i, x) in r.iter().enumerate() {
            let v = if i == 1 {
                (x.abs() - floor).max(0.0)
            } else {
                x.abs()
            };
            if v.is_nan() {
                return f64::NAN;
            }
            res = res.max(v);
        }
    }
    res
}

/// Half-width in ln(∇_rad/∇_ad) of the C¹ blend of the Schwarzschild gradient
/// ∇ = min(∇_rad, ∇_ad) (see [`schwarzschild_gradient`]): 0.05, i.e. ∇_rad within ±5 % of
/// ∇_ad. Inside the band ∇ lies below the hard minimum by at most a factor e^{−δ/4}
/// (−1.2 %).
pub const GRAD_BLEND_HALF_WIDTH: f64 = 0.05;

/// The Schwarzschild temperature gradient ∇ = min(∇_rad, ∇_ad) (KWW 2012, §6.1), made C¹
/// by a quadratic blend over |x| < δ, x = ln(∇_rad/∇_ad), δ = [`GRAD_BLEND_HALF_WIDTH`]:
///
/// ln ∇ = ln ∇_ad + g(x), g(x) = x (x ≤ −δ), −(x − δ)²/(4δ) (|x| < δ), 0 (x ≥ δ),
///
/// so that g and g′ are continuous. A hard minimum makes the transport rows of the faces at
/// the radiative–convective boundary jump between two Jacobians, and Newton then cycles
/// (the RCB moves by one face per iteration). `p_rad` and `p_ad` are the partials of ∇_rad
/// and ∇_ad with respect to the five unknowns of the row; returns ∇ and its partials.
/// Where ∇_rad ≤ 0 (L ≤ 0) or ∇_ad ≤ 0 the hard minimum is used.
pub fn schwarzschild_gradient(
    grad_rad: f64,
    grad_ad: f64,
    p_rad: &[f64; 5],
    p_ad: &[f64; 5],
) -> (f64, [f64; 5]) {
    let d = GRAD_BLEND_HALF_WIDTH;
    if !(grad_rad > 0.0 && grad_ad > 0.0) || d <= 0.0 {
        return if grad_rad > grad_ad {
            (grad_ad, *p_ad)
        } else {
            (grad_rad, *p_rad)
        };
    }
    let x = (grad_rad / grad_ad).ln();
    if x <= -d {
        return (grad_rad, *p_rad);
    }
    if x >= d {
        return (grad_ad, *p_ad);
    }
    let g = -(x - d).powi(2) / (4.0 * d);
    let dg_dx = -(x - d) / (2.0 * d);
    let grad = grad_ad * g.exp();
    let mut out = [0.0; 5];
    for i in 0..5 {
        // d ln ∇ = (1 − g′) d ln ∇_ad + g′ d ln ∇_rad.
        out[i] = grad * ((1.0 - dg_dx) * p_ad[i] / grad_ad + dg_dx * p_rad[i] / grad_rad);
    }
    (grad, out)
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

/// Solves the system for `model` in place by damped Newton iteration, with the default
/// transport ([`Transport::default`]). On failure the model holds the last iterate (callers
/// keep their own copy to retry from).
pub fn newton(
    ctx: &Context<'_>,
    model: &mut Model,
    set: &NewtonSettings,
) -> Result<NewtonResult, NewtonFailure> {
    newton_with(ctx, &Transport::default(), model, set)
}

/// [`newton`] with the given transport prescription (e.g. [`Transport::from_controls`]).
pub fn newton_with(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &mut Model,
    set: &NewtonSettings,
) -> Result<NewtonResult, NewtonFailure> {
    newton_reusing(ctx, transport, model, set, None)
}

/// [`newton_with`], assembling its first iterate into the vectors of `spare` (e.g. the
/// system of the step before) instead of allocating them: the same numbers.
pub fn newton_reusing(
    ctx: &Context<'_>,
    transport: &Transport,
    model: &mut Model,
    set: &NewtonSettings,
    mut spare: Option<System>,
) -> Result<NewtonResult, NewtonFailure> {
    let n = model.n();
    let ls = ctx.l_scale;
    let mut last_corr = f64::INFINITY;
    let mut last_res = f64::INFINITY;
    let mut prev_res = f64::INFINITY;
    let mut trust: f64 = 1.0;
    // Buffers kept across iterations: the last iterate's system (refilled by the next
    // assembly), the correction and the elimination's G blocks.
    let mut d: Vec<[f64; 4]> = Vec::with_capacity(n);
    let mut g_work: Vec<Block> = Vec::with_capacity(n);
    for iter in 0..=set.max_iterations {
        let sys = assemble_reusing(ctx, transport, model, true, spare.take())
            .map_err(NewtonFailure::Physics)?;
        let res = scaled_residual(&sys);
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
        // Or the residual is a decade below its tolerance: every equation then holds to that
        // accuracy whatever the size of the last correction. Corrections need not shrink
        // there: they move along near-null directions of the Jacobian (L in a nearly
        // isothermal radiative layer, where ∇_rad ≪ ∇_ad and L hardly changes any
        // residual), and one more step from such a state can even leave it (L near zero at
        // the core at tiny Δt, where the Schwarzschild switch to ∇ = ∇_rad < 0 multiplies
        // the transport residual by ~1e9: Newton then cycled between the two).
        let stalled = iter >= 1 && res < STALLED_RESIDUAL_FRACTION * set.tol_residual;
        if (res < set.tol_residual && last_corr < set.tol_correction.sqrt())
            || (last_corr < set.tol_correction && res < set.tol_residual.sqrt())
            || floor
            || stalled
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
        d.clear();
        d.extend(sys.f.iter().map(|r| [-r[0], -r[1], -r[2], -r[3]]));
        blocktri::solve_with(&sys.a, &sys.b, &sys.c, &mut d, &mut g_work)
            .map_err(NewtonFailure::Singular)?;
        // Damping: keep every log correction within max_dln, and L changes within
        // NEWTON_L_MAX_CHANGE · max(|L|, L_s).
        // Step-length control: a correction that did not reduce the residual halves the
        // length of the next one (down to NEWTON_MIN_TRUST); progress restores it. This
        // breaks the two-cycles Newton falls into where ∇_ad changes steeply with T (the
        // SCvH95 H2 dissociation / PPT region near log T ≈ 4.3, log P ≈ 11.9).
        if iter > 0 {
            trust = if res > NEWTON_NO_PROGRESS * prev_res {
                (0.5 * trust).max(NEWTON_MIN_TRUST)
            } else {
                (2.0 * trust).min(1.0)
            };
        }
        prev_res = res;
        let mut alpha: f64 = trust;
        let mut corr = 0.0_f64;
        for k in 0..n {
            for (i, dv) in d[k].iter().enumerate() {
                if !dv.is_finite() {
                    return Err(NewtonFailure::NonFinite);
                }
                let lim = if i == 1 {
                    NEWTON_L_MAX_CHANGE * (model.l[k].abs() / ls).max(1.0)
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
        // Inward flux in the interior: a face whose L turns negative is radiative with
        // ∇ = ∇_rad < 0 (Schwarzschild), and deep in the envelope, where κ P / T⁴ is large,
        // ∇_rad = c L is of order −1e5…−1e9 for L ~ −L_s: a linear step that overshoots a
        // near-zero L there (the base face at the first tiny time steps) multiplies the
        // transport residual by that. One iteration may lower L_k only down to
        // min(2 L_k, 0) − NEWTON_NEGATIVE_GRAD_STEP / c_k, i.e. ∇_rad by at most
        // NEWTON_NEGATIVE_GRAD_STEP below min(2 ∇_rad, 0).
        for k in 1..n {
            let c_k = sys.faces[k].grad_rad_per_l;
            let dl = d[k][1] * ls;
            if !(c_k.is_finite() && c_k > 0.0 && dl < 0.0) {
                continue;
            }
            let floor = (2.0 * model.l[k]).min(0.0) - NEWTON_NEGATIVE_GRAD_STEP / c_k;
            if model.l[k] > floor && model.l[k] + alpha * dl < floor {
                alpha = (model.l[k] - floor) / -dl;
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
        spare = Some(sys);
    }
    Err(NewtonFailure::NotConverged {
        residual: last_res,
        correction: last_corr,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∇ as a function of x = ln(∇_rad/∇_ad) at ∇_ad = 0.3, with ∂∇/∂(ln ∇_rad).
    fn grad_of(x: f64) -> (f64, f64) {
        let gad = 0.3;
        let grad_rad = gad * x.exp();
        // Unknown 0 moves ln ∇_rad only: p_rad = ∇_rad, p_ad = 0.
        let (g, d) = schwarzschild_gradient(grad_rad, gad, &[grad_rad, 0., 0., 0., 0.], &[0.0; 5]);
        (g, d[0])
    }

    #[test]
    fn blended_gradient_is_the_schwarzschild_minimum_outside_the_band() {
        let d = GRAD_BLEND_HALF_WIDTH;
        for x in [-1.0, -2.0 * d, -d - 1e-9] {
            let (g, _) = grad_of(x);
            assert!((g - 0.3 * x.exp()).abs() < 1e-15, "x = {x}");
        }
        for x in [d + 1e-9, 2.0 * d, 1.0] {
            assert_eq!(grad_of(x).0, 0.3, "x = {x}");
        }
        // Inside the band it never exceeds the hard minimum and stays within e^(−δ/4) of it.
        for i in 0..=100 {
            let x = -d + 2.0 * d * i as f64 / 100.0;
            let (g, _) = grad_of(x);
            let hard = 0.3 * x.exp().min(1.0);
            assert!(g <= hard * (1.0 + 1e-12) && g >= hard * (-d / 4.0).exp() * (1.0 - 1e-12));
        }
    }

    #[test]
    fn blended_gradient_is_c1_and_its_partials_match_differences() {
        let d = GRAD_BLEND_HALF_WIDTH;
        // Continuity of value and slope at the band edges.
        for edge in [-d, d] {
            let (a, da) = grad_of(edge - 1e-10);
            let (b, db) = grad_of(edge + 1e-10);
            assert!((a - b).abs() < 1e-9, "value jumps at {edge}");
            assert!(
                (da - db).abs() < 1e-6,
                "slope jumps at {edge}: {da} vs {db}"
            );
        }
        // Partials against central differences in ln ∇_rad inside the band.
        for x in [-0.8 * d, -0.3 * d, 0.0, 0.4 * d, 0.9 * d] {
            let h = 1e-6;
            let fd = (grad_of(x + h).0 - grad_of(x - h).0) / (2.0 * h);
            let an = grad_of(x).1;
            assert!((fd - an).abs() < 1e-8, "x = {x}: {an} vs {fd}");
        }
    }
}
