//! Thin adapters from the real physics crates (`kelvin-eos`, `kelvin-kap`, `kelvin-planet`)
//! to the engine's traits, and a builder of CR16's physics bundle.
//!
//! No physics is implemented here: each adapter forwards to the crate that owns it and maps
//! errors into [`PhysicsError`].

use crate::error::{EngineError, PhysicsError};
use crate::physics::{
    Boundary, BoundaryInput, CoreModel, EscapeInput, EscapeRate, EscapeRegime, HostStar, MassLoss,
    OuterBoundary, Physics,
};
use crate::planet::{CoreKind, PlanetSpec};
use kelvin_api::{Composition, Eos, Opacity};
use kelvin_planet as kp;
use std::sync::{Arc, Mutex};

/// The Guillot (2010) fixed-τ boundary of `kelvin-planet` (id `guillot10`).
#[derive(Debug, Clone)]
pub struct Guillot10Boundary(pub kp::Guillot10);

impl Guillot10Boundary {
    fn atm_input(
        &self,
        input: &BoundaryInput,
        comp: &Composition,
    ) -> Result<kp::AtmInput, PhysicsError> {
        let t_eq = kp::atm::t_eq_from_flux(input.f_bol_erg_cm2_s, input.bond_albedo)
            .map_err(|e| self.err(input, e))?;
        Ok(kp::AtmInput {
            l_erg_s: input.l_erg_s,
            r_cm: input.r_cm,
            m_g: input.m_g,
            t_eq_k: t_eq,
            composition: *comp,
        })
    }

    fn err(&self, input: &BoundaryInput, e: kp::AtmError) -> PhysicsError {
        PhysicsError::Boundary {
            id: kp::Guillot10::ID,
            l_erg_s: input.l_erg_s,
            r_cm: input.r_cm,
            source: Box::new(e),
        }
    }
}

impl OuterBoundary for Guillot10Boundary {
    fn id(&self) -> &'static str {
        kp::Guillot10::ID
    }

    fn eval(
        &self,
        input: &BoundaryInput,
        eos: &dyn Eos,
        kap: &dyn Opacity,
        comp: &Composition,
    ) -> Result<Boundary, PhysicsError> {
        let ai = self.atm_input(input, comp)?;
        let b = self
            .0
            .boundary_from(&ai, eos, kap, input.guess)
            .map_err(|e| self.err(input, e))?;
        Ok(Boundary {
            ln_p: b.ln_p,
            ln_t: b.ln_t,
            d_ln_p_d_l: b.d_ln_p_d_l,
            d_ln_p_d_ln_r: b.d_ln_p_d_ln_r,
            d_ln_t_d_l: b.d_ln_t_d_l,
            d_ln_t_d_ln_r: b.d_ln_t_d_ln_r,
            r_photo_cm: input.r_cm,
            r_visible_cm: input.r_cm,
            p_visible: b.ln_p.exp(),
            t_visible_k: b.ln_t.exp(),
            t_eq_k: ai.t_eq_k,
        })
    }

    fn photospheres(
        &self,
        input: &BoundaryInput,
        b: &Boundary,
        eos: &dyn Eos,
        kap: &dyn Opacity,
        comp: &Composition,
    ) -> Result<Boundary, PhysicsError> {
        let ai = self.atm_input(input, comp)?;
        // Re-solve the boundary to obtain kelvin-planet's full boundary record (cheap: the
        // Newton starts at the solution).
        let ab = self
            .0
            .boundary_from(&ai, eos, kap, Some((b.ln_p, b.ln_t)))
            .map_err(|e| self.err(input, e))?;
        let ph = self
            .0
            .photospheres_allow_interior(&ai, &ab, eos, kap)
            .map_err(|e| self.err(input, e))?;
        Ok(Boundary {
            r_photo_cm: ph.thermal.r_cm,
            r_visible_cm: ph.visible.r_cm,
            p_visible: ph.visible.p_dyn_cm2,
            t_visible_k: ph.visible.t_k,
            ..*b
        })
    }
}

