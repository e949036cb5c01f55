//! Helpers shared by the fuzz targets in `fuzz_targets/`.

use kelvin_api::{Composition, Opacity};
use kelvin_kap::KapTable;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The input as text, or `None` if it is not UTF-8 (every text parser of kelvin takes `&str`;
/// its callers read files with `read_to_string`, which refuses such bytes before parsing).
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A scratch folder private to this process, under `$TMPDIR` (the CI script points `TMPDIR`
/// at its own temporary folder, removed when it ends), for the targets whose entry points read
/// files. Created on first use; reused for every input.
pub fn scratch_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("kelvin-fuzz-{}", std::process::id()));
        if let Err(e) = std::fs::create_dir_all(&dir) {
            panic!("fuzz harness: cannot create {}: {e}", dir.display());
        }
        dir
    })
}

/// Writes `bytes` to `path`, panicking on an I/O error (a harness failure, not a finding).
pub fn write_file(path: &Path, bytes: &[u8]) {
    if let Err(e) = std::fs::write(path, bytes) {
        panic!("fuzz harness: cannot write {}: {e}", path.display());
    }
}

/// Removes `path` if it exists (harness clean-up between inputs).
pub fn remove_file(path: &Path) {
    match std::fs::remove_file(path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => panic!("fuzz harness: cannot remove {}: {e}", path.display()),
    }
}

/// Bitwise equality of two floats (NaN equals NaN of the same payload, 0.0 differs from -0.0).
pub fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// At most this many nodes per axis are probed (the first, the last and evenly spaced ones).
pub const PROBES: usize = 12;

/// Up to [`PROBES`] node indices of an axis of `n` points, the first and last included.
pub fn probe_indices(n: usize) -> Vec<usize> {
    if n <= PROBES {
        (0..n).collect()
    } else {
        (0..PROBES).map(|k| k * (n - 1) / (PROBES - 1)).collect()
    }
}

/// (log10 R, log10 T) points of an opacity table to probe: nodes, cell centres, and just
/// outside the edges (within and beyond the edge rounding the tables accept).
pub fn probe_points(t: &KapTable) -> Vec<(f64, f64)> {
    let (r, tt) = (t.log10_r(), t.log10_t());
    let mut pts = Vec::new();
    for &i in &probe_indices(tt.len()) {
        for &j in &probe_indices(r.len()) {
            pts.push((r[j], tt[i]));
            if i + 1 < tt.len() && j + 1 < r.len() {
                pts.push((0.5 * (r[j] + r[j + 1]), 0.5 * (tt[i] + tt[i + 1])));
            }
        }
    }
    let (r0, r1, t0, t1) = (r[0], r[r.len() - 1], tt[0], tt[tt.len() - 1]);
    for d in [0.5e-10, 1e-6] {
        pts.push((r0 - d, t0));
        pts.push((r1 + d, t1));
        pts.push((r0, t0 - d));
        pts.push((r1, t1 + d));
    }
    pts
}

/// Evaluates `kap` at (log10 R, log10 T) points: every result must be a finite state or a
/// typed error.
pub fn check_opacity(kap: &dyn Opacity, comp: &Composition, pts: &[(f64, f64)]) {
    let ln10 = std::f64::consts::LN_10;
    for &(lr, lt) in pts {
        let ln_t = lt * ln10;
        let ln_rho = (lr + 3.0 * lt - 18.0) * ln10;
        match kap.kappa(comp, ln_rho, ln_t) {
            Ok(s) => assert!(
                s.ln_kappa.is_finite()
                    && s.d_ln_kappa_d_ln_rho.is_finite()
                    && s.d_ln_kappa_d_ln_t.is_finite(),
                "{}: non-finite opacity at log R = {lr}, log T = {lt}: {s:?}",
                kap.id()
            ),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

/// Evaluates a table at (log10 R, log10 T) points: a value returned must be finite.
pub fn check_table_eval(t: &KapTable, pts: &[(f64, f64)]) {
    for &(lr, lt) in pts {
        if let Some((f, f_r, f_t)) = t.eval(lr, lt) {
            assert!(
                f.is_finite() && f_r.is_finite() && f_t.is_finite(),
                "non-finite table value at log R = {lr}, log T = {lt}"
            );
        }
    }
}

/// Lets panics raised inside the `parquet` crate unwind instead of aborting the fuzzer.
///
/// `kelvin_grid` reads Parquet files under `catch_unwind` and turns a panic of the Parquet
/// reader (a third-party bug on malformed files) into a typed error. libFuzzer's panic hook
/// aborts on every panic, caught or not, so the reading targets install this hook first: a
/// panic whose location is in the `parquet` crate unwinds to kelvin's `catch_unwind`; any other
/// panic still aborts, and so does a Parquet panic that kelvin fails to catch (libFuzzer's
/// wrapper aborts when a panic reaches it).
pub fn allow_caught_parquet_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let fuzzer_hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let in_parquet = info
                .location()
                .is_some_and(|l| l.file().contains("/parquet-"));
            if !in_parquet {
                fuzzer_hook(info);
            }
        }));
    });
}
