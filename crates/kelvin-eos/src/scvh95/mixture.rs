//! The common species representation ([`Sp`]) and the additive-volume mixture with SCvH95's
//! ideal entropy of mixing.

use super::blend::smootherstep;
use super::fields::*;
use kelvin_api::constants::K_BOLTZMANN_CGS;
use kelvin_api::Dpt;
use std::f64::consts::LN_10;

/// Share of the particle (or electron) total below which a component is left out of the
/// mixing entropy (its contribution is then below 10⁻⁸ of the total).
const MIX_NEGLIGIBLE: f64 = 1e-10;
/// Free electrons per nucleus below which a component's electrons are not counted in the
/// mixing entropy, ramped in smoothly (C²) up to twice this value. The tables print the
/// concentrations to 6 digits, so 1 − X(H2) − X(H) carries rounding residues up to ~5·10⁻⁶
/// that are not electrons; x ln x of such residues would put spurious 1/x terms into the
/// second derivatives (∇_ad partials).
const E_MIX_MIN: f64 = 1e-5;

/// The C² ramp of [`E_MIX_MIN`] applied to electrons per nucleus `e` with its response
/// derivatives: ẽ = e R((e − e₀)/e₀), R the quintic smoothstep.
fn ramp_electrons(e: Dpt, ep: Dpt, et: Dpt) -> (Dpt, Dpt, Dpt) {
    if e.val <= E_MIX_MIN {
        // R = R' = R'' = 0: no electrons are counted (the mixing entropy skips components
        // without a positive number).
        return (Dpt::default(), Dpt::default(), Dpt::default());
    }
    let (r, dr, ddr) = smootherstep(e.val, E_MIX_MIN, E_MIX_MIN);
    if r == 1.0 {
        return (e, ep, et);
    }
    // f(e) = e R(e): f' = R + e R', f'' = 2 R' + e R''
    let f = e.val * r;
    let f1 = r + e.val * dr;
    let f2 = 2.0 * dr + e.val * ddr;
    let out = dpt(f, f1 * e.d_ln_p, f1 * e.d_ln_t);
    let resp = |q: Dpt| {
        dpt(
            f1 * q.val,
            f2 * e.d_ln_p * q.val + f1 * q.d_ln_p,
            f2 * e.d_ln_t * q.val + f1 * q.d_ln_t,
        )
    };
    (out, resp(ep), resp(et))
}

/// A species (or the mixture) in the common representation used for blending and mixing.
/// `*_r` are the response derivatives (from the derivative columns), with their partials.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Sp {
    pub(super) ln_rho: Dpt,
    pub(super) s: Dpt,
    pub(super) u: Dpt,
    /// Free particles per nucleus (electrons included).
    pub(super) a: Dpt,
    /// Free electrons per nucleus.
    pub(super) e: Dpt,
    pub(super) ln_rho_p_r: f64,
    pub(super) ln_rho_t_r: f64,
    pub(super) s_p_r: Dpt,
    pub(super) s_t_r: Dpt,
    pub(super) a_p_r: Dpt,
    pub(super) a_t_r: Dpt,
    pub(super) e_p_r: Dpt,
    pub(super) e_t_r: Dpt,
}

pub(super) const fn dpt(val: f64, d_ln_p: f64, d_ln_t: f64) -> Dpt {
    Dpt {
        val,
        d_ln_p,
        d_ln_t,
    }
}

