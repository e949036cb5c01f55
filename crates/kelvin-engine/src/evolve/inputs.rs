//! What a run derives from its inputs alone: its fixed quantities (orbit, core heat capacity,
//! age limit) and the radius caps and set-up of its initial models.

use super::orbit::{bondi_radius_cm, f_bol, resolve_orbit, Orbit};
use super::stop::NoStartNumbers;
use crate::controls::Controls;
use crate::error::{EngineError, PhysicsError};
use crate::initial::{self, Setup};
use crate::physics::Physics;
use crate::planet::{cr16_s_max_kb, PlanetSpec};
use crate::solver::PlanetPhysics;
use kelvin_api::constants::{M_EARTH_CGS, R_EARTH_CGS};
use kelvin_api::irradiation::Irradiation;

/// Per-run fixed quantities.
pub(super) struct Run<'a> {
    pub(super) phys: &'a Physics,
    pub(super) spec: &'a PlanetSpec,
    pub(super) controls: &'a Controls,
    pub(super) orbit: Orbit,
    /// Heat capacity of the core c_v M_core [erg K⁻¹].
    pub(super) cv_mcore: f64,
    /// Age at which the run ends [s].
    pub(super) max_age_s: f64,
}

/// What [`crate::evolve_with_checkpoints`] and [`crate::resume`] derive from the inputs alone: the run's
/// fixed quantities and the set-up of (cooler-restart) initial models.
pub(super) struct Prepared<'a> {
    pub(super) run: Run<'a>,
    pub(super) comp: kelvin_api::Composition,
    pub(super) m_core_g: f64,
    pub(super) m_env_g: f64,
    pub(super) m_p: f64,
    pub(super) r_core: f64,
    pub(super) f_bol0: f64,
    pub(super) r_max_cm: f64,
    pub(super) roche_fraction: f64,
    pub(super) r_max_roche_cm: f64,
    pub(super) r_max_evolution_cm: f64,
    pub(super) s_floor: f64,
    pub(super) domain_log: std::cell::RefCell<Option<String>>,
}

impl<'a> Prepared<'a> {
    pub(super) fn new(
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
        let t_eq = Irradiation {
            f_bol_erg_cm2_s: f_bol0,
            bond_albedo: spec.bond_albedo,
        }
        .t_eq_k();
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
    pub(super) fn no_start_numbers(&self, smallest: Option<(f64, f64)>) -> NoStartNumbers {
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
    pub(super) fn t_eq_k(&self) -> f64 {
        self.irradiation0().t_eq_k()
    }

    /// The irradiation at age 0.
    pub(super) fn irradiation0(&self) -> Irradiation {
        Irradiation {
            f_bol_erg_cm2_s: self.f_bol0,
            bond_albedo: self.run.spec.bond_albedo,
        }
    }

    /// The set-up of an initial model of this planet at age 0.
    pub(super) fn setup(&self) -> Setup<'_> {
        Setup {
            r_max_cm: self.r_max_cm,
            planet: PlanetPhysics {
                phys: self.run.phys,
                comp: &self.comp,
                irradiation: self.irradiation0(),
            },
            m_core_g: self.m_core_g,
            r_core_cm: self.r_core,
            m_env_g: self.m_env_g,
            r_hill_cm: self.run.orbit.r_hill_cm,
            controls: self.run.controls,
            domain_log: Some(&self.domain_log),
        }
    }
}
