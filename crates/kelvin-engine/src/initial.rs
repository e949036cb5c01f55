//! Initial models: core plus envelope at a chosen specific entropy (CR16 §2.1).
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
//!    model (radius below a fraction of the Hill radius): a bisection in s ([`hottest_bound`]).
//!    Where shooting finds no model at the hotter entropies, the continuation in flux
//!    ([`continue_in_flux`]) is tried above the entropy found, and the hotter start kept.

use crate::controls::Controls;
use crate::error::{EngineError, PhysicsError};
use crate::model::{MeshFunction, Model};
use crate::physics::Physics;
use crate::solver::{self, Context, Mode, NewtonSettings, System, S_UNIT};
use kelvin_api::constants::G_CGS;
use kelvin_api::irradiation::Irradiation;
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
    /// Bolometric flux at the planet and Bond albedo.
    pub irradiation: Irradiation,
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

impl Setup<'_> {
    /// This planet's irradiation at another bolometric flux (the flux continuation).
    fn at_flux(&self, f_bol_erg_cm2_s: f64) -> Irradiation {
        Irradiation {
            f_bol_erg_cm2_s,
            ..self.irradiation
        }
    }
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
    adiabat_newton(phys, comp, ln_p, s, ln_t_guess, 1e-9).map(|(st, _)| st)
}

/// Newton steps of [`adiabat_point`] below this end the iteration with a first-order
/// correction of ln T and ln ρ: Newton's next step, and the error of the correction, are
/// then ~(1e-6)² (quadratic convergence), below the 1e-9 of [`adiabat_state`].
const ADIABAT_POINT_LAST_STEP: f64 = 1e-6;

/// (ln T, ∇_ad, ln ρ) on the adiabat s at ln P for the shooting guess: as [`adiabat_state`],
/// but the last Newton step is applied to ln T and (through ∂ ln ρ/∂ ln T) to ln ρ instead
/// of confirmed by one more EOS call. ∇_ad is that of the last evaluated state.
fn adiabat_point(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
) -> Result<(f64, f64, f64), PhysicsError> {
    let (st, step) = adiabat_newton(phys, comp, ln_p, s, ln_t_guess, ADIABAT_POINT_LAST_STEP)?;
    Ok((
        st.ln_t + step,
        st.grad_ad.val,
        st.ln_rho.val + st.ln_rho.d_ln_t * step,
    ))
}

