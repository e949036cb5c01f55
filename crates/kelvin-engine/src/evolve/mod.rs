//! The evolution loop: initial model, BDF2 (or backward-Euler) steps with retries, mass loss,
//! stops.

use crate::checkpoint::Checkpoint;
use crate::controls::{Controls, TimeIntegrator};
use crate::error::{EngineError, InputError, PhysicsError};
use crate::initial::{self, Setup, StaticFailure, StaticModel};
use crate::model::Model;
use crate::physics::{EscapeInput, EscapeRate, EscapeRegime, Physics};
use crate::planet::{cr16_s_max_kb, InitialState, PlanetSpec, ResolvedPlanet};
use crate::remesh;
use crate::solver::{self, Context, Mode, NewtonFailure, NewtonSettings, System, S_UNIT};
use kelvin_api::constants::{
    G_CGS, K_BOLTZMANN_CGS, M_EARTH_CGS, M_U_CGS, R_EARTH_CGS, SIGMA_SB_CGS, YEAR_S,
};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::time::Instant;

/// One row of the history: the state after an accepted step (model 0 = the initial model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// Model number (0 = initial model).
    pub model_number: usize,
    /// Age [yr].
    pub star_age: f64,
    /// Time step that led to this model [yr].
    pub dt: f64,
    /// Total mass [M⊕].
    pub mass_mearth: f64,
    /// Core mass [M⊕].
    pub core_mass_mearth: f64,
    /// Envelope mass [M⊕].
    pub envelope_mass_mearth: f64,
    /// Envelope mass fraction M_env / M_p.
    pub f_env: f64,
    /// Radius at τ = 2/3 [R⊕] (the reported planet radius, CR16 §2.2).
    pub radius_rearth: f64,
    /// Radius of the outer face of the mesh (atmosphere base at fixed τ) [R⊕].
    pub boundary_radius_rearth: f64,
    /// Radius at τ_v = 1 [R⊕] (mass-loss radius, CR16 §2.3).
    pub visible_radius_rearth: f64,
    /// Core radius [R⊕].
    pub core_radius_rearth: f64,
    /// Effective temperature (T_int⁴ + T_eq⁴)^¼ [K], with T_int⁴ signed (see `t_int_k`).
    pub t_eff_k: f64,
    /// Intrinsic temperature (L / 4πσR²)^¼ at R(τ = 2/3) [K], signed with the net flux:
    /// a net inward flux through the surface (L < 0, the envelope heated by the irradiated
    /// outer layers, e.g. as it decompresses under mass loss) is reported as −|T_int⁴|^¼.
    pub t_int_k: f64,
    /// Equilibrium temperature [K].
    pub t_eq_k: f64,
    /// Intrinsic luminosity at the top of the envelope [erg s⁻¹].
    pub l_int_erg_s: f64,
    /// Core luminosity L_core (CR16 eq. 4) [erg s⁻¹].
    pub l_core_erg_s: f64,
    /// Radiogenic luminosity [erg s⁻¹].
    pub l_radio_erg_s: f64,
    /// Temperature of the base zone [K].
    pub t_base_k: f64,
    /// Pressure of the base zone [dyn cm⁻²].
    pub p_base_dyn_cm2: f64,
    /// Specific entropy of the base zone [k_B/baryon].
    pub s_base_kb: f64,
    /// Mass-loss rate applied in the step [g s⁻¹].
    pub mdot_g_s: f64,
    /// Escape regime of that rate.
    pub escape_regime: EscapeRegime,
    /// XUV flux at the planet [erg cm⁻² s⁻¹].
    pub f_xuv_erg_cm2_s: f64,
    /// Bolometric flux at the planet [erg cm⁻² s⁻¹].
    pub f_bol_erg_cm2_s: f64,
    /// Hill radius [R⊕].
    pub r_hill_rearth: f64,
    /// Number of zones.
    pub num_zones: usize,
    /// Newton iterations of the step.
    pub num_newton_iters: usize,
    /// Retries (and redos) of the step.
    pub num_retries: usize,
    /// Mass lost since the start, ∫Ṁ dt [g].
    pub mass_lost_g: f64,
    /// Total energy E = Σ dm (u − G m / r) + c_v M_core T_base [erg].
    pub e_total_erg: f64,
    /// Cumulative energy error (E − E₀ + ∫(L_int − L_radio) dt) / ∫|L_int| dt (no mass loss).
    pub rel_e_err: f64,
}

/// A profile: per-zone columns, zone 1 (index 0) = surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Profile {
    /// Model number.
    pub model_number: usize,
    /// Age [yr].
    pub star_age: f64,
    /// Zone number (1 = surface).
    pub zone: Vec<usize>,
    /// Mass inside the top face of the zone [g].
    pub mass_g: Vec<f64>,
    /// Zone mass [g].
    pub dm_g: Vec<f64>,
    /// Radius of the top face [cm].
    pub radius_cm: Vec<f64>,
    /// ln P at the zone centre [dyn cm⁻²].
    pub ln_p: Vec<f64>,
    /// ln T at the zone centre [K].
    pub ln_t: Vec<f64>,
    /// Density [g cm⁻³].
    pub rho: Vec<f64>,
    /// Luminosity through the top face [erg s⁻¹].
    pub l_erg_s: Vec<f64>,
    /// Specific entropy [k_B/baryon].
    pub s_kb: Vec<f64>,
    /// ∇ used at the top face.
    pub grad: Vec<f64>,
    /// ∇_ad at the top face.
    pub grad_ad: Vec<f64>,
    /// ∇_rad at the top face.
    pub grad_rad: Vec<f64>,
    /// Rosseland opacity at the zone centre [cm² g⁻¹].
    pub kappa: Vec<f64>,
    /// Convective top face (Schwarzschild).
    pub convective: Vec<bool>,
}

/// Receives every accepted step and the profiles.
pub trait Observer {
    /// Called after every accepted step (and once for the initial model).
    fn on_step(&mut self, row: &HistoryRow);
    /// Whether a profile is wanted for this row (in addition to `profile_interval`).
    fn wants_profile(&self, _row: &HistoryRow) -> bool {
        false
    }
    /// Called with a profile when one is due.
    fn on_profile(&mut self, _row: &HistoryRow, _profile: &Profile) {}
    /// Called with a checkpoint of the run (see [`evolve_with_checkpoints`]).
    fn on_checkpoint(&mut self, _checkpoint: &Checkpoint) {}
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullObserver;

impl Observer for NullObserver {
    fn on_step(&mut self, _row: &HistoryRow) {}
}

/// An observer that keeps every row in memory.
#[derive(Debug, Default, Clone)]
pub struct HistoryRecorder {
    /// Rows so far.
    pub rows: Vec<HistoryRow>,
    /// Profiles so far.
    pub profiles: Vec<Profile>,
}

impl Observer for HistoryRecorder {
    fn on_step(&mut self, row: &HistoryRow) {
        self.rows.push(row.clone());
    }
    fn on_profile(&mut self, _row: &HistoryRow, profile: &Profile) {
        self.profiles.push(profile.clone());
    }
}

/// Why the envelope is called unbound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum UnboundReason {
    /// No bound static envelope at the requested initial state.
    NoStaticModel,
    /// The τ = 2/3 radius exceeded the Hill-radius limit.
    BeyondHillRadius,
    /// The escape model reported Roche-lobe overflow (R_EUV ≥ R_Hill).
    RocheLobeOverflow,
    /// The τ = 2/3 radius exceeded `unbound_bondi_fraction` of the Bondi radius at T_eq: the
    /// envelope has inflated into the boil-off regime (Owen & Wu 2016), where it is not
    /// hydrostatic.
    BeyondBondiRadius,
    /// No bound static envelope at any entropy of the initial-model search: the numbers the
    /// search was held to.
    NoBoundStart(Box<NoStartNumbers>),
}

/// The limits a search for a bound initial model was held to, and what it found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoStartNumbers {
    /// Largest τ = 2/3 radius accepted as bound [R⊕]: min(unbound_hill_fraction R_Hill,
    /// unbound_bondi_fraction R_Bondi).
    pub r_limit_rearth: f64,
    /// Bondi radius at T_eq [R⊕].
    pub r_bondi_rearth: f64,
    /// Hill radius [R⊕].
    pub r_hill_rearth: f64,
    /// Core radius [R⊕].
    pub r_core_rearth: f64,
    /// Equilibrium temperature [K].
    pub t_eq_k: f64,
    /// Entropy range searched [k_B/baryon].
    pub s_range_kb: (f64, f64),
    /// The smallest static envelope found beyond the limit: (entropy [k_B/baryon], τ = 2/3
    /// radius [R⊕]); `None` when no static envelope exists at all in the range.
    pub smallest_static_beyond_limit: Option<(f64, f64)>,
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
#[non_exhaustive]
pub enum StopReason {
    /// The requested age was reached.
    MaxAge,
    /// f_env fell below `strip_f_env`: the planet is a bare core from this age on.
    EnvelopeStripped {
        /// Age at which the threshold was reached [yr].
        age_yr: f64,
    },
    /// The envelope is not bound.
    EnvelopeUnbound {
        /// Age [yr].
        age_yr: f64,
        /// Why.
        reason: UnboundReason,
    },
    /// The structure reached the edge of a microphysics component's domain (e.g. the
    /// SCvH95 hydrogen table ends at log P = 11.4 on its log T ≤ 3.54 isotherms, so a cold
    /// adiabat at P > 0.25 Mbar and T < 4200 K has no EOS), and smaller time steps did not
    /// avoid it. Not a solver failure: the physics given cannot describe the next state.
    /// At age 0 it means the initial-model search found no bound envelope while some of its
    /// trial envelopes at the planet's irradiation left a table (whether a bound envelope
    /// exists is then undetermined with these tables).
    OutsideMicrophysicsDomain {
        /// Age of the last accepted model [yr].
        age_yr: f64,
        /// The component's error at the first failed attempt.
        detail: String,
    },
    /// The retry budget was exhausted.
    NumericalFailure {
        /// Age of the last accepted model [yr].
        age_yr: f64,
        /// Time step of the last attempt [yr].
        dt_yr: f64,
        /// What failed in the last attempt.
        reason: String,
    },
    /// The step limit `max_steps` was reached.
    MaxSteps,
}

