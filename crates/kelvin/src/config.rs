//! The run configuration: TOML, one section per struct, `deny_unknown_fields`, and defaults
//! that reproduce CR16. Each section documents its keys through [`Documented`], which is the
//! single source for `kelvin defaults` and for the unknown-key check.

use crate::suggest::nearest;
use kelvin_api::docs::{Documented, FieldDoc};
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

impl std::str::FromStr for CoreChoice {
    type Err = ConfigError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rocky" => Ok(Self::Rocky),
            "icerock" => Ok(Self::Icerock),
            "icerock5050" => Ok(Self::Icerock5050),
            other => Err(ConfigError::Invalid {
                section: "planet",
                key: "core",
                value: other.to_string(),
                reason: "expected one of rocky, icerock, icerock5050".into(),
            }),
        }
    }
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
            doc: "bolometric flux at the planet, 1 F_earth = L_sun/(4 pi AU^2) (give a_au or flux_fearth)",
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
    ];
}

/// `[eos]`: equation of state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EosConfig {
    /// EOS id: "scvh95" (embedded) or "cms19" (tables from `data_dir`).
    pub id: String,
    /// Helium mass fraction Y of the envelope.
    pub y: f64,
    /// Metal mass fraction Z of the envelope.
    pub z: f64,
    /// How metals enter the SCvH EOS: "as_helium" (MESA r7623) or another option of kelvin-eos.
    pub metals: String,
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
            id: "scvh95".into(),
            y: 0.25,
            z: 0.03,
            metals: "as_helium".into(),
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
    /// How the XUV law is scaled to this host: `bolometric` (∝ L_bol/L☉) or `solar`
    /// (the Sun-like XUV history CR16 §2.3 assume, whatever L_bol is).
    pub xuv_scaling: String,
}

impl Default for HostConfig {
    fn default() -> Self {
        Self {
            luminosity_lsun: 1.0,
            mass_msun: 1.0,
            xuv_scaling: "solar".into(),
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
}

impl Default for AtmConfig {
    fn default() -> Self {
        let p = kelvin_planet::atm::Guillot10Params::default();
        Self {
            tau_boundary: p.tau_boundary,
            kappa_v_cm2_g: p.kappa_v_cm2_g,
            bond_albedo: p.bond_albedo,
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
            doc: "visible opacity kappa_v of Guillot (2010) eq. 49 (MESA default atm_irradiated_kap_v)",
        },
        FieldDoc {
            key: "bond_albedo",
            unit: "",
            doc: "Bond albedo, T_eq^4 = (1 - A) F / (4 sigma); CR16's Fortney et al. (2007) values not located, 0 by default",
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
}

impl Default for KapConfig {
    fn default() -> Self {
        let o = kelvin_kap::Cr16Options::default();
        Self {
            blend_log10_t_lower: o.blend_log10_t_lower,
            blend_log10_t_upper: o.blend_log10_t_upper,
            z_scaling: o.z_scaling,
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
    ];
}

/// `[escape]`: photo-evaporation (CR16 §2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EscapeConfig {
    /// Heating efficiency ε of the energy-limited rate.
    pub efficiency: f64,
    /// Which rate is imposed: "lesser", "energy_limited" or "recombination_limited".
    pub regime: String,
    /// XUV history: "ribas05" or "cr16_lineage".
    pub xuv: String,
    /// Impose the rr-limited rate only where MC09 eq. 20 is valid (sonic point above R_EUV,
    /// λ = GM/(c_s² R_EUV) > 2); elsewhere energy-limited. False: CR16 §2.3 literally.
    pub rr_requires_sonic_point_above_base: bool,
}

impl Default for EscapeConfig {
    fn default() -> Self {
        Self {
            efficiency: 0.1,
            regime: "lesser".into(),
            xuv: "ribas05".into(),
            rr_requires_sonic_point_above_base: true,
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
            doc: "host XUV history: ribas05 (29.7 (t/Gyr)^-1.23 erg cm^-2 s^-1 at 1 AU, saturated before 0.1 Gyr) or cr16_lineage (log10 L_EUV = 29.12 - 1.24 log10 t/Gyr, held at its 10 Myr value before 10 Myr)",
        },
        FieldDoc {
            key: "rr_requires_sonic_point_above_base",
            unit: "-",
            doc: "with regime = lesser, use the rr-limited rate (MC09 eq. 20) only where its sonic point G M/(2 c_s^2) lies above R_EUV, else energy-limited; false = CR16 §2.3 literally",
        },
    ];
}

/// The whole configuration of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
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

impl Config {
    /// Reads and validates a TOML file.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses TOML text; `origin` names it in errors. Unknown sections and keys are refused
    /// with the nearest valid name.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let value: toml::Table = toml::from_str(text).map_err(|e| ConfigError::Parse {
            origin: origin.into(),
            message: e.to_string(),
        })?;
        check_keys(&value, origin)?;
        let cfg: Config = toml::Value::Table(value)
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse {
                origin: origin.into(),
                message: e.to_string(),
            })?;
        Ok(cfg)
    }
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

/// Every key of every section with unit, default and meaning, as commented TOML.
pub fn defaults_toml() -> String {
    let defaults =
        toml::Value::try_from(Config::default()).unwrap_or(toml::Value::Table(toml::Table::new()));
    let mut out = String::from(
        "# kelvin configuration: every key with its unit, default and meaning.\n\
         # Generated from the config structs (`kelvin defaults`).\n",
    );
    for (sec, fields) in sections() {
        out.push_str(&format!("\n[{sec}]\n"));
        for f in fields {
            let unit = if f.unit.is_empty() { "1" } else { f.unit };
            out.push_str(&format!("# {} [{}]\n", f.doc, unit));
            match defaults.get(sec).and_then(|s| s.get(f.key)) {
                Some(v) => out.push_str(&format!("{} = {}\n", f.key, v)),
                None => out.push_str(&format!("# {} = (unset)\n", f.key)),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_serialised_key_is_documented() {
        let v = toml::Value::try_from(Config::default()).unwrap();
        for (sec, fields) in sections() {
            if let Some(t) = v.get(sec).and_then(|s| s.as_table()) {
                for k in t.keys() {
                    assert!(
                        fields.iter().any(|f| f.key == k),
                        "[{sec}] {k} undocumented"
                    );
                }
            }
        }
    }

    #[test]
    fn unknown_key_names_the_nearest_valid_one() {
        let err = Config::from_toml_str("[planet]\nmass_mearht = 5\n", "t.toml").unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("mass_mearht") && msg.contains("mass_mearth"),
            "{msg}"
        );
        let err = Config::from_toml_str("[plante]\n", "t.toml").unwrap_err();
        assert!(err.to_string().contains("did you mean `planet`"), "{err}");
    }

    #[test]
    fn wrong_type_is_a_parse_error_with_position() {
        let err =
            Config::from_toml_str("[planet]\nmass_mearth = \"heavy\"\n", "t.toml").unwrap_err();
        assert!(matches!(err, ConfigError::Parse { .. }), "{err}");
    }

    #[test]
    fn unknown_core_is_refused() {
        let err = Config::from_toml_str("[planet]\ncore = \"granite\"\n", "t.toml").unwrap_err();
        assert!(err.to_string().contains("granite"), "{err}");
    }
}