/// The inert core of `kelvin-planet` (Rogers et al. 2011 radii, CR16 c_v and L_radio).
#[derive(Debug, Clone)]
pub struct HeavyCoreModel {
    /// The core.
    pub core: kp::HeavyCore,
    /// Whether the thermal-inertia term is on.
    pub thermal_inertia: bool,
}

impl CoreModel for HeavyCoreModel {
    fn id(&self) -> &'static str {
        "rogers11"
    }
    fn radius_cm(&self, m_core_g: f64) -> Result<f64, PhysicsError> {
        if (m_core_g / self.core.mass_g() - 1.0).abs() > 1e-9 {
            return Err(PhysicsError::BadValue {
                component: "rogers11",
                what: "core mass differs from the mass the core model was built for",
                value: m_core_g,
            });
        }
        Ok(self.core.radius_cm())
    }
    fn heat_capacity_erg_g_k(&self) -> f64 {
        if self.thermal_inertia {
            self.core.heat_capacity_erg_k() / self.core.mass_g()
        } else {
            0.0
        }
    }
    fn l_radio_erg_s(&self, _m_core_g: f64, age_s: f64) -> Result<f64, PhysicsError> {
        self.core
            .l_radio_erg_s(age_s)
            .map_err(|e| PhysicsError::Core {
                id: "rogers11",
                source: Box::new(e),
            })
    }
}

/// The host star of `kelvin-planet` (Ribas et al. 2005 XUV by default).
#[derive(Debug, Clone)]
pub struct PlanetHost(pub kp::Host);

impl PlanetHost {
    fn err(age_s: f64, e: kp::HostError) -> PhysicsError {
        PhysicsError::Host {
            id: "ribas05",
            age_s,
            source: Box::new(e),
        }
    }
}

impl HostStar for PlanetHost {
    fn id(&self) -> &'static str {
        "ribas05"
    }
    fn mass_g(&self) -> f64 {
        self.0.m_star_g()
    }
    fn f_bol_erg_cm2_s(&self, age_s: f64, a_cm: f64) -> Result<f64, PhysicsError> {
        self.0
            .f_bol_erg_cm2_s(age_s, a_cm)
            .map_err(|e| Self::err(age_s, e))
    }
    fn f_xuv_erg_cm2_s(&self, age_s: f64, a_cm: f64) -> Result<f64, PhysicsError> {
        self.0
            .f_xuv_erg_cm2_s(age_s, a_cm)
            .map_err(|e| Self::err(age_s, e))
    }
    fn equivalent_orbit_cm(&self, age_s: f64, flux: f64) -> Result<f64, PhysicsError> {
        self.0
            .equivalent_orbit_cm(age_s, flux)
            .map_err(|e| Self::err(age_s, e))
    }
}

/// `kelvin-planet`'s escape input from the engine's: the planet at its τ_v = 1 level.
pub fn planet_escape_input(input: &EscapeInput) -> kp::EscapeInput {
    kp::EscapeInput {
        m_p_g: input.m_p_g,
        r_p_cm: input.r_visible_cm,
        p_photo_dyn_cm2: input.p_visible,
        t_photo_k: input.t_visible_k,
        f_xuv_erg_cm2_s: input.f_xuv_erg_cm2_s,
        a_cm: input.a_cm,
        m_star_g: input.m_star_g,
    }
}

/// A `kelvin-planet` escape error as the engine's: Roche-lobe overflow is a physical end of
/// the track, anything else a failure of escape model `id`.
pub fn escape_error(id: &'static str, e: kp::EscapeError) -> PhysicsError {
    match e {
        kp::EscapeError::RocheLobeOverflow {
            r_euv_cm,
            r_hill_cm,
            ..
        } => PhysicsError::RocheLobeOverflow {
            r_euv_cm,
            r_hill_cm,
        },
        e => PhysicsError::Escape {
            id,
            source: Box::new(e),
        },
    }
}