impl StopReason {
    /// A short label (`max_age`, `envelope_stripped`, …) for tables.
    pub fn label(&self) -> &'static str {
        match self {
            Self::MaxAge => "max_age",
            Self::EnvelopeStripped { .. } => "envelope_stripped",
            Self::EnvelopeUnbound { .. } => "envelope_unbound",
            Self::OutsideMicrophysicsDomain { .. } => "outside_microphysics_domain",
            Self::NumericalFailure { .. } => "numerical_failure",
            Self::MaxSteps => "max_steps",
        }
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Why it stopped.
    pub stop: StopReason,
    /// Accepted steps.
    pub steps: usize,
    /// Retries and redos.
    pub retries: usize,
    /// Newton iterations over all attempts.
    pub newton_iterations: usize,
    /// Mass lost ∫Ṁ dt [g].
    pub mass_lost_g: f64,
    /// Entropy of the initial model [k_B/baryon].
    pub initial_entropy_kb: f64,
    /// The last row (the initial model's row when no step was taken); `None` if no model
    /// exists (no bound initial model).
    pub final_row: Option<HistoryRow>,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// The last accepted model (for restarts and failure diagnosis).
    #[serde(skip)]
    pub final_model: Option<Model>,
}

/// The outcome of one attempted step (MESA's protocol).
#[derive(Debug)]
pub enum StepOutcome {
    /// Accepted; go on.
    KeepGoing,
    /// Newton failed or a physics call failed: retry with a smaller dt.
    Retry(String),
    /// Converged but the changes were too large: redo with a smaller dt.
    Redo(f64),
    /// Stop.
    Terminate(StopReason),
}

/// Orbit and irradiation resolved with the host.
#[derive(Debug, Clone, Copy)]
struct Orbit {
    a_cm: f64,
    r_hill_cm: f64,
}

fn resolve_orbit(p: &ResolvedPlanet, phys: &Physics, m_p: f64) -> Result<Orbit, EngineError> {
    let a_cm = match (p.a_cm, p.flux_erg_cm2_s) {
        (Some(a), _) => a,
        (None, Some(f)) => phys.host.equivalent_orbit_cm(0.0, f)?,
        (None, None) => {
            return Err(InputError::OutOfRange {
                field: "a_au",
                value: f64::NAN,
                reason: "give a_au or flux_fearth",
            }
            .into())
        }
    };
    let m_star = phys.host.mass_g();
    if !(m_star.is_finite() && m_star > 0.0 && a_cm.is_finite() && a_cm > 0.0) {
        return Err(PhysicsError::BadValue {
            component: phys.host.id(),
            what: "stellar mass or orbit",
            value: m_star,
        }
        .into());
    }
    Ok(Orbit {
        a_cm,
        r_hill_cm: a_cm * (m_p / (3.0 * m_star)).cbrt(),
    })
}

fn f_bol(phys: &Physics, orbit: &Orbit, age_s: f64) -> Result<f64, PhysicsError> {
    phys.host.f_bol_erg_cm2_s(age_s, orbit.a_cm)
}

fn f_xuv(phys: &Physics, orbit: &Orbit, age_s: f64) -> Result<f64, PhysicsError> {
    phys.host.f_xuv_erg_cm2_s(age_s, orbit.a_cm)
}

/// Total energy of the envelope plus the core's thermal energy [erg] (see [`HistoryRow`]).
pub fn total_energy(model: &Model, sys: &System, cv_mcore: f64) -> f64 {
    let n = model.n();
    let m_face = model.m_face();
    let mut e = 0.0;
    // r³ at the top face of zone k (the bottom face of zone k − 1, formed once).
    let mut r_top3 = model.ln_r.first().map_or(0.0, |&ln_r| (3.0 * ln_r).exp());
    for k in 0..n {
        let r_bot3 = if k + 1 < n {
            (3.0 * model.ln_r[k + 1]).exp()
        } else {
            model.r_core_cm.powi(3)
        };
        let r_c = (0.5 * (r_top3 + r_bot3)).cbrt();
        let m_c = m_face[k] - 0.5 * model.dm[k];
        e += model.dm[k] * (sys.zones[k].u - G_CGS * m_c / r_c);
        r_top3 = r_bot3;
    }
    e + cv_mcore * model.ln_t[n - 1].exp()
}

fn make_profile(model: &Model, sys: &System, number: usize, age_yr: f64) -> Profile {
    let n = model.n();
    let m_face = model.m_face();
    let mut p = Profile {
        model_number: number,
        star_age: age_yr,
        ..Profile::default()
    };
    for k in 0..n {
        let z = &sys.zones[k];
        let f = &sys.faces[k];
        p.zone.push(k + 1);
        p.mass_g.push(m_face[k]);
        p.dm_g.push(model.dm[k]);
        p.radius_cm.push(model.ln_r[k].exp());
        p.ln_p.push(model.ln_p[k]);
        p.ln_t.push(model.ln_t[k]);
        p.rho.push(z.ln_rho.exp());
        p.l_erg_s.push(model.l[k]);
        p.s_kb.push(z.s / S_UNIT);
        p.grad.push(f.grad);
        p.grad_ad.push(f.grad_ad);
        p.grad_rad.push(f.grad_rad);
        p.kappa.push(z.ln_kap.exp());
        p.convective.push(f.convective);
    }
    p
}

/// Per-run fixed quantities.
pub(crate) struct Run<'a> {
    pub(crate) phys: &'a Physics,
    pub(crate) spec: &'a PlanetSpec,
    pub(crate) controls: &'a Controls,
    orbit: Orbit,
    cv_mcore: f64,
    max_age_s: f64,
}

struct StepStats {
    mdot: EscapeRate,
    f_xuv: f64,
    f_bol: f64,
    l_radio: f64,
    iterations: usize,
    retries: usize,
}

fn make_row(
    run: &Run<'_>,
    model: &Model,
    sys: &System,
    number: usize,
    dt_s: f64,
    st: &StepStats,
    mass_lost: f64,
    e_total: f64,
    rel_e_err: f64,
) -> HistoryRow {
    let n = model.n();
    let m_env = model.m_env_g();
    let m_p = model.m_total_g();
    let r_photo = sys.boundary.r_photo_cm;
    let l_int = model.l[0];
    // Signed T_int⁴ = L/(4πσR²); T_int carries the sign of the flux.
    let t_int4 = l_int / (4.0 * PI * SIGMA_SB_CGS * r_photo * r_photo);
    let t_int = t_int4.signum() * t_int4.abs().powf(0.25);
    let t_eq = sys.boundary.t_eq_k;
    HistoryRow {
        model_number: number,
        star_age: model.age_s / YEAR_S,
        dt: dt_s / YEAR_S,
        mass_mearth: m_p / M_EARTH_CGS,
        core_mass_mearth: model.m_core_g / M_EARTH_CGS,
        envelope_mass_mearth: m_env / M_EARTH_CGS,
        f_env: m_env / m_p,
        radius_rearth: r_photo / R_EARTH_CGS,
        boundary_radius_rearth: model.r_surface_cm() / R_EARTH_CGS,
        visible_radius_rearth: sys.boundary.r_visible_cm / R_EARTH_CGS,
        core_radius_rearth: model.r_core_cm / R_EARTH_CGS,
        t_eff_k: (t_int4 + t_eq.powi(4)).max(0.0).powf(0.25),
        t_int_k: t_int,
        t_eq_k: t_eq,
        l_int_erg_s: l_int,
        l_core_erg_s: sys.l_core,
        l_radio_erg_s: st.l_radio,
        t_base_k: model.ln_t[n - 1].exp(),
        p_base_dyn_cm2: model.ln_p[n - 1].exp(),
        s_base_kb: sys.zones[n - 1].s / S_UNIT,
        mdot_g_s: st.mdot.mdot_g_s,
        escape_regime: st.mdot.regime,
        f_xuv_erg_cm2_s: st.f_xuv,
        f_bol_erg_cm2_s: st.f_bol,
        r_hill_rearth: run.orbit.r_hill_cm / R_EARTH_CGS,
        num_zones: n,
        num_newton_iters: st.iterations,
        num_retries: st.retries,
        mass_lost_g: mass_lost,
        e_total_erg: e_total,
        rel_e_err,
    }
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
                            Err(EngineError::InitialModel { .. }) => {
                                initial::continue_in_flux(set, s_lo, s_law, 1e-3 * set.f_bol)
                            }
                            Err(e) => Err(e),
                        }
                    }
                    // Fallback: relax a model found at a lower irradiation (down to 1e-3 of
                    // the planet's flux) to this one.
                    Err(EngineError::InitialModel { .. }) => {
                        initial::continue_in_flux(set, s_lo, s_law, 1e-3 * set.f_bol)
                    }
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
    set.phys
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

