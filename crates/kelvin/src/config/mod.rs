//! The run configuration: TOML, one section per struct, `deny_unknown_fields`, and defaults
//! that reproduce CR16. Each section documents its keys through [`Documented`], which is the
//! single source for `kelvin defaults` and for the unknown-key check.

mod check;
mod defaults;
mod overrides;
mod presets;

pub use check::RequiredPlanet;
pub use defaults::defaults_toml;
pub use overrides::{set_dotted, split_dotted};
pub use presets::{preset, Preset, PresetSetting, PRESETS};

use crate::suggest::nearest;
use kelvin_api::docs::{Documented, FieldDoc};
use kelvin_eos::{EosId, Metals};
use kelvin_planet::{
    CoreRadiusRelation, EfficiencyLaw, EscapeFormula, EscapeMode, EscapeModel, LuminosityModel,
    SunUnit, ThermalOpacity, XuvHistory, XuvScaling,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors reading or validating a configuration.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read config {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not valid TOML or a value has the wrong type.
    #[error("{origin}: {message}")]
    Parse {
        /// File name or "<flags>".
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A section that does not exist.
    #[error("{origin}: unknown section [{section}]{}", hint(.suggestion))]
    UnknownSection {
        /// File name.
        origin: String,
        /// The section given.
        section: String,
        /// The nearest valid section.
        suggestion: Option<String>,
    },
    /// A key that does not exist in its section.
    #[error("{origin}: unknown key `{key}` in [{section}]{}", key_hint(.suggestion, .valid))]
    UnknownKey {
        /// File name.
        origin: String,
        /// The section.
        section: String,
        /// The key given.
        key: String,
        /// The nearest valid key.
        suggestion: Option<String>,
        /// Every valid key of the section.
        valid: Vec<String>,
    },
    /// Several unknown sections or keys, all reported at once.
    #[error("{origin}: {} unknown sections or keys:{}", .errors.len(), list_errors(.errors))]
    Several {
        /// File name.
        origin: String,
        /// Each problem (an `UnknownSection` or `UnknownKey`).
        errors: Vec<ConfigError>,
    },
    /// A preset name that does not exist.
    #[error("{origin}: unknown preset {name:?} (valid presets: {})", .valid.join(", "))]
    UnknownPreset {
        /// File name or "--preset".
        origin: String,
        /// The name given.
        name: String,
        /// Every valid preset.
        valid: Vec<String>,
    },
    /// A dotted key that is not of the form `section.key`.
    #[error("`{key}` is not of the form section.key")]
    NotDotted {
        /// The key given.
        key: String,
    },
    /// A value outside its allowed range, or keys that contradict each other.
    #[error("invalid [{section}] {key} = {value}: {reason}")]
    Invalid {
        /// The section.
        section: &'static str,
        /// The key.
        key: &'static str,
        /// The value given, as text.
        value: String,
        /// What is allowed.
        reason: String,
    },
}

fn list_errors(errors: &[ConfigError]) -> String {
    errors.iter().map(|e| format!("\n  - {e}")).collect()
}

fn key_hint(s: &Option<String>, valid: &[String]) -> String {
    match s {
        Some(k) => format!(" (did you mean `{k}`?)"),
        None => format!(" (valid keys: {})", valid.join(", ")),
    }
}

fn hint(s: &Option<String>) -> String {
    match s {
        Some(k) => format!(" (did you mean `{k}`?)"),
        None => String::new(),
    }
}

/// `[planet]`: the planet to evolve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanetConfig {
    /// Total initial mass [M⊕] (core + envelope). Required.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_mearth: Option<f64>,
    /// Initial envelope mass fraction M_env / M_p, in (0, 1). Required.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_env: Option<f64>,
    /// Core composition: "rocky", "icerock" or "icerock5050".
    pub core: CoreChoice,
    /// Orbital semi-major axis [AU]; give this or `flux_fearth`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a_au: Option<f64>,
    /// Bolometric flux at the planet [F⊕]; give this or `a_au`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flux_fearth: Option<f64>,
    /// Initial specific entropy at the envelope base [k_B/baryon] (default: CR16's recipe).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_entropy_kb: Option<f64>,
    /// Initial intrinsic luminosity [erg s⁻¹] (default: CR16's recipe).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_luminosity_erg_s: Option<f64>,
    /// Initial radius at τ = 2/3 [R⊕] (default: CR16's recipe).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_radius_rearth: Option<f64>,
    /// Core luminosity on: L_core = −c_v M_core dT/dt + L_radio (CR16 eq. 4). False sets
    /// L_core = 0 (no radiogenic heat, no heat capacity), as CR16 Table 1 (§3.1).
    pub core_luminosity: bool,
    /// Core mass–radius relation (default `lineage_v40`: the v40 table for rocky cores,
    /// CR16's fits otherwise).
    pub core_radius: CoreRadiusRelation,
}

impl Default for PlanetConfig {
    fn default() -> Self {
        Self {
            mass_mearth: None,
            f_env: None,
            core: CoreChoice::default(),
            a_au: None,
            flux_fearth: None,
            initial_entropy_kb: None,
            initial_luminosity_erg_s: None,
            initial_radius_rearth: None,
            core_luminosity: true,
            core_radius: CoreRadiusRelation::LineageV40,
        }
    }
}

/// Core composition names accepted in the config (mapped onto the core models).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum CoreChoice {
    /// Earth-like: 70 % silicate, 30 % Fe (Rogers et al. 2011; CR16 §2.1).
    #[default]
    Rocky,
    /// Ice–rock: 67 % H₂O, 23 % silicate, 10 % Fe (Rogers et al. 2011; CR16 §2.1).
    Icerock,
    /// 50 % ice, 50 % rock, as CR16 Table 1 (radius from Fortney et al. 2007).
    Icerock5050,
}

