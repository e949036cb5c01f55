//! The run description: what planet, where, how it starts and how long it runs.

use crate::error::InputError;
use kelvin_api::constants::{AU_CGS, F_EARTH_CGS, M_EARTH_CGS, R_EARTH_CGS, YEAR_S};
use kelvin_api::Composition;
use serde::{Deserialize, Serialize};

pub use kelvin_api::irradiation::DEFAULT_BOND_ALBEDO;

/// How the initial envelope is set (CR16 §2.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// CR16: s_max = 2.1662 log10(M_p/M⊕) + 10.6855 k_B/baryon for M_p ≥ 17 M⊕, the hottest
    /// bound envelope below (capped by that law).
    #[default]
    Default,
    /// A given specific entropy at the base of the envelope [k_B/baryon].
    EntropyKb(f64),
    /// A given intrinsic luminosity [erg s⁻¹].
    LuminosityErgS(f64),
    /// A given radius at τ = 2/3 [R⊕].
    RadiusRearth(f64),
}

/// A planet and its run.
///
/// Masses: give two of `core_mass_mearth`, `mass_mearth`, and one of `f_env` /
/// `envelope_mass_mearth` (f_env = M_env / M_p). Irradiation: give one of `a_au`, `flux_fearth`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanetSpec {
    /// Core mass [M⊕].
    pub core_mass_mearth: Option<f64>,
    /// Total planet mass [M⊕].
    pub mass_mearth: Option<f64>,
    /// Envelope mass fraction M_env / M_p.
    pub f_env: Option<f64>,
    /// Envelope mass [M⊕].
    pub envelope_mass_mearth: Option<f64>,
    /// Orbital distance [AU].
    pub a_au: Option<f64>,
    /// Bolometric flux at the planet [F⊕] (sets the orbit from the host's luminosity at
    /// the start).
    pub flux_fearth: Option<f64>,
    /// Bond albedo A in [0, 1) (T_eq⁴ = (1 − A) F / (4σ)): the planet's one albedo, paired with
    /// the host's flux into the boundary's irradiation. CR16 §2.2 take albedos "from Fortney et
    /// al. (2007)", whose table was not located (docs/physics-params.md §3); `kelvin evolve`'s
    /// default is the CR16 lineage's 0.1 (§8a).
    pub bond_albedo: f64,
    /// Envelope composition.
    pub composition: Composition,
    /// Initial state.
    pub initial: InitialState,
    /// Age at which the run stops [yr].
    pub max_age_yr: f64,
    /// Mass loss on/off.
    pub mass_loss: bool,
}

impl Default for PlanetSpec {
    fn default() -> Self {
        Self {
            core_mass_mearth: None,
            mass_mearth: Some(5.0),
            f_env: Some(0.02),
            envelope_mass_mearth: None,
            a_au: Some(0.1),
            flux_fearth: None,
            bond_albedo: DEFAULT_BOND_ALBEDO,
            composition: Composition::cr16(),
            initial: InitialState::Default,
            max_age_yr: 1.0e10,
            mass_loss: true,
        }
    }
}

/// A [`PlanetSpec`] resolved to cgs numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedPlanet {
    /// Core mass [g].
    pub m_core_g: f64,
    /// Envelope mass [g].
    pub m_env_g: f64,
    /// Orbital distance [cm]; `None` when set from the flux (resolved with the host).
    pub a_cm: Option<f64>,
    /// Flux [erg cm⁻² s⁻¹] when given instead of the orbit.
    pub flux_erg_cm2_s: Option<f64>,
    /// Age at which the run stops [s].
    pub max_age_s: f64,
}

fn check_pos(field: &'static str, v: Option<f64>) -> Result<Option<f64>, InputError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(InputError::OutOfRange {
            field,
            value: x,
            reason: "must be finite and > 0",
        }),
        other => Ok(other),
    }
}

impl PlanetSpec {
    /// A planet of total mass `mass_mearth` with envelope fraction `f_env` (CR16 Tables 2–3).
    pub fn with_total_mass(mass_mearth: f64, f_env: f64) -> Self {
        Self {
            mass_mearth: Some(mass_mearth),
            f_env: Some(f_env),
            core_mass_mearth: None,
            envelope_mass_mearth: None,
            ..Self::default()
        }
    }

