//! Initial models: core plus envelope at a chosen specific entropy (CR16 §2.1, ENGINE.md
//! "Initial model").
//!
//! 1. Guess: from the outer boundary at a trial radius R, integrate hydrostatic equilibrium
//!    inwards in ln P with T(P) = max(T_b, T_ad(P; s_c)) (an isothermal radiative layer over the
//!    adiabat), and find R such that the envelope mass ends at r = R_core (bisection on the
//!    first root above R_core: the compact branch). L is estimated from ∇_rad = ∇_ad at the
//!    radiative–convective boundary of the guess.
//! 2. Solve the static problem (mass, hydrostatic, transport equations; uniform L; base-zone
//!    entropy fixed) by the Newton machinery of [`crate::solver`]; L comes out as an
//!    eigenvalue.
//! 3. For M_p < 17 M⊕ the default entropy is the hottest one for which step 1–2 gives a bound
//!    model (radius below a fraction of the Hill radius): a bisection in s.

use crate::controls::Controls;
use crate::error::{EngineError, PhysicsError};
use crate::model::{MeshFunction, Model};
use crate::physics::Physics;
use crate::solver::{self, Context, Mode, NewtonSettings, System, S_UNIT};
use kelvin_api::constants::G_CGS;
use kelvin_api::Composition;
use std::f64::consts::PI;

/// The fixed data of an initial-model construction.
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    /// Physics.
    pub phys: &'a Physics,
    /// Composition.
    pub comp: &'a Composition,
    /// Core mass [g].
    pub m_core_g: f64,
    /// Core radius [cm].
    pub r_core_cm: f64,
    /// Envelope mass [g].
    pub m_env_g: f64,
    /// Bolometric flux at the planet [erg cm⁻² s⁻¹].
    pub f_bol: f64,
    /// Bond albedo.
    pub albedo: f64,
    /// Hill radius [cm].
    pub r_hill_cm: f64,
    /// Largest radius of an acceptable bound static model [cm] (see
    /// [`Controls::initial_max_hill_fraction`], [`Controls::initial_max_bondi_fraction`]).
    pub r_max_cm: f64,
    /// Controls.
    pub controls: &'a Controls,
    /// Records the first microphysics error met by a trial integration of the initial-model
    /// search (a trial that fails counts as "no envelope at this radius"; if no model is
    /// found, this tells a table edge from a physically unbound envelope). `None` to not
    /// record.
    pub domain_log: Option<&'a std::cell::RefCell<Option<String>>>,
}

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
    let mut ln_t = ln_t_guess;
    for _ in 0..40 {
        let st = phys
            .eos
            .eval_pt(comp, ln_p, ln_t)
            .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        let f = st.s.val - s;
        let d = st.s.d_ln_t;
        if !(d.is_finite() && d > 0.0) {
            return Err(PhysicsError::BadValue {
                component: "eos",
                what: "ds/dlnT on the adiabat",
                value: d,
            });
        }
        let step = (-f / d).clamp(-0.5, 0.5);
        if step.abs() < 1e-9 {
            return Ok(st);
        }
        ln_t += step;
    }
    Err(PhysicsError::BadValue {
        component: "eos",
        what: "adiabat temperature (no convergence) at ln P",
        value: ln_p,
    })
}

/// One point of a shooting profile.
#[derive(Debug, Clone, Copy)]
struct Point {
    m_ext: f64,
    r: f64,
    ln_p: f64,
    ln_t: f64,
}

/// Outcome of one inward integration.
struct Shot {
    /// true if the envelope mass was used up at r ≥ R_core.
    reached_core: bool,
    profile: Vec<Point>,
    /// L from ∇_rad = ∇_ad at the radiative–convective boundary of the guess.
    l_rcb: f64,
    ln_p_b: f64,
}

const H_LNP: f64 = 0.1;
const MAX_POINTS: usize = 20_000;
const LN_P_MAX: f64 = 46.0; // P = 1e20 dyn cm⁻²: far beyond any envelope base.