/// The value of a choice key (`T` one of the config's enums) from its name, as a flag gives
/// it: the one conversion of a name outside a TOML file, with serde's list of valid names.
pub fn parse_choice<T: serde::de::DeserializeOwned>(
    section: &'static str,
    key: &'static str,
    name: &str,
) -> Result<T, ConfigError> {
    use serde::de::{value::Error, value::StrDeserializer, IntoDeserializer};
    let de: StrDeserializer<'_, Error> = name.into_deserializer();
    T::deserialize(de).map_err(|e| ConfigError::Invalid {
        section,
        key,
        value: name.to_string(),
        reason: e.to_string(),
    })
}

impl Documented for PlanetConfig {
    const SECTION: &'static str = "planet";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "mass_mearth",
            unit: "M_earth",
            doc: "total initial planet mass, core + envelope (required)",
        },
        FieldDoc {
            key: "f_env",
            unit: "",
            doc: "initial envelope mass fraction M_env/M_p, 1e-8 <= f_env < 1 (required)",
        },
        FieldDoc {
            key: "core",
            unit: "-",
            doc: "core composition: rocky (70% silicate/30% Fe), icerock (67% H2O/23% silicate/10% Fe), icerock5050 (CR16 Table 1)",
        },
        FieldDoc {
            key: "a_au",
            unit: "AU",
            doc: "orbital semi-major axis (give a_au or flux_fearth)",
        },
        FieldDoc {
            key: "flux_fearth",
            unit: "F_earth",
            doc: "bolometric flux at the planet in the F_earth of host.flux_unit (iau2015: L_sun/(4 pi AU^2) = 1.361e6 erg cm^-2 s^-1; sun5800k: 1.356e6, 10 F_earth at 0.32 AU) (give a_au or flux_fearth)",
        },
        FieldDoc {
            key: "initial_entropy_kb",
            unit: "k_B/baryon",
            doc: "initial envelope-base entropy; default CR16 §2.1: s_max = 2.1662 log10(M_p/M_earth) + 10.6855 for M_p >= 17, else the hottest bound envelope",
        },
        FieldDoc {
            key: "initial_luminosity_erg_s",
            unit: "erg s^-1",
            doc: "initial intrinsic luminosity, instead of the entropy",
        },
        FieldDoc {
            key: "initial_radius_rearth",
            unit: "R_earth",
            doc: "initial radius at tau = 2/3, instead of the entropy",
        },
        FieldDoc {
            key: "core_luminosity",
            unit: "bool",
            doc: "core heat on: L_core = -c_v M_core dT/dt + L_radio (CR16 eq. 4); false: L_core = 0, no radiogenic heat and no core heat capacity (CR16 Table 1, §3.1)",
        },
        FieldDoc {
            key: "core_radius",
            unit: "-",
            doc: "core mass-radius relation: cr16_fits (CR16 §2.1 fits of Rogers et al. 2011: rocky 0.97 M^0.28, icerock 1.27 M^0.27; icerock5050 Fortney, Marley & Barnes 2007 eqs. 7-8 with ice fraction 1/2), rogers_v40_10pa (rocky cores only: the Rogers 'Planet model v40' table, 30% Fe/70% silicate, at P_ext = 10 Pa, as a public MESA driver of the CR16 code lineage reads it, docs/physics-params.md §8d; monotone log M-log R interpolation, 0.1-100 M_earth, masses outside refused; 3.5% below 0.97 M^0.28 at 20 M_earth), lineage_v40 (the v40 table for rocky cores, cr16_fits for the others, whose lineage table is not public; what preset cr16_lineage sets), cr16_power_laws (CR16 §2.1's power laws for every core, 1.27 M^0.27 also for the 50/50 core) or fmb07_eq7 (ice-bearing cores only: FMB07 eq. 7 with ice fraction 0.67 for icerock, CR16 §2.1's 67% H2O, and 1/2 for icerock5050); default lineage_v40",
        },
    ];
}

