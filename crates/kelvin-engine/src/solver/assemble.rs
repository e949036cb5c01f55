//! The residuals and analytic Jacobian of the Henyey system (module doc of [`super`]),
//! and the Schwarzschild gradient with its partials.

use super::*;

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
pub(super) fn ln_cp_sqrt_delta(ctx: &Context<'_>, ln_p: f64, ln_t: f64) -> Option<f64> {
    let st = ctx
        .planet
        .phys
        .eos
        .eval_pt(ctx.planet.comp, ln_p, ln_t)
        .ok()?;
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
pub(super) fn mlt_zone_q(z: &ZoneState) -> Option<f64> {
    let delta = -z.dlnrho_dlnt;
    if z.cp > 0.0 && delta > 0.0 && z.cp.is_finite() && delta.is_finite() {
        Some(z.cp.ln() + 0.5 * delta.ln())
    } else {
        None
    }
}

/// Partials of ln(c_P δ^{1/2}) = `q` in (ln P, ln T) at a zone by central differences of
/// [`MLT_FD_STEP`] (one-sided where a neighbour point is off the table; 0 if both are).
pub(super) fn mlt_zone_dq(ctx: &Context<'_>, q: f64, ln_p: f64, ln_t: f64) -> (f64, f64) {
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
pub(super) fn refill<T: Clone>(spare: Option<&mut Vec<T>>, n: usize, fill: T) -> Vec<T> {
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
            ctx.planet.phys,
            ctx.planet.comp,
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
