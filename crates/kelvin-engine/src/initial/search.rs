//! The default initial entropy: the hottest bound envelope, the continuation in flux and
//! the coolest static start (module doc, step 3).

use super::*;

/// Core mass fraction of the planet below which the cap of a bound initial model at
/// [`Controls::initial_max_core_radii`] core radii is not applied (see [`with_tiny_core_cap`]).
pub const TINY_CORE_MASS_FRACTION: f64 = 0.01;

/// Mean molecular weight of the Bondi radius of the initial-model cap (the value of the
/// engine's cap, [`Controls::initial_max_bondi_fraction`]).
pub(super) const BONDI_MU: f64 = 2.35;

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
pub(super) fn with_tiny_core_cap<'a>(set: &Setup<'a>) -> Setup<'a> {
    let m_p = set.m_core_g + set.m_env_g;
    let core_cap_cm = set.controls.initial_max_core_radii * set.r_core_cm;
    if set.m_core_g >= TINY_CORE_MASS_FRACTION * m_p || set.r_max_cm < core_cap_cm * (1.0 - 1e-12) {
        return *set;
    }
    // T_eq⁴ = (1 − A) F / (4σ); R_Bondi = G M_p μ m_u / (2 k T_eq).
    let t_eq_k = set.planet.irradiation.t_eq_k().max(1.0);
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
pub(super) enum Trial {
    /// A converged static model below the radius cap.
    Bound(Box<StaticModel>),
    /// A converged static model at or above the radius cap: every hotter envelope is
    /// larger still.
    TooLarge,
    /// No model (no compact shooting guess below the Hill limit, or Newton did not
    /// converge): says nothing about hotter envelopes.
    NoModel,
}

pub(super) fn trial(set: &Setup<'_>, s_kb: f64, roots: &mut Vec<(f64, f64)>) -> Trial {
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
pub(super) struct Direct {
    s_kb: f64,
    model: StaticModel,
    open_above: bool,
}

/// Fraction of the radius cap above which a found envelope is not continued in flux: a
/// hotter bound envelope could gain at most the last 2 % in radius (≈ 0.1 k_B/baryon for
/// close-in giants).
pub(super) const NEAR_CAP_FRACTION: f64 = 0.98;

/// The hottest bound envelope found by shooting at the planet's own irradiation: scan down
/// from `s_hi` in steps of 0.5 k_B/baryon for the first bound model, then bisect the step
/// above it to `tol`.
pub(super) fn hottest_bound_direct(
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
            1e-3 * set.planet.irradiation.f_bol_erg_cm2_s,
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
pub(super) fn solve_static(
    set: &Setup<'_>,
    mut model: Model,
    s_kb: f64,
    s_c: f64,
    l_scale: f64,
) -> Result<StaticModel, StaticFailure> {
    let ctx = set.static_context(l_scale, Mode::StaticEntropy(s_c));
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
pub(super) const FLUX_CONTINUATION_MAX_FACTOR: f64 = 3.0;
/// Smallest factor in flux of one continuation step before the entropy is lowered.
pub(super) const FLUX_CONTINUATION_MIN_FACTOR: f64 = 1.02;
/// Entropy decrement [k_B/baryon] of the continuation when a flux step fails or the model
/// continued to the target flux is larger than the bound-model radius cap.
pub(super) const ENTROPY_CONTINUATION_STEP_KB: f64 = 0.25;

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
pub(super) fn continue_in_flux_capped(
    set: &Setup<'_>,
    s_lo: f64,
    s_hi: f64,
    f_min: f64,
) -> Result<Option<(f64, StaticModel)>, EngineError> {
    let target = set.planet.irradiation.f_bol_erg_cm2_s;
    let mut f_start = target / 10.0;
    let mut start = None;
    while f_start >= f_min {
        // Trials at a lower flux say nothing about the planet's own irradiation: do not
        // log their microphysics errors.
        let low = Setup {
            planet: set.at_flux(f_start),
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
            planet: set.at_flux(f_next),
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
                        planet: set.at_flux(f),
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