/// Evolves a planet from its initial model until a stop condition, reporting every step.
///
/// Errors are invalid input (before anything runs), a physics failure while setting up, or a
/// static model that exists but cannot be converged. Every other end — including numerical
/// failure after the retry budget — is a [`StopReason`] in the summary.
///
/// With the default initial state, a run that ends as a numerical failure (or, without mass
/// loss, as an unbound envelope) is restarted from a colder static envelope (up to four
/// times, 1 k_B/baryon colder each); the observer then sees only the kept attempt, and the
/// summary's `initial_entropy_kb` is that attempt's.
///
/// The same as [`evolve_with_checkpoints`] with `every_steps = 0`.
pub fn evolve(
    spec: &PlanetSpec,
    phys: &Physics,
    controls: &Controls,
    observer: &mut dyn Observer,
) -> Result<RunSummary, EngineError> {
    evolve_with_checkpoints(spec, phys, controls, observer, 0)
}

/// [`evolve`], handing the observer a [`Checkpoint`] ([`Observer::on_checkpoint`]) after
/// every `every_steps` accepted steps of an attempt (0 = never) and once at the end of the
/// run (marked complete, with the summary's stop reason). [`resume`] continues a run from
/// any of them exactly. No checkpoint is made when no initial model exists.
///
/// With cooler restarts, checkpoints of an attempt that later fails are handed on too (a
/// run resumed from one restarts as this one did).
pub fn evolve_with_checkpoints(
    spec: &PlanetSpec,
    phys: &Physics,
    controls: &Controls,
    observer: &mut dyn Observer,
    every_steps: usize,
) -> Result<RunSummary, EngineError> {
    let t0 = Instant::now();
    let prep = Prepared::new(spec, phys, controls)?;
    let set = prep.setup();
    let mut smallest_oversize = None;
    let Some((s0_kb, sm)) = build_initial(
        &set,
        spec.initial,
        prep.m_p / M_EARTH_CGS,
        prep.roche_fraction,
        prep.r_max_roche_cm,
        prep.r_max_evolution_cm,
        &mut smallest_oversize,
    )?
    else {
        // A search whose trial envelopes (at the planet's own irradiation) left the
        // microphysics tables has not shown that no bound envelope exists: whether one
        // exists is undetermined with these tables; say which table stopped it.
        let stop = match prep.domain_log.borrow_mut().take() {
            Some(detail) => StopReason::OutsideMicrophysicsDomain {
                age_yr: 0.0,
                detail: format!("no initial model found; {detail}"),
            },
            None => StopReason::EnvelopeUnbound {
                age_yr: 0.0,
                reason: match spec.initial {
                    InitialState::Default => UnboundReason::NoBoundStart(Box::new(
                        prep.no_start_numbers(smallest_oversize.map(|(s, r)| (s, r / R_EARTH_CGS))),
                    )),
                    _ => UnboundReason::NoStaticModel,
                },
            },
        };
        return Ok(RunSummary {
            stop,
            steps: 0,
            retries: 0,
            newton_iterations: 0,
            mass_lost_g: 0.0,
            initial_entropy_kb: f64::NAN,
            final_row: None,
            wall_time_s: t0.elapsed().as_secs_f64(),
            final_model: None,
        });
    };
    run_attempts(
        &prep,
        AttemptId {
            restarts: 0,
            s_kb: s0_kb,
        },
        Start::Fresh(Box::new(sm)),
        Vec::new(),
        observer,
        every_steps,
        t0,
    )
}

/// Continues the run saved in `checkpoint` (see [`evolve_with_checkpoints`]) to its end and
/// returns its summary; `spec`, `phys` and `controls` must be those of the saved run.
///
/// The observer first receives the saved history (rows and profiles) and then the rest, so
/// it sees what an uninterrupted run shows it, bit for bit; so are the summary's numbers
/// (all but `wall_time_s`, which adds the time before the checkpoint to this call's). With
/// cooler restarts the saved events are held with the attempt's new ones until the attempt
/// is kept, and a failing attempt restarts as in an uninterrupted run. A complete checkpoint
/// is replayed and its summary returned. Checkpoints continue every `every_steps` steps
/// (0 = none), counted as in the uninterrupted run, and at the end.
///
/// Errors: [`crate::CheckpointError::Mismatch`] if the inputs differ from the saved run's,
/// and those of [`evolve`].
pub fn resume(
    spec: &PlanetSpec,
    phys: &Physics,
    controls: &Controls,
    checkpoint: &Checkpoint,
    observer: &mut dyn Observer,
    every_steps: usize,
) -> Result<RunSummary, EngineError> {
    let t0 = Instant::now();
    let t0 = std::time::Duration::try_from_secs_f64(checkpoint.wall_time_s)
        .ok()
        .and_then(|d| t0.checked_sub(d))
        .unwrap_or(t0);
    checkpoint.check_inputs(spec, phys, controls)?;
    let prep = Prepared::new(spec, phys, controls)?;
    if let Some(stop) = checkpoint.stop() {
        replay(&checkpoint.events, observer);
        if every_steps > 0 {
            observer.on_checkpoint(checkpoint);
        }
        return Ok(checkpoint.state.clone().into_summary(
            stop,
            checkpoint.start_entropy_kb,
            checkpoint.wall_time_s,
        ));
    }
    run_attempts(
        &prep,
        AttemptId {
            restarts: checkpoint.restarts,
            s_kb: checkpoint.start_entropy_kb,
        },
        Start::Resumed(Box::new(checkpoint.state.clone())),
        checkpoint.events.clone(),
        observer,
        every_steps,
        t0,
    )
}

/// What [`evolve_with_checkpoints`] and [`resume`] derive from the inputs alone: the run's
/// fixed quantities and the set-up of (cooler-restart) initial models.
struct Prepared<'a> {
    run: Run<'a>,
    comp: kelvin_api::Composition,
    m_core_g: f64,
    m_env_g: f64,
    m_p: f64,
    r_core: f64,
    f_bol0: f64,
    r_max_cm: f64,
    roche_fraction: f64,
    r_max_roche_cm: f64,
    r_max_evolution_cm: f64,
    s_floor: f64,
    domain_log: std::cell::RefCell<Option<String>>,
}

impl<'a> Prepared<'a> {
    fn new(
        spec: &'a PlanetSpec,
        phys: &'a Physics,
        controls: &'a Controls,
    ) -> Result<Self, EngineError> {
        controls.validate()?;
        let planet = spec.resolve()?;
        let m_p = planet.m_core_g + planet.m_env_g;
        let r_core = phys.core.radius_cm(planet.m_core_g)?;
        if !(r_core.is_finite() && r_core > 0.0) {
            return Err(PhysicsError::BadValue {
                component: phys.core.id(),
                what: "core radius",
                value: r_core,
            }
            .into());
        }
        let cv = phys.core.heat_capacity_erg_g_k();
        if !(cv.is_finite() && cv >= 0.0) {
            return Err(PhysicsError::BadValue {
                component: phys.core.id(),
                what: "core heat capacity",
                value: cv,
            }
            .into());
        }
        let orbit = resolve_orbit(&planet, phys, m_p)?;
        let run = Run {
            phys,
            spec,
            controls,
            orbit,
            cv_mcore: cv * planet.m_core_g,
            max_age_s: planet.max_age_s,
        };
        let f_bol0 = f_bol(phys, &orbit, 0.0)?;
        // Radius cap of a bound initial model: a fraction of min(Hill, Bondi at T_eq).
        let t_eq = (f_bol0 * (1.0 - spec.bond_albedo) / (4.0 * SIGMA_SB_CGS)).powf(0.25);
        let r_bondi = bondi_radius_cm(m_p, t_eq); // as Prepared::t_eq_k
        let r_max_other_cm = (controls.initial_max_bondi_fraction * r_bondi)
            .min(controls.initial_max_core_radii * r_core);
        let r_max_cm = (controls.initial_max_hill_fraction * orbit.r_hill_cm).min(r_max_other_cm);
        let roche_fraction = initial::roche_lobe_hill_fraction(m_p / phys.host.mass_g());
        let r_max_roche_cm = (roche_fraction * orbit.r_hill_cm).min(r_max_other_cm);
        // The largest τ = 2/3 radius the evolution accepts as bound (its unbound stops).
        let r_max_evolution_cm = (controls.unbound_hill_fraction * orbit.r_hill_cm)
            .min(controls.unbound_bondi_fraction * r_bondi);
        let s_floor = controls
            .initial_s_min_kb
            .min(cr16_s_max_kb(m_p / M_EARTH_CGS) - 0.5);
        Ok(Self {
            run,
            comp: spec.composition,
            m_core_g: planet.m_core_g,
            m_env_g: planet.m_env_g,
            m_p,
            r_core,
            f_bol0,
            r_max_cm,
            roche_fraction,
            r_max_roche_cm,
            r_max_evolution_cm,
            s_floor,
            domain_log: std::cell::RefCell::new(None),
        })
    }

