#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Data for the CMS19 / CD21 integration tests (included with `mod cms19_support;`).
//!
//! Always available: the slices in `tests/data/cms19_slice/` — rectangular blocks of the
//! published tables copied line by line (provenance, the script that cuts them and the
//! published files' checksums in its README), each file checked against `SHA256SUMS` when
//! loaded. When the environment variable `KELVIN_DATA` is set, the tests also run on the full
//! published tables in that directory (or its `cms19/` folder), verified against the published
//! checksums; set but without the tables, the tests fail (no silent fallback). Unset, each test
//! that has a full-table part says so on its output.

use std::path::{Path, PathBuf};

use kelvin_eos::cms19::{Cms19, Cms19File, Cms19Options, Cms19Table, KELVIN_DATA_ENV};
use sha2::{Digest, Sha256};

/// The directory of the slices.
pub const SLICE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cms19_slice");

/// One slice of the published tables (the blocks `make_slice.py` cuts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Slice {
    /// log T 2.20–2.80, log P −4.20…−3.00 GPa (1–10 bar), all five files.
    Cool,
    /// log T 3.50–4.10, log P 1.00…3.00 GPa (0.1–10 Mbar), H and He.
    Dense,
    /// log T 6.90–7.10, log P −3.50…−1.50 GPa, H and He.
    Hot,
}

impl Slice {
    /// All slices.
    pub const ALL: [Slice; 3] = [Slice::Cool, Slice::Dense, Slice::Hot];

    /// The sub-directory name.
    pub fn name(self) -> &'static str {
        match self {
            Slice::Cool => "cool",
            Slice::Dense => "dense",
            Slice::Hot => "hot",
        }
    }

    /// Its directory.
    pub fn dir(self) -> PathBuf {
        Path::new(SLICE_DIR).join(self.name())
    }

    /// The files cut for this slice.
    pub fn files(self) -> &'static [Cms19File] {
        match self {
            Slice::Cool => &Cms19File::ALL,
            Slice::Dense | Slice::Hot => &[Cms19File::H, Cms19File::He],
        }
    }

    /// Whether the slice has the files of `table`.
    pub fn has(self, table: Cms19Table) -> bool {
        table.files().iter().all(|f| self.files().contains(f))
    }

    /// The isotherms kept, log₁₀ T (first, last), as in `make_slice.py`.
    pub fn log10_t_range(self) -> (f64, f64) {
        match self {
            Slice::Cool => (2.2, 2.8),
            Slice::Dense => (3.5, 4.1),
            Slice::Hot => (6.9, 7.1),
        }
    }

    /// The pressures kept, log₁₀ P \[GPa\] (first, last), as in `make_slice.py`.
    pub fn log10_p_gpa_range(self) -> (f64, f64) {
        match self {
            Slice::Cool => (-4.2, -3.0),
            Slice::Dense => (1.0, 3.0),
            Slice::Hot => (-3.5, -1.5),
        }
    }

    /// Number of (isotherms, pressures) of the block.
    pub fn shape(self) -> (usize, usize) {
        let n = |(a, b): (f64, f64)| ((b - a) / 0.05).round() as usize + 1;
        (n(self.log10_t_range()), n(self.log10_p_gpa_range()))
    }
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The entries of `SHA256SUMS`: (digest, path relative to the slice directory).
pub fn recorded_sums() -> Vec<(String, String)> {
    let path = format!("{SLICE_DIR}/SHA256SUMS");
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path} is missing or unreadable: {e}"))
        .lines()
        .map(|l| {
            let (sum, rel) = l
                .split_once("  ")
                .unwrap_or_else(|| panic!("{path}: malformed line {l:?}"));
            (sum.to_string(), rel.to_string())
        })
        .collect()
}

/// The SHA-256 recorded for `rel` (e.g. `cool/TABLE_H_TP_v1`).
pub fn recorded_sha256(rel: &str) -> String {
    recorded_sums()
        .into_iter()
        .find(|(_, r)| r == rel)
        .map(|(sum, _)| sum)
        .unwrap_or_else(|| panic!("{rel} is not listed in {SLICE_DIR}/SHA256SUMS"))
}

/// The path of one slice file.
pub fn slice_path(slice: Slice, file: Cms19File) -> PathBuf {
    slice.dir().join(file.file_name())
}

/// The text of one slice file, after checking it against `SHA256SUMS`.
pub fn slice_text(slice: Slice, file: Cms19File) -> String {
    let path = slice_path(slice, file);
    let bytes = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "CMS19 slice {} is missing or unreadable: {e}",
            path.display()
        )
    });
    let rel = format!("{}/{}", slice.name(), file.file_name());
    assert_eq!(
        sha256_hex(&bytes),
        recorded_sha256(&rel),
        "{} differs from the SHA-256 recorded in SHA256SUMS",
        path.display()
    );
    String::from_utf8(bytes).unwrap()
}

/// Options for the slices: they are sub-grids, not the published files, so the comparison
/// with the published checksums is off; [`load_slice`] checks them against `SHA256SUMS`.
pub fn slice_options() -> Cms19Options {
    Cms19Options {
        verify_checksums: false,
        ..Cms19Options::default()
    }
}

/// The EOS `table` from a slice; every file read must match its recorded SHA-256.
pub fn load_slice(slice: Slice, table: Cms19Table) -> Cms19 {
    let eos = Cms19::from_dir_with(slice.dir(), table, slice_options())
        .unwrap_or_else(|e| panic!("loading the {} slice: {e}", slice.name()));
    for c in eos.checksums() {
        let rel = format!("{}/{}", slice.name(), c.file.file_name());
        assert_eq!(c.sha256_hex, recorded_sha256(&rel), "{rel}");
    }
    eos
}

/// The directory holding the full published tables, from `KELVIN_DATA` (the files, or a
/// `cms19/` folder with them); `None` when the variable is unset or empty. Set to a directory
/// without the tables, this fails the test.
pub fn full_tables_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(std::env::var_os(KELVIN_DATA_ENV).filter(|v| !v.is_empty())?);
    let name = Cms19File::H.file_name();
    for d in [dir.clone(), dir.join("cms19")] {
        if d.join(name).is_file() {
            return Some(d);
        }
    }
    panic!(
        "{KELVIN_DATA_ENV} = {} holds no CMS19 tables ({name} neither there nor in cms19/); \
         unset it to test on the slices alone",
        dir.display()
    )
}

/// The EOS `table` from the full published tables (checksums verified), if `KELVIN_DATA`
/// names them.
pub fn load_full(table: Cms19Table) -> Option<Cms19> {
    let dir = full_tables_dir()?;
    Some(
        Cms19::from_dir(&dir, table)
            .unwrap_or_else(|e| panic!("loading the full tables from {}: {e}", dir.display())),
    )
}

/// Says on the test's output that its full-table part did not run.
pub fn note_no_full_tables(test: &str) {
    println!(
        "{test}: {KELVIN_DATA_ENV} is not set: checked on the slices of tests/data/cms19_slice \
         only (set {KELVIN_DATA_ENV} to a directory with the published tables to check the full \
         tables too)"
    );
}