/// `[eos]`: equation of state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EosConfig {
    /// The equation of state.
    pub id: EosId,
    /// Helium mass fraction Y of the envelope.
    pub y: f64,
    /// Metal mass fraction Z of the envelope.
    pub z: f64,
    /// How metals enter the SCvH EOS.
    pub metals: Metals,
    /// Directory holding large optional tables (CMS19); `KELVIN_DATA` when unset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub data_dir: Option<PathBuf>,
    /// Evaluate the EOS from a table pre-mixed for the envelope composition
    /// (`kelvin_eos::Premixed`; speed), or mix the species at every call (false).
    pub premixed: bool,
}

impl Default for EosConfig {
    fn default() -> Self {
        Self {
            id: EosId::Scvh95,
            y: 0.25,
            z: 0.03,
            metals: Metals::AsHelium,
            data_dir: None,
            premixed: true,
        }
    }
}

impl Documented for EosConfig {
    const SECTION: &'static str = "eos";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "id",
            unit: "-",
            doc: "equation of state: scvh95 (Saumon, Chabrier & van Horn 1995; CR16 §2) or cms19 (Chabrier et al. 2019, tables from data_dir)",
        },
        FieldDoc {
            key: "y",
            unit: "",
            doc: "helium mass fraction of the envelope (CR16 §2: 0.25)",
        },
        FieldDoc {
            key: "z",
            unit: "",
            doc: "metal mass fraction of the envelope (CR16 §2: 0.03)",
        },
        FieldDoc {
            key: "metals",
            unit: "-",
            doc: "metals in the SCvH EOS: as_helium (MESA r7623, Y_eff = 1 - X) or additive_volume (a water-like third component of the additive-volume mixture)",
        },
        FieldDoc {
            key: "data_dir",
            unit: "path",
            doc: "directory with the optional large tables (CMS19); default: $KELVIN_DATA",
        },
        FieldDoc {
            key: "premixed",
            unit: "bool",
            doc: "true: evaluate the EOS from a table pre-mixed for this composition (0.02 dex in T, 0.05 dex in P, built as a track reaches it; about twice as fast, ln rho within 3e-4 of the direct mixture); false: mix H and He at every call",
        },
    ];
}

/// `[host]`: the host star.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HostConfig {
    /// Bolometric luminosity [L☉] (constant in time, as CR16).
    pub luminosity_lsun: f64,
    /// Stellar mass [M☉] (tidal factor, Hill radius).
    pub mass_msun: f64,
    /// How the XUV law is scaled to this host (default `solar`: the Sun-like XUV history
    /// CR16 §2.3 assume, whatever L_bol is).
    pub xuv_scaling: XuvScaling,
    /// What L☉ (of `luminosity_lsun`) and F⊕ (of `planet.flux_fearth`) mean (default
    /// `sun5800k`, the 5800 K Sun of the CR16 code lineage).
    pub flux_unit: SunUnit,
    /// (B−V)₀ colour of the host (the row of Jackson et al. 2012 Table 2 for `escape.xuv =
    /// "jackson12"`).
    pub b_minus_v: f64,
    /// Bolometric luminosity history.
    pub luminosity_model: LuminosityModel,
    /// Stellar age when the planet's age is 0 [Myr] (`luminosity_model = "bhac15"`).
    pub stellar_age_at_start_myr: f64,
}

impl Default for HostConfig {
    fn default() -> Self {
        Self {
            luminosity_lsun: 1.0,
            mass_msun: 1.0,
            xuv_scaling: XuvScaling::Solar,
            flux_unit: SunUnit::Sun5800K,
            b_minus_v: 0.65,
            luminosity_model: LuminosityModel::Constant,
            stellar_age_at_start_myr: 1.0,
        }
    }
}

