//! Initial models: the start the planet description asks for (CR16 §2.1 by default), with
//! its fallbacks, and the colder starts of cooler restarts.

use super::inputs::Prepared;
use super::stop::{StopReason, UnboundReason};
use crate::controls::Controls;
use crate::error::EngineError;
use crate::initial::{self, Setup, StaticFailure, StaticModel};
use crate::planet::{cr16_s_max_kb, InitialState};
use kelvin_api::constants::{M_EARTH_CGS, R_EARTH_CGS};

impl Prepared<'_> {
    /// The first start of the run: its initial entropy [k_B/baryon] and static model, or,
    /// when there is none, the stop at age 0 that says why.
    pub(super) fn first_start(
        &self,
    ) -> Result<Result<(f64, StaticModel), StopReason>, EngineError> {
        let set = self.setup();
        let mut smallest_oversize = None;
        let Some(found) = build_initial(
            &set,
            self.run.spec.initial,
            self.m_p / M_EARTH_CGS,
            self.roche_fraction,
            self.r_max_roche_cm,
            self.r_max_evolution_cm,
            &mut smallest_oversize,
        )?
        else {
            // A search whose trial envelopes (at the planet's own irradiation) left the
            // microphysics tables has not shown that no bound envelope exists: whether one
            // exists is undetermined with these tables; say which table stopped it.
            let stop = match self.domain_log.borrow_mut().take() {
                Some(detail) => StopReason::OutsideMicrophysicsDomain {
                    age_yr: 0.0,
                    detail: format!("no initial model found; {detail}"),
                },
                None => StopReason::EnvelopeUnbound {
                    age_yr: 0.0,
                    reason: match self.run.spec.initial {
                        InitialState::Default => {
                            UnboundReason::NoBoundStart(Box::new(self.no_start_numbers(
                                smallest_oversize.map(|(s, r)| (s, r / R_EARTH_CGS)),
                            )))
                        }
                        _ => UnboundReason::NoStaticModel,
                    },
                },
            };
            return Ok(Err(stop));
        };
        Ok(Ok(found))
    }
}

/// Largest number of cooler restarts of a default-start run (see [`crate::evolve`]).
pub(crate) const COOLER_RESTARTS: usize = 4;
/// Entropy decrement of one cooler restart [k_B/baryon].
const COOLER_RESTART_STEP_KB: f64 = 1.0;
/// Entropy step of the coldest-static-envelope scan of the initial model [k_B/baryon].
const COOLEST_SCAN_STEP_KB: f64 = 0.25;

/// The next colder start below `s_kb`: the first static envelope at s_kb − k·step (k ≥ 1)
/// that exists and is bound (τ = 2/3 radius below `r_max_cm`), not below `s_floor`.
pub(super) fn next_cooler_start(
    set: &Setup<'_>,
    s_kb: f64,
    s_floor: f64,
    r_max_cm: f64,
) -> Option<(f64, StaticModel)> {
    let mut s = s_kb - COOLER_RESTART_STEP_KB;
    while s >= s_floor - 1e-12 {
        if let Ok(m) = initial::static_model_at_entropy(set, s) {
            if initial::photo_radius(&m) < r_max_cm {
                return Some((s, m));
            }
        }
        s -= COOLER_RESTART_STEP_KB;
    }
    None
}