fn shoot(set: &Setup<'_>, r_surf: f64, l: f64, s_c: f64, keep: bool) -> Result<Shot, PhysicsError> {
    let m_p = set.m_core_g + set.m_env_g;
    let ctx = Context {
        phys: set.phys,
        comp: set.comp,
        age_s: 0.0,
        f_bol: set.f_bol,
        albedo: set.albedo,
        l_scale: l,
        mode: Mode::StaticEntropy(s_c),
        boundary_guess: None,
    };
    let bnd = solver::eval_boundary(&ctx, l, r_surf, m_p)?;
    let ln_t_b = bnd.ln_t;
    // The isothermal layer T = T_b at ln P: (ln ρ, s).
    let isothermal = |ln_p: f64| -> Result<(f64, f64), PhysicsError> {
        let st = set
            .phys
            .eos
            .eval_pt(set.comp, ln_p, ln_t_b)
            .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        Ok((st.ln_rho.val, st.s.val))
    };
    // ln T on the adiabat at ln P, or, when the adiabat cannot be evaluated there (it runs
    // below the EOS tables, e.g. a cold adiabat at the low boundary pressure) but is
    // certainly colder than T_b (s(P, T_b) > s_c, s increasing with T), a marker one e-fold
    // below T_b: the guess then follows the isothermal layer, which does not need it.
    let adiabat_or_colder = |ln_p: f64, guess: f64| -> Result<(f64, f64), PhysicsError> {
        match adiabat_state(set.phys, set.comp, ln_p, s_c, guess) {
            Ok(st) => Ok((st.ln_t, st.grad_ad.val.clamp(0.0, 1.0))),
            Err(e) => match isothermal(ln_p) {
                Ok((_, s_b)) if s_b > s_c => Ok((ln_t_b - 1.0, 0.0)),
                _ => Err(e),
            },
        }
    };
    let mut ln_t_ad = adiabat_or_colder(bnd.ln_p, ln_t_b)?.0;
    let mut l_rcb = f64::NAN;
    // T(P) = max(T_b, T_ad(P)); returns (ln T, ln ρ). The guess carries the last adiabat
    // point (ln P, ln T, ∇_ad) for a first-order extrapolation.
    let state_at = |ln_p: f64, g: &mut (f64, f64, f64)| -> Result<(f64, f64), PhysicsError> {
        let guess = g.1 + g.2 * (ln_p - g.0);
        let (lt, gad) = adiabat_or_colder(ln_p, guess)?;
        *g = (ln_p, lt, gad);
        if lt >= ln_t_b {
            let st = set
                .phys
                .eos
                .eval_pt(set.comp, ln_p, lt)
                .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
            return Ok((lt, st.ln_rho.val));
        }
        Ok((ln_t_b, isothermal(ln_p)?.0))
    };
    let deriv = |ln_p: f64, m: f64, r: f64, ln_rho: f64| -> (f64, f64) {
        let p = ln_p.exp();
        let dm = -4.0 * PI * r.powi(4) * p / (G_CGS * m);
        let dr = -r * r * p / (G_CGS * m * ln_rho.exp());
        (dm, dr)
    };
    let mut profile = Vec::new();
    let mut ln_p = bnd.ln_p;
    let mut m = m_p;
    let mut r = r_surf;
    let mut guess = (bnd.ln_p, ln_t_ad, 0.0);
    let (mut ln_t, mut ln_rho) = state_at(ln_p, &mut guess)?;
    if keep {
        profile.push(Point {
            m_ext: 0.0,
            r,
            ln_p,
            ln_t,
        });
    }
    let mut found_rcb = false;
    let check_rcb =
        |ln_p: f64, ln_t: f64, m: f64, found: &mut bool, l_rcb: &mut f64, ln_t_ad: f64| {
            if !*found && ln_t_ad >= ln_t_b {
                *found = true;
                if let Ok(z) = solver::zone_state(set.phys, set.comp, ln_p, ln_t, 0) {
                    // ∇_rad = ∇_ad: L = ∇_ad 16π a c G m T⁴ / (3 κ P) (KWW eq. 5.28).
                    *l_rcb = z.grad_ad
                        * 16.0
                        * PI
                        * kelvin_api::constants::A_RAD_CGS
                        * kelvin_api::constants::C_LIGHT_CGS
                        * G_CGS
                        * m
                        * (4.0 * ln_t - z.ln_kap - ln_p).exp()
                        / 3.0;
                }
            }
        };
    check_rcb(ln_p, ln_t, m, &mut found_rcb, &mut l_rcb, guess.1);
    let m_c = set.m_core_g;
    for _ in 0..MAX_POINTS {
        // RK4 in ln P.
        let h = H_LNP;
        let (k1m, k1r) = deriv(ln_p, m, r, ln_rho);
        let mut g2 = guess;
        let (_, rho2) = state_at(ln_p + 0.5 * h, &mut g2)?;
        let (k2m, k2r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k1m, r + 0.5 * h * k1r, rho2);
        let (k3m, k3r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k2m, r + 0.5 * h * k2r, rho2);
        let mut g4 = g2;
        let (t4, rho4) = state_at(ln_p + h, &mut g4)?;
        let m3 = m + h * k3m;
        let r3 = r + h * k3r;
        if m3 <= 0.0 || r3 <= 0.0 {
            return Ok(Shot {
                reached_core: false,
                profile,
                l_rcb,
                ln_p_b: bnd.ln_p,
            });
        }
        let (k4m, k4r) = deriv(ln_p + h, m3, r3, rho4);
        let m_new = m + h / 6.0 * (k1m + 2.0 * k2m + 2.0 * k3m + k4m);
        let r_new = r + h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        if m_new <= m_c {
            let th = (m - m_c) / (m - m_new);
            let r_base = r + th * (r_new - r);
            if keep {
                profile.push(Point {
                    m_ext: set.m_env_g,
                    r: r_base,
                    ln_p: ln_p + th * h,
                    ln_t: ln_t + th * (t4 - ln_t),
                });
            }
            if !l_rcb.is_finite() {
                check_rcb(ln_p, ln_t, m, &mut found_rcb, &mut l_rcb, ln_t_b + 1.0);
            }
            return Ok(Shot {
                reached_core: r_base >= set.r_core_cm,
                profile,
                l_rcb,
                ln_p_b: bnd.ln_p,
            });
        }
        if r_new < set.r_core_cm || !(r_new.is_finite() && m_new.is_finite()) {
            return Ok(Shot {
                reached_core: false,
                profile,
                l_rcb,
                ln_p_b: bnd.ln_p,
            });
        }
        ln_p += h;
        m = m_new;
        r = r_new;
        ln_t = t4;
        ln_rho = rho4;
        guess = g4;
        ln_t_ad = g4.1;
        check_rcb(ln_p, ln_t, m, &mut found_rcb, &mut l_rcb, ln_t_ad);
        if keep {
            profile.push(Point {
                m_ext: m_p - m,
                r,
                ln_p,
                ln_t,
            });
        }
        if ln_p > LN_P_MAX {
            break;
        }
    }
    Ok(Shot {
        reached_core: false,
        profile,
        l_rcb,
        ln_p_b: bnd.ln_p,
    })
}

