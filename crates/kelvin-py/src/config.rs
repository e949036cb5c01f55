//! The configuration as the CLI resolves it (file or dict, preset, keywords), and the keys'
//! names and defaults.

use crate::errors::ConfigError;
use crate::keywords::{dotted, remove_key, table_from_dict};
use kelvin::config::{sections, Config};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The configuration of `kelvin.evolve(config, **keys)` as the CLI builds it from a file and
/// flags: the file (or dict) first, its preset, then the keywords (`a_au` and `flux_fearth`
/// replace each other, as the flags do); validated.
pub(crate) fn resolve(
    path: Option<&str>,
    table: Option<&Bound<'_, PyDict>>,
    overrides: &Bound<'_, PyDict>,
) -> PyResult<Config> {
    let (mut base, origin) = match (path, table) {
        (Some(p), _) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| ConfigError::new_err(format!("cannot read config {p}: {e}")))?;
            let t: toml::Table =
                toml::from_str(&text).map_err(|e| ConfigError::new_err(format!("{p}: {e}")))?;
            (t, p.to_string())
        }
        (None, Some(d)) => (table_from_dict(d, "config")?, "<config dict>".to_string()),
        (None, None) => (toml::Table::new(), "<keywords>".to_string()),
    };
    let over = table_from_dict(overrides, "evolve()")?;
    let has = |k: &str| over.get("planet").and_then(|p| p.get(k)).is_some();
    match (has("a_au"), has("flux_fearth")) {
        (true, true) => {
            return Err(ConfigError::new_err(
                "give a_au or flux_fearth, not both".to_string(),
            ))
        }
        (true, false) => remove_key(&mut base, "planet.flux_fearth"),
        (false, true) => remove_key(&mut base, "planet.a_au"),
        (false, false) => {}
    }
    kelvin::config::merge(&mut base, over);
    let config_err = |e: kelvin::config::ConfigError| ConfigError::new_err(e.to_string());
    let cfg = Config::from_table(base, &origin).map_err(config_err)?;
    cfg.required_planet().map_err(config_err)?;
    Ok(cfg)
}

pub(crate) fn config_text(cfg: &Config) -> PyResult<String> {
    toml::to_string(cfg).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// The resolved, validated configuration (TOML text) of a config file or dict and keywords.
#[pyfunction]
#[pyo3(signature = (path, table, overrides))]
pub(crate) fn resolve_config(
    path: Option<String>,
    table: Option<Bound<'_, PyDict>>,
    overrides: Bound<'_, PyDict>,
) -> PyResult<String> {
    config_text(&resolve(path.as_deref(), table.as_ref(), &overrides)?)
}

/// A configuration's TOML text as JSON (the struct's serde form), after checking it.
#[pyfunction]
pub(crate) fn config_json(text: &str, origin: &str) -> PyResult<String> {
    let cfg =
        Config::from_toml_str(text, origin).map_err(|e| ConfigError::new_err(e.to_string()))?;
    serde_json::to_string(&cfg).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// The dotted config key of a keyword (`mass_mearth` → `planet.mass_mearth`), checked.
#[pyfunction]
pub(crate) fn dotted_key(name: &str) -> PyResult<String> {
    let key = dotted(name).map_err(|e| ConfigError::new_err(e.to_string()))?;
    if key != "preset" {
        kelvin::gridrun::validate_key(&key).map_err(|e| ConfigError::new_err(e.to_string()))?;
    }
    Ok(key)
}

/// Every key: (section, key, unit, default as a TOML literal or None when unset, meaning).
#[pyfunction]
pub(crate) fn defaults() -> Vec<(String, String, String, Option<String>, String)> {
    let d =
        toml::Value::try_from(Config::default()).unwrap_or(toml::Value::Table(toml::Table::new()));
    let mut out = Vec::new();
    for (sec, fields) in sections() {
        for f in fields {
            let unit = if f.unit.is_empty() { "1" } else { f.unit };
            out.push((
                sec.to_string(),
                f.key.to_string(),
                unit.to_string(),
                d.get(sec).and_then(|s| s.get(f.key)).map(|v| v.to_string()),
                f.doc.to_string(),
            ));
        }
    }
    out
}

/// What `kelvin defaults` prints.
#[pyfunction]
pub(crate) fn defaults_toml() -> String {
    kelvin::config::defaults_toml()
}