    /// The limits of the default initial-model search, for a run that found no start.
    fn no_start_numbers(&self, smallest: Option<(f64, f64)>) -> NoStartNumbers {
        let t_eq = self.t_eq_k();
        NoStartNumbers {
            r_limit_rearth: self.r_max_evolution_cm / R_EARTH_CGS,
            r_bondi_rearth: bondi_radius_cm(self.m_p, t_eq) / R_EARTH_CGS,
            r_hill_rearth: self.run.orbit.r_hill_cm / R_EARTH_CGS,
            r_core_rearth: self.r_core / R_EARTH_CGS,
            t_eq_k: t_eq,
            s_range_kb: (self.s_floor, cr16_s_max_kb(self.m_p / M_EARTH_CGS)),
            smallest_static_beyond_limit: smallest,
        }
    }

    /// Equilibrium temperature at age 0 [K] (the Bondi radius's temperature).
    fn t_eq_k(&self) -> f64 {
        (self.f_bol0 * (1.0 - self.run.spec.bond_albedo) / (4.0 * SIGMA_SB_CGS)).powf(0.25)
    }

    fn setup(&self) -> Setup<'_> {
        Setup {
            r_max_cm: self.r_max_cm,
            phys: self.run.phys,
            comp: &self.comp,
            m_core_g: self.m_core_g,
            r_core_cm: self.r_core,
            m_env_g: self.m_env_g,
            f_bol: self.f_bol0,
            albedo: self.run.spec.bond_albedo,
            r_hill_cm: self.run.orbit.r_hill_cm,
            controls: self.run.controls,
            domain_log: Some(&self.domain_log),
        }
    }
}

/// Which attempt of the cooler-restart loop runs: restarts before it and its start entropy.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AttemptId {
    pub(crate) restarts: usize,
    pub(crate) s_kb: f64,
}

/// Where an attempt starts.
enum Start {
    /// From a static model (its row is the attempt's model 0).
    Fresh(Box<StaticModel>),
    /// From a saved loop state.
    Resumed(Box<LoopState>),
}

/// Runs attempts from `start` until one is kept. `events` are those the running attempt has
/// already produced (a resumed one).
///
/// Cooler restarts (default initial state): the hottest bound envelope is only CR16's choice
/// of a start (§2.1), and radii at late ages forget the initial entropy. A start that the
/// evolution cannot follow — very thin envelopes blown up by the heat of the core within
/// years, ending as a numerical failure or an unbound envelope — is replaced by the static
/// envelope `COOLER_RESTART_STEP_KB` colder, up to `COOLER_RESTARTS` times. With mass loss
/// the unbound stop is physics (boil-off) and is kept; only a numerical failure is restarted
/// (thin envelopes at low irradiation, where mass loss is negligible, blown up by the core's
/// heat within years of the hot start).
#[allow(clippy::too_many_arguments)]
fn run_attempts(
    prep: &Prepared<'_>,
    mut attempt: AttemptId,
    mut start: Start,
    mut events: Vec<Event>,
    observer: &mut dyn Observer,
    every_steps: usize,
    t0: Instant,
) -> Result<RunSummary, EngineError> {
    let run = &prep.run;
    let with_mass_loss = run.spec.mass_loss && run.phys.escape.is_some();
    let restart_cooler = matches!(run.spec.initial, InitialState::Default);
    if !restart_cooler {
        replay(&events, observer);
        if every_steps == 0 {
            events = Vec::new();
        }
    }
    loop {
        let mut tape = Tape {
            inner: &mut *observer,
            hold: restart_cooler,
            record: every_steps > 0,
            events: std::mem::take(&mut events),
        };
        let plan = Plan {
            every_steps,
            attempt,
        };
        let (summary, final_state) = evolve_from(run, start, &mut tape, &plan, t0)?;
        if restart_cooler {
            let failed = match summary.stop {
                StopReason::NumericalFailure { .. } => true,
                StopReason::EnvelopeUnbound { .. } => !with_mass_loss,
                _ => false,
            };
            let next = if failed && attempt.restarts < COOLER_RESTARTS {
                next_cooler_start(
                    &prep.setup(),
                    attempt.s_kb,
                    prep.s_floor,
                    prep.r_max_evolution_cm,
                )
            } else {
                None
            };
            if let Some((s_next, sm_next)) = next {
                attempt = AttemptId {
                    restarts: attempt.restarts + 1,
                    s_kb: s_next,
                };
                start = Start::Fresh(Box::new(sm_next));
                continue;
            }
            replay(&tape.events, tape.inner);
        }
        if let Some(state) = final_state {
            let ck = Checkpoint::new(
                run,
                &plan,
                state,
                tape.events,
                summary.wall_time_s,
                Some(&summary.stop),
            );
            tape.inner.on_checkpoint(&ck);
        }
        return Ok(summary);
    }
}

/// Largest number of cooler restarts of a default-start run (see [`evolve`]).
pub(crate) const COOLER_RESTARTS: usize = 4;
/// Entropy decrement of one cooler restart [k_B/baryon].
const COOLER_RESTART_STEP_KB: f64 = 1.0;
/// Entropy step of the coldest-static-envelope scan of the initial model [k_B/baryon].
const COOLEST_SCAN_STEP_KB: f64 = 0.25;

/// The next colder start below `s_kb`: the first static envelope at s_kb − k·step (k ≥ 1)
/// that exists and is bound (τ = 2/3 radius below `r_max_cm`), not below `s_floor`.
fn next_cooler_start(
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

/// What an [`Observer`] was told during one attempt of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) enum Event {
    Step(HistoryRow),
    Profile(HistoryRow, Box<Profile>),
}

/// Passes the caller's observer on: holds the events of an attempt that may still be
/// discarded by a cooler restart (`hold`), or keeps a copy of those passed on for
/// checkpoints (`record`).
struct Tape<'a> {
    inner: &'a mut dyn Observer,
    hold: bool,
    record: bool,
    events: Vec<Event>,
}

/// Passes held events on, in their order.
fn replay(events: &[Event], target: &mut dyn Observer) {
    for e in events {
        match e {
            Event::Step(row) => target.on_step(row),
            Event::Profile(row, p) => target.on_profile(row, p),
        }
    }
}

impl Observer for Tape<'_> {
    fn on_step(&mut self, row: &HistoryRow) {
        if self.hold || self.record {
            self.events.push(Event::Step(row.clone()));
        }
        if !self.hold {
            self.inner.on_step(row);
        }
    }
    fn wants_profile(&self, row: &HistoryRow) -> bool {
        self.inner.wants_profile(row)
    }
    fn on_profile(&mut self, row: &HistoryRow, profile: &Profile) {
        if self.hold || self.record {
            self.events
                .push(Event::Profile(row.clone(), Box::new(profile.clone())));
        }
        if !self.hold {
            self.inner.on_profile(row, profile);
        }
    }
    fn on_checkpoint(&mut self, checkpoint: &Checkpoint) {
        self.inner.on_checkpoint(checkpoint);
    }
}

/// How checkpoints are taken in one attempt.
pub(crate) struct Plan {
    /// Accepted steps between checkpoints (0 = none).
    pub(crate) every_steps: usize,
    /// The attempt running.
    pub(crate) attempt: AttemptId,
}

/// What the evolution loop carries from one accepted step to the next.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct LoopState {
    pub(crate) model: Model,
    pub(crate) sys: System,
    /// Zone entropies of `model` (s⁰ of the next step).
    pub(crate) s_prev: Vec<f64>,
    /// The last step's entropy change of each zone of `model`, s⁰ − s⁻¹ (zeros before the
    /// first step): what BDF2 needs of the step before.
    pub(crate) ds_prev: Vec<f64>,
    /// The model before the last accepted step and that step's Δt (see [`predict`]).
    pub(crate) previous: Option<(Model, f64)>,
    /// Δt of the next attempt before its limits [s].
    pub(crate) dt: f64,
    pub(crate) steps: usize,
    pub(crate) total_retries: usize,
    pub(crate) total_iters: usize,
    pub(crate) mass_lost: f64,
    /// Energy of the initial model, ∫(L_int − L_radio) dt and ∫|L_int| dt [erg].
    pub(crate) e0: f64,
    pub(crate) e_out: f64,
    pub(crate) e_scale: f64,
    pub(crate) last_row: HistoryRow,
    /// Ṁ of the previous step and the age it was evaluated at (see `extrapolated_rate`).
    pub(crate) prev_rate: Option<(f64, f64)>,
    /// The slope of Ṁ over the step before (see `trend_slope`).
    pub(crate) prev_slope: f64,
    /// The last microphysics-domain failure of any attempt: (accepted steps then, text).
    pub(crate) last_domain_failure: Option<(usize, String)>,
}

impl LoopState {
    pub(crate) fn into_summary(
        self,
        stop: StopReason,
        initial_entropy_kb: f64,
        wall_time_s: f64,
    ) -> RunSummary {
        let mut final_row = self.last_row;
        final_row.mass_lost_g = self.mass_lost;
        RunSummary {
            stop,
            steps: self.steps,
            retries: self.total_retries,
            newton_iterations: self.total_iters,
            mass_lost_g: self.mass_lost,
            initial_entropy_kb,
            final_row: Some(final_row),
            wall_time_s,
            final_model: Some(self.model),
        }
    }
}

