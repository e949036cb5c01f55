//! The inert heavy-element core (CR16 §2.4): radius, heat capacity and radiogenic heating.
//!
//! CR16 use the Rogers et al. (2011) models for the core radius ([`rogers11`]) and, for the
//! gas giants of their Table 1, a 50 % ice / 50 % rock core whose mass–radius relation they
//! do not print ([`fmb07`], a candidate). The core luminosity is (CR16 eq. 4)
//! L_core = −c_v M_core dT_core/dt + L_radio(t) ([`HeavyCore::l_core_erg_s`]), with
//! L_radio from chondritic radionuclides ([`radiogenic`]).

pub mod fmb07;
pub mod radiogenic;
pub mod rogers11;
pub mod rogers_v40;

pub use radiogenic::RadiogenicParams;

use crate::Req;
use kelvin_api::constants::{M_EARTH_CGS, R_EARTH_CGS};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// Errors of the heavy-core module.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum CoreError {
    /// An argument is NaN, infinite or out of its physical range.
    #[error("heavy_core: invalid input {what} = {value} ({requirement})")]
    InvalidInput {
        /// Which argument.
        what: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A core-kind name that is not known.
    #[error(
        "heavy_core: unknown core kind {name:?} (expected one of: rocky, ice_rock, ice_rock_5050)"
    )]
    UnknownKind {
        /// The name given.
        name: String,
    },
    /// A core mass outside the range of the mass–radius relation.
    #[error("heavy_core: {relation}: core mass {mass_mearth} M_earth is outside [{min_mearth}, {max_mearth}] M_earth")]
    OutOfDomain {
        /// Which relation.
        relation: &'static str,
        /// The mass given [M⊕].
        mass_mearth: f64,
        /// Lower bound [M⊕].
        min_mearth: f64,
        /// Upper bound [M⊕].
        max_mearth: f64,
    },
    /// An embedded mass–radius table could not be read.
    #[error("heavy_core: table {table}, line {line}: {reason}")]
    Table {
        /// The table's file name.
        table: &'static str,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A radius relation that does not cover this core composition.
    #[error("heavy_core: core radius relation {relation} has no {kind} core ({reason})")]
    RelationNotForKind {
        /// The relation's config name.
        relation: &'static str,
        /// The core kind's name.
        kind: &'static str,
        /// Which kinds it covers.
        reason: &'static str,
    },
}

/// Which mass–radius relation sets the core radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CoreRadiusRelation {
    /// CR16's fits of the Rogers et al. (2011) models (rocky 0.97 M^0.28, ice–rock
    /// 1.27 M^0.27; [`rogers11`]) and FMB07 eqs. 7–8 with ice fraction ½ for the 50/50 core
    /// ([`fmb07`]).
    Cr16Fits,
    /// The "Planet model v40" table at P_ext = 10 Pa for the rocky core, as the population
    /// driver of the CR16 code lineage uses it ([`rogers_v40`]; docs/physics-params.md §8d).
    /// Rocky cores only, 0.1–100 M⊕.
    #[serde(rename = "rogers_v40_10pa")]
    RogersV40TenPa,
    /// The lineage's cores as far as they are public: the v40 table (P_ext = 10 Pa) for the
    /// rocky core (continued beyond 0.1–100 M⊕ with CR16's exponent 0.28), CR16's fits for
    /// the others (the lineage's ice–rock table is not public,
    /// docs/physics-params.md §8d). What `preset = "cr16_lineage"` sets. Default.
    #[default]
    #[serde(rename = "lineage_v40")]
    LineageV40,
    /// CR16 §2.1's power laws for every kind: rocky 0.97 M^0.28, ice–rock and the 50/50 core
    /// 1.27 M^0.27 (the Table 1 candidate that is not FMB07).
    Cr16PowerLaws,
    /// Fortney, Marley & Barnes (2007) eq. 7 for the ice-bearing cores with their ice
    /// fraction (ice–rock 0.67, CR16 §2.1; the 50/50 core ½). Rocky cores are refused (eq. 7
    /// at f = 0 is iron-free rock, not CR16's 30 % Fe core).
    #[serde(rename = "fmb07_eq7")]
    Fmb07Eq7,
}

/// Ice mass fraction of CR16's ice–rock core (67 % H₂O, 23 % silicate, 10 % Fe; CR16 §2.1).
pub const ICE_ROCK_ICE_FRACTION: f64 = 0.67;

