//! The assembly `kelvin evolve` runs, for the reference tests: a configuration with a
//! planet's keys set by dotted key (as the flags set them), built into the engine's run by
//! [`kelvin::physics::build_run`].
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, dead_code)]

use kelvin::config::{set_dotted, Config};
use kelvin::engine::{evolve, Controls, NullObserver, RunSummary};
use kelvin::physics::{build_run, RunSetup, SharedTables};
use std::sync::OnceLock;

/// CR16's physics as the paper prints it, on which the reference tests' tolerances were
/// set: the preset `cr16_printed` (no albedo, MESA's κ_v = 4e-3 cm² g⁻¹, the thermal opacity
/// from the tables, the IAU Sun, CR16 §2.1's core fits; docs/config.md).
pub const PRINTED: &[(&str, &str)] = &[("preset", "\"cr16_printed\"")];

/// A TOML value from its literal.
fn literal(text: &str) -> toml::Value {
    let t: toml::Table = toml::from_str(&format!("v = {text}")).unwrap();
    t["v"].clone()
}

/// The configuration of `base` keys, then `keys`, each a (dotted key, TOML literal).
pub fn config_with<S: AsRef<str>>(base: &[(&str, &str)], keys: &[(&str, S)]) -> Config {
    let mut table = toml::Table::new();
    for (k, v) in base {
        set_dotted(&mut table, k, literal(v), "test").unwrap();
    }
    for (k, v) in keys {
        set_dotted(&mut table, k, literal(v.as_ref()), "test").unwrap();
    }
    Config::from_table(table, "test").unwrap()
}

/// The tables of the default `[eos]` and `[kap]` sections, parsed once.
pub fn tables() -> &'static SharedTables {
    static T: OnceLock<SharedTables> = OnceLock::new();
    T.get_or_init(|| SharedTables::load(&Config::default()).unwrap())
}

/// The run of the printed-paper physics with `keys` set.
pub fn printed_run<S: AsRef<str>>(keys: &[(&str, S)]) -> RunSetup {
    build_run(&config_with(PRINTED, keys), tables()).unwrap()
}

/// The run of `kelvin evolve`'s own defaults with `keys` set.
pub fn default_run<S: AsRef<str>>(keys: &[(&str, S)]) -> RunSetup {
    build_run(&config_with(&[], keys), tables()).unwrap()
}

/// The run evolved with `controls`, observed by nobody.
pub fn evolve_quietly(run: &RunSetup, controls: &Controls) -> RunSummary {
    evolve(&run.spec, &run.physics, controls, &mut NullObserver).unwrap()
}

/// The value of column `value` in the row of the project's transcription `reference/<file>`
/// whose first columns equal `key` (to 1e-12 relative), or `None`.
pub fn reference_value(file: &str, key: &[f64], value: usize) -> Option<f64> {
    let path = format!("{}/../../reference/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines().skip(1).find_map(|line| {
        let v: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
        let same = key
            .iter()
            .zip(&v)
            .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(1e-300));
        same.then_some(v[value])
    })
}