/// Newton in ln T for s(ln P, ln T) = s until the next step is below `last_step`: the last
/// evaluated state and that (not taken) step.
fn adiabat_newton(
    phys: &Physics,
    comp: &Composition,
    ln_p: f64,
    s: f64,
    ln_t_guess: f64,
    last_step: f64,
) -> Result<(kelvin_api::EosState, f64), PhysicsError> {
    let mut ln_t = ln_t_guess;
    for _ in 0..40 {
        let st = phys
            .eos
            .eval_pt(comp, ln_p, ln_t)
            .map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        let d = st.s.d_ln_t;
        if !(d.is_finite() && d > 0.0) {
            return Err(PhysicsError::BadValue {
                component: "eos",
                what: "ds/dlnT on the adiabat",
                value: d,
            });
        }
        let step = (-(st.s.val - s) / d).clamp(-0.5, 0.5);
        if step.abs() < last_step {
            return Ok((st, step));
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
    /// A continuous measure of how the shot ended, positive iff it reached the core:
    /// (r_base − R_core)/R_core where the envelope mass ran out at r_base, −(m − M_core)/M_env
    /// for the mass m left at R_core; NaN for other ends. A root finder's guide.
    miss: f64,
    profile: Vec<Point>,
    /// L from ∇_rad = ∇_ad at the radiative–convective boundary of the guess.
    l_rcb: f64,
    ln_p_b: f64,
}

/// Step of the shooting integration in ln P where r and m change slowly. 0.2 (was 0.1):
/// the shot is the Newton solve's guess and the bound test of the entropy search; on 60
/// population planets the final radii moved by ≤ 7e-5 relative and the search took 15 %
/// less time.
const H_LNP: f64 = 0.2;
/// Largest relative change of r or m over one shooting step (see [`shoot`]).
const MAX_REL_CHANGE: f64 = 0.2;
/// Smallest shooting step in ln P (with MAX_POINTS steps, a shot that needs less ends
/// unresolved: "not at the core").
const H_LNP_MIN: f64 = 1e-7;
/// The rest of a shot is integrated at constant density when it ends within this interval
/// in ln P (see [`shoot`]): ρ then changes by < 0.1 % (d ln ρ / d ln P = 1/Γ₁ < 1).
const DLNP_CONSTANT_DENSITY: f64 = 1e-3;
const MAX_POINTS: usize = 20_000;
const LN_P_MAX: f64 = 46.0; // P = 1e20 dyn cm⁻²: far beyond any envelope base.

fn shoot(set: &Setup<'_>, r_surf: f64, l: f64, s_c: f64, keep: bool) -> Result<Shot, PhysicsError> {
    let m_p = set.m_core_g + set.m_env_g;
    let ctx = Context {
        phys: set.phys,
        comp: set.comp,
        age_s: 0.0,
        irradiation: set.irradiation,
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
    // Returns (ln T, ∇_ad, ln ρ), ln ρ being the adiabat's at that ln T (NaN for the marker).
    let adiabat_or_colder = |ln_p: f64, guess: f64| -> Result<(f64, f64, f64), PhysicsError> {
        match adiabat_point(set.phys, set.comp, ln_p, s_c, guess) {
            Ok((lt, gad, lr)) => Ok((lt, gad.clamp(0.0, 1.0), lr)),
            Err(e) => match isothermal(ln_p) {
                Ok((_, s_b)) if s_b > s_c => Ok((ln_t_b - 1.0, 0.0, f64::NAN)),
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
        let (lt, gad, ln_rho_ad) = adiabat_or_colder(ln_p, guess)?;
        *g = (ln_p, lt, gad);
        if lt >= ln_t_b {
            // The adiabat's own state at (ln P, lt): no second EOS call.
            return Ok((lt, ln_rho_ad));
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
    let r_c = set.r_core_cm;
    for _ in 0..MAX_POINTS {
        let (k1m, k1r) = deriv(ln_p, m, r, ln_rho);
        // Close to the end of the envelope (its mass used up, or r at the core) within a
        // ln P interval below DLNP_CONSTANT_DENSITY, P, T and ρ hardly change over the
        // rest: land with ρ constant, m(r) = m + (4π/3) ρ (r'³ − r³). This is the centre of
        // a coreless body around a small stand-in core, where P is nearly uniform while
        // r and m fall steeply (d ln r / d ln P = −H_P / r diverges), and an integration
        // in ln P would need vanishing steps.
        let dlnp_rest = ((m - m_c) / -k1m).min((r - r_c) / -k1r);
        if dlnp_rest.is_finite() && (0.0..DLNP_CONSTANT_DENSITY).contains(&dlnp_rest) {
            let r3_base = r.powi(3) - 3.0 * (m - m_c) / (4.0 * PI * ln_rho.exp());
            let r_base = r3_base.max(0.0).cbrt();
            if keep {
                profile.push(Point {
                    m_ext: set.m_env_g,
                    r: r_base.max(r_c),
                    ln_p,
                    ln_t,
                });
            }
            if !l_rcb.is_finite() {
                check_rcb(ln_p, ln_t, m, &mut found_rcb, &mut l_rcb, ln_t_b + 1.0);
            }
            return Ok(Shot {
                reached_core: r_base >= r_c,
                miss: (r_base - r_c) / r_c,
                profile,
                l_rcb,
                ln_p_b: bnd.ln_p,
            });
        }
        // RK4 in ln P. The step is H_LNP unless r or m would change by more than the
        // fraction MAX_REL_CHANGE over it (near a small core, see above); a step whose
        // intermediate state overshoots (m ≤ m_core or r ≤ 0) is halved, down to
        // H_LNP_MIN.
        let rel = (k1r / r).abs().max((k1m / m).abs());
        let mut h = if rel * H_LNP > MAX_REL_CHANGE {
            (MAX_REL_CHANGE / rel).max(H_LNP_MIN)
        } else {
            H_LNP
        };
        let (k2m, k2r, k3m, k3r, g4, t4, rho4, m3, r3) = loop {
            let mut g2 = guess;
            let (_, rho2) = state_at(ln_p + 0.5 * h, &mut g2)?;
            let (k2m, k2r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k1m, r + 0.5 * h * k1r, rho2);
            let (k3m, k3r) = deriv(ln_p + 0.5 * h, m + 0.5 * h * k2m, r + 0.5 * h * k2r, rho2);
            let mut g4 = g2;
            let (t4, rho4) = state_at(ln_p + h, &mut g4)?;
            let m3 = m + h * k3m;
            let r3 = r + h * k3r;
            let overshoot = m3 <= 0.0 || r3 <= 0.0 || !(k2m.is_finite() && k3m.is_finite());
            if overshoot && h > 2.0 * H_LNP_MIN {
                h *= 0.5;
                continue;
            }
            break (k2m, k2r, k3m, k3r, g4, t4, rho4, m3, r3);
        };
        if m3 <= 0.0 || r3 <= 0.0 {
            return Ok(Shot {
                reached_core: false,
                miss: f64::NAN,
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
                miss: (r_base - r_c) / r_c,
                profile,
                l_rcb,
                ln_p_b: bnd.ln_p,
            });
        }
        if r_new < set.r_core_cm || !(r_new.is_finite() && m_new.is_finite()) {
            // The mass left where r crosses R_core (linear within the step).
            let th = (r - r_c) / (r - r_new);
            let m_at_core = m + th * (m_new - m);
            return Ok(Shot {
                reached_core: false,
                miss: if m_at_core.is_finite() {
                    -(m_at_core - m_c).max(0.0) / set.m_env_g
                } else {
                    f64::NAN
                },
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
        miss: f64::NAN,
        profile,
        l_rcb,
        ln_p_b: bnd.ln_p,
    })
}

/// Where [`find_radius`] starts.
#[derive(Clone, Copy)]
enum Start {
    /// Scan outwards from the core on the grid R_core · 1.0005 · 1.25^k.
    Core,
    /// As [`Start::Core`], but skip the grid points below `hint` [cm], the smallest radius
    /// on the compact branch of a colder envelope at the same L: a hotter envelope is
    /// puffier, so those points do not reach the core either. The grid point below the hint
    /// is shot to confirm; if it reaches the core, the scan starts at the core.
    CoreAbove(f64),
    /// Near the root `r` [cm] found at a slightly different L: bracket it within
    /// ± NEAR_BRACKETS_LN in ln R; if that fails, scan from 0.9 r.
    Near(f64),
}

/// Half-widths in ln R of the brackets of [`Start::Near`], tried in turn (the root moves by
/// ~1e-5 in ln R between the L iterations of [`static_model_at_entropy`]).
const NEAR_BRACKETS_LN: [f64; 2] = [2e-5, 1e-3];
/// Width in ln R to which the root of [`find_radius`] is bisected.
const FIND_RADIUS_TOL_LN: f64 = 1e-5;

/// Finds the smallest surface radius whose inward integration ends at the core
/// (the compact branch). `None` if no radius up to `r_max` works.
fn find_radius(
    set: &Setup<'_>,
    l: f64,
    s_c: f64,
    r_max: f64,
    start: Start,
) -> Result<Option<(f64, Shot)>, PhysicsError> {
    // The last shot that reached the core, with its ln R: every search below ends at one
    // (the upper end of its bracket moves only to a radius that reaches the core), so the
    // caller gets the root's profile without shooting it again. Each probe keeps its profile
    // for that (a push per integration step, < 1 % of a shot; the saved shot is one of ~20).
    let last_reaching: std::cell::RefCell<Option<(f64, Shot)>> = std::cell::RefCell::new(None);
    let root = |ln_r: Option<f64>| -> Result<Option<(f64, Shot)>, PhysicsError> {
        let Some(ln_r) = ln_r else { return Ok(None) };
        let r = ln_r.exp();
        match last_reaching.borrow_mut().take() {
            Some((x, shot)) if x == ln_r => Ok(Some((r, shot))),
            _ => Ok(Some((r, shoot(set, r, l, s_c, true)?))),
        }
    };
    // Whether a shot from ln R reaches the core, and its miss measure.
    let probe = |ln_r: f64| -> (bool, f64) {
        match shoot(set, ln_r.exp(), l, s_c, true) {
            Ok(s) => {
                let out = (s.reached_core, s.miss);
                if s.reached_core {
                    *last_reaching.borrow_mut() = Some((ln_r, s));
                }
                out
            }
            Err(e) => {
                // A physics failure at a trial radius (e.g. out of the tables) counts as
                // "no".
                if let Some(log) = set.domain_log {
                    let mut first = log.borrow_mut();
                    if first.is_none() {
                        *first = Some(format!(
                            "trial envelope at s = {:.3} k_B/baryon, R = {:.4e} cm, \
                             F_bol = {:.4e} erg/cm2/s: {e}",
                            s_c / S_UNIT,
                            ln_r.exp(),
                            set.irradiation.f_bol_erg_cm2_s
                        ));
                    }
                }
                (false, f64::NAN)
            }
        }
    };
    let reaches = |ln_r: f64| -> bool { probe(ln_r).0 };
    let ln_max = r_max.ln();
    // Shrinks a bracket [ln_lo (not reaching), ln_hi (reaching)] to FIND_RADIUS_TOL_LN and
    // returns its upper end. Illinois (modified regula falsi) steps on the miss measure,
    // kept at least 0.4 of the tolerance inside the bracket so that it closes from both
    // sides; a bisection step where a miss is not finite or the bracket shrank by less than
    // half in two steps.
    let bisect = |mut ln_lo: f64, mut ln_hi: f64| -> f64 {
        let (mut f_lo, mut f_hi) = (f64::NAN, f64::NAN);
        let mut side = 0i32;
        let mut width_before = ln_hi - ln_lo;
        for it in 0..80 {
            let width = ln_hi - ln_lo;
            if width < FIND_RADIUS_TOL_LN {
                break;
            }
            let guided = f_lo.is_finite() && f_hi.is_finite() && f_lo <= 0.0 && f_hi > f_lo;
            let slow = it % 2 == 0 && it > 0 && width > 0.5 * width_before;
            if it % 2 == 0 {
                width_before = width;
            }
            let mid = if guided && !slow {
                let x = ln_lo - f_lo * (ln_hi - ln_lo) / (f_hi - f_lo);
                let d = 0.4 * FIND_RADIUS_TOL_LN;
                x.clamp(ln_lo + d, ln_hi - d)
            } else {
                0.5 * (ln_lo + ln_hi)
            };
            let (ok, f) = probe(mid);
            if ok {
                ln_hi = mid;
                f_hi = if f > 0.0 { f } else { f64::NAN };
                if side == 1 {
                    f_lo *= 0.5;
                }
                side = 1;
            } else {
                ln_lo = mid;
                f_lo = if f <= 0.0 { f } else { f64::NAN };
                if side == -1 {
                    f_hi *= 0.5;
                }
                side = -1;
            }
        }
        ln_hi
    };
    let ln_core = (set.r_core_cm * 1.0005).ln();
    let step = 1.25_f64.ln();
    let (ln_lo0, r_start) = match start {
        Start::Core => (ln_core, None),
        Start::CoreAbove(hint) => {
            // The grid point below the hint, by the same additions as the scan.
            let mut x = ln_core;
            while x + step < hint.ln() && x + step <= ln_max {
                x += step;
            }
            let x_next = (x + step).min(ln_max);
            if x > ln_core && x_next > x && !reaches(x) {
                // Continue the scan of [`Start::Core`] from the next grid point.
                return root(scan(&reaches, &bisect, x, x_next, ln_max, step));
            }
            (ln_core, None)
        }
        Start::Near(r) => {
            // Brackets of growing width around r.
            for half in NEAR_BRACKETS_LN {
                let (a, b) = (r.ln() - half, r.ln() + half);
                if a <= ln_core || b > ln_max {
                    break;
                }
                if reaches(a) {
                    // Also the wider brackets' ends are above a: the root lies below.
                    break;
                }
                if reaches(b) {
                    return root(Some(bisect(a, b)));
                }
            }
            ((r * 0.9).max(set.r_core_cm * 1.0005).ln(), Some(r))
        }
    };
    let Some(ln_hi) = scan(&reaches, &bisect, ln_lo0, ln_lo0, ln_max, step) else {
        return Ok(None);
    };
    if ln_hi == ln_lo0 && r_start.is_some() {
        // The start was already above the root: search again from the core.
        return find_radius(set, l, s_c, r_max, Start::Core);
    }
    root(Some(ln_hi))
}

/// The scan of [`find_radius`]: from `x0` outwards in steps of `step` in ln R (the last
/// trial at `ln_max` itself, so that a root between the last step and r_max is not missed)
/// to the first radius reaching the core, then bisection of the step below it (`ln_lo` is
/// the largest radius known not to reach the core). Returns ln R of the root, or `x0` if
/// `x0` itself reaches the core.
fn scan(
    reaches: &dyn Fn(f64) -> bool,
    bisect: &dyn Fn(f64, f64) -> f64,
    mut ln_lo: f64,
    x0: f64,
    ln_max: f64,
    step: f64,
) -> Option<f64> {
    let mut x = x0;
    while x <= ln_max {
        if reaches(x) {
            if x == ln_lo {
                return Some(x);
            }
            return Some(bisect(ln_lo, x));
        }
        ln_lo = x;
        x = if x < ln_max && x + step > ln_max {
            ln_max
        } else {
            x + step
        };
    }
    None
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
    static_model_search(set, s_kb, None).0
}

/// [`static_model_at_entropy`] with the scan of the first shooting search started at
/// `hint` (see [`Start::CoreAbove`]). Also returns the radius found by that first search
/// (at the fixed first luminosity guess), a hint for hotter envelopes.
fn static_model_search(
    set: &Setup<'_>,
    s_kb: f64,
    hint: Option<f64>,
) -> (Result<StaticModel, StaticFailure>, Option<f64>) {
    let mut r0 = None;
    let res = static_model_inner(set, s_kb, hint, &mut r0);
    (res, r0)
}

fn static_model_inner(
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

/// Core mass fraction of the planet below which the cap of a bound initial model at
/// [`Controls::initial_max_core_radii`] core radii is not applied (see [`with_tiny_core_cap`]).
pub const TINY_CORE_MASS_FRACTION: f64 = 0.01;

/// Mean molecular weight of the Bondi radius of the initial-model cap (the value of the
/// engine's cap, [`Controls::initial_max_bondi_fraction`]).
const BONDI_MU: f64 = 2.35;

/// `set` with the radius cap of a bound initial model recomputed without the limit in core
/// radii when the core is less than [`TINY_CORE_MASS_FRACTION`] of the planet's mass and that
/// limit is the binding one.
///
/// Why: the limit in core radii rules out envelopes far larger than their core, a sign of an
/// unbound start for a planet whose core carries the mass. For a gas giant on a tiny core
/// (a coreless planet's stand-in core: 0.02 M⊕, 0.3 R⊕) the core is only the inner boundary
/// of the envelope, and 20 core radii (6 R⊕) is far below any giant. The physical limits of
/// a bound envelope, a fraction of the Hill radius (the Roche lobe in the fallback search)
/// and of the Bondi radius at T_eq, still apply.
fn with_tiny_core_cap<'a>(set: &Setup<'a>) -> Setup<'a> {
    let m_p = set.m_core_g + set.m_env_g;
    let core_cap_cm = set.controls.initial_max_core_radii * set.r_core_cm;
    if set.m_core_g >= TINY_CORE_MASS_FRACTION * m_p || set.r_max_cm < core_cap_cm * (1.0 - 1e-12) {
        return *set;
    }
    // T_eq⁴ = (1 − A) F / (4σ); R_Bondi = G M_p μ m_u / (2 k T_eq).
    let t_eq_k = set.irradiation.t_eq_k().max(1.0);
    let r_bondi_cm = G_CGS * m_p * BONDI_MU * kelvin_api::constants::M_U_CGS
        / (2.0 * kelvin_api::constants::K_BOLTZMANN_CGS * t_eq_k);
    let cap_cm = (set.controls.initial_max_hill_fraction * set.r_hill_cm)
        .min(set.controls.initial_max_bondi_fraction * r_bondi_cm);
    Setup {
        r_max_cm: cap_cm.max(set.r_max_cm),
        ..*set
    }
}

/// Outcome of one trial entropy of the hottest-bound search.
enum Trial {
    /// A converged static model below the radius cap.
    Bound(Box<StaticModel>),
    /// A converged static model at or above the radius cap: every hotter envelope is
    /// larger still.
    TooLarge,
    /// No model (no compact shooting guess below the Hill limit, or Newton did not
    /// converge): says nothing about hotter envelopes.
    NoModel,
}

fn trial(set: &Setup<'_>, s_kb: f64, roots: &mut Vec<(f64, f64)>) -> Trial {
    // The first-search root of the hottest colder envelope tried so far.
    let hint = roots
        .iter()
        .filter(|(s, _)| *s < s_kb)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|&(_, r)| r);
    let (r, r0) = static_model_search(set, s_kb, hint);
    if let Some(r0) = r0 {
        roots.push((s_kb, r0));
    }
    match r {
        Ok(m) if photo_radius(&m) < set.r_max_cm => Trial::Bound(Box::new(m)),
        Ok(_) => Trial::TooLarge,
        Err(_) => Trial::NoModel,
    }
}

/// Result of the direct search: the entropy, its model, and whether the failure just above
/// it was [`Trial::NoModel`] (a hotter bound envelope may then exist that shooting did not
/// find).
struct Direct {
    s_kb: f64,
    model: StaticModel,
    open_above: bool,
}

/// Fraction of the radius cap above which a found envelope is not continued in flux: a
/// hotter bound envelope could gain at most the last 2 % in radius (≈ 0.1 k_B/baryon for
/// close-in giants).
const NEAR_CAP_FRACTION: f64 = 0.98;

/// The hottest bound envelope found by shooting at the planet's own irradiation: scan down
/// from `s_hi` in steps of 0.5 k_B/baryon for the first bound model, then bisect the step
/// above it to `tol`.
fn hottest_bound_direct(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    tol: f64,
) -> Result<Direct, EngineError> {
    let step = 0.5;
    let mut roots = Vec::new();
    let mut s = s_hi;
    let mut found = None;
    let mut open_above = false;
    while s >= s_lo - 1e-12 {
        match trial(set, s, &mut roots) {
            Trial::Bound(m) => {
                found = Some((s, *m));
                break;
            }
            Trial::TooLarge => open_above = false,
            Trial::NoModel => open_above = true,
        }
        s -= step;
    }
    let Some((s_ok, model)) = found else {
        return Err(EngineError::InitialModel {
            reason: format!("no bound static envelope for s in [{s_lo}, {s_hi}] k_B/baryon"),
        });
    };
    let mut best = Direct {
        s_kb: s_ok,
        model,
        open_above,
    };
    if s_ok >= s_hi {
        return Ok(best);
    }
    let (mut lo, mut hi) = (s_ok, (s_ok + step).min(s_hi));
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        match trial(set, mid, &mut roots) {
            Trial::Bound(m) => {
                lo = mid;
                best.s_kb = mid;
                best.model = *m;
            }
            Trial::TooLarge => {
                hi = mid;
                best.open_above = false;
            }
            Trial::NoModel => {
                hi = mid;
                best.open_above = true;
            }
        }
    }
    Ok(best)
}

/// The hottest bound envelope: the largest s in [s_lo, s_hi] with a bound static model
/// (τ = 2/3 radius below `set.r_max_cm`, see [`with_tiny_core_cap`]), to `tol` k_B/baryon.
///
/// First by shooting at the planet's own irradiation (a scan down from `s_hi` and a
/// bisection). For close-in giants shooting fails at the hot entropies (the
/// isothermal-over-adiabat guess is poor under a thick outer radiative zone) and can succeed
/// only at a cold one, which would start the planet colder than it is at 0.3 Gyr. So when the
/// entropy just above the one found had no model at all (rather than a model above the cap)
/// and the model found is not already close to the cap, the continuation in flux
/// ([`continue_in_flux`]) is tried over the entropies above, and the hotter of the two kept.
pub fn hottest_bound(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    tol: f64,
) -> Result<(f64, StaticModel), EngineError> {
    let set = with_tiny_core_cap(set);
    let direct = hottest_bound_direct(&set, s_lo, s_hi, tol)?;
    let near_cap = photo_radius(&direct.model) >= NEAR_CAP_FRACTION * set.r_max_cm;
    if direct.open_above && !near_cap && direct.s_kb + tol < s_hi {
        if let Ok(Some((s2, m2))) = continue_in_flux_capped(
            &set,
            direct.s_kb,
            s_hi,
            1e-3 * set.irradiation.f_bol_erg_cm2_s,
        ) {
            if s2 > direct.s_kb {
                return Ok((s2, m2));
            }
        }
    }
    Ok((direct.s_kb, direct.model))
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
        irradiation: set.irradiation,
        l_scale,
        mode: Mode::StaticEntropy(s_c),
        boundary_guess: None,
    };
    match solver::newton_with(
        &ctx,
        &crate::mlt::Transport::from_controls(set.controls),
        &mut model,
        &static_settings(set.controls),
    ) {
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
/// `set`, starting from an existing model (a continuation step of [`continue_in_flux`]: the
/// model is built by relaxation from a cooler one).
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
    continue_in_flux_capped(&with_tiny_core_cap(set), s_lo, s_hi, f_min)
}

/// [`continue_in_flux`] with the radius cap of `set` as given.
fn continue_in_flux_capped(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    f_min: f64,
) -> Result<Option<(f64, StaticModel)>, EngineError> {
    let target = set.irradiation.f_bol_erg_cm2_s;
    let mut f_start = target / 10.0;
    let mut start = None;
    while f_start >= f_min {
        // Trials at a lower flux say nothing about the planet's own irradiation: do not
        // log their microphysics errors.
        let low = Setup {
            irradiation: set.at_flux(f_start),
            domain_log: None,
            ..*set
        };
        if let Ok(d) = hottest_bound_direct(&low, s_lo, s_hi, set.controls.initial_s_tolerance_kb) {
            start = Some((d.s_kb, d.model));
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
            irradiation: set.at_flux(f_next),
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
                    let here = Setup {
                        irradiation: set.at_flux(f),
                        ..*set
                    };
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

/// The coldest static envelope in [s_lo, s_hi] [k_B/baryon] that cools, scanning upwards in
/// steps of `step_kb`: the first entropy whose static model exists, whose τ = 2/3 radius is
/// below `r_max_cm` and whose intrinsic luminosity is at least `l_min` (the core's heating
/// at age 0, L_radio(0) of CR16 eq. 4). Used when no hot start below the initial-model cap
/// exists. CR16 §2.1 start from a hot, re-inflated envelope that then cools; a colder start,
/// with L_int < L_core, takes heat in from the core (or, with L_int < 0, from the irradiated
/// atmosphere) and heats up: 1 M⊕, f_env = 1e-4 at 1000 F⊕ from s = 5 had T_base = 213 K
/// under T_eq = 1565 K and L_int = −2.3e23 erg/s. The coldest envelope with L_int ≥ l_min
/// lies within one step above the envelope's equilibrium with its core and irradiation,
/// and radii at late ages forget the initial entropy. Trials search for a radius up to
/// `r_max_cm` (not only to the initial-model fraction of the Hill radius).
///
/// When no bound envelope in the range cools (every bound model is fainter than the core's
/// heating: then no bound start in equilibrium exists and the planet heats up whatever its
/// start), the coldest bound static envelope, the start before this rule. The flag says
/// whether the start found cools. `None` when no entropy in the range has a bound model;
/// `smallest_oversize` then holds the smallest radius [cm] (and its entropy) of the static
/// envelopes that exist but lie beyond `r_max_cm`, if any does.
pub fn coolest_static(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    step_kb: f64,
    r_max_cm: f64,
    l_min: f64,
    smallest_oversize: &mut Option<(f64, f64)>,
) -> Option<(f64, StaticModel, bool)> {
    // Trials far from the planet's hottest envelope say nothing about table edges.
    let hill_fraction = if set.r_hill_cm > 0.0 {
        (r_max_cm / set.r_hill_cm).max(set.controls.initial_max_hill_fraction)
    } else {
        set.controls.initial_max_hill_fraction
    };
    let wide = Controls {
        initial_max_hill_fraction: hill_fraction,
        ..set.controls.clone()
    };
    let quiet = Setup {
        domain_log: None,
        controls: &wide,
        ..*set
    };
    let mut coldest: Option<(f64, StaticModel)> = None;
    let mut s = s_lo;
    while s <= s_hi + 1e-12 {
        if let Ok(m) = static_model_at_entropy(&quiet, s) {
            let r = photo_radius(&m);
            if r >= r_max_cm {
                if smallest_oversize.is_none_or(|(_, r0)| r < r0) {
                    *smallest_oversize = Some((s, r));
                }
                // Hotter envelopes are larger still.
                if coldest.is_some() {
                    break;
                }
            } else if m.model.l[0] >= l_min {
                return Some((s, m, true));
            } else if coldest.is_none() {
                coldest = Some((s, m));
            }
        }
        s += step_kb;
    }
    coldest.map(|(s, m)| (s, m, false))
}