/// The initial state of the loop at a static model; emits its row (model 0).
fn initial_state(
    run: &Run<'_>,
    sm: StaticModel,
    observer: &mut dyn Observer,
) -> Result<LoopState, EngineError> {
    let phys = run.phys;
    let c = run.controls;
    let model = sm.model;
    let mut sys = sm.system;
    let s_prev: Vec<f64> = sys.zones.iter().map(|z| z.s).collect();
    let l_radio0 = phys.core.l_radio_erg_s(model.m_core_g, 0.0)?;
    let e0 = total_energy(&model, &sys, run.cv_mcore);
    let stats = StepStats {
        mdot: EscapeRate {
            mdot_g_s: 0.0,
            regime: EscapeRegime::None,
        },
        f_xuv: f_xuv(phys, &run.orbit, 0.0)?,
        f_bol: f_bol(phys, &run.orbit, 0.0)?,
        l_radio: l_radio0,
        iterations: sm.iterations,
        retries: 0,
    };
    sys.l_core = l_radio0;
    let row0 = make_row(run, &model, &sys, 0, 0.0, &stats, 0.0, e0, 0.0);
    emit(observer, c, &row0, &model, &sys);
    Ok(LoopState {
        model,
        sys,
        ds_prev: vec![0.0; s_prev.len()],
        s_prev,
        previous: None,
        dt: c.dt_initial_yr * YEAR_S,
        steps: 0,
        total_retries: 0,
        total_iters: sm.iterations,
        mass_lost: 0.0,
        e0,
        e_out: 0.0,
        e_scale: 0.0,
        last_row: row0,
        prev_rate: None,
        prev_slope: 0.0,
        last_domain_failure: None,
    })
}

/// One attempt: the loop from `start` to a stop. Returns the summary and, with checkpoints
/// on, the final loop state.
#[allow(clippy::too_many_lines)]
fn evolve_from(
    run: &Run<'_>,
    start: Start,
    tape: &mut Tape<'_>,
    plan: &Plan,
    t0: Instant,
) -> Result<(RunSummary, Option<LoopState>), EngineError> {
    let phys = run.phys;
    let c = run.controls;
    let comp = run.spec.composition;
    let state = match start {
        Start::Fresh(sm) => initial_state(run, *sm, tape)?,
        Start::Resumed(state) => *state,
    };
    let LoopState {
        mut model,
        mut sys,
        mut s_prev,
        mut ds_prev,
        mut previous,
        mut dt,
        mut steps,
        mut total_retries,
        mut total_iters,
        mut mass_lost,
        e0,
        mut e_out,
        mut e_scale,
        mut last_row,
        mut prev_rate,
        mut prev_slope,
        mut last_domain_failure,
    } = state;
    let settings = NewtonSettings {
        max_iterations: c.newton_max_iterations,
        tol_correction: c.newton_tol_correction,
        tol_residual: c.newton_tol_residual,
        max_dln: c.newton_max_dln,
    };
    let mass_loss_on = run.spec.mass_loss && phys.escape.is_some();
    // The system of the step before, whose vectors the next step's first assembly refills.
    let mut spare_sys: Option<System> = None;
    // The loop state as it stands (cloned: only when a checkpoint is taken).
    macro_rules! snapshot {
        () => {
            LoopState {
                model: model.clone(),
                sys: sys.clone(),
                s_prev: s_prev.clone(),
                ds_prev: ds_prev.clone(),
                previous: previous.clone(),
                dt,
                steps,
                total_retries,
                total_iters,
                mass_lost,
                e0,
                e_out,
                e_scale,
                last_row: last_row.clone(),
                prev_rate,
                prev_slope,
                last_domain_failure: last_domain_failure.clone(),
            }
        };
    }
    let stop = loop {
        if model.age_s >= run.max_age_s * (1.0 - 1e-12) {
            break StopReason::MaxAge;
        }
        if steps >= c.max_steps {
            break StopReason::MaxSteps;
        }
        // dt limits.
        let dt_cap = (c.dt_max_age_fraction * model.age_s).max(c.dt_initial_yr * YEAR_S);
        dt = dt.min(c.dt_max_yr * YEAR_S).min(dt_cap);
        // Mass-loss rate from the current state (explicit in the step).
        let mut rate = EscapeRate {
            mdot_g_s: 0.0,
            regime: EscapeRegime::None,
        };
        let fx = f_xuv(phys, &run.orbit, model.age_s)?;
        // The escape model's input at the start of the step (the state Ṁ is explicit in).
        let mut escape_input: Option<EscapeInput> = None;
        if mass_loss_on && model.age_s >= c.mass_loss_start_yr * YEAR_S * (1.0 - 1e-12) {
            if let Some(esc) = &phys.escape {
                let b = &sys.boundary;
                let input = EscapeInput {
                    age_s: model.age_s,
                    m_p_g: model.m_total_g(),
                    r_visible_cm: b.r_visible_cm,
                    p_visible: b.p_visible,
                    t_visible_k: b.t_visible_k,
                    r_photo_cm: b.r_photo_cm,
                    f_xuv_erg_cm2_s: fx,
                    a_cm: run.orbit.a_cm,
                    m_star_g: phys.host.mass_g(),
                    l_int_erg_s: model.l[0],
                    t_eq_k: b.t_eq_k,
                };
                escape_input = Some(input);
                rate = match esc.rate(&input) {
                    Ok(r) => r,
                    Err(PhysicsError::RocheLobeOverflow { .. }) => {
                        break StopReason::EnvelopeUnbound {
                            age_yr: model.age_s / YEAR_S,
                            reason: UnboundReason::RocheLobeOverflow,
                        };
                    }
                    Err(e) => return Err(e.into()),
                };
                if !(rate.mdot_g_s.is_finite() && rate.mdot_g_s >= 0.0) {
                    return Err(PhysicsError::BadValue {
                        component: esc.id(),
                        what: "mass-loss rate",
                        value: rate.mdot_g_s,
                    }
                    .into());
                }
            }
        }
        let m_env = model.m_env_g();
        // Ṁ's change from the planet's state over the last step, at fixed forcing: the rate
        // of this state at the previous step's age and XUV flux minus that step's rate.
        let raw_slope = match (prev_rate, escape_input) {
            (Some((m_old, age_old)), Some(input)) if rate.mdot_g_s > 0.0 && m_old > 0.0 => {
                let m_then = rate_at_age(phys, &run.orbit, &input, age_old)?;
                (m_then - m_old) / (model.age_s - age_old).max(1.0)
            }
            _ => 0.0,
        };
        let slope = trend_slope(raw_slope, prev_slope);
        let rate_now = rate;
        let mean_rate = |dt: f64| -> Result<f64, PhysicsError> {
            match escape_input {
                Some(input) if rate_now.mdot_g_s > 0.0 => {
                    step_mean_rate(phys, &run.orbit, &input, rate_now.mdot_g_s, slope, dt)
                }
                _ => Ok(rate_now.mdot_g_s),
            }
        };
        if rate.mdot_g_s > 0.0 {
            dt = dt.min(c.dt_target_dm_env * m_env / rate.mdot_g_s);
            // Stripping within this step?
            let m_p = model.m_total_g();
            let dm_needed = (m_env - c.strip_f_env * m_p) / (1.0 - c.strip_f_env);
            // The last wisp: a thin envelope that Ṁ removes within
            // STRIP_ENDGAME_AGE_FRACTION of the age is stripped at the age its mean rate
            // gives, instead of in ever smaller steps of `dt_target_dm_env` of what is left.
            let t_left = dm_needed / rate.mdot_g_s;
            if m_env < STRIP_ENDGAME_F_ENV_MAX * m_p
                && t_left < STRIP_ENDGAME_AGE_FRACTION * model.age_s
            {
                let mdot_eff = mean_rate(t_left)?;
                mass_lost += dm_needed;
                break StopReason::EnvelopeStripped {
                    age_yr: (model.age_s + dm_needed / mdot_eff) / YEAR_S,
                };
            }
            let mdot_eff = mean_rate(dt)?;
            if mdot_eff * dt >= dm_needed {
                let t_strip = dm_needed / mdot_eff;
                mass_lost += dm_needed;
                break StopReason::EnvelopeStripped {
                    age_yr: (model.age_s + t_strip) / YEAR_S,
                };
            }
        }
        // A step does not cross the age at which mass loss starts: the explicit Ṁ of the
        // first mass-loss step is then taken at that age, whatever the step control.
        let t_ml = c.mass_loss_start_yr * YEAR_S;
        if mass_loss_on && model.age_s < t_ml * (1.0 - 1e-12) && model.age_s + dt > t_ml {
            dt = t_ml - model.age_s;
        }
        // Not beyond the requested age.
        let remaining = run.max_age_s - model.age_s;
        if dt > remaining {
            dt = remaining;
        }
        // Attempt the step, retrying with smaller dt.
        let mut retries_here = 0usize;
        let mut iters_here = 0usize;
        // The first microphysics-domain failure of this step, if any.
        let mut domain_failure: Option<String> = None;
        // Δt and change ratio of the last redo of this step.
        let mut last_redo: Option<(f64, f64)> = None;
        // Whether the attempts of this step start Newton from the extrapolated state (or,
        // with mass removal, from the remapped one); off after an attempt with it failed.
        let mut use_predictor = previous.is_some();
        let outcome = loop {
            rate = EscapeRate {
                mdot_g_s: mean_rate(dt)?,
                ..rate_now
            };
            let res = attempt_step(
                run,
                &model,
                (&s_prev, &ds_prev),
                previous.as_ref(),
                &sys,
                dt,
                rate,
                &comp,
                &settings,
                use_predictor,
                spare_sys.take(),
            );
            match res {
                Ok((trial, trial_sys, it, dm_removed, ratio, s_before)) => {
                    iters_here += it;
                    // A change that did not shrink when Δt was cut (to under half) is not a
                    // time-discretisation error (e.g. the response of the outer layers to the
                    // mass removed, or remeshing): accept it instead of redoing further.
                    let insensitive = last_redo.is_some_and(|(dt_r, ratio_r): (f64, f64)| {
                        dt < 0.5 * dt_r && ratio > REDO_INSENSITIVE_FRACTION * ratio_r
                    });
                    if ratio > c.dt_redo_ratio && dt > 1e-6 * YEAR_S && !insensitive {
                        last_redo = Some((dt, ratio));
                        retries_here += 1;
                        total_retries += 1;
                        dt *= (0.8 / ratio).max(0.1);
                        if retries_here > c.max_retries_per_step
                            || total_retries > c.max_retries_total
                        {
                            break Err(format!("redo budget exhausted (change ratio {ratio:.3})"));
                        }
                        spare_sys = Some(trial_sys);
                        continue;
                    }
                    break Ok((trial, trial_sys, dm_removed, ratio, s_before));
                }
                Err(fail) => {
                    if fail.domain {
                        if domain_failure.is_none() {
                            domain_failure = Some(fail.msg.clone());
                        }
                        last_domain_failure = Some((steps, fail.msg.clone()));
                    }
                    let msg = fail.msg;
                    iters_here += c.newton_max_iterations;
                    if use_predictor {
                        // Try the same Δt once more from the unextrapolated state (the
                        // extrapolation may leave a table or Newton's basin).
                        use_predictor = false;
                        continue;
                    }
                    retries_here += 1;
                    total_retries += 1;
                    if retries_here > c.max_retries_per_step
                        || total_retries > c.max_retries_total
                        || dt < DT_MIN_AGE_FRACTION * model.age_s
                    {
                        break Err(msg);
                    }
                    dt *= c.dt_retry_factor;
                }
            }
        };
        total_iters += iters_here;
        let (trial, trial_sys, dm_removed, ratio, s_before) = match outcome {
            Ok(x) => x,
            Err(reason) => {
                // Classify the failure (ENGINE decisions: every stop carries a reason).
                // 1. An envelope that the current Ṁ removes within a small fraction of the
                //    age is stripped: the step failed on the last wisp of gas.
                if rate_now.mdot_g_s > 0.0 {
                    let m_p = model.m_total_g();
                    let dm_needed = (model.m_env_g() - c.strip_f_env * m_p) / (1.0 - c.strip_f_env);
                    let t_strip = dm_needed.max(0.0) / rate_now.mdot_g_s;
                    if t_strip < STRIP_EXTRAPOLATION_AGE_FRACTION * model.age_s {
                        mass_lost += dm_needed.max(0.0);
                        break StopReason::EnvelopeStripped {
                            age_yr: (model.age_s + t_strip) / YEAR_S,
                        };
                    }
                }
                // 2. The structure left the domain of a microphysics table in this step, or
                //    in one of the last DOMAIN_MEMORY_STEPS steps (which then only went on
                //    at ever smaller Δt along the table's edge).
                let recent = last_domain_failure
                    .as_ref()
                    .filter(|(at, _)| steps.saturating_sub(*at) <= DOMAIN_MEMORY_STEPS)
                    .map(|(_, m)| m.clone());
                if let Some(detail) = domain_failure.or(recent) {
                    break StopReason::OutsideMicrophysicsDomain {
                        age_yr: model.age_s / YEAR_S,
                        detail,
                    };
                }
                break StopReason::NumericalFailure {
                    age_yr: model.age_s / YEAR_S,
                    dt_yr: dt / YEAR_S,
                    reason,
                };
            }
        };
        // Accept.
        prev_rate = Some((rate_now.mdot_g_s, model.age_s));
        prev_slope = raw_slope;
        let out_before = model.l[0] - stats_l_radio(run, &model)?;
        let l_before = model.l[0];
        previous = Some((std::mem::replace(&mut model, trial), dt));
        spare_sys = Some(std::mem::replace(&mut sys, trial_sys));
        s_prev = sys.zones.iter().map(|z| z.s).collect();
        ds_prev = s_prev.iter().zip(&s_before).map(|(s, s0)| s - s0).collect();
        mass_lost += dm_removed;
        steps += 1;
        // The step's energy loss in the integrator's order: end-of-step luminosities for
        // backward Euler, the trapezoid for BDF2.
        let out_now = model.l[0] - stats_l_radio(run, &model)?;
        match c.time_integrator {
            TimeIntegrator::BackwardEuler => {
                e_out += out_now * dt;
                e_scale += model.l[0].abs() * dt;
            }
            TimeIntegrator::Bdf2 => {
                e_out += 0.5 * (out_now + out_before) * dt;
                e_scale += 0.5 * (model.l[0].abs() + l_before.abs()) * dt;
            }
        }
        let stats = StepStats {
            mdot: rate,
            f_xuv: fx,
            f_bol: f_bol(phys, &run.orbit, model.age_s)?,
            l_radio: stats_l_radio(run, &model)?,
            iterations: iters_here,
            retries: retries_here,
        };
        let e_now = total_energy(&model, &sys, run.cv_mcore);
        let rel = if e_scale > 0.0 {
            (e_now - e0 + e_out) / e_scale
        } else {
            0.0
        };
        let row = make_row(run, &model, &sys, steps, dt, &stats, mass_lost, e_now, rel);
        emit(tape, c, &row, &model, &sys);
        last_row = row;
        // Next dt.
        let grow = if ratio > 0.0 {
            (1.0 / ratio).sqrt().clamp(0.3, c.dt_max_growth)
        } else {
            c.dt_max_growth
        };
        dt *= grow;
        // Stops after the step.
        let f_env = model.m_env_g() / model.m_total_g();
        if f_env < c.strip_f_env {
            break StopReason::EnvelopeStripped {
                age_yr: model.age_s / YEAR_S,
            };
        }
        if sys.boundary.r_photo_cm > c.unbound_hill_fraction * run.orbit.r_hill_cm {
            break StopReason::EnvelopeUnbound {
                age_yr: model.age_s / YEAR_S,
                reason: UnboundReason::BeyondHillRadius,
            };
        }
        let r_bondi = bondi_radius_cm(model.m_total_g(), sys.boundary.t_eq_k);
        if sys.boundary.r_photo_cm > c.unbound_bondi_fraction * r_bondi {
            break StopReason::EnvelopeUnbound {
                age_yr: model.age_s / YEAR_S,
                reason: UnboundReason::BeyondBondiRadius,
            };
        }
        if plan.every_steps > 0 && steps.is_multiple_of(plan.every_steps) {
            let ck = Checkpoint::new(
                run,
                plan,
                snapshot!(),
                tape.events.clone(),
                t0.elapsed().as_secs_f64(),
                None,
            );
            tape.inner.on_checkpoint(&ck);
        }
    };
    let kept = (plan.every_steps > 0).then(|| snapshot!());
    let state = LoopState {
        model,
        sys,
        s_prev,
        ds_prev,
        previous,
        dt,
        steps,
        total_retries,
        total_iters,
        mass_lost,
        e0,
        e_out,
        e_scale,
        last_row,
        prev_rate,
        prev_slope,
        last_domain_failure,
    };
    let summary = state.into_summary(stop, plan.attempt.s_kb, t0.elapsed().as_secs_f64());
    Ok((summary, kept))
}

