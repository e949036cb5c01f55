//! The TOML run configuration (`crates/kelvin/src/config/`).
//!
//! Input: the text of a config file. Checks that parsing, validation and assembling a run
//! never panic, and that a parsed config survives the serialise/parse round trip a run
//! directory relies on (`config.toml` is written with the run and read again by `--resume`).
#![no_main]

use kelvin::config::Config;
use kelvin::physics::{self, SharedTables};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// The default tables (SCvH95 + MESA r7623 opacities), parsed once per process.
fn tables() -> &'static SharedTables {
    static T: OnceLock<SharedTables> = OnceLock::new();
    T.get_or_init(|| match SharedTables::load(&Config::default()) {
        Ok(t) => t,
        Err(e) => panic!("fuzz harness: the default tables do not load: {e}"),
    })
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    let cfg = match Config::from_toml_str(text, "fuzz.toml") {
        Ok(c) => c,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };

    // A parsed config is checked (`Config::check`); a run also needs the planet's keys.
    let valid = cfg.required_planet().map_err(|e| e.to_string()).is_ok();
    let _ = cfg.controls.validate().map_err(|e| e.to_string());
    if let Ok(comp) = physics::composition(&cfg.eos) {
        let _ = physics::planet_spec(&cfg, comp).resolve();
    }
    if valid {
        let _ = physics::build_run(&cfg, tables()).map_err(|e| e.to_string());
    }

    // Round trip through TOML text.
    let s1 = match toml::to_string(&cfg) {
        Ok(s) => s,
        Err(e) => panic!("a parsed config does not serialise: {e}\n{cfg:?}"),
    };
    let back = match Config::from_toml_str(&s1, "round trip") {
        Ok(c) => c,
        Err(e) => panic!("a serialised config does not parse again: {e}\n--- text ---\n{s1}"),
    };
    let s2 = match toml::to_string(&back) {
        Ok(s) => s,
        Err(e) => panic!("the re-parsed config does not serialise: {e}"),
    };
    assert_eq!(s1, s2, "config changed in the TOML round trip");
});