impl CoreRadiusRelation {
    /// Config name (`cr16_fits`, `rogers_v40_10pa`, `lineage_v40`, `cr16_power_laws`,
    /// `fmb07_eq7`).
    pub fn name(self) -> &'static str {
        match self {
            CoreRadiusRelation::Cr16Fits => "cr16_fits",
            CoreRadiusRelation::RogersV40TenPa => "rogers_v40_10pa",
            CoreRadiusRelation::LineageV40 => "lineage_v40",
            CoreRadiusRelation::Cr16PowerLaws => "cr16_power_laws",
            CoreRadiusRelation::Fmb07Eq7 => "fmb07_eq7",
        }
    }

    /// Every relation, in config-name order of the docs.
    pub const ALL: [CoreRadiusRelation; 5] = [
        CoreRadiusRelation::Cr16Fits,
        CoreRadiusRelation::RogersV40TenPa,
        CoreRadiusRelation::LineageV40,
        CoreRadiusRelation::Cr16PowerLaws,
        CoreRadiusRelation::Fmb07Eq7,
    ];

    /// Whether the relation has a core of this kind.
    pub fn covers(self, kind: CoreKind) -> bool {
        match self {
            CoreRadiusRelation::RogersV40TenPa => kind == CoreKind::Rocky,
            CoreRadiusRelation::Fmb07Eq7 => kind != CoreKind::Rocky,
            _ => true,
        }
    }

    /// Core radius [R⊕] of a `kind` core of mass [M⊕] (> 0).
    pub fn radius_rearth(self, kind: CoreKind, mass_mearth: f64) -> Result<f64, CoreError> {
        let m = check("core mass_mearth", mass_mearth, Req::Positive)?;
        if !self.covers(kind) {
            return Err(CoreError::RelationNotForKind {
                relation: self.name(),
                kind: kind.name(),
                reason: match self {
                    CoreRadiusRelation::RogersV40TenPa => {
                        "the table is for the 30 % Fe / 70 % silicate core only"
                    }
                    _ => "FMB07 eq. 7 is for ice/rock mixtures; at f = 0 it is iron-free rock",
                },
            });
        }
        match (self, kind) {
            (CoreRadiusRelation::Cr16Fits, _) => kind.radius_rearth(m),
            (CoreRadiusRelation::RogersV40TenPa, CoreKind::Rocky) => {
                rogers_v40::RogersV40::embedded()?.radius_rearth(m)
            }
            (CoreRadiusRelation::LineageV40, CoreKind::Rocky) => lineage_v40_rocky_rearth(m),
            (CoreRadiusRelation::LineageV40, _) => kind.radius_rearth(m),
            (CoreRadiusRelation::Cr16PowerLaws, CoreKind::Rocky) => {
                Ok(rogers11::radius_rocky_rearth(m))
            }
            (CoreRadiusRelation::Cr16PowerLaws, _) => Ok(rogers11::radius_ice_rock_rearth(m)),
            (CoreRadiusRelation::Fmb07Eq7, CoreKind::IceRock) => {
                fmb07::radius_ice_rock_rearth(ICE_ROCK_ICE_FRACTION, m)
            }
            (CoreRadiusRelation::Fmb07Eq7, _) => fmb07::radius_ice_rock_rearth(0.5, m),
            (CoreRadiusRelation::RogersV40TenPa, _) => unreachable!("refused by covers() above"),
        }
    }

    /// The relation of config name `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// The rocky core of `lineage_v40` [R⊕]: the v40 table inside its 0.1–100 M⊕, and beyond
/// either end CR16's exponent (R ∝ M^0.28, §2.1) continued from the table's end point, so the
/// default covers every core mass continuously (the table's own range is refused by
/// `rogers_v40_10pa`).
fn lineage_v40_rocky_rearth(mass_mearth: f64) -> Result<f64, CoreError> {
    let t = rogers_v40::RogersV40::embedded()?;
    let masses = t.masses_mearth();
    let (lo, hi) = match (masses.first(), masses.last()) {
        (Some(&lo), Some(&hi)) => (lo, hi),
        _ => return t.radius_rearth(mass_mearth),
    };
    let end = mass_mearth.clamp(lo, hi);
    Ok(t.radius_rearth(end)? * (mass_mearth / end).powf(rogers11::ROCKY_EXPONENT))
}

/// Checks one scalar argument.
pub(crate) fn check(what: &'static str, value: f64, req: Req) -> Result<f64, CoreError> {
    if req.holds(value) {
        Ok(value)
    } else {
        Err(CoreError::InvalidInput {
            what,
            value,
            requirement: req.describe(),
        })
    }
}