fn stats_l_radio(run: &Run<'_>, model: &Model) -> Result<f64, PhysicsError> {
    run.phys.core.l_radio_erg_s(model.m_core_g, model.age_s)
}

fn emit(observer: &mut dyn Observer, c: &Controls, row: &HistoryRow, model: &Model, sys: &System) {
    observer.on_step(row);
    let due = (c.profile_interval > 0 && row.model_number.is_multiple_of(c.profile_interval))
        || observer.wants_profile(row);
    if due {
        let p = make_profile(model, sys, row.model_number, row.star_age);
        observer.on_profile(row, &p);
    }
}

/// A step that cannot be completed although the current Ṁ would strip the envelope (down to
/// `strip_f_env`) within this fraction of the age ends the run as
/// [`StopReason::EnvelopeStripped`] at age + t_strip (the stripping age is then uncertain by
/// at most this fraction of the age).
const STRIP_EXTRAPOLATION_AGE_FRACTION: f64 = 0.05;

/// An envelope that the current Ṁ removes (down to `strip_f_env`) within this fraction of
/// the age ends the run as [`StopReason::EnvelopeStripped`] at the age its step-mean rate
/// gives. With Ṁ changing by ~10 % over that time the stripping age is then uncertain by
/// ~0.1 % of the age; the benchmark track (5 M⊕, 2 %, 0.1 AU) took 50 of its ~300 steps,
/// at f_env < 1.4 × 10⁻⁵, for its last 3.5 Myr.
const STRIP_ENDGAME_AGE_FRACTION: f64 = 0.01;

