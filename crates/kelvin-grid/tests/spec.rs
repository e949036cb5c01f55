//! Grid-file parsing, expansion and validation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin_grid::{AxisValue, BoxError, GridError, GridSpec};

const EXAMPLE: &str = r#"
[base]
planet.core = "rocky"
run.mass_loss = false
[[axis]]
key = "planet.mass_mearth"
values = [1.0, 2.0, 4.0]
[[axis]]
key = "planet.f_env"
logspace = [-4, -0.7, 6]
[sample]
ages_gyr = [0.1, 1.0, 10.0]
columns = ["radius_rearth", "f_env", "mass_mearth"]
"#;

fn float(v: &AxisValue) -> f64 {
    match v {
        AxisValue::Float(x) => *x,
        other => panic!("not a float: {other:?}"),
    }
}

#[test]
fn example_expands_as_outer_product_first_axis_slowest() {
    let spec = GridSpec::from_toml_str(EXAMPLE, "grid.toml").unwrap();
    assert_eq!(spec.n_runs(), 18);
    let runs = spec.runs();
    assert_eq!(runs.len(), 18);
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r.run_id, i as u64);
        // run_id = i_mass * 6 + i_fenv
        assert_eq!(float(&r.values[0].1), [1.0, 2.0, 4.0][i / 6]);
        assert_eq!(r.values[0].0, "planet.mass_mearth");
        assert_eq!(r.values[1].0, "planet.f_env");
    }
    // Merged config: base keys kept, axis keys set in the nested table.
    let c = &runs[7].config;
    let planet = c["planet"].as_table().unwrap();
    assert_eq!(planet["core"].as_str(), Some("rocky"));
    assert_eq!(planet["mass_mearth"].as_float(), Some(2.0));
    assert_eq!(c["run"]["mass_loss"].as_bool(), Some(false));
    assert_eq!(runs[7].ages_gyr, vec![0.1, 1.0, 10.0]);
    assert_eq!(
        runs[7].columns,
        vec!["radius_rearth", "f_env", "mass_mearth"]
    );
    assert!(spec.run(18).is_none());
}

#[test]
fn logspace_matches_exact_decimal_values() {
    // Reference: 10^(-4 + i*3.3/5) evaluated with 40-digit decimal arithmetic (Python
    // `decimal`), rounded to f64. Tolerance 1e-15 relative: the f64 exponent carries ~1e-16
    // absolute rounding error (ln 10 * 1e-16 = 2.3e-16 relative in 10^x) plus <= 1 ulp
    // (1.1e-16) from powf.
    let expected = [
        0.0001,
        0.000_457_088_189_614_875_04,
        0.002_089_296_130_854_039_4,
        0.009_549_925_860_214_359,
        0.043_651_583_224_016_6,
        0.199_526_231_496_887_97,
    ];
    let spec = GridSpec::from_toml_str(EXAMPLE, "grid.toml").unwrap();
    let ax = &spec.axes()[1];
    assert_eq!(ax.values.len(), 6);
    for (v, e) in ax.values.iter().zip(expected) {
        let x = float(v);
        assert!(((x - e) / e).abs() < 1e-15, "{x} vs {e}");
    }
    // Endpoints are exact decades / exact stop (10^-4 is the nearest double to 1e-4).
    assert_eq!(float(&ax.values[0]), 1e-4);
}

#[test]
fn linspace_and_integer_string_bool_axes() {
    let text = r#"
[[axis]]
key = "a.x"
linspace = [0, 1, 5]
[[axis]]
key = "a.n"
values = [3, 4]
[[axis]]
key = "b.id"
values = ["freedman14", "freedman08"]
[[axis]]
key = "c.flag"
values = [true]
[sample]
ages_gyr = [1]
columns = ["r"]
"#;
    let spec = GridSpec::from_toml_str(text, "g.toml").unwrap();
    let xs: Vec<f64> = spec.axes()[0].values.iter().map(float).collect();
    assert_eq!(xs, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    assert_eq!(spec.n_runs(), 5 * 2 * 2);
    let r = spec.run(3).unwrap(); // x index 0, n index 1, id index 1
    assert_eq!(r.config["a"]["n"].as_integer(), Some(4));
    assert_eq!(r.config["b"]["id"].as_str(), Some("freedman08"));
    assert_eq!(r.config["c"]["flag"].as_bool(), Some(true));
    assert_eq!(r.config["a"]["x"].as_float(), Some(0.0));
}

#[test]
fn zip_advances_axes_together() {
    let text = r#"
[[axis]]
key = "p.m"
values = [1.0, 2.0]
[[axis]]
key = "p.a"
values = [0.1, 0.2, 0.3]
[[axis]]
key = "p.t"
values = [300.0, 600.0, 900.0]
zip = true
[sample]
ages_gyr = [1.0]
columns = ["r"]
"#;
    let spec = GridSpec::from_toml_str(text, "g.toml").unwrap();
    assert_eq!(spec.n_runs(), 6);
    for r in spec.runs() {
        let a = float(&r.values[1].1);
        let t = float(&r.values[2].1);
        assert_eq!(
            t,
            [300.0, 600.0, 900.0][[0.1, 0.2, 0.3].iter().position(|&x| x == a).unwrap()]
        );
    }
}

#[test]
fn base_config_file_is_overlaid_by_base_table() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("run.toml"),
        "[planet]\ncore = \"iron\"\nmass_mearth = 5.0\n[star]\nmass_msun = 1.0\n",
    )
    .unwrap();
    let grid = dir.path().join("grid.toml");
    std::fs::write(
        &grid,
        "base_config = \"run.toml\"\n[base]\nplanet.core = \"rocky\"\n[[axis]]\nkey = \"planet.mass_mearth\"\nvalues = [1.0]\n[sample]\nages_gyr = [1.0]\ncolumns = [\"r\"]\n",
    )
    .unwrap();
    let spec = GridSpec::from_path(&grid).unwrap();
    let c = &spec.run(0).unwrap().config;
    assert_eq!(c["planet"]["core"].as_str(), Some("rocky"));
    assert_eq!(c["planet"]["mass_mearth"].as_float(), Some(1.0));
    assert_eq!(c["star"]["mass_msun"].as_float(), Some(1.0));
}

