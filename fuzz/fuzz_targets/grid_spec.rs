//! The grid file (`crates/kelvin-grid/src/spec.rs`, `GridSpec::from_toml_str`).
//!
//! Input: the text of a grid file. Checks that parsing and expanding the grid never panic,
//! that the expansion has `n_runs()` points with one value per axis, that the grid runner's
//! checks of every point (`kelvin::gridrun::validate_spec`) never panic, and that the output
//! table's header written as CSV reads back with the same layout.
//!
//! `base_config` names a file read from disk. The target allows only `base_config =
//! "base.toml"` (a valid run config in its scratch folder) so that an input cannot make it
//! read arbitrary files of the machine (`/dev/stdin` would block, `/dev/zero` never ends).
#![no_main]

use kelvin_grid::{GridSpec, GridTable};
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

/// Expand and validate every point of grids up to this size.
const MAX_EXPANDED_RUNS: u64 = 64;

fn origin() -> &'static str {
    static O: OnceLock<String> = OnceLock::new();
    O.get_or_init(|| {
        let dir = kelvin_fuzz::scratch_dir();
        kelvin_fuzz::write_file(
            &dir.join("base.toml"),
            include_bytes!("../../examples/sub_neptune.toml"),
        );
        dir.join("grid.toml").to_string_lossy().into_owned()
    })
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = kelvin_fuzz::text(data) else {
        return;
    };
    if let Ok(doc) = text.parse::<toml::Table>() {
        if let Some(toml::Value::String(p)) = doc.get("base_config") {
            if p != "base.toml" {
                return;
            }
        }
    }
    let spec = match GridSpec::from_toml_str(text, origin()) {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };

    let n = spec.n_runs();
    assert!(n >= 1, "a parsed grid has at least one run");
    for a in spec.axes() {
        assert!(!a.values.is_empty(), "axis {} has no values", a.key);
        let k = a.kind();
        assert!(a.values.iter().all(|v| v.kind() == k), "mixed kinds");
    }
    assert!(spec.run(n).is_none(), "run id n_runs() exists");
    let check = |id: u64| {
        let Some(p) = spec.run(id) else {
            panic!("run {id} of {n} missing");
        };
        assert_eq!(p.run_id, id);
        assert_eq!(p.values.len(), spec.axes().len());
        let _ = p.describe();
    };
    if n <= MAX_EXPANDED_RUNS {
        assert_eq!(spec.runs().len() as u64, n);
        for id in 0..n {
            check(id);
        }
        let _ = kelvin::gridrun::validate_spec(&spec).map_err(|e| e.to_string());
    } else {
        check(0);
        check(n / 2);
        check(n - 1);
    }

    // The output table's header round trip.
    let empty = GridTable::empty_for(&spec);
    let csv = empty.to_csv_string();
    let path = PathBuf::from("header.csv");
    let back = match GridTable::from_csv_str(&csv, &path) {
        Ok(t) => t,
        Err(e) => panic!("the header of a valid grid does not read back: {e}\n{csv}"),
    };
    assert_eq!(back.axis_keys, empty.axis_keys);
    assert_eq!(back.columns, empty.columns);
    assert!(back.rows.is_empty());
});