impl Documented for HostConfig {
    const SECTION: &'static str = "host";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "luminosity_lsun",
            unit: "L_sun",
            doc: "bolometric luminosity of the host, constant in time (CR16: Sun-like)",
        },
        FieldDoc {
            key: "mass_msun",
            unit: "M_sun",
            doc: "host mass, for the Hill radius of the tidal factor (Erkaev et al. 2007)",
        },
        FieldDoc {
            key: "xuv_scaling",
            unit: "-",
            doc: "XUV law scaled to the host: bolometric (times L_bol/L_sun) or solar (the Sun-like XUV history CR16 assume)",
        },
        FieldDoc {
            key: "flux_unit",
            unit: "-",
            doc: "the Sun behind L_sun (luminosity_lsun) and F_earth (planet.flux_fearth): iau2015 (IAU 2015 nominal L_sun = 3.828e33 erg/s, F_earth = L_sun/(4 pi AU^2) = 1.361e6 erg cm^-2 s^-1) or sun5800k (a public MESA driver of the CR16 code lineage, docs/physics-params.md §8a: L_sun = 4 pi R_sun^2 sigma (5800 K)^4 = 3.906e33 erg/s with R_sun = 6.9598e10 cm; its orbits put 10 F_earth at 0.32 AU (AU = 1.496e13 cm), so F_earth = sigma 5800^4 (R_sun/AU)^2 / (10 x 0.32^2) = 1.356e6 erg cm^-2 s^-1); default sun5800k, with the lineage's atmosphere (docs/decisions.md)",
        },
        FieldDoc {
            key: "b_minus_v",
            unit: "mag",
            doc: "(B-V)_0 colour of the host, used only by escape.xuv = jackson12 to pick its row of Jackson et al. (2012) Table 2 (0.29-1.41; default 0.65, the Sun's bin 0.565-0.675: log L_X/L_bol = -3.67 to 10^7.84 yr, then t^-1.13)",
        },
        FieldDoc {
            key: "luminosity_model",
            unit: "-",
            doc: "bolometric luminosity history of the host: constant (luminosity_lsun, CR16) or bhac15 (the solar-metallicity tracks of Baraffe et al. 2015 for 0.1-1.4 M_sun, fifteen masses, embedded with their SHA-256 in crates/kelvin-planet/data/bhac15/; linear in log t-log L along a track, L_sun = 3.839e33 erg/s; host.mass_msun within 1 % of a track uses it, between two tracks log L is linear in log M at fixed log t; masses outside 0.099-1.414 M_sun and stellar ages outside the track(s) are refused with the range; luminosity_lsun unused); default constant",
        },
        FieldDoc {
            key: "stellar_age_at_start_myr",
            unit: "Myr",
            doc: "stellar age when the planet's age is 0, for luminosity_model = bhac15 (the host's age is the planet's age plus this); default 1.0",
        },
    ];
}

/// `[run]`: what to run and where to write it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunConfig {
    /// Age at which the run stops [Gyr].
    pub age_gyr: f64,
    /// Photo-evaporative mass loss on or off.
    pub mass_loss: bool,
    /// Output directory (created when the run ends; must not hold a previous run unless
    /// `overwrite`).
    pub out: PathBuf,
    /// Replace a previous run in `out` (off: such a run is refused before any work).
    pub overwrite: bool,
    /// Accepted steps between two checkpoints of the run state (0: none); an interrupted run
    /// continues from the last one with `kelvin evolve --resume DIR`.
    pub checkpoint_every_steps: usize,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            age_gyr: 10.0,
            mass_loss: true,
            out: PathBuf::from("runs/kelvin"),
            overwrite: false,
            checkpoint_every_steps: 50,
        }
    }
}

impl Documented for RunConfig {
    const SECTION: &'static str = "run";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "age_gyr",
            unit: "Gyr",
            doc: "stop at this planet age (CR16 Tables 2-3: 10 Gyr)",
        },
        FieldDoc {
            key: "mass_loss",
            unit: "bool",
            doc: "photo-evaporative mass loss (CR16 §2.3), switched on at controls.mass_loss_start_age",
        },
        FieldDoc {
            key: "out",
            unit: "path",
            doc: "run directory for history.data, profile<N>.data, history.csv, run.json",
        },
        FieldDoc {
            key: "overwrite",
            unit: "bool",
            doc: "replace an earlier run in `out` (as --overwrite; off: refused before any work)",
        },
        FieldDoc {
            key: "checkpoint_every_steps",
            unit: "steps",
            doc: "checkpoint the run state every N accepted steps and at the end (0: never); \
                  `kelvin evolve --resume DIR` continues an interrupted run from the last one",
        },
    ];
}

/// `[atm]`: the irradiated grey atmosphere and outer boundary (Guillot 2010 eq. 49).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AtmConfig {
    /// Thermal optical depth of the outer boundary.
    pub tau_boundary: f64,
    /// Visible opacity κ_v [cm² g⁻¹].
    pub kappa_v_cm2_g: f64,
    /// Bond albedo.
    pub bond_albedo: f64,
    /// Thermal opacity of the boundary and the atmosphere above it.
    pub thermal_opacity: ThermalOpacity,
}