impl Sp {
    /// From a table sample (derivatives per log10 on both axes).
    #[inline]
    pub(super) fn from_table<const NCH: usize, const NCHD: usize>(q: View<'_, NCH, NCHD>) -> Self {
        let l = 1.0 / LN_10;
        let sv = (q.f(F_LS) * LN_10).exp();
        let uv = (q.f(F_LU) * LN_10).exp();
        let s = dpt(sv, sv * q.fy(F_LS), sv * q.fx(F_LS));
        let resp = |c: usize| {
            dpt(
                sv * q.f(c),
                s.d_ln_p * q.f(c) + sv * q.fy(c) * l,
                s.d_ln_t * q.f(c) + sv * q.fx(c) * l,
            )
        };
        let lin = |c: usize| dpt(q.f(c) * l, q.fy(c) * l * l, q.fx(c) * l * l);
        Self {
            ln_rho: dpt(q.f(F_LRHO) * LN_10, q.fy(F_LRHO), q.fx(F_LRHO)),
            s,
            u: dpt(uv, uv * q.fy(F_LU), uv * q.fx(F_LU)),
            a: dpt(q.f(F_A), q.fy(F_A) * l, q.fx(F_A) * l),
            e: dpt(q.f(F_E), q.fy(F_E) * l, q.fx(F_E) * l),
            ln_rho_p_r: q.f(F_DRP),
            ln_rho_t_r: q.f(F_DRT),
            s_p_r: resp(F_DSP),
            s_t_r: resp(F_DST),
            a_p_r: lin(F_DAP),
            a_t_r: lin(F_DAT),
            e_p_r: lin(F_DEP),
            e_t_r: lin(F_DET),
        }
    }
}

/// One mixture component: mass fraction, mass per nucleus \[g\], state.
#[derive(Debug, Clone, Copy)]
pub(super) struct Component<'a> {
    pub(super) mass_frac: f64,
    pub(super) m_nucleus: f64,
    pub(super) sp: &'a Sp,
}

/// Ideal mixing function g(n) = N ln N − Σ nᵢ ln nᵢ over `n` (per gram) with its exact
/// partials and those of its response derivatives: returns (g, g_P-response, g_T-response)
/// where the responses use `np_r`, `nt_r` (number derivatives, with partials) and the
/// Hessian ∂²g/∂nᵢ∂nⱼ = 1/N − δᵢⱼ/nᵢ contracted with the exact `n` partials.
fn mixing_g(n: &[Dpt], np_r: &[Dpt], nt_r: &[Dpt]) -> (Dpt, Dpt, Dpt) {
    let total: f64 = n.iter().map(|q| q.val).sum();
    // At most 3 components: a fixed array, no allocation in the hot path.
    let mut keep = [0usize; 3];
    let mut nk = 0;
    for (i, q) in n.iter().enumerate().take(3) {
        if q.val > 0.0 && q.val > MIX_NEGLIGIBLE * total {
            keep[nk] = i;
            nk += 1;
        }
    }
    let keep = &keep[..nk];
    if keep.len() < 2 {
        return (Dpt::default(), Dpt::default(), Dpt::default());
    }
    let nt: f64 = keep.iter().map(|&i| n[i].val).sum();
    let inv_nt = 1.0 / nt;
    let mut g = Dpt::default();
    let mut gp = Dpt::default();
    let mut gt = Dpt::default();
    let sum_p: f64 = keep.iter().map(|&i| n[i].d_ln_p).sum();
    let sum_t: f64 = keep.iter().map(|&i| n[i].d_ln_t).sum();
    let (mean_p, mean_t) = (sum_p * inv_nt, sum_t * inv_nt);
    for &i in keep {
        let inv_n = 1.0 / n[i].val;
        // gᵢ = ∂g/∂nᵢ = ln(N / nᵢ); g = Σ nᵢ gᵢ.
        let gi = (nt * inv_n).ln();
        g.val += n[i].val * gi;
        g.d_ln_p += gi * n[i].d_ln_p;
        g.d_ln_t += gi * n[i].d_ln_t;
        gp.val += gi * np_r[i].val;
        gt.val += gi * nt_r[i].val;
        // ∂gᵢ/∂x = Σⱼ (1/N − δᵢⱼ/nᵢ) ∂nⱼ/∂x = Σ ∂n/∂x / N − ∂nᵢ/∂x / nᵢ
        let gi_p = mean_p - n[i].d_ln_p * inv_n;
        let gi_t = mean_t - n[i].d_ln_t * inv_n;
        gp.d_ln_p += gi_p * np_r[i].val + gi * np_r[i].d_ln_p;
        gp.d_ln_t += gi_t * np_r[i].val + gi * np_r[i].d_ln_t;
        gt.d_ln_p += gi_p * nt_r[i].val + gi * nt_r[i].d_ln_p;
        gt.d_ln_t += gi_t * nt_r[i].val + gi * nt_r[i].d_ln_t;
    }
    (g, gp, gt)
}