/// The CR16 escape (lesser of energy-limited and rr-limited) of `kelvin-planet`.
#[derive(Debug, Clone)]
pub struct PlanetEscape(pub kp::MurrayClay09);

impl MassLoss for PlanetEscape {
    fn id(&self) -> &'static str {
        kp::MurrayClay09::ID
    }
    fn rate(&self, input: &EscapeInput) -> Result<EscapeRate, PhysicsError> {
        let r = self
            .0
            .rate(&planet_escape_input(input))
            .map_err(|e| escape_error(kp::MurrayClay09::ID, e))?;
        Ok(EscapeRate {
            mdot_g_s: r.mdot_g_s,
            regime: match r.regime {
                kp::EscapeRegime::EnergyLimited => EscapeRegime::EnergyLimited,
                kp::EscapeRegime::RecombinationLimited => EscapeRegime::RecombinationLimited,
                _ => EscapeRegime::None,
            },
        })
    }
}

/// RK4 step in ln P of the τ = 2/3 and τ_v = 1 integrations above the boundary
/// (`kelvin-planet`'s `photosphere_step_ln_p`, default 0.02). These run once per attempted
/// step and were a third of the run time of a track at 0.02. At 0.1 the RK4 error (∝ h⁴)
/// of the photospheric radius offset is ~6e-5 relative (checked against 0.02 on the CR16
/// Table 2 cells); at 0.25 it is ~40× that, a few 1e-6 of R: on 60 population planets
/// (mass loss on, R_p from τ_v = 1) the 4.5 Gyr radii moved by ≤ 9e-7 and the masses by
/// ≤ 2e-8 against 0.1, for 8 % less time.
pub const PHOTOSPHERE_STEP_LN_P: f64 = 0.25;

/// The Guillot (2010) boundary parameters every kelvin run uses: the library defaults (τ_b,
/// κ_v, Newton settings) with the engine's photosphere step and the given Bond albedo.
/// Callers override τ_b or κ_v by struct update.
pub fn atmosphere_params(bond_albedo: f64) -> kp::Guillot10Params {
    kp::Guillot10Params {
        bond_albedo,
        photosphere_step_ln_p: PHOTOSPHERE_STEP_LN_P,
        ..kp::Guillot10Params::default()
    }
}

/// The shared tables of CR16's microphysics (SCvH95 EOS, MESA r7623 opacities), loaded
/// once and shared by every run.
#[derive(Clone)]
pub struct Cr16Tables {
    /// SCvH95 EOS.
    pub eos: Arc<dyn Eos>,
    /// MESA r7623 opacity combination.
    pub opacity: Arc<dyn Opacity>,
    /// The EOS pre-mixed per envelope composition, built on first use and shared by every
    /// planet of that composition (`kelvin_eos::Premixed`).
    premixed: Arc<Mutex<Vec<Arc<kelvin_eos::Premixed>>>>,
    /// The opacity re-tabulated per envelope composition (`kelvin_kap::Tabulated`), likewise.
    tabulated: Arc<Mutex<Vec<Arc<kelvin_kap::Tabulated>>>>,
}

/// The entry of `list` for `comp`, created by `make` on the first request for it.
fn per_composition<T>(
    list: &Mutex<Vec<Arc<T>>>,
    comp: Composition,
    comp_of: impl Fn(&T) -> Composition,
    make: impl FnOnce() -> T,
) -> Arc<T> {
    // A poisoned lock only means another thread panicked while pushing: the list is intact.
    let mut list = list.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(t) = list.iter().find(|t| comp_of(t) == comp) {
        return t.clone();
    }
    let t = Arc::new(make());
    list.push(t.clone());
    t
}