/// Finds the smallest surface radius whose inward integration ends at the core
/// (the compact branch). `None` if no radius up to `r_max` works.
fn find_radius(
    set: &Setup<'_>,
    l: f64,
    s_c: f64,
    r_max: f64,
    r_start: Option<f64>,
) -> Result<Option<f64>, PhysicsError> {
    let ln_lo0 = r_start
        .map_or(set.r_core_cm * 1.0005, |r| {
            (r * 0.9).max(set.r_core_cm * 1.0005)
        })
        .ln();
    let ln_max = r_max.ln();
    let step = 1.25_f64.ln();
    let mut ln_lo = ln_lo0;
    let mut ln_hi = f64::NAN;
    let mut x = ln_lo0;
    while x <= ln_max {
        let shot = shoot(set, x.exp(), l, s_c, false);
        match shot {
            Ok(s) if s.reached_core => {
                ln_hi = x;
                break;
            }
            Ok(_) => ln_lo = x,
            // A physics failure at a trial radius (e.g. out of the tables) counts as "no".
            Err(e) => {
                if let Some(log) = set.domain_log {
                    let mut first = log.borrow_mut();
                    if first.is_none() {
                        *first = Some(format!(
                            "trial envelope at s = {:.3} k_B/baryon, R = {:.4e} cm, \
                             F_bol = {:.4e} erg/cm2/s: {e}",
                            s_c / S_UNIT,
                            x.exp(),
                            set.f_bol
                        ));
                    }
                }
                ln_lo = x
            }
        }
        x += step;
    }
    if !ln_hi.is_finite() {
        return Ok(None);
    }
    if ln_hi == ln_lo0 {
        if r_start.is_some() {
            // The start was already above the root: search again from the core.
            return find_radius(set, l, s_c, r_max, None);
        }
        return Ok(Some(ln_hi.exp()));
    }
    for _ in 0..60 {
        if ln_hi - ln_lo < 1e-5 {
            break;
        }
        let mid = 0.5 * (ln_lo + ln_hi);
        match shoot(set, mid.exp(), l, s_c, false) {
            Ok(s) if s.reached_core => ln_hi = mid,
            _ => ln_lo = mid,
        }
    }
    Ok(Some(ln_hi.exp()))
}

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
fn model_from_profile(set: &Setup<'_>, shot: &Shot, r_surf: f64, l: f64) -> Option<Model> {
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

fn static_settings(c: &Controls) -> NewtonSettings {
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
    let s_c = s_kb * S_UNIT;
    let m_p = set.m_core_g + set.m_env_g;
    // Search radii up to the Hill limit; the tighter cap r_max_cm is applied by the
    // hottest-bound search to the converged model.
    let r_max = set.controls.initial_max_hill_fraction * set.r_hill_cm;
    // Luminosity guess: T_int = 100 K at twice the core radius, refined from the RCB.
    let mut l =
        4.0 * PI * (2.0 * set.r_core_cm).powi(2) * kelvin_api::constants::SIGMA_SB_CGS * 1e8;
    let mut r = f64::NAN;
    let mut shot = None;
    for it in 0..6 {
        let start = if it == 0 { None } else { Some(r) };
        let rr = find_radius(set, l, s_c, r_max, start).map_err(StaticFailure::Physics)?;
        let Some(rr) = rr else {
            return Err(StaticFailure::Unbound { s_kb });
        };
        r = rr;
        let s = shoot(set, r, l, s_c, true).map_err(StaticFailure::Physics)?;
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
    let _ = m_p;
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

/// The hottest bound envelope: the largest s in [s_lo, s_hi] with a bound static model,
/// by bisection to `tol` k_B/baryon. Returns the model at that entropy.
pub fn hottest_bound(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    tol: f64,
) -> Result<(f64, StaticModel), EngineError> {
    let limit = set.r_max_cm;
    let ok = |s: f64| -> Option<StaticModel> {
        let r = static_model_at_entropy(set, s);
        match r {
            Ok(m) if photo_radius(&m) < limit => Some(m),
            _ => None,
        }
    };
    // Scan down from s_hi for the first bound model, then bisect the step above it.
    let step = 0.5;
    let mut s_ok = f64::NAN;
    let mut best = None;
    let mut s = s_hi;
    while s >= s_lo - 1e-12 {
        if let Some(m) = ok(s) {
            s_ok = s;
            best = Some((s, m));
            break;
        }
        s -= step;
    }
    let Some(mut best) = best else {
        return Err(EngineError::InitialModel {
            reason: format!("no bound static envelope for s in [{s_lo}, {s_hi}] k_B/baryon"),
        });
    };
    if s_ok >= s_hi {
        return Ok(best);
    }
    let (mut lo, mut hi) = (s_ok, (s_ok + step).min(s_hi));
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        match ok(mid) {
            Some(m) => {
                lo = mid;
                best = (mid, m);
            }
            None => hi = mid,
        }
    }
    Ok(best)
}

/// Solves the static problem (base entropy `s_c` in cgs, `s_kb` in k_B/baryon for messages)
/// from the starting `model`, and fills its photospheric levels.
fn solve_static(
    set: &Setup<'_>,
    mut model: Model,
    s_kb: f64,
    s_c: f64,
    l_scale: f64,
) -> Result<StaticModel, StaticFailure> {
    let ctx = Context {
        phys: set.phys,
        comp: set.comp,
        age_s: 0.0,
        f_bol: set.f_bol,
        albedo: set.albedo,
        l_scale,
        mode: Mode::StaticEntropy(s_c),
        boundary_guess: None,
    };
    match solver::newton(&ctx, &mut model, &static_settings(set.controls)) {
        Ok(mut res) => {
            solver::fill_photospheres(&ctx, &model, &mut res.system)
                .map_err(StaticFailure::Physics)?;
            Ok(StaticModel {
                model,
                system: res.system,
                iterations: res.iterations,
            })
        }
        Err(e) => Err(StaticFailure::NotConverged {
            s_kb,
            reason: format!("{e:?}"),
        }),
    }
}

/// The Roche-lobe radius of the planet as a fraction of its Hill radius, from Eggleton
/// (1983, ApJ 268, 368), Eq. (2): r_L / a = 0.49 q^{2/3} / (0.6 q^{2/3} + ln(1 + q^{1/3})),
/// with q = M_p / M_* and R_Hill = a (q/3)^{1/3}. About 0.70 for q ≪ 1.
pub fn roche_lobe_hill_fraction(q: f64) -> f64 {
    let q13 = q.cbrt();
    let q23 = q13 * q13;
    let r_l = 0.49 * q23 / (0.6 * q23 + q13.ln_1p());
    r_l / (q / 3.0).cbrt()
}

/// Re-solves the static problem at base entropy `s_kb` [k_B/baryon] and the irradiation of
/// `set`, starting from an existing model (a continuation step; ENGINE.md "Initial model":
/// build the model by relaxation from a cooler one).
pub fn relax_static(
    set: &Setup<'_>,
    start: &Model,
    s_kb: f64,
) -> Result<StaticModel, StaticFailure> {
    let model = start.clone();
    let l_scale = model.l[0].abs().max(1e15);
    solve_static(set, model, s_kb, s_kb * S_UNIT, l_scale)
}

/// Largest factor in bolometric flux of one continuation step of [`continue_in_flux`].
const FLUX_CONTINUATION_MAX_FACTOR: f64 = 3.0;
/// Smallest factor in flux of one continuation step before the entropy is lowered.
const FLUX_CONTINUATION_MIN_FACTOR: f64 = 1.02;
/// Entropy decrement [k_B/baryon] of the continuation when a flux step fails or the model
/// continued to the target flux is larger than the bound-model radius cap.
const ENTROPY_CONTINUATION_STEP_KB: f64 = 0.25;

/// Fallback for a planet whose static model cannot be *found* by shooting at its own
/// irradiation (the isothermal-over-adiabat guess of [`static_model_at_entropy`] fails when
/// the outer radiative zone is thick): the hottest bound model at a lower flux (F/10,
/// F/100, … down to `f_min`), continued in flux at fixed entropy to the planet's flux by
/// static Newton solves ([`relax_static`]), then lowered in entropy by continuation until
/// its τ = 2/3 radius is below the cap `set.r_max_cm`. `Ok(None)` when this fails too.
pub fn continue_in_flux(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    f_min: f64,
) -> Result<Option<(f64, StaticModel)>, EngineError> {
    let target = set.f_bol;
    let mut f_start = target / 10.0;
    let mut start = None;
    while f_start >= f_min {
        // Trials at a lower flux say nothing about the planet's own irradiation: do not
        // log their microphysics errors.
        let low = Setup {
            f_bol: f_start,
            domain_log: None,
            ..*set
        };
        if let Ok(x) = hottest_bound(&low, s_lo, s_hi, set.controls.initial_s_tolerance_kb) {
            start = Some(x);
            break;
        }
        f_start /= 10.0;
    }
    let Some((mut s_kb, mut sm)) = start else {
        return Ok(None);
    };
    // Continue in flux at fixed entropy.
    let mut f = f_start;
    let mut factor = FLUX_CONTINUATION_MAX_FACTOR;
    while f < target {
        let f_next = (f * factor).min(target);
        let step = Setup {
            f_bol: f_next,
            ..*set
        };
        match relax_static(&step, &sm.model, s_kb) {
            Ok(next) => {
                sm = next;
                f = f_next;
                factor = (factor * 1.5).min(FLUX_CONTINUATION_MAX_FACTOR);
            }
            Err(_) => {
                factor = factor.sqrt();
                if factor < FLUX_CONTINUATION_MIN_FACTOR {
                    // Try a colder envelope at the flux reached so far.
                    s_kb -= ENTROPY_CONTINUATION_STEP_KB;
                    if s_kb < s_lo {
                        return Ok(None);
                    }
                    let here = Setup { f_bol: f, ..*set };
                    match relax_static(&here, &sm.model, s_kb) {
                        Ok(next) => sm = next,
                        Err(_) => return Ok(None),
                    }
                    factor = FLUX_CONTINUATION_MAX_FACTOR;
                }
            }
        }
    }
    // Lower the entropy until the model is within the radius cap.
    while photo_radius(&sm) >= set.r_max_cm {
        s_kb -= ENTROPY_CONTINUATION_STEP_KB;
        if s_kb < s_lo {
            return Ok(None);
        }
        match relax_static(set, &sm.model, s_kb) {
            Ok(next) => sm = next,
            Err(_) => return Ok(None),
        }
    }
    Ok(Some((s_kb, sm)))
}

/// The coldest static envelope in [s_lo, s_hi] [k_B/baryon], scanning upwards in steps of
/// `step_kb`: the first entropy whose static model exists and whose τ = 2/3 radius is below
/// `r_max_cm`. Used when no hot start below the initial-model cap exists: CR16 §2.1 takes
/// the hottest bound envelope; a planet without one starts from the coldest static envelope
/// instead (for a strongly irradiated low-mass planet, the coldest with L ≥ 0, already
/// close to its irradiated equilibrium), since radii at late ages forget the initial
/// entropy. `None` when no entropy in the range works.
pub fn coolest_static(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    step_kb: f64,
    r_max_cm: f64,
) -> Option<(f64, StaticModel)> {
    // Trials far from the planet's hottest envelope say nothing about table edges.
    let quiet = Setup {
        domain_log: None,
        ..*set
    };
    let mut s = s_lo;
    while s <= s_hi + 1e-12 {
        if let Ok(m) = static_model_at_entropy(&quiet, s) {
            if photo_radius(&m) < r_max_cm {
                return Some((s, m));
            }
        }
        s += step_kb;
    }
    None
}
