//! The orbit and the host's irradiation: the orbit from a distance or a flux, the Hill and
//! Bondi radii, the bolometric and XUV fluxes at the planet.

use crate::error::{EngineError, InputError, PhysicsError};
use crate::physics::Physics;
use crate::planet::ResolvedPlanet;
use kelvin_api::constants::{G_CGS, K_BOLTZMANN_CGS, M_U_CGS};

/// Orbit and irradiation resolved with the host.
#[derive(Debug, Clone, Copy)]
pub(super) struct Orbit {
    /// Semi-major axis [cm].
    pub(super) a_cm: f64,
    /// Hill radius a (M_p / 3M⋆)^⅓ [cm].
    pub(super) r_hill_cm: f64,
}

/// The orbit of the planet: `a_au`, or the orbit receiving `flux_fearth` at age 0.
pub(super) fn resolve_orbit(
    p: &ResolvedPlanet,
    phys: &Physics,
    m_p: f64,
) -> Result<Orbit, EngineError> {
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

/// Bolometric flux at the planet at `age_s` [erg cm⁻² s⁻¹].
pub(super) fn f_bol(phys: &Physics, orbit: &Orbit, age_s: f64) -> Result<f64, PhysicsError> {
    phys.host.f_bol_erg_cm2_s(age_s, orbit.a_cm)
}

/// XUV flux at the planet at `age_s` [erg cm⁻² s⁻¹].
pub(super) fn f_xuv(phys: &Physics, orbit: &Orbit, age_s: f64) -> Result<f64, PhysicsError> {
    phys.host.f_xuv_erg_cm2_s(age_s, orbit.a_cm)
}

/// Mean molecular weight of the H/He gas in the Bondi radius (molecular, solar-like).
const BONDI_MU: f64 = 2.35;

/// Bondi radius R_B = G M μ m_u / (2 k_B T) [cm] of a planet of mass `m_g` in gas at `t_k`
/// (the sonic point of an isothermal Parker wind; Owen & Wu 2016 use R_B = G M / (2 c_s²)).
pub(super) fn bondi_radius_cm(m_g: f64, t_k: f64) -> f64 {
    G_CGS * m_g * BONDI_MU * M_U_CGS / (2.0 * K_BOLTZMANN_CGS * t_k.max(1.0))
}