/// Composition of the heavy-element core.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoreKind {
    /// Earth-like rock: 70 % silicate, 30 % Fe (CR16 §2.1); R = 0.97 M^0.28 (Rogers et al.
    /// 2011 fit as quoted by CR16); c_v = 1.0 J K⁻¹ g⁻¹; χ = 1.
    Rocky,
    /// Ice–rock: 67 % H₂O, 23 % silicate, 10 % Fe (CR16 §2.1); R = 1.27 M^0.27;
    /// c_v = 1.2 J K⁻¹ g⁻¹; χ = 0.33.
    IceRock,
    /// 50 % ice / 50 % rock (CR16 Table 1): Fortney, Marley & Barnes (2007) ice/rock
    /// relation with ice fraction ½ (candidate, UNCONFIRMED; see [`fmb07`]); c_v and χ
    /// taken as for [`CoreKind::IceRock`] (CR16 give no values for this core; Table 1 runs
    /// have no core luminosity).
    #[serde(rename = "ice_rock_5050")]
    IceRock5050,
}

impl CoreKind {
    /// Config name (`rocky`, `ice_rock`, `ice_rock_5050`).
    pub fn name(self) -> &'static str {
        match self {
            CoreKind::Rocky => "rocky",
            CoreKind::IceRock => "ice_rock",
            CoreKind::IceRock5050 => "ice_rock_5050",
        }
    }

    /// Core radius [R⊕] for a core mass [M⊕] (> 0).
    pub fn radius_rearth(self, mass_mearth: f64) -> Result<f64, CoreError> {
        let m = check("core mass_mearth", mass_mearth, Req::Positive)?;
        match self {
            CoreKind::Rocky => Ok(rogers11::radius_rocky_rearth(m)),
            CoreKind::IceRock => Ok(rogers11::radius_ice_rock_rearth(m)),
            CoreKind::IceRock5050 => fmb07::radius_ice_rock_rearth(0.5, m),
        }
    }

    /// Core radius \[cm\] for a core mass \[g\] (> 0).
    pub fn radius_cm(self, mass_g: f64) -> Result<f64, CoreError> {
        let m = check("core mass_g", mass_g, Req::Positive)?;
        Ok(self.radius_rearth(m / M_EARTH_CGS)? * R_EARTH_CGS)
    }

    /// Effective specific heat c_v [erg g⁻¹ K⁻¹]: 1.0 J K⁻¹ g⁻¹ = 10⁷ erg g⁻¹ K⁻¹ (rock) and
    /// 1.2 J K⁻¹ g⁻¹ (ice–rock), CR16 §2.4 after Guillot et al. (1995). The descendant
    /// inlists' 10¹⁰ (docs/physics-params.md §1c) is not used.
    pub fn specific_heat_erg_g_k(self) -> f64 {
        match self {
            CoreKind::Rocky => 1.0e7,
            CoreKind::IceRock | CoreKind::IceRock5050 => 1.2e7,
        }
    }

    /// Mass fraction χ of chondritic (radiogenic) material: 1 (rocky) or 0.33 (ice–rock),
    /// CR16 §2.4. For the 50/50 core the ice–rock value is used (see [`CoreKind::IceRock5050`]).
    pub fn chondritic_fraction(self) -> f64 {
        match self {
            CoreKind::Rocky => 1.0,
            CoreKind::IceRock | CoreKind::IceRock5050 => 0.33,
        }
    }
}

impl fmt::Display for CoreKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CoreKind {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rocky" => Ok(CoreKind::Rocky),
            "ice_rock" => Ok(CoreKind::IceRock),
            "ice_rock_5050" => Ok(CoreKind::IceRock5050),
            _ => Err(CoreError::UnknownKind {
                name: s.to_string(),
            }),
        }
    }
}

/// Parameters of the inert core (config section `heavy_core`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeavyCoreParams {
    /// Core composition (`rocky`, `ice_rock`, `ice_rock_5050`). Default `rocky`
    /// (CR16's Earth-like core).
    pub kind: CoreKind,
    /// Override of c_v [erg g⁻¹ K⁻¹]; `None` (default) takes the CR16 value of the kind.
    pub specific_heat_erg_g_k: Option<f64>,
    /// Override of the chondritic fraction χ; `None` (default) takes the CR16 value.
    pub chondritic_fraction: Option<f64>,
    /// Include L_radio in L_core (default true; CR16 Table 1 runs have none).
    pub radiogenic_heating: bool,
    /// Include the thermal-inertia term −c_v M dT/dt in L_core (default true).
    pub thermal_inertia: bool,
    /// Radionuclide table (default: CR16 §2.4).
    pub radiogenic: RadiogenicParams,
    /// Mass–radius relation of the core (default CR16's fits).
    pub radius_relation: CoreRadiusRelation,
}