/// Additive-volume mixture with the ideal entropy of mixing (SCvH95 §5). Returns the mixture
/// state and the particles per gram (for μ).
pub(super) fn mix(comps: &[Component]) -> (Sp, f64) {
    let mut out = Sp::default();
    // Volume per gram V = Σ X_k / ρ_k; φ_k = X_k/(ρ_k V).
    let mut x_over_rho = [0.0; 3];
    for (v, c) in x_over_rho.iter_mut().zip(comps) {
        *v = c.mass_frac * (-c.sp.ln_rho.val).exp();
    }
    let vol: f64 = x_over_rho.iter().take(comps.len()).sum();
    for (c, &xr) in comps.iter().zip(&x_over_rho) {
        let phi = xr / vol;
        out.ln_rho.d_ln_p += phi * c.sp.ln_rho.d_ln_p;
        out.ln_rho.d_ln_t += phi * c.sp.ln_rho.d_ln_t;
        out.ln_rho_p_r += phi * c.sp.ln_rho_p_r;
        out.ln_rho_t_r += phi * c.sp.ln_rho_t_r;
        let x = c.mass_frac;
        let add = |acc: &mut Dpt, q: Dpt| {
            acc.val += x * q.val;
            acc.d_ln_p += x * q.d_ln_p;
            acc.d_ln_t += x * q.d_ln_t;
        };
        add(&mut out.s, c.sp.s);
        add(&mut out.u, c.sp.u);
        add(&mut out.s_p_r, c.sp.s_p_r);
        add(&mut out.s_t_r, c.sp.s_t_r);
    }
    out.ln_rho.val = -vol.ln();
    // Numbers per gram: particles n_k = X_k a_k / m_k, electrons ε_k = X_k e_k / m_k.
    let scale = |q: Dpt, f: f64| dpt(q.val * f, q.d_ln_p * f, q.d_ln_t * f);
    let mut n = [Dpt::default(); 3];
    let mut np = [Dpt::default(); 3];
    let mut nt = [Dpt::default(); 3];
    let mut e = [Dpt::default(); 3];
    let mut ep = [Dpt::default(); 3];
    let mut et = [Dpt::default(); 3];
    let k = comps.len().min(3);
    let mut particles = 0.0;
    for (i, c) in comps.iter().take(k).enumerate() {
        let f = c.mass_frac / c.m_nucleus;
        n[i] = scale(c.sp.a, f);
        np[i] = scale(c.sp.a_p_r, f);
        nt[i] = scale(c.sp.a_t_r, f);
        let (ce, cep, cet) = ramp_electrons(c.sp.e, c.sp.e_p_r, c.sp.e_t_r);
        e[i] = scale(ce, f);
        ep[i] = scale(cep, f);
        et[i] = scale(cet, f);
        particles += n[i].val;
    }
    let (g1, g1p, g1t) = mixing_g(&n[..k], &np[..k], &nt[..k]);
    let (g2, g2p, g2t) = mixing_g(&e[..k], &ep[..k], &et[..k]);
    let kb = K_BOLTZMANN_CGS;
    let acc = |a: &mut Dpt, p: Dpt, q: Dpt| {
        a.val += kb * (p.val - q.val);
        a.d_ln_p += kb * (p.d_ln_p - q.d_ln_p);
        a.d_ln_t += kb * (p.d_ln_t - q.d_ln_t);
    };
    acc(&mut out.s, g1, g2);
    acc(&mut out.s_p_r, g1p, g2p);
    acc(&mut out.s_t_r, g1t, g2t);
    (out, particles)
}