/// The run defaults of the boundary are the CR16 lineage's evolve-phase atmosphere and
/// irradiation (docs/physics-params.md §8a–b; docs/decisions.md): κ_v = 1/300 cm² g⁻¹, the
/// Rogers & Seager (2010) thermal opacity, A = 0.1, τ = 2/3. (The library's own
/// `Guillot10Params::default()` keeps MESA's κ_v = 4e-3, the tables and A = 0.)
pub const DEFAULT_KAPPA_V_CM2_G: f64 = 1.0 / 300.0;
/// Default Bond albedo: the lineage's one constant for every planet (docs/physics-params.md §8a).
pub const DEFAULT_BOND_ALBEDO: f64 = 0.1;

impl Default for AtmConfig {
    fn default() -> Self {
        let p = kelvin_planet::atm::Guillot10Params::default();
        Self {
            tau_boundary: p.tau_boundary,
            kappa_v_cm2_g: DEFAULT_KAPPA_V_CM2_G,
            bond_albedo: DEFAULT_BOND_ALBEDO,
            thermal_opacity: ThermalOpacity::RogersSeager10,
        }
    }
}

impl Documented for AtmConfig {
    const SECTION: &'static str = "atm";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "tau_boundary",
            unit: "",
            doc: "thermal optical depth of the outer boundary (CR16 §2.2 after Owen & Wu 2013: fixed tau; radii quoted at 2/3)",
        },
        FieldDoc {
            key: "kappa_v_cm2_g",
            unit: "cm^2 g^-1",
            doc: "visible opacity kappa_v of Guillot (2010) eq. 49; default 1/300, the CR16 lineage's evolve inlist (1/column depth of 300 g cm^-2, docs/physics-params.md §8b); MESA's atm_irradiated_kap_v is 4e-3",
        },
        FieldDoc {
            key: "bond_albedo",
            unit: "",
            doc: "Bond albedo, T_eq^4 = (1 - A) F / (4 sigma); default 0.1, the one constant of the CR16 lineage's population driver (docs/physics-params.md §8a; CR16 §2.2 cite Fortney et al. 2007, whose values were not located)",
        },
        FieldDoc {
            key: "thermal_opacity",
            unit: "-",
            doc: "thermal opacity kappa_th of the boundary (tau_boundary = kappa_th P/g, gamma = kappa_v/kappa_th) and the atmosphere above it: tables (the [kap] opacities) or rogers_seager10 (Rogers & Seager 2010 fit, kappa_th = 10^-7.32 P^0.68 T^0.45 cm^2 g^-1, P in dyn cm^-2, T in K, as the fixed-tau boundary of a public MESA driver of the CR16 code lineage, docs/physics-params.md §2d, §8b); default rogers_seager10",
        },
    ];
}

/// `[kap]`: the opacity combination (MESA r7623: Freedman low-T tables blended into OPAL GS98).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KapConfig {
    /// Lower edge of the Freedman → OPAL blend in log10 T.
    pub blend_log10_t_lower: f64,
    /// Upper edge of the blend in log10 T.
    pub blend_log10_t_upper: f64,
    /// How the [M/H] = 0 Freedman table is scaled to the envelope Z.
    pub z_scaling: kelvin_kap::FreedmanZScaling,
    /// Evaluate the opacity from a grid re-tabulated for the envelope composition
    /// (`kelvin_kap::Tabulated`; speed), or evaluate the composite at every call (false).
    pub tabulated: bool,
}

impl Default for KapConfig {
    fn default() -> Self {
        let o = kelvin_kap::Cr16Options::default();
        Self {
            blend_log10_t_lower: o.blend_log10_t_lower,
            blend_log10_t_upper: o.blend_log10_t_upper,
            z_scaling: o.z_scaling,
            tabulated: true,
        }
    }
}

impl Documented for KapConfig {
    const SECTION: &'static str = "kap";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "blend_log10_t_lower",
            unit: "log10 K",
            doc: "lower edge of the low-T (Freedman) to OPAL blend (MESA kap_blend_logT_lower_bdy: 3.80; older MESA 4.0)",
        },
        FieldDoc {
            key: "blend_log10_t_upper",
            unit: "log10 K",
            doc: "upper edge of the blend (MESA kap_blend_logT_upper_bdy: 3.88; older MESA 4.1)",
        },
        FieldDoc {
            key: "z_scaling",
            unit: "-",
            doc: "Freedman table at Z != 0.02: freedman14_mesa_labels (Freedman 2014 metallicity term, [M/H] = log10(Z/0.02)), freedman14_lodders03, unscaled",
        },
        FieldDoc {
            key: "tabulated",
            unit: "bool",
            doc: "true: evaluate the opacity from a grid re-tabulated for this composition (0.01 dex in T, 0.1 dex in R, built as a track reaches it); false: evaluate the Freedman/OPAL combination at every call",
        },
    ];
}