impl Default for HeavyCoreParams {
    fn default() -> Self {
        Self {
            kind: CoreKind::Rocky,
            specific_heat_erg_g_k: None,
            chondritic_fraction: None,
            radiogenic_heating: true,
            thermal_inertia: true,
            radiogenic: RadiogenicParams::default(),
            radius_relation: CoreRadiusRelation::default(),
        }
    }
}

/// An inert core of given mass and composition (immutable).
#[derive(Debug, Clone, PartialEq)]
pub struct HeavyCore {
    kind: CoreKind,
    mass_g: f64,
    radius_cm: f64,
    c_v: f64,
    chi: f64,
    radiogenic_heating: bool,
    thermal_inertia: bool,
    radiogenic: RadiogenicParams,
}

impl HeavyCore {
    /// Builds the core of mass `mass_g` \[g\] (> 0).
    pub fn new(params: &HeavyCoreParams, mass_g: f64) -> Result<Self, CoreError> {
        let mass_g = check("core mass_g", mass_g, Req::Positive)?;
        let c_v = match params.specific_heat_erg_g_k {
            Some(v) => check("specific_heat_erg_g_k", v, Req::NonNegative)?,
            None => params.kind.specific_heat_erg_g_k(),
        };
        let chi = match params.chondritic_fraction {
            Some(v) => {
                if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                    return Err(CoreError::InvalidInput {
                        what: "chondritic_fraction",
                        value: v,
                        requirement: "must be finite and in [0, 1]",
                    });
                }
                v
            }
            None => params.kind.chondritic_fraction(),
        };
        params.radiogenic.validate()?;
        Ok(Self {
            kind: params.kind,
            mass_g,
            radius_cm: params
                .radius_relation
                .radius_rearth(params.kind, mass_g / M_EARTH_CGS)?
                * R_EARTH_CGS,
            c_v,
            chi,
            radiogenic_heating: params.radiogenic_heating,
            thermal_inertia: params.thermal_inertia,
            radiogenic: params.radiogenic.clone(),
        })
    }

    /// Composition.
    pub fn kind(&self) -> CoreKind {
        self.kind
    }
    /// Mass \[g\].
    pub fn mass_g(&self) -> f64 {
        self.mass_g
    }
    /// Radius \[cm\] (fixed in time, CR16 §2.4).
    pub fn radius_cm(&self) -> f64 {
        self.radius_cm
    }
    /// Mean density [g cm⁻³].
    pub fn mean_density_g_cm3(&self) -> f64 {
        self.mass_g / (4.0 / 3.0 * std::f64::consts::PI * self.radius_cm.powi(3))
    }
    /// Whether the thermal-inertia term −c_v M_core dT/dt of CR16 eq. 4 is on.
    pub fn thermal_inertia(&self) -> bool {
        self.thermal_inertia
    }
    /// Total heat capacity c_v M_core [erg K⁻¹].
    pub fn heat_capacity_erg_k(&self) -> f64 {
        self.c_v * self.mass_g
    }
    /// Chondritic fraction χ used.
    pub fn chondritic_fraction(&self) -> f64 {
        self.chi
    }

    /// L_radio(t) = χ M_core Σ_i H_i e^(−λ_i t) [erg s⁻¹] at planet age `age_s` ≥ 0 \[s\]
    /// (CR16 §2.4; 0 if radiogenic heating is off).
    pub fn l_radio_erg_s(&self, age_s: f64) -> Result<f64, CoreError> {
        if !self.radiogenic_heating {
            check("age_s", age_s, Req::NonNegative)?;
            return Ok(0.0);
        }
        Ok(self.chi * self.mass_g * self.radiogenic.specific_power_erg_g_s(age_s)?)
    }

    /// L_core = −c_v M_core dT_core/dt + L_radio(t) [erg s⁻¹] (CR16 eq. 4), with
    /// `d_t_core_dt_k_s` the rate of change of the core temperature [K s⁻¹] (CR16 take
    /// the Lagrangian dT/dt at the base of the envelope).
    pub fn l_core_erg_s(&self, age_s: f64, d_t_core_dt_k_s: f64) -> Result<f64, CoreError> {
        let dtdt = check("d_t_core_dt_k_s", d_t_core_dt_k_s, Req::Finite)?;
        let inertia = if self.thermal_inertia {
            -self.c_v * self.mass_g * dtdt
        } else {
            0.0
        };
        Ok(inertia + self.l_radio_erg_s(age_s)?)
    }
}
