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

kelvin_api::config_section! {
    /// `[planet]`: the planet to evolve.
    #[section = "planet"]
    pub struct PlanetConfig {
        /// total initial planet mass, core + envelope (required)
        #[unit = "M_earth"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mass_mearth: Option<f64> = None,
        /// initial envelope mass fraction M_env/M_p, 1e-8 <= f_env < 1 (required)
        #[unit = "1"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub f_env: Option<f64> = None,
        /// core composition: rocky, icerock or icerock5050
        #[unit = "-"]
        pub core: CoreChoice = CoreChoice::default(),
        /// orbital semi-major axis (give a_au or flux_fearth)
        #[unit = "AU"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub a_au: Option<f64> = None,
        /// bolometric flux at the planet, in the F_earth of host.flux_unit (or a_au)
        #[unit = "F_earth"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub flux_fearth: Option<f64> = None,
        /// initial envelope-base entropy (unset: CR16 §2.1's hot start)
        #[unit = "k_B/baryon"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub initial_entropy_kb: Option<f64> = None,
        /// initial intrinsic luminosity, instead of the entropy
        #[unit = "erg s^-1"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub initial_luminosity_erg_s: Option<f64> = None,
        /// initial radius at tau = 2/3, instead of the entropy
        #[unit = "R_earth"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub initial_radius_rearth: Option<f64> = None,
        /// core heat on (CR16 eq. 4); false: L_core = 0, as CR16 Table 1
        #[unit = "bool"]
        pub core_luminosity: bool = true,
        /// core mass-radius relation (lineage_v40, cr16_fits, rogers_v40_10pa, ...)
        #[unit = "-"]
        pub core_radius: CoreRadiusRelation = CoreRadiusRelation::default(),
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

kelvin_api::config_section! {
    /// `[eos]`: equation of state.
    #[section = "eos"]
    pub struct EosConfig {
        /// equation of state: scvh95 (Saumon, Chabrier & van Horn 1995) or cms19
        #[unit = "-"]
        pub id: EosId = EosId::Scvh95,
        /// helium mass fraction Y of the envelope (CR16 §2: 0.25)
        #[unit = "1"]
        pub y: f64 = 0.25,
        /// metal mass fraction Z of the envelope (CR16 §2: 0.03)
        #[unit = "1"]
        pub z: f64 = 0.03,
        /// how metals enter the SCvH EOS: as_helium (MESA r7623) or additive_volume
        #[unit = "-"]
        pub metals: Metals = Metals::AsHelium,
        /// directory with the optional large tables (CMS19); default: $KELVIN_DATA
        #[unit = "path"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub data_dir: Option<PathBuf> = None,
        /// evaluate the EOS from a table pre-mixed for this composition (speed)
        #[unit = "bool"]
        pub premixed: bool = true,
    }
}

kelvin_api::config_section! {
    /// `[host]`: the host star.
    #[section = "host"]
    pub struct HostConfig {
        /// bolometric luminosity of the host, constant in time (CR16: Sun-like)
        #[unit = "L_sun"]
        pub luminosity_lsun: f64 = 1.0,
        /// host mass, for the Hill radius of the tidal factor (Erkaev et al. 2007)
        #[unit = "M_sun"]
        pub mass_msun: f64 = host_default().mass_msun,
        /// XUV law scaled to the host: bolometric (times L_bol/L_sun) or solar (CR16)
        #[unit = "-"]
        pub xuv_scaling: XuvScaling = host_default().xuv_scaling,
        /// the Sun behind L_sun and F_earth: iau2015 or sun5800k (the CR16 lineage's)
        #[unit = "-"]
        pub flux_unit: SunUnit = host_default().sun,
        /// (B-V)_0 colour of the host, for escape.xuv = jackson12
        #[unit = "mag"]
        pub b_minus_v: f64 = 0.65,
        /// bolometric luminosity history: constant (luminosity_lsun, CR16) or bhac15
        #[unit = "-"]
        pub luminosity_model: LuminosityModel = LuminosityModel::Constant,
        /// stellar age when the planet's age is 0, for luminosity_model = bhac15
        #[unit = "Myr"]
        pub stellar_age_at_start_myr: f64 = 1.0,
    }
}

kelvin_api::config_section! {
    /// `[run]`: what to run and where to write it.
    #[section = "run"]
    pub struct RunConfig {
        /// stop at this planet age (CR16 Tables 2-3: 10 Gyr)
        #[unit = "Gyr"]
        pub age_gyr: f64 = 10.0,
        /// photo-evaporative mass loss (CR16 §2.3), from controls.mass_loss_start_yr
        #[unit = "bool"]
        pub mass_loss: bool = true,
        /// run directory for history.data, profile<N>.data, history.csv, run.json
        #[unit = "path"]
        pub out: PathBuf = PathBuf::from("runs/kelvin"),
        /// replace an earlier run in `out` (as --overwrite; off: refused before any work)
        #[unit = "bool"]
        pub overwrite: bool = false,
        /// checkpoint every N accepted steps and at the end (0: never), for --resume
        #[unit = "steps"]
        pub checkpoint_every_steps: usize = 50,
    }
}

/// The defaults of the physics types a run is built from: each config default below is the
/// physics crate's own (one set of defaults; docs/physics-params.md §8a–d for the CR16 lineage
/// values they hold: κ_v = 1/300 cm² g⁻¹, the Rogers & Seager 2010 κ_th, A = 0.1, the 5800 K Sun,
/// the v40 rocky cores).
fn atm_default() -> kelvin_planet::atm::Guillot10Params {
    kelvin_planet::atm::Guillot10Params::default()
}

fn host_default() -> kelvin_planet::HostParams {
    kelvin_planet::HostParams::default()
}

kelvin_api::config_section! {
    /// `[atm]`: the irradiated grey atmosphere and outer boundary (Guillot 2010 eq. 49).
    #[section = "atm"]
    pub struct AtmConfig {
        /// thermal optical depth of the outer boundary (CR16 §2.2: radii at 2/3)
        #[unit = "1"]
        pub tau_boundary: f64 = atm_default().tau_boundary,
        /// visible opacity kappa_v of Guillot (2010) eq. 49
        #[unit = "cm^2 g^-1"]
        pub kappa_v_cm2_g: f64 = atm_default().kappa_v_cm2_g,
        /// Bond albedo A, T_eq^4 = (1 - A) F / (4 sigma)
        #[unit = "1"]
        pub bond_albedo: f64 = kelvin_engine::planet::DEFAULT_BOND_ALBEDO,
        /// thermal opacity of the boundary and the atmosphere above it: rogers_seager10 or tables
        #[unit = "-"]
        pub thermal_opacity: ThermalOpacity = atm_default().thermal_opacity,
    }
}

kelvin_api::config_section! {
    /// `[kap]`: the opacity combination (MESA r7623: Freedman low-T tables blended into OPAL
    /// GS98).
    #[section = "kap"]
    pub struct KapConfig {
        /// lower edge of the low-T (Freedman) to OPAL blend (MESA: 3.80)
        #[unit = "log10 K"]
        pub blend_log10_t_lower: f64 = kelvin_kap::Cr16Options::default().blend_log10_t_lower,
        /// upper edge of the blend (MESA: 3.88)
        #[unit = "log10 K"]
        pub blend_log10_t_upper: f64 = kelvin_kap::Cr16Options::default().blend_log10_t_upper,
        /// Freedman table at Z != 0.02: freedman14_mesa_labels, freedman14_lodders03, unscaled
        #[unit = "-"]
        pub z_scaling: kelvin_kap::FreedmanZScaling = kelvin_kap::Cr16Options::default().z_scaling,
        /// evaluate the opacity from a grid re-tabulated for this composition (speed)
        #[unit = "bool"]
        pub tabulated: bool = true,
    }
}

kelvin_api::config_section! {
    /// `[escape]`: photo-evaporation (CR16 §2.3) and the models beyond it.
    #[section = "escape"]
    pub struct EscapeConfig {
        /// energy-limited heating efficiency epsilon (CR16 eq. 1: 0.1)
        #[unit = "1"]
        pub efficiency: f64 = 0.1,
        /// imposed rate: lesser (CR16), energy_limited or recombination_limited
        #[unit = "-"]
        pub regime: EscapeMode = EscapeMode::Lesser,
        /// host XUV history: ribas05 (Ribas et al. 2005, CR16) or a later law
        #[unit = "-"]
        pub xuv: XuvHistory = XuvHistory::Ribas05,
        /// with regime = lesser, the rr-limited rate only where MC09 eq. 20 is valid
        #[unit = "-"]
        pub rr_requires_sonic_point_above_base: bool = true,
        /// escape formula: cr16 (CR16 eqs. 1-3 as printed) or lineage_energy_limited
        #[unit = "-"]
        pub formula: EscapeFormula = EscapeFormula::Cr16,
        /// escape model, or several joined by '+' (the largest rate is imposed)
        #[unit = "-"]
        pub model: EscapeModel = EscapeModel::default(),
        /// efficiency of the cr16 energy-limited rate: constant or owen_wu17
        #[unit = "-"]
        pub efficiency_law: EfficiencyLaw = EfficiencyLaw::Constant,
        /// mean molecular weight at the base of the core-powered and boil-off wind
        #[unit = "m_H"]
        pub core_powered_mu: f64 = 2.35,
        /// boil-off after disc dispersal (Owen & Wu 2016) opens the track
        #[unit = "bool"]
        pub boil_off: bool = false,
        /// age after which boil-off (escape.boil_off) no longer applies
        #[unit = "Myr"]
        pub boil_off_end_myr: f64 = 20.0,
    }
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
        rename_old_keys(&mut value, &sections())?;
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

/// The current name of the key, or of the old name, nearest to `name`, if one is near.
pub(crate) fn nearest_key(name: &str, fields: &[FieldDoc]) -> Option<String> {
    let names = fields
        .iter()
        .flat_map(|f| std::iter::once(f.key).chain(f.aliases.iter().copied()));
    let near = nearest(name, names)?;
    fields
        .iter()
        .find(|f| f.accepts(near))
        .map(|f| f.key.to_string())
}

/// Renames every key given under an old name (an alias) to its current name, so that the
/// file's keys and a preset's are merged under one name; a key given under both is refused.
fn rename_old_keys(
    table: &mut toml::Table,
    secs: &[(&'static str, &'static [FieldDoc])],
) -> Result<(), ConfigError> {
    for (sec, fields) in secs {
        let Some(toml::Value::Table(t)) = table.get_mut(*sec) else {
            continue;
        };
        for f in fields.iter() {
            for old in f.aliases {
                let Some(v) = t.remove(*old) else {
                    continue;
                };
                if t.contains_key(f.key) {
                    return Err(ConfigError::Invalid {
                        section: sec,
                        key: f.key,
                        value: format!("given also as `{old}`"),
                        reason: format!("give the key once (`{old}` is its old name)"),
                    });
                }
                t.insert(f.key.into(), v);
            }
        }
    }
    Ok(())
}

/// Refuses sections and keys that no struct declares, naming the nearest valid one; every
/// unknown name of the file is reported at once.
fn check_keys(table: &toml::Table, origin: &str) -> Result<(), ConfigError> {
    check_keys_in(table, origin, &sections())
}

/// [`check_keys`] against the sections `secs`: a key's old names (its aliases) are accepted.
fn check_keys_in(
    table: &toml::Table,
    origin: &str,
    secs: &[(&'static str, &'static [FieldDoc])],
) -> Result<(), ConfigError> {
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
                if !fields.iter().any(|f| f.accepts(key)) {
                    errors.push(ConfigError::UnknownKey {
                        origin: origin.into(),
                        section: name.clone(),
                        key: key.clone(),
                        suggestion: nearest_key(key, fields),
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