fn err_of(text: &str) -> GridError {
    match GridSpec::from_toml_str(text, "bad_grid.toml") {
        Ok(_) => panic!("accepted a bad grid:\n{text}"),
        Err(e) => e,
    }
}

const SAMPLE: &str = "[sample]\nages_gyr = [1.0]\ncolumns = [\"r\"]\n";

/// Every message names the file; `needle` (key or reason) must be in it too.
fn assert_msg(e: &GridError, needle: &str) {
    let m = e.to_string();
    assert!(m.contains("bad_grid.toml"), "no file name in: {m}");
    assert!(m.contains(needle), "`{needle}` not in: {m}");
}

#[test]
fn unknown_keys_are_errors() {
    let e = err_of(&format!("axes = 1\n{SAMPLE}"));
    assert!(matches!(e, GridError::UnknownKey { .. }));
    assert_msg(&e, "`axes`");
    let e = err_of(&format!("[[axis]]\nkey = \"p.m\"\nvalue = [1.0]\n{SAMPLE}"));
    assert!(matches!(e, GridError::UnknownKey { .. }));
    assert_msg(&e, "`value`");
    assert_msg(&e, "axis[0]");
    let e = err_of("[sample]\nages_gyr = [1.0]\ncolumns = [\"r\"]\nevery = 3\n");
    assert!(matches!(e, GridError::UnknownKey { .. }));
    assert_msg(&e, "`every`");
}

#[test]
fn empty_axis_is_an_error() {
    let e = err_of(&format!(
        "[[axis]]\nkey = \"planet.f_env\"\nvalues = []\n{SAMPLE}"
    ));
    assert!(matches!(e, GridError::EmptyAxis { .. }), "{e:?}");
    assert_msg(&e, "planet.f_env");
}

#[test]
fn bad_ranges_are_errors() {
    let cases = [
        ("logspace = [-4, -0.7, 0]", "n = 0"),
        ("logspace = [-4, -0.7, -2]", "n = -2"),
        ("linspace = [0, 1, 2.5]", "integer"),
        ("linspace = [0, inf, 3]", "not finite"),
        ("linspace = [nan, 1, 3]", "not finite"),
        ("logspace = [-4, 400, 3]", "not a finite positive"),
        ("linspace = [0, 1]", "3 elements"),
        ("linspace = [0, \"1\", 3]", "must be a number"),
        ("linspace = [1, 1, 3]", "repeated"),
    ];
    for (range, needle) in cases {
        let e = err_of(&format!(
            "[[axis]]\nkey = \"planet.f_env\"\n{range}\n{SAMPLE}"
        ));
        assert!(matches!(e, GridError::BadRange { .. }), "{range}: {e:?}");
        assert_msg(&e, "planet.f_env");
        assert_msg(&e, needle);
    }
}