/// The endgame of [`STRIP_ENDGAME_AGE_FRACTION`] applies only to envelopes thinner than this
/// fraction of the planet's mass, where Ṁ is steady. At the onset of mass loss a puffy
/// envelope's Ṁ falls by orders of magnitude as its radius contracts: without this bound 13
/// population planets (4–6 M⊕, f_env 0.10–0.36 at 0.07 AU) were stripped at 10 Myr that
/// the full evolution strips at 38–108 Myr, and so were 26 boil-off planets that it finds
/// unbound.
const STRIP_ENDGAME_F_ENV_MAX: f64 = 1e-3;

/// Mean molecular weight of the H/He gas in the Bondi radius (molecular, solar-like).
const BONDI_MU: f64 = 2.35;

/// Bondi radius R_B = G M μ m_u / (2 k_B T) [cm] of a planet of mass `m_g` in gas at `t_k`
/// (the sonic point of an isothermal Parker wind; Owen & Wu 2016 use R_B = G M / (2 c_s²)).
fn bondi_radius_cm(m_g: f64, t_k: f64) -> f64 {
    G_CGS * m_g * BONDI_MU * M_U_CGS / (2.0 * K_BOLTZMANN_CGS * t_k.max(1.0))
}

/// A redo whose change ratio stayed above this fraction of the previous redo's, although Δt
/// was cut to less than half, is accepted (the change does not scale with Δt).
const REDO_INSENSITIVE_FRACTION: f64 = 0.5;

/// A run whose retries are exhausted within this many accepted steps of a
/// microphysics-domain failure stops as [`StopReason::OutsideMicrophysicsDomain`].
const DOMAIN_MEMORY_STEPS: usize = 20;

/// A step that fails at Δt below this fraction of the age is not retried further (the
/// equations are then dominated by round-off in T Δs/Δt).
const DT_MIN_AGE_FRACTION: f64 = 1e-12;

/// Bounds of the extrapolated mass-loss rate relative to the rate at the start of the step.
const MDOT_EXTRAPOLATION_BOUNDS: (f64, f64) = (0.5, 1.5);

/// The escape rate of the state `input` at another age, with the host's XUV flux of that age
/// [g s⁻¹].
fn rate_at_age(
    phys: &Physics,
    orbit: &Orbit,
    input: &EscapeInput,
    age_s: f64,
) -> Result<f64, PhysicsError> {
    let Some(esc) = &phys.escape else {
        return Ok(0.0);
    };
    let at = EscapeInput {
        age_s,
        f_xuv_erg_cm2_s: f_xuv(phys, orbit, age_s)?,
        ..*input
    };
    Ok(esc.rate(&at)?.mdot_g_s)
}

/// The mass-loss rate averaged over a step of length `dt` [g s⁻¹]: the forcing's part (the
/// host's XUV flux and the age, at the state of the start of the step) by Simpson's rule
/// over the step, plus the state's part extrapolated linearly with `state_slope` (the
/// change of Ṁ from the planet's state over the previous step, see [`extrapolated_rate`]).
/// The forcing is known at any age, so it is integrated rather than extrapolated: a linear
/// extrapolation of the whole Ṁ from the step before misses the curvature of F_XUV ∝ t^−1.23
/// by 4 % of Ṁ at Δt = 0.15 t and 16 % at 0.3 t.
fn step_mean_rate(
    phys: &Physics,
    orbit: &Orbit,
    input: &EscapeInput,
    mdot_now: f64,
    state_slope: f64,
    dt: f64,
) -> Result<f64, PhysicsError> {
    let t = input.age_s;
    let mid = rate_at_age(phys, orbit, input, t + 0.5 * dt)?;
    let end = rate_at_age(phys, orbit, input, t + dt)?;
    let forcing_mean = (mdot_now + 4.0 * mid + end) / 6.0;
    Ok(extrapolated_rate(forcing_mean, state_slope, dt))
}

/// The mass-loss rate averaged over a step of length `dt`, extrapolated linearly from the
/// rate at the start of the step and its slope over the previous step (second-order
/// Adams–Bashforth for dM/dt = −Ṁ(t): Ṁ_eff = Ṁ_n + ½ Δt dṀ/dt), kept within
/// [`MDOT_EXTRAPOLATION_BOUNDS`] of Ṁ_n. Forward Euler (Ṁ_eff = Ṁ_n) over-removes mass while
/// Ṁ is falling with the XUV flux (∝ t^−1.23 after saturation, Ribas et al. 2005); at the
/// 5 % envelope-mass step limit that error moved the benchmark's stripping age by ~20 %.
fn extrapolated_rate(mdot_now: f64, slope: f64, dt: f64) -> f64 {
    let (lo, hi) = MDOT_EXTRAPOLATION_BOUNDS;
    (mdot_now + 0.5 * dt * slope).clamp(lo * mdot_now, hi * mdot_now)
}

/// The slope used to extrapolate Ṁ over a step: the last one (`slope`) while it has the sign
/// of the one before (`prev`), else 0 (forward Euler). The second-order extrapolation is for
/// a rate that follows a trend, as the XUV decline; when Ṁ alternates from step to step (a
/// boil-off planet, where Ṁ is very sensitive to R_EUV near the Hill radius) extrapolating
/// each jump amplifies the next one: a 7.6 M⊕, f_env 0.67 planet at 0.25 AU alternated
/// between Ṁ = 7e15 and 1.7e16 g/s, the time-step control held Δt at 1–10 yr and the run
/// ended at max_steps (5000); with forward Euler in such steps it overflows its Roche lobe
/// in 395 steps.
fn trend_slope(slope: f64, prev: f64) -> f64 {
    if slope * prev > 0.0 {
        slope
    } else {
        0.0
    }
}

/// The largest relative change between two models, in units of the targets (1 = on target).
///
/// ln T is compared at equal *exterior* mass M_p − m (measured from the surface of each
/// model), by linear interpolation in the old model. With mass loss the layers at fixed m
/// (from the centre) decompress as the overburden is removed — a quasi-static response to
/// the explicit Ṁ Δt, already limited by `dt_target_dm_env` — so comparing at fixed m would
/// make the time step track the mass removed, not the thermal evolution (this held Δt near
/// 1e6 yr for the whole mass-loss phase of the benchmark). The outermost 2 % of the
/// envelope mass, where mass removal and remeshing act, is left out.
///
/// The surface-luminosity change is relative to max(|L_old|, `l_floor`): L may pass through
/// zero (net inward heating through the surface under mass loss), where a purely relative
/// change is meaningless; `l_floor` is [`L_CHANGE_FLOOR_IRRADIATION`] of the absorbed
/// stellar luminosity, below which changes of L hardly move the boundary temperature.
fn change_ratio(c: &Controls, old: &Model, new: &Model, dm_removed: f64, l_floor: f64) -> f64 {
    // Exterior mass of each zone centre.
    let ext = |m: &Model| -> Vec<f64> {
        let mut q = Vec::with_capacity(m.n());
        let mut acc = 0.0;
        for k in 0..m.n() {
            q.push(acc + 0.5 * m.dm[k]);
            acc += m.dm[k];
        }
        q
    };
    let qo = ext(old);
    let qn = ext(new);
    let q_cut = 2e-2 * new.m_env_g();
    let mut dlnt = 0.0_f64;
    let no = old.n();
    let mut j = 0usize; // old zone index with qo[j] <= q < qo[j+1]
    for k in 0..new.n() {
        let q = qn[k];
        if q < q_cut {
            continue;
        }
        while j + 1 < no && qo[j + 1] <= q {
            j += 1;
        }
        let t_old = if q <= qo[0] {
            old.ln_t[0]
        } else if j + 1 >= no {
            old.ln_t[no - 1]
        } else {
            let w = (q - qo[j]) / (qo[j + 1] - qo[j]);
            old.ln_t[j] + w * (old.ln_t[j + 1] - old.ln_t[j])
        };
        dlnt = dlnt.max((new.ln_t[k] - t_old).abs());
    }
    let dlnr = (old.ln_r[0] - new.ln_r[0]).abs();
    let dl = (old.l[0] - new.l[0]).abs() / old.l[0].abs().max(l_floor).max(1e-30);
    let dmenv = dm_removed / old.m_env_g();
    (dlnt / c.dt_target_dln_t)
        .max(dlnr / c.dt_target_dln_r)
        .max(dl / c.dt_target_dl)
        .max(dmenv / c.dt_target_dm_env)
}

/// Floor of the luminosity scale of the time-step control, as a fraction of the absorbed
/// stellar luminosity 4πR²σT_eq⁴ (see [`change_ratio`]): a change of L by 1 % of it moves
/// T_b⁴ by about 1 % of the irradiation term (Guillot 2010 eq. 49).
const L_CHANGE_FLOOR_IRRADIATION: f64 = 1e-2;

/// An accepted attempt: the model, its structure, Newton iterations, mass removed, change
/// ratio, and the start-of-step entropies s⁰ mapped onto the new zones.
type Attempt = (Model, System, usize, f64, f64, Vec<f64>);

/// Why an attempted step failed.
#[derive(Debug)]
struct StepFailure {
    /// Description with the numbers.
    msg: String,
    /// The failure was a microphysics component leaving its domain (EOS or opacity
    /// out of its tables, or the atmosphere integration failing), not the solver.
    domain: bool,
}

impl StepFailure {
    fn numerical(msg: String) -> Self {
        Self { msg, domain: false }
    }

