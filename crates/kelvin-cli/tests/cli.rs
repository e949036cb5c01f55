//! End-to-end checks of the `kelvin` binary: the run directory is readable by the Python
//! `mesa_reader` package (MESA's own reader), and bad input is refused before any output.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn kelvin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_kelvin"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kelvin-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn short_run(out: &Path) {
    let st = kelvin()
        .args([
            "evolve",
            "--mass-mearth",
            "5",
            "--f-env",
            "0.02",
            "--flux-fearth",
            "10",
            "--age-gyr",
            "0.02",
            "--mass-loss",
            "on",
            "--out",
        ])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "evolve failed: {}",
        String::from_utf8_lossy(&st.stderr)
    );
}

/// What `scripts/test` provides for the MESA-format test.
const SETUP: &str = "a Python environment with mesa_reader in target/py-venv";

/// The Python interpreter for the MESA-format test: `KELVIN_TEST_PYTHON` (set by
/// `scripts/test` to its virtual environment's), else `python3`.
fn test_python() -> String {
    std::env::var("KELVIN_TEST_PYTHON")
        .ok()
        .filter(|p| !p.is_empty())
        .unwrap_or_else(|| "python3".into())
}

#[test]
fn mesa_reader_reads_history_and_profiles() {
    let out = tmp("mesa");
    short_run(&out);
    let script = r#"
import sys, mesa_reader as mr
d = sys.argv[1]
h = mr.MesaData(d + '/history.data')
for c in ['model_number', 'star_age', 'mass_mearth', 'f_env', 'radius_rearth', 'mdot_g_s']:
    assert c in h.bulk_names, c
assert h.header('version_number').startswith('kelvin'), h.header('version_number')
age = h.data('star_age')
assert len(age) > 2 and all(b > a for a, b in zip(age, age[1:])), 'ages not increasing'
l = mr.MesaLogDir(d, history_file='history.data', index_file='profiles.index')
p = l.profile_data(profile_number=1)
z = p.data('zone')
assert z[0] == 1 and len(z) > 10
print('ok', len(age), len(z))
"#;
    let python = test_python();
    let probe = Command::new(&python)
        .args(["-c", "import mesa_reader"])
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run {python} ({e}): run the tests with `scripts/test`, which sets up \
                 {SETUP}"
            )
        });
    assert!(
        probe.status.success(),
        "{python} cannot import mesa_reader: run the tests with `scripts/test`, which sets up \
         {SETUP}:\n{}",
        String::from_utf8_lossy(&probe.stderr)
    );
    let py = Command::new(&python)
        .arg("-c")
        .arg(script)
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        py.status.success(),
        "mesa_reader could not read the run: {}",
        String::from_utf8_lossy(&py.stderr)
    );
    let csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let head = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    for c in ["star_age", "mass_mearth", "f_env", "radius_rearth"] {
        assert!(head.split(',').any(|h| h == c), "history.csv lacks {c}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_input_is_refused_before_any_output() {
    let cases: [&[&str]; 5] = [
        &["--f-env", "1.0"],
        &["--f-env", "-0.1"],
        &["--mass-mearth", "-5"],
        &["--core", "granite"],
        &["--mass-mearth", "NaN"],
    ];
    for extra in cases {
        let out = tmp("bad");
        let mut args = vec![
            "evolve",
            "--mass-mearth",
            "5",
            "--f-env",
            "0.02",
            "--a-au",
            "0.1",
            "--age-gyr",
            "0.01",
        ];
        args.extend_from_slice(extra);
        let o = kelvin()
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "accepted {extra:?}");
        assert!(!err.contains("panicked"), "panicked on {extra:?}: {err}");
        assert!(
            err.contains("error"),
            "no error message for {extra:?}: {err}"
        );
        assert!(!out.exists(), "wrote output for bad input {extra:?}");
    }
}

#[test]
fn unknown_config_key_names_the_nearest_valid_one() {
    let dir = tmp("cfg");
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("bad.toml");
    std::fs::write(
        &cfg,
        "[planet]\nmass_mearth = 5\nf_env = 0.02\na_au = 0.1\nflux_fearht = 10\n",
    )
    .unwrap();
    let o = kelvin().arg("evolve").arg(&cfg).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("flux_fearht"), "{err}");
    assert!(err.contains("did you mean `flux_fearth`"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn eos_command_prints_the_ideal_gas_limit() {
    // A molecular H2/He gas at 1 bar and 300 K: mu ≈ 2.34 for X = 0.72 with metals counted as
    // helium (Y_eff = 0.28): 1/mu = X/2 + Y_eff/4 = 0.43 → mu = 2.33; ∇_ad ≈ 2/7 for H2.
    let o = kelvin()
        .args(["eos", "--p-bar", "1", "--t-k", "300"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    let val = |name: &str| -> f64 {
        s.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!((val("mu") - 2.326).abs() < 0.03, "{s}");
    assert!((val("grad_ad") - 2.0 / 7.0).abs() < 0.02, "{s}");
}

/// Output into a pipe whose reader is gone (`kelvin eos … | head`) ends kelvin quietly, by
/// SIGPIPE as any Unix filter, not with a panic (exit 101 and a backtrace).
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    let mut child = kelvin()
        .args(["eos", "--p-bar", "1", "--t-k", "1000"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(out.status.code(), Some(101), "{err}");
    assert!(
        out.status.success() || out.status.signal() == Some(libc_sigpipe()),
        "{:?}: {err}",
        out.status
    );
}

/// SIGPIPE's number on the platforms kelvin runs on (POSIX: 13 on Linux and macOS).
#[cfg(unix)]
fn libc_sigpipe() -> i32 {
    13
}