/// Builds the initial model requested by the planet description. `Ok(None)` means no bound
/// static envelope exists (a stop reason, not an error).
///
/// `roche_fraction` is the Roche-lobe radius over the Hill radius and `r_max_roche_cm` the
/// radius cap of a bound model with the Hill-radius cap replaced by the Roche lobe (the
/// fallback search of the default initial state).
fn build_initial(
    set: &Setup<'_>,
    initial: InitialState,
    m_p_mearth: f64,
    roche_fraction: f64,
    r_max_roche_cm: f64,
    r_max_evolution_cm: f64,
    smallest_oversize: &mut Option<(f64, f64)>,
) -> Result<Option<(f64, StaticModel)>, EngineError> {
    let at = |s: f64| -> Result<Option<StaticModel>, EngineError> {
        match initial::static_model_at_entropy(set, s) {
            Ok(m) => Ok(Some(m)),
            Err(StaticFailure::Unbound { .. }) => Ok(None),
            Err(StaticFailure::NotConverged { s_kb, reason }) => Err(EngineError::InitialModel {
                reason: format!("static model at s = {s_kb} k_B/baryon did not converge: {reason}"),
            }),
            Err(StaticFailure::Physics(e)) => Err(e.into()),
        }
    };
    match initial {
        InitialState::EntropyKb(s) => Ok(at(s)?.map(|m| (s, m))),
        InitialState::Default => {
            let s_law = cr16_s_max_kb(m_p_mearth);
            let law = if m_p_mearth >= 17.0 {
                at(s_law).ok().flatten()
            } else {
                None
            };
            if let Some(m) = law {
                Ok(Some((s_law, m)))
            } else {
                // Below 17 M⊕, or when the law's entropy has no bound static model with
                // this EOS: the hottest bound envelope, capped by the law.
                let s_lo = set.controls.initial_s_min_kb.min(s_law - 0.5);
                match initial::hottest_bound(set, s_lo, s_law, set.controls.initial_s_tolerance_kb)
                {
                    Ok(x) => Ok(Some(x)),
                    Err(EngineError::InitialModel { .. })
                        if roche_fraction > set.controls.initial_max_hill_fraction =>
                    {
                        // Fallback: no bound model within `initial_max_hill_fraction` of the
                        // Hill radius. Search again up to the planet's Roche lobe (Eggleton
                        // 1983), the physical limit of a bound envelope.
                        let wide = Controls {
                            initial_max_hill_fraction: roche_fraction,
                            ..set.controls.clone()
                        };
                        let set2 = Setup {
                            r_max_cm: r_max_roche_cm,
                            controls: &wide,
                            ..*set
                        };
                        match initial::hottest_bound(
                            &set2,
                            s_lo,
                            s_law,
                            set.controls.initial_s_tolerance_kb,
                        ) {
                            Ok(x) => Ok(Some(x)),
                            Err(EngineError::InitialModel { .. }) => initial::continue_in_flux(
                                set,
                                s_lo,
                                s_law,
                                1e-3 * set.planet.irradiation.f_bol_erg_cm2_s,
                            ),
                            Err(e) => Err(e),
                        }
                    }
                    // Fallback: relax a model found at a lower irradiation (down to 1e-3 of
                    // the planet's flux) to this one.
                    Err(EngineError::InitialModel { .. }) => initial::continue_in_flux(
                        set,
                        s_lo,
                        s_law,
                        1e-3 * set.planet.irradiation.f_bol_erg_cm2_s,
                    ),
                    Err(e) => Err(e),
                }
                .map(|found| {
                    // Last fallback: no hot start below the initial-model radius cap exists
                    // (strongly irradiated low-mass planets, whose coldest static envelope
                    // with L ≥ 0 is already larger than the cap). Start from the coldest
                    // static envelope the evolution itself accepts as bound.
                    found.or_else(|| {
                        initial::coolest_static(
                            set,
                            s_lo,
                            s_law,
                            COOLEST_SCAN_STEP_KB,
                            r_max_evolution_cm,
                            l_core_at_start(set),
                            smallest_oversize,
                        )
                        .map(|(s, m, _)| (s, m))
                    })
                })
            }
        }
        InitialState::LuminosityErgS(target) => {
            secant_on_entropy(set, m_p_mearth, |sm| sm.model.l[0].ln() - target.ln())
        }
        InitialState::RadiusRearth(target) => secant_on_entropy(set, m_p_mearth, |sm| {
            (sm.system.boundary.r_photo_cm / R_EARTH_CGS).ln() - target.ln()
        }),
    }
}

/// The core's heating of the envelope at age 0 [erg/s]: L_radio(0) (CR16 eq. 4; 0 with the
/// core's heat off). A static envelope with a smaller intrinsic luminosity takes heat in
/// from the core and heats up. A failure of the core model counts as 0 (then only L_int ≥ 0
/// is asked of a start).
fn l_core_at_start(set: &Setup<'_>) -> f64 {
    set.planet
        .phys
        .core
        .l_radio_erg_s(set.m_core_g, 0.0)
        .ok()
        .filter(|l| l.is_finite())
        .unwrap_or(0.0)
        .max(0.0)
}

/// Finds the entropy whose static model zeroes `f` (monotone increasing in s), by secant
/// iteration from two starting entropies, with bisection safeguards.
fn secant_on_entropy(
    set: &Setup<'_>,
    m_p_mearth: f64,
    f: impl Fn(&StaticModel) -> f64,
) -> Result<Option<(f64, StaticModel)>, EngineError> {
    let eval = |s: f64| -> Option<(f64, StaticModel)> {
        initial::static_model_at_entropy(set, s)
            .ok()
            .map(|m| (f(&m), m))
    };
    let s_law = cr16_s_max_kb(m_p_mearth);
    let mut lo = set.controls.initial_s_min_kb.min(s_law - 2.0);
    let mut hi = s_law + 1.0;
    let Some((f_lo, _)) = eval(lo) else {
        return Ok(None);
    };
    if f_lo > 0.0 {
        return Err(EngineError::InitialModel {
            reason: format!("target below the coldest model tried (s = {lo} k_B/baryon)"),
        });
    }
    // Find a bound upper end with f > 0 (shrink towards lo while unbound).
    let mut f_hi = f64::NAN;
    for _ in 0..30 {
        match eval(hi) {
            Some((fh, _)) => {
                f_hi = fh;
                break;
            }
            None => hi = 0.5 * (lo + hi),
        }
    }
    if !(f_hi > 0.0) {
        return Ok(None);
    }
    let mut best: Option<(f64, StaticModel)> = None;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        match eval(mid) {
            Some((fm, m)) => {
                if fm.abs() < 1e-6 || hi - lo < 1e-7 {
                    return Ok(Some((mid, m)));
                }
                if fm < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
                best = Some((mid, m));
            }
            None => hi = mid,
        }
    }
    Ok(best)
}
