//! Every shipped example config parses and names a complete planet.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::Config;
use std::path::Path;

#[test]
fn every_example_config_parses() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"));
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("examples/ directory") {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if text.contains("[[axis]]") {
            continue; // grid files are checked by the grid tests
        }
        let cfg = Config::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(cfg.planet.mass_mearth.is_some(), "{}", path.display());
        assert!(cfg.planet.f_env.is_some(), "{}", path.display());
        n += 1;
    }
    assert!(n >= 4, "expected the four example planets, found {n}");
}