impl Cr16Tables {
    /// Parses the embedded tables.
    pub fn load() -> Result<Self, EngineError> {
        let eos =
            kelvin_eos::Scvh95::new().map_err(|source| PhysicsError::Eos { zone: 0, source })?;
        let kap = kelvin_kap::Cr16Opacity::new(kelvin_kap::Cr16Options::default())
            .map_err(|source| PhysicsError::Opacity { zone: 0, source })?;
        Ok(Self {
            eos: Arc::new(eos),
            opacity: Arc::new(kap),
            premixed: Arc::new(Mutex::new(Vec::new())),
            tabulated: Arc::new(Mutex::new(Vec::new())),
        })
    }

    /// The EOS pre-mixed for `comp` (created on the first request for that composition).
    pub fn premixed_eos(&self, comp: Composition) -> Arc<dyn Eos> {
        let t: Arc<kelvin_eos::Premixed> = per_composition(
            &self.premixed,
            comp,
            kelvin_eos::Premixed::composition,
            || kelvin_eos::Premixed::new(self.eos.clone(), comp),
        );
        t
    }

    /// The opacity re-tabulated for `comp` (created on the first request for that
    /// composition).
    pub fn tabulated_opacity(&self, comp: Composition) -> Arc<dyn Opacity> {
        let t: Arc<kelvin_kap::Tabulated> = per_composition(
            &self.tabulated,
            comp,
            kelvin_kap::Tabulated::composition,
            || kelvin_kap::Tabulated::new(self.opacity.clone(), comp),
        );
        t
    }

    /// CR16's physics bundle for one planet (the EOS pre-mixed and the opacity re-tabulated
    /// for its composition, as `kelvin evolve` runs by default): Guillot (2010) boundary at
    /// τ = 2/3 with the planet's albedo, Rogers et al. (2011) core of the planet's kind and mass, a Sun-like
    /// host (Ribas et al. 2005 XUV), CR16 escape.
    pub fn physics_for(&self, spec: &PlanetSpec) -> Result<Physics, EngineError> {
        let planet = spec.resolve()?;
        self.physics_with(spec, planet.m_core_g, true)
    }

    /// As [`Self::physics_for`], with the core luminosity on or off (CR16 Table 1 runs have
    /// L_core = 0).
    pub fn physics_with(
        &self,
        spec: &PlanetSpec,
        m_core_g: f64,
        core_luminosity: bool,
    ) -> Result<Physics, EngineError> {
        let atm = kp::Guillot10::new(atmosphere_params(spec.bond_albedo)).map_err(|e| {
            PhysicsError::Boundary {
                id: kp::Guillot10::ID,
                l_erg_s: f64::NAN,
                r_cm: f64::NAN,
                source: Box::new(e),
            }
        })?;
        let kind = match spec.core_kind {
            CoreKind::Rocky => kp::CoreKind::Rocky,
            CoreKind::IceRock => kp::CoreKind::IceRock,
            CoreKind::IceRock5050 => kp::CoreKind::IceRock5050,
        };
        let params = kp::HeavyCoreParams {
            kind,
            radiogenic_heating: core_luminosity,
            thermal_inertia: core_luminosity,
            ..kp::HeavyCoreParams::default()
        };
        let core = kp::HeavyCore::new(&params, m_core_g).map_err(|e| PhysicsError::Core {
            id: "rogers11",
            source: Box::new(e),
        })?;
        let escape = kp::MurrayClay09::new(kp::EscapeParams::default()).map_err(|e| {
            PhysicsError::Escape {
                id: kp::MurrayClay09::ID,
                source: Box::new(e),
            }
        })?;
        Ok(Physics {
            eos: self.premixed_eos(spec.composition),
            opacity: self.tabulated_opacity(spec.composition),
            boundary: Arc::new(Guillot10Boundary(atm)),
            core: Arc::new(HeavyCoreModel {
                core,
                thermal_inertia: core_luminosity,
            }),
            host: Arc::new(PlanetHost(kp::Host::sun_like())),
            escape: Some(Arc::new(PlanetEscape(escape))),
        })
    }
}
