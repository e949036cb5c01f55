//! The paper's reference tables (CR16 Tables 1–4, `reference/` of the project), embedded in
//! the binary so that `kelvin reproduce` works from any directory. Each is checked against its
//! SHA-256 in `reference/SHA256SUMS` when it is used; `--reference FILE` replaces it.

use crate::common::ReproduceError;
use sha2::{Digest, Sha256};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// `reference/SHA256SUMS`: `<hex digest>  <file>` per line.
const SHA256SUMS: &str = include_str!("../../../reference/SHA256SUMS");

/// The embedded tables, as (file name in `reference/`, text).
const EMBEDDED: &[(&str, &str)] = &[
    (
        TABLE1_FILE,
        include_str!("../../../reference/table1_jovian_radii.csv"),
    ),
    (
        TABLE2_FILE,
        include_str!("../../../reference/table2_rocky_10gyr_radii.csv"),
    ),
    (
        TABLE3_FILE,
        include_str!("../../../reference/table3_icerock_10gyr_radii.csv"),
    ),
    (
        TABLE4_FILE,
        include_str!("../../../reference/table4_fit_coefficients.csv"),
    ),
];

/// CR16 Table 1 (gas giants).
pub const TABLE1_FILE: &str = "table1_jovian_radii.csv";
/// CR16 Table 2 (rocky cores, 10 Gyr radii).
pub const TABLE2_FILE: &str = "table2_rocky_10gyr_radii.csv";
/// CR16 Table 3 (ice–rock cores, 10 Gyr radii).
pub const TABLE3_FILE: &str = "table3_icerock_10gyr_radii.csv";
/// CR16 Table 4 (fit coefficients).
pub const TABLE4_FILE: &str = "table4_fit_coefficients.csv";

/// Where a reference table comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReferenceSource {
    /// The copy embedded in the binary (a file name of `reference/`).
    Embedded(&'static str),
    /// A file given by the user.
    File(PathBuf),
}

impl ReferenceSource {
    /// The user's file if one is given, else the embedded table `file`.
    pub fn or_embedded(user: Option<&Path>, file: &'static str) -> Self {
        match user {
            Some(p) => Self::File(p.to_path_buf()),
            None => Self::Embedded(file),
        }
    }

    /// The name used in messages: the path, or `embedded:reference/<file>`.
    pub fn label(&self) -> PathBuf {
        match self {
            Self::Embedded(f) => PathBuf::from(format!("embedded:reference/{f}")),
            Self::File(p) => p.clone(),
        }
    }

    /// The table's text (the embedded copy verified against its checksum).
    pub fn text(&self) -> Result<Cow<'static, str>, ReproduceError> {
        match self {
            Self::Embedded(f) => embedded_text(f).map(Cow::Borrowed),
            Self::File(p) => std::fs::read_to_string(p)
                .map(Cow::Owned)
                .map_err(|source| ReproduceError::Io {
                    path: p.clone(),
                    source,
                }),
        }
    }
}

/// The embedded text of `reference/<file>`, checked against `reference/SHA256SUMS`.
pub fn embedded_text(file: &str) -> Result<&'static str, ReproduceError> {
    let bad = |reason: String| ReproduceError::Reference {
        path: PathBuf::from(format!("embedded:reference/{file}")),
        line: 0,
        reason,
    };
    let text = EMBEDDED
        .iter()
        .find(|(f, _)| *f == file)
        .map(|(_, t)| *t)
        .ok_or_else(|| {
            let names: Vec<&str> = EMBEDDED.iter().map(|(f, _)| *f).collect();
            bad(format!(
                "no such embedded table (embedded: {})",
                names.join(", ")
            ))
        })?;
    let expected = recorded_sha256(file)
        .ok_or_else(|| bad("no checksum recorded in reference/SHA256SUMS".into()))?;
    let found = sha256_hex(text.as_bytes());
    if found != expected {
        return Err(bad(format!(
            "checksum mismatch: SHA-256 {found}, SHA256SUMS records {expected}"
        )));
    }
    Ok(text)
}

/// The digest recorded for `file` in `reference/SHA256SUMS`.
fn recorded_sha256(file: &str) -> Option<&'static str> {
    SHA256SUMS.lines().find_map(|l| {
        let mut it = l.split_whitespace();
        match (it.next(), it.next()) {
            (Some(sum), Some(f)) if f.trim_start_matches('*') == file => Some(sum),
            _ => None,
        }
    })
}

/// Lower-case hex SHA-256 of `bytes`.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// SHA-256 checksums of the embedded reference tables, as (file, hex digest).
pub fn reference_checksums() -> Vec<(String, String)> {
    EMBEDDED
        .iter()
        .filter_map(|(f, _)| recorded_sha256(f).map(|s| (format!("reference/{f}"), s.into())))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_table_matches_its_recorded_checksum() {
        for (f, _) in EMBEDDED {
            assert!(embedded_text(f).is_ok(), "{f}");
        }
        assert_eq!(reference_checksums().len(), EMBEDDED.len());
    }

    #[test]
    fn unknown_table_and_missing_file_are_typed_errors() {
        let e = embedded_text("table9.csv").unwrap_err().to_string();
        assert!(e.contains("no such embedded table"), "{e}");
        let e = ReferenceSource::File("/nonexistent/t.csv".into())
            .text()
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/t.csv"), "{e}");
    }
}