/// `[escape]`: photo-evaporation (CR16 §2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EscapeConfig {
    /// Heating efficiency ε of the energy-limited rate.
    pub efficiency: f64,
    /// Which rate is imposed.
    pub regime: EscapeMode,
    /// XUV history.
    pub xuv: XuvHistory,
    /// Impose the rr-limited rate only where MC09 eq. 20 is valid (sonic point above R_EUV,
    /// λ = GM/(c_s² R_EUV) > 2); elsewhere energy-limited. False: CR16 §2.3 literally.
    pub rr_requires_sonic_point_above_base: bool,
    /// Escape formula.
    pub formula: EscapeFormula,
    /// Escape model(s), joined by "+" in TOML (the largest rate is imposed).
    pub model: EscapeModel,
    /// Efficiency of the CR16 energy-limited rate.
    pub efficiency_law: EfficiencyLaw,
    /// Mean molecular weight [m_H] of the gas below a core-powered or boil-off wind.
    pub core_powered_mu: f64,
    /// Boil-off (Owen & Wu 2016) opens the track at the mass-loss start.
    pub boil_off: bool,
    /// Age after which boil-off no longer applies [Myr].
    pub boil_off_end_myr: f64,
}

impl Default for EscapeConfig {
    fn default() -> Self {
        Self {
            efficiency: 0.1,
            regime: EscapeMode::Lesser,
            xuv: XuvHistory::Ribas05,
            rr_requires_sonic_point_above_base: true,
            formula: EscapeFormula::Cr16,
            model: EscapeModel::default(),
            efficiency_law: EfficiencyLaw::Constant,
            core_powered_mu: 2.35,
            boil_off: false,
            boil_off_end_myr: 20.0,
        }
    }
}

