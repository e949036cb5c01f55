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
use crate::solver::{self, Context, Mode, NewtonSettings, PlanetPhysics, System, S_UNIT};
use kelvin_api::constants::G_CGS;
use kelvin_api::irradiation::Irradiation;
use kelvin_api::Composition;
use std::f64::consts::PI;

mod adiabat;
mod radius;
mod search;
mod shoot;
mod static_model;

pub use adiabat::{adiabat_state, ln_t_on_adiabat};
pub use search::{
    continue_in_flux, coolest_static, hottest_bound, relax_static, roche_lobe_hill_fraction,
    TINY_CORE_MASS_FRACTION,
};
pub use static_model::{photo_radius, static_model_at_entropy, StaticFailure, StaticModel};

use adiabat::*;
use radius::*;
use search::*;
use shoot::*;
use static_model::*;

/// The fixed data of an initial-model construction.
#[derive(Clone, Copy)]
pub struct Setup<'a> {
    /// The planet: physics, composition and irradiation (the solver's [`PlanetPhysics`]).
    pub planet: PlanetPhysics<'a>,
    /// Core mass [g].
    pub m_core_g: f64,
    /// Core radius [cm].
    pub r_core_cm: f64,
    /// Envelope mass [g].
    pub m_env_g: f64,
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
    /// This planet at another bolometric flux (the flux continuation).
    fn at_flux(&self, f_bol_erg_cm2_s: f64) -> PlanetPhysics<'_> {
        PlanetPhysics {
            irradiation: Irradiation {
                f_bol_erg_cm2_s,
                ..self.planet.irradiation
            },
            ..self.planet
        }
    }

    /// The solver's context of a static solve of this planet at age 0.
    fn static_context(&self, l_scale: f64, mode: Mode<'static>) -> Context<'_> {
        Context {
            planet: self.planet,
            age_s: 0.0,
            l_scale,
            mode,
            boundary_guess: None,
        }
    }
}
