//! The radius whose inward integration ends at the core (bisection on the compact branch).

use super::*;

/// Where [`find_radius`] starts.
#[derive(Clone, Copy)]
pub(super) enum Start {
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
pub(super) const NEAR_BRACKETS_LN: [f64; 2] = [2e-5, 1e-3];
/// Width in ln R to which the root of [`find_radius`] is bisected.
pub(super) const FIND_RADIUS_TOL_LN: f64 = 1e-5;

/// Finds the smallest surface radius whose inward integration ends at the core
/// (the compact branch). `None` if no radius up to `r_max` works.
pub(super) fn find_radius(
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
                            set.planet.irradiation.f_bol_erg_cm2_s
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
pub(super) fn scan(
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