impl Documented for EscapeConfig {
    const SECTION: &'static str = "escape";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc {
            key: "efficiency",
            unit: "",
            doc: "energy-limited heating efficiency epsilon (CR16 eq. 1: 0.1)",
        },
        FieldDoc {
            key: "regime",
            unit: "-",
            doc: "imposed rate: lesser (CR16: min of energy-limited and Murray-Clay 2009 rr-limited), energy_limited, recombination_limited",
        },
        FieldDoc {
            key: "xuv",
            unit: "-",
            doc: "host XUV history: ribas05 (Ribas et al. 2005: 29.7 (t/Gyr)^-1.23 erg cm^-2 s^-1 at 1 AU, saturated before 0.1 Gyr), ribas05_unsaturated (29.7 ((t + 1 Myr)/Gyr)^-1.23 at 1 AU, no saturation, as the mass-loss routine of a public MESA driver of the CR16 code lineage, docs/physics-params.md §8c; 15x ribas05 at 10 Myr) cr16_lineage (log10 L_EUV = 29.12 - 1.24 log10 t/Gyr of another lineage file, docs/physics-params.md §4, held at its 10 Myr value before 10 Myr), jackson12 (Jackson et al. 2012 Table 2: L_X/L_bol saturated then decaying as t^-alpha, row by host.b_minus_v, times the host's L_bol(t); L_EUV from L_X by Sanz-Forcada et al. 2011 eq. 3), sanz_forcada11 (Sanz-Forcada et al. 2011 eqs. 3 and 5: L_X = 6.3e-4 L_bol before tau_i = 2.03e20 L_bol^-0.65 Gyr, then 1.89e28 (t/Gyr)^-1.55 erg/s; log10 L_EUV = 4.80 + 0.860 log10 L_X) or tu15_slow / tu15_medium / tu15_fast (Tu et al. 2015 rotation tracks of a 1 M_sun star, 10th/50th/90th percentile initial rotation: L_X = 2.0e31 t^-1.12, 2.6e32 t^-1.42, 2.3e36 t^-2.50 and L_EUV = 7.4e31 t^-0.96, 4.8e32 t^-1.22, 1.2e36 t^-2.15 erg/s, t in Myr, held at their values at t_sat = 5.7, 23, 226 Myr; host.mass_msun 0.95-1.05); the last five give L_XUV = L_X + L_EUV in erg/s and F_XUV = L_XUV/(4 pi a^2), host.xuv_scaling unused",
        },
        FieldDoc {
            key: "rr_requires_sonic_point_above_base",
            unit: "-",
            doc: "with regime = lesser, use the rr-limited rate (MC09 eq. 20) only where its sonic point G M/(2 c_s^2) lies above R_EUV, else energy-limited; false = CR16 §2.3 literally",
        },
        FieldDoc {
            key: "formula",
            unit: "-",
            doc: "escape formula: cr16 (CR16 eqs. 1-3 as printed: energy-limited eps pi F R_p R_EUV^2/(G M_p K_tide) and MC09 rr-limited, combined by `regime`) or lineage_energy_limited (a public MESA driver of the CR16 code lineage, docs/physics-params.md §8c: Mdot = eps pi F_XUV R_p^3/(G M_p), K_tide = 1, R_EUV = R_p, energy-limited only; `regime` and the rr-limited keys unused)",
        },
        FieldDoc {
            key: "model",
            unit: "-",
            doc: "escape model, or several joined by '+' of which the largest rate is imposed (e.g. \"cr16+core_powered\"): cr16 (CR16 §2.3 photo-evaporation, set by formula/regime/efficiency), kubyshkina18 (Kubyshkina et al. 2018 hydro-based approximation, eqs. 9-10 and Table 1: exp(beta) F_XUV^a1 (d/AU)^a2 (R_p/R_earth)^a3 Lambda^(zeta + theta ln d/AU), Lambda = G M_p m_H/(k T_eq R_p), R_p at tau_v = 1; its grid is 1-39 M_earth, 1-10 R_earth, 300-2000 K, 0.002-1.3 AU, extrapolated outside), core_powered (Gupta & Schlichting 2019 eqs. 11 and 13: min of the Bondi-limited isothermal Parker wind at T_eq, 4 pi r_s^2 c_s rho exp(-G M_p/(c_s^2 R)) from the tau_v = 1 level, and the energy limit L_int R_core/(G M_core) of the structure's own intrinsic luminosity); default cr16",
        },
        FieldDoc {
            key: "efficiency_law",
            unit: "-",
            doc: "efficiency of the cr16 energy-limited rate: constant (`efficiency`) or owen_wu17 (Owen & Wu 2017 eq. 3: 0.1 (v_esc/15 km s^-1)^-2, v_esc = (2 G M_p/R_p)^(1/2) at tau_v = 1; `efficiency` unused)",
        },
        FieldDoc {
            key: "core_powered_mu",
            unit: "m_H",
            doc: "mean molecular weight of the gas at the base of the core-powered (and boil-off) wind: sound speed (k T_eq/(mu m_H))^(1/2), base density P mu m_H/(k T); default 2.35 (H2 + He of the CR16 mixture)",
        },
        FieldDoc {
            key: "boil_off",
            unit: "bool",
            doc: "boil-off after disc dispersal (Owen & Wu 2016) opens the track: from controls.mass_loss_start_yr the uncapped Parker-wind rate of core_powered (no energy limit: the envelope's heat pays) is imposed while its time scale M_env/Mdot is shorter than the age and the age is below boil_off_end_myr, then `model` takes over; default false",
        },
        FieldDoc {
            key: "boil_off_end_myr",
            unit: "Myr",
            doc: "age after which boil-off (escape.boil_off) no longer applies; default 20 (10 Myr after the default mass-loss start: Owen & Wu 2016's boil-off is over within a few Myr of disc dispersal, and without an end the criterion M_env/Mdot < age would keep a hot, thinning envelope boiling for Gyr)",
        },
    ];
}

/// The whole configuration of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// The preset the values started from (top-level `preset = "NAME"`), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// `[planet]`.
    pub planet: PlanetConfig,
    /// `[host]`.
    pub host: HostConfig,
    /// `[eos]`.
    pub eos: EosConfig,
    /// `[run]`.
    pub run: RunConfig,
    /// `[atm]`.
    pub atm: AtmConfig,
    /// `[kap]`.
    pub kap: KapConfig,
    /// `[escape]`.
    pub escape: EscapeConfig,
    /// `[controls]`: numerical controls of the solver.
    pub controls: kelvin_engine::Controls,
}

/// Section name → documented keys, for every section of [`Config`].
pub fn sections() -> Vec<(&'static str, &'static [FieldDoc])> {
    vec![
        (PlanetConfig::SECTION, PlanetConfig::FIELDS),
        (HostConfig::SECTION, HostConfig::FIELDS),
        (EosConfig::SECTION, EosConfig::FIELDS),
        (RunConfig::SECTION, RunConfig::FIELDS),
        (AtmConfig::SECTION, AtmConfig::FIELDS),
        (KapConfig::SECTION, KapConfig::FIELDS),
        (EscapeConfig::SECTION, EscapeConfig::FIELDS),
        (
            kelvin_engine::Controls::SECTION,
            kelvin_engine::Controls::FIELDS,
        ),
    ]
}

/// Merges `over` into `base`, section by section (keys of `over` win): how presets, files and
/// Python's config dicts are layered.
pub fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