    fn physics(what: &str, e: &PhysicsError) -> Self {
        let domain = matches!(
            e,
            PhysicsError::Eos {
                source: kelvin_api::EosError::OutOfDomain { .. },
                ..
            } | PhysicsError::Opacity {
                source: kelvin_api::KapError::OutOfDomain { .. },
                ..
            } | PhysicsError::Boundary { .. }
        );
        Self {
            msg: format!("{what}: {e}"),
            domain,
        }
    }
}

/// Largest relative change of a face's L that [`predict`] extrapolates.
const PREDICTOR_MAX_DL_FRACTION: f64 = 0.3;

/// Largest Δt ratio over which [`predict`] extrapolates.
const PREDICTOR_MAX_DT_RATIO: f64 = 2.0;

/// Newton's start for a step without mass removal (with it, see
/// [`remesh::remap_to_exterior_mass`]): the change over the last accepted step (`before` →
/// `model`), scaled by the ratio of the time steps, added to the trial state (linear
/// extrapolation in time of ln r, ln T, L and ln P). Only where the remeshed
/// trial has as many zones as both models (zone k is then taken as the same zone; a remesh
/// that split and merged equally many is not told apart). Newton's converged result does
/// not depend on the guess, only its iteration count.
fn predict(trial: &mut Model, model: &Model, before: &Model, dt_ratio: f64) {
    let n = trial.n();
    if model.n() != n || before.n() != n || !(dt_ratio.is_finite() && dt_ratio > 0.0) {
        return;
    }
    let f = dt_ratio.min(PREDICTOR_MAX_DT_RATIO);
    for k in 0..n {
        trial.ln_r[k] += f * (model.ln_r[k] - before.ln_r[k]);
        trial.ln_t[k] += f * (model.ln_t[k] - before.ln_t[k]);
        // L only where it changes slowly: where it does not (the first years, L near zero
        // in an isothermal layer, where Newton's corrections of L are near-null directions),
        // an extrapolated L led Newton to states it accepted but could not continue from.
        let dl = f * (model.l[k] - before.l[k]);
        if dl.abs() < PREDICTOR_MAX_DL_FRACTION * model.l[k].abs() {
            trial.l[k] += dl;
        }
        trial.ln_p[k] += f * (model.ln_p[k] - before.ln_p[k]);
    }
}

#[allow(clippy::too_many_arguments)]
fn attempt_step(
    run: &Run<'_>,
    model: &Model,
    (s_prev, ds_prev): (&[f64], &[f64]),
    before: Option<&(Model, f64)>,
    sys: &System,
    dt: f64,
    rate: EscapeRate,
    comp: &kelvin_api::Composition,
    settings: &NewtonSettings,
    use_predictor: bool,
    spare: Option<System>,
) -> Result<Attempt, StepFailure> {
    // Newton starts from the extrapolated (or, after mass removal, the remapped) state
    // unless an attempt from it failed.
    let predictor = before.filter(|_| use_predictor);
    let c = run.controls;
    let phys = run.phys;
    let mut trial = model.clone();
    let mut sp = s_prev.to_vec();
    let mut dsp = ds_prev.to_vec();
    let mut removed = 0.0;
    if rate.mdot_g_s > 0.0 {
        removed = remesh::remove_mass(&mut trial, (&mut sp, &mut dsp), rate.mdot_g_s * dt);
        remesh::rebalance_pressure(&mut trial, sys.boundary.ln_p.exp());
    }
    remesh::remesh(
        &mut trial,
        (&mut sp, &mut dsp),
        phys,
        comp,
        sys.boundary.ln_p,
        sys.boundary.ln_t,
        c,
    );

    if removed > 0.0 && use_predictor {
        // The layers under the removed gas decompress: start from the old structure at
        // the same exterior mass, with radii that match its densities (a failed attempt
        // is retried from the zones' own states, as one from the predictor is).
        remesh::remap_to_exterior_mass(&mut trial, model);
        if let Some((before, dt_before)) = predictor {
            // And the last step's change at fixed exterior mass, extrapolated: 13–24 %
            // fewer Newton iterations for mass-losing tracks, the same histories to 1e-8.
            remesh::extrapolate_at_exterior_mass(
                &mut trial,
                model,
                before,
                (dt / *dt_before).min(PREDICTOR_MAX_DT_RATIO),
                PREDICTOR_MAX_DL_FRACTION,
            );
        }
        remesh::radii_from_densities(&mut trial, phys, comp);
    } else if let Some((before, dt_before)) = predictor {
        predict(&mut trial, model, before, dt / *dt_before);
    }
    let n = trial.n();
    trial.age_s = model.age_s + dt;
    let l_radio = phys
        .core
        .l_radio_erg_s(trial.m_core_g, trial.age_s)
        .map_err(|e| StepFailure::physics("core", &e))?;
    let fb = f_bol(phys, &run.orbit, trial.age_s).map_err(|e| StepFailure::physics("host", &e))?;
    let t_base_prev = model.ln_t[model.n() - 1].exp();
    // The time derivative, dy/dt ≈ (y − y*)/Δt_eff: y* = y⁰ and Δt_eff = Δt for backward
    // Euler; for variable-step BDF2 with ω = Δt/Δt⁻¹ (Hairer & Wanner 1996, §III.5),
    // dy/dt ≈ [(1+2ω)/(1+ω) (y − y⁰) − ω²/(1+ω) (y⁰ − y⁻¹)]/Δt, i.e.
    // y* = y⁰ + ω²/(1+2ω) (y⁰ − y⁻¹) and Δt_eff = Δt (1+ω)/(1+2ω).
    let (dt_eff, s_star, t_base_star) = match (c.time_integrator, before) {
        (TimeIntegrator::Bdf2, Some((old, dt_old))) => {
            let w = dt / dt_old;
            let a = w * w / (1.0 + 2.0 * w);
            let t_old = old.ln_t[old.n() - 1].exp();
            let s_star: Vec<f64> = sp.iter().zip(&dsp).map(|(s, d)| s + a * d).collect();
            (
                dt * (1.0 + w) / (1.0 + 2.0 * w),
                s_star,
                t_base_prev + a * (t_base_prev - t_old),
            )
        }
        _ => (dt, sp.clone(), t_base_prev),
    };
    let l_scale = model.l[0]
        .abs()
        .max(sys.l_core.abs())
        .max(l_radio.abs())
        .max(1e15);
    let ctx = Context {
        phys,
        comp,
        age_s: trial.age_s,
        f_bol: fb,
        albedo: run.spec.bond_albedo,
        l_scale,
        mode: Mode::Evolve {
            dt_s: dt_eff,
            s_prev: &s_star,
            t_base_prev: t_base_star,
            cv_mcore: run.cv_mcore,
            l_radio,
        },
        boundary_guess: Some((sys.boundary.ln_p, sys.boundary.ln_t)),
    };
    debug_assert_eq!(sp.len(), n);
    match solver::newton_reusing(
        &ctx,
        &crate::mlt::Transport::from_controls(c),
        &mut trial,
        settings,
        spare,
    ) {
        Ok(mut res) => {
            solver::fill_photospheres(&ctx, &trial, &mut res.system)
                .map_err(|e| StepFailure::physics("photospheres", &e))?;
            // 4πR²σT_eq⁴: the stellar luminosity the planet absorbs and re-emits.
            let r = trial.r_surface_cm();
            let l_irr = 4.0 * PI * r * r * SIGMA_SB_CGS * res.system.boundary.t_eq_k.powi(4);
            let ratio = change_ratio(
                c,
                model,
                &trial,
                removed,
                L_CHANGE_FLOOR_IRRADIATION * l_irr,
            );
            Ok((trial, res.system, res.iterations, removed, ratio, sp))
        }
        Err(NewtonFailure::Physics(e)) => Err(StepFailure::physics("physics", &e)),
        Err(NewtonFailure::Singular(k)) => Err(StepFailure::numerical(format!(
            "singular Jacobian block at zone {}",
            k + 1
        ))),
        Err(NewtonFailure::NotConverged {
            residual,
            correction,
        }) => Err(StepFailure::numerical(format!(
            "Newton not converged (residual {residual:.3e}, correction {correction:.3e})"
        ))),
        Err(NewtonFailure::NonFinite) => Err(StepFailure::numerical(
            "non-finite Newton correction".into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_trend_extrapolates_only_a_steady_trend() {
        assert_eq!(trend_slope(-2.0, -1.0), -2.0);
        assert_eq!(trend_slope(3.0, 1.0), 3.0);
        assert_eq!(trend_slope(-2.0, 1.0), 0.0);
        assert_eq!(trend_slope(2.0, -1.0), 0.0);
        assert_eq!(trend_slope(2.0, 0.0), 0.0);
    }

    #[test]
    fn extrapolated_rate_is_linear_and_bounded() {
        // Constant rate: unchanged.
        assert_eq!(extrapolated_rate(2.0, 0.0, 10.0), 2.0);
        // Linear: Ṁ_n + ½ Δt dṀ/dt, the mean of a linear Ṁ(t) over the step.
        assert!((extrapolated_rate(2.0, -0.01, 10.0) - 1.95).abs() < 1e-12);
        // Bounded by [0.5, 1.5] Ṁ_n.
        assert_eq!(extrapolated_rate(2.0, -1.0, 10.0), 1.0);
        assert_eq!(extrapolated_rate(2.0, 1.0, 10.0), 3.0);
    }
}