    /// Checks the description and converts it to cgs.
    pub fn resolve(&self) -> Result<ResolvedPlanet, InputError> {
        let core = check_pos("core_mass_mearth", self.core_mass_mearth)?;
        let total = check_pos("mass_mearth", self.mass_mearth)?;
        let menv = check_pos("envelope_mass_mearth", self.envelope_mass_mearth)?;
        if let Some(f) = self.f_env {
            if !(f.is_finite() && f > 0.0 && f < 1.0) {
                return Err(InputError::OutOfRange {
                    field: "f_env",
                    value: f,
                    reason: "must be in (0, 1)",
                });
            }
        }
        let given = [
            core.is_some(),
            total.is_some(),
            self.f_env.is_some(),
            menv.is_some(),
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if given != 2 || (self.f_env.is_some() && menv.is_some()) {
            return Err(InputError::OutOfRange {
                field: "mass_mearth",
                value: given as f64,
                reason: "give exactly two of core_mass_mearth, mass_mearth, and f_env or \
                         envelope_mass_mearth",
            });
        }
        let (m_core, m_env) = match (core, total, self.f_env, menv) {
            (Some(c), Some(t), None, None) => (c, t - c),
            (Some(c), None, Some(f), None) => (c, c * f / (1.0 - f)),
            (Some(c), None, None, Some(e)) => (c, e),
            (None, Some(t), Some(f), None) => (t * (1.0 - f), t * f),
            (None, Some(t), None, Some(e)) => (t - e, e),
            _ => {
                return Err(InputError::OutOfRange {
                    field: "mass_mearth",
                    value: given as f64,
                    reason: "this combination of mass fields does not fix the planet",
                })
            }
        };
        if !(m_core > 0.0 && m_env > 0.0) {
            return Err(InputError::OutOfRange {
                field: "mass_mearth",
                value: m_core + m_env,
                reason: "core and envelope masses must both be positive",
            });
        }
        let f_env = m_env / (m_core + m_env);
        if !(1e-8..1.0).contains(&f_env) {
            return Err(InputError::OutOfRange {
                field: "f_env",
                value: f_env,
                reason: "must be in [1e-8, 1)",
            });
        }
        let a = check_pos("a_au", self.a_au)?;
        let flux = check_pos("flux_fearth", self.flux_fearth)?;
        if a.is_some() == flux.is_some() {
            return Err(InputError::OutOfRange {
                field: "a_au",
                value: f64::NAN,
                reason: "give exactly one of a_au and flux_fearth",
            });
        }
        if !(self.bond_albedo.is_finite() && (0.0..1.0).contains(&self.bond_albedo)) {
            return Err(InputError::OutOfRange {
                field: "bond_albedo",
                value: self.bond_albedo,
                reason: "must be in [0, 1)",
            });
        }
        if !(self.max_age_yr.is_finite() && self.max_age_yr > 0.0) {
            return Err(InputError::OutOfRange {
                field: "max_age_yr",
                value: self.max_age_yr,
                reason: "must be finite and > 0",
            });
        }
        match self.initial {
            InitialState::Default => {}
            InitialState::EntropyKb(s) => {
                if !(s.is_finite() && s > 0.0) {
                    return Err(InputError::OutOfRange {
                        field: "initial.entropy_kb",
                        value: s,
                        reason: "must be finite and > 0",
                    });
                }
            }
            InitialState::LuminosityErgS(l) => {
                if !(l.is_finite() && l > 0.0) {
                    return Err(InputError::OutOfRange {
                        field: "initial.luminosity_erg_s",
                        value: l,
                        reason: "must be finite and > 0",
                    });
                }
            }
            InitialState::RadiusRearth(r) => {
                if !(r.is_finite() && r > 0.0) {
                    return Err(InputError::OutOfRange {
                        field: "initial.radius_rearth",
                        value: r,
                        reason: "must be finite and > 0",
                    });
                }
            }
        }
        let c = self.composition;
        if kelvin_api::Composition::from_y_z(c.y, c.z).is_err()
            || (c.x + c.y + c.z - 1.0).abs() > 1e-9
        {
            return Err(InputError::OutOfRange {
                field: "composition",
                value: c.x + c.y + c.z,
                reason: "mass fractions must be in [0, 1] and sum to 1",
            });
        }
        Ok(ResolvedPlanet {
            m_core_g: m_core * M_EARTH_CGS,
            m_env_g: m_env * M_EARTH_CGS,
            a_cm: a.map(|x| x * AU_CGS),
            flux_erg_cm2_s: flux.map(|x| x * F_EARTH_CGS),
            max_age_s: self.max_age_yr * YEAR_S,
        })
    }
}

/// CR16 §2.1: s_max / (k_B/baryon) = 2.1662 log10(M_p/M⊕) + 10.6855, the hottest initial
/// envelope, fitted by CR16 for M_p ≥ 17 M⊕.
pub fn cr16_s_max_kb(m_p_mearth: f64) -> f64 {
    2.1662 * m_p_mearth.log10() + 10.6855
}

/// R⊕ in cm, re-exported for callers converting radii.
pub const R_EARTH_CM: f64 = R_EARTH_CGS;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn total_mass_and_f_env_resolve() {
        let p = PlanetSpec::with_total_mass(5.0, 0.02).resolve().unwrap();
        assert!((p.m_env_g / M_EARTH_CGS - 0.1).abs() < 1e-12);
        assert!((p.m_core_g / M_EARTH_CGS - 4.9).abs() < 1e-12);
    }

    #[test]
    fn invalid_inputs_are_rejected() {
        for f in [0.0, 1.0, 1.5, -0.1, f64::NAN] {
            assert!(
                PlanetSpec::with_total_mass(5.0, f).resolve().is_err(),
                "f_env {f}"
            );
        }
        assert!(PlanetSpec::with_total_mass(-5.0, 0.1).resolve().is_err());
        let both = PlanetSpec {
            flux_fearth: Some(10.0),
            ..PlanetSpec::default()
        };
        assert!(both.resolve().is_err());
        let three = PlanetSpec {
            core_mass_mearth: Some(4.0),
            ..PlanetSpec::default()
        };
        assert!(three.resolve().is_err());
    }

    #[test]
    fn s_max_law_matches_cr16_text() {
        // CR16 §2.1: at 1 M⊕ the fit reduces to its intercept 10.6855.
        assert!((cr16_s_max_kb(1.0) - 10.6855).abs() < 1e-12);
        assert!((cr16_s_max_kb(100.0) - (2.0 * 2.1662 + 10.6855)).abs() < 1e-12);
    }
}