impl Config {
    /// Reads and validates a TOML file.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        Self::from_file_with_preset(path, None)
    }

    /// Reads a TOML file, starting from the values of `preset` (e.g. `--preset`; it
    /// replaces the file's own `preset` key) when given.
    pub fn from_file_with_preset(path: &Path, preset: Option<&str>) -> Result<Self, ConfigError> {
        let origin = path.display().to_string();
        Self::from_table_with_preset(Self::read_table(path)?, &origin, preset)
    }

    /// The defaults with the values of preset `name` applied.
    pub fn from_preset(name: &str) -> Result<Self, ConfigError> {
        Self::from_toml_str_with_preset("", "--preset", Some(name))
    }

    /// Parses TOML text; `origin` names it in errors. Unknown sections and keys are refused
    /// with the nearest valid name.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ConfigError> {
        Self::from_toml_str_with_preset(text, origin, None)
    }

    /// As [`Config::from_toml_str`], with a preset: the preset named by `preset` (else by
    /// the text's top-level `preset` key) sets its values first, then the text's own keys
    /// are applied over them.
    pub fn from_toml_str_with_preset(
        text: &str,
        origin: &str,
        preset_override: Option<&str>,
    ) -> Result<Self, ConfigError> {
        Self::from_table_with_preset(parse_table(text, origin)?, origin, preset_override)
    }

    /// The configuration of a TOML table (a file's, with any overrides set into it by
    /// [`set_dotted`]): deserialised once and checked ([`Config::check`]).
    pub fn from_table(table: toml::Table, origin: &str) -> Result<Self, ConfigError> {
        Self::from_table_with_preset(table, origin, None)
    }

    /// As [`Config::from_table`], with the preset named by `preset_override` (else by the
    /// table's top-level `preset` key) applied first.
    pub fn from_table_with_preset(
        mut value: toml::Table,
        origin: &str,
        preset_override: Option<&str>,
    ) -> Result<Self, ConfigError> {
        let file_preset = match value.remove("preset") {
            None => None,
            Some(toml::Value::String(s)) => Some(s),
            Some(other) => {
                return Err(ConfigError::Invalid {
                    section: "(top level)",
                    key: "preset",
                    value: other.to_string(),
                    reason: format!(
                        "expected the name of a preset as a string ({})",
                        PRESETS
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })
            }
        };
        check_keys(&value, origin)?;
        let chosen = match (preset_override, file_preset) {
            (Some(p), _) => Some((p.to_string(), "--preset".to_string())),
            (None, Some(p)) => Some((p, origin.to_string())),
            (None, None) => None,
        };
        if let Some((name, from)) = &chosen {
            let mut base = preset(name, from)?.table()?;
            merge(&mut base, value);
            value = base;
            value.insert("preset".into(), toml::Value::String(name.clone()));
        }
        let cfg: Config = toml::Value::Table(value)
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse {
                origin: origin.into(),
                message: e.to_string(),
            })?;
        cfg.check()?;
        Ok(cfg)
    }

    /// Reads a TOML file as a table (to set overrides into before [`Config::from_table`]).
    pub fn read_table(path: &Path) -> Result<toml::Table, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        parse_table(&text, &path.display().to_string())
    }
}

/// TOML text as a table; `origin` names it in errors.
fn parse_table(text: &str, origin: &str) -> Result<toml::Table, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        origin: origin.into(),
        message: e.to_string(),
    })
}

/// Refuses sections and keys that no struct declares, naming the nearest valid one; every
/// unknown name of the file is reported at once.
fn check_keys(table: &toml::Table, origin: &str) -> Result<(), ConfigError> {
    let secs = sections();
    let mut errors = Vec::new();
    for (name, v) in table {
        let Some((_, fields)) = secs.iter().find(|(s, _)| s == name) else {
            errors.push(ConfigError::UnknownSection {
                origin: origin.into(),
                section: name.clone(),
                suggestion: nearest(name, secs.iter().map(|(s, _)| *s)).map(str::to_string),
            });
            continue;
        };
        if let toml::Value::Table(t) = v {
            for key in t.keys() {
                if !fields.iter().any(|f| f.key == key) {
                    errors.push(ConfigError::UnknownKey {
                        origin: origin.into(),
                        section: name.clone(),
                        key: key.clone(),
                        suggestion: nearest(key, fields.iter().map(|f| f.key)).map(str::to_string),
                        valid: fields.iter().map(|f| f.key.to_string()).collect(),
                    });
                }
            }
        }
    }
    match errors.len() {
        0 => Ok(()),
        1 => Err(errors.remove(0)),
        _ => Err(ConfigError::Several {
            origin: origin.into(),
            errors,
        }),
    }
}

#[cfg(test)]
mod tests;