#[test]
fn malformed_axes_are_errors() {
    let cases = [
        ("key = \"p.m\"", "exactly one of"),
        (
            "key = \"p.m\"\nvalues = [1.0]\nlinspace = [0, 1, 2]",
            "exactly one of",
        ),
        ("key = \"p.m\"\nvalues = [1.0, 2]", "one type"),
        ("key = \"p.m\"\nvalues = [1.0, 1.0]", "repeats"),
        ("key = \"p.m\"\nvalues = [1.0]\nzip = true", "first axis"),
    ];
    for (body, needle) in cases {
        let e = err_of(&format!("[[axis]]\n{body}\n{SAMPLE}"));
        assert!(matches!(e, GridError::BadAxis { .. }), "{body}: {e:?}");
        assert_msg(&e, needle);
    }
    let e = err_of(&format!(
        "[[axis]]\nkey = \"p.m\"\nvalues = [1.0, 2.0]\n[[axis]]\nkey = \"p.t\"\nvalues = [1.0]\nzip = true\n{SAMPLE}"
    ));
    assert!(matches!(e, GridError::BadAxis { .. }));
    assert_msg(&e, "p.t");
    let e = err_of(&format!("[[axis]]\nvalues = [1.0]\n{SAMPLE}"));
    assert!(matches!(e, GridError::MissingKey { .. }));
}

#[test]
fn duplicate_and_colliding_keys_are_errors() {
    let e = err_of(&format!(
        "[[axis]]\nkey = \"p.m\"\nvalues = [1.0]\n[[axis]]\nkey = \"p.m\"\nvalues = [2.0]\n{SAMPLE}"
    ));
    assert!(matches!(e, GridError::DuplicateAxis { .. }));
    assert_msg(&e, "p.m");
    let e = err_of(&format!(
        "[[axis]]\nkey = \"p\"\nvalues = [1.0]\n[[axis]]\nkey = \"p.m\"\nvalues = [2.0]\n{SAMPLE}"
    ));
    assert!(matches!(e, GridError::BadKey { .. }));
    let e = err_of(&format!(
        "[base]\np = 3\n[[axis]]\nkey = \"p.m\"\nvalues = [2.0]\n{SAMPLE}"
    ));
    assert!(matches!(e, GridError::BadKey { .. }));
    assert_msg(&e, "not a table");
    for key in ["p..m", "", "p.m x", "run_id"] {
        let e = err_of(&format!(
            "[[axis]]\nkey = \"{key}\"\nvalues = [2.0]\n{SAMPLE}"
        ));
        assert!(matches!(e, GridError::BadKey { .. }), "{key}: {e:?}");
    }
}

#[test]
fn bad_samples_are_errors() {
    let axis = "[[axis]]\nkey = \"p.m\"\nvalues = [1.0]\n";
    let cases = [
        ("ages_gyr = []\ncolumns = [\"r\"]", "empty"),
        (
            "ages_gyr = [1.0, 1.0]\ncolumns = [\"r\"]",
            "strictly increasing",
        ),
        ("ages_gyr = [-1.0]\ncolumns = [\"r\"]", ">= 0"),
        ("ages_gyr = [1.0]\ncolumns = []", "empty"),
        ("ages_gyr = [1.0]\ncolumns = [\"r\", \"r\"]", "twice"),
        ("ages_gyr = [1.0]\ncolumns = [\"status\"]", "reserved"),
        ("ages_gyr = [1.0]\ncolumns = [\"p.m\"]", "axis"),
    ];
    for (body, needle) in cases {
        let e = err_of(&format!("{axis}[sample]\n{body}\n"));
        assert!(matches!(e, GridError::BadSample { .. }), "{body}: {e:?}");
        assert_msg(&e, needle);
    }
    let e = err_of(axis);
    assert!(matches!(e, GridError::MissingKey { .. }));
    assert_msg(&e, "sample");
    let e = err_of("[sample]\ncolumns = [\"r\"]\n");
    assert_msg(&e, "ages_gyr");
}

#[test]
fn invalid_toml_names_the_file() {
    let e = err_of("[[axis]\nkey = 1");
    assert!(matches!(e, GridError::Toml { .. }));
    assert_msg(&e, "not valid TOML");
}

#[test]
fn key_validator_rejects_before_any_run() {
    let spec = GridSpec::from_toml_str(EXAMPLE, "bad_grid.toml").unwrap();
    let known = ["planet.mass_mearth"];
    let v = |k: &str| -> Result<(), BoxError> {
        if known.contains(&k) {
            Ok(())
        } else {
            Err(format!("no such config key (known: {})", known.join(", ")).into())
        }
    };
    let e = spec.validate_keys(&v).unwrap_err();
    assert!(matches!(e, GridError::InvalidKey { .. }));
    assert_msg(&e, "planet.f_env");
    assert!(spec.validate_keys(&|_| Ok(())).is_ok());
    // Config validator sees every run's merged config and names the failing run.
    let e = spec
        .validate_configs(&|p| {
            let m = p.config["planet"]["mass_mearth"].as_float().unwrap();
            if m > 3.0 {
                Err("mass too large".into())
            } else {
                Ok(())
            }
        })
        .unwrap_err();
    match &e {
        GridError::InvalidConfig { run_id, .. } => assert_eq!(*run_id, 12),
        other => panic!("{other:?}"),
    }
    assert_msg(&e, "planet.mass_mearth=4.0");
}
