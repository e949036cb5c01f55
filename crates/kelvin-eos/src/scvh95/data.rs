//! The embedded SCvH95 files, their checksums, the pre-built joint interpolant, and the
//! tables parsed from them once.

use super::fields::*;
use super::grid::{MultiGrid, Sample};
use super::parse::*;
use super::{LOG10_P_TABLE_MIN, LOG10_T_S_MATCH};
use crate::ideal::{self, IdealSpecies};
use kelvin_api::EosError;
use sha2::{Digest, Sha256};
use std::f64::consts::LN_10;

/// The embedded tables, parsed once.
#[derive(Debug)]
pub(super) struct Tables {
    /// `H_TAB_I` and `HE_TAB_I`.
    pub(super) h_he: JointTable,
    /// The two PPT phase tables, parsed on first use: only [`PptTreatment::PhaseTables`]
    /// reads them (15 % of the tables' load time otherwise spent at every start).
    pub(super) h_p1: std::sync::OnceLock<Result<SpeciesTable, EosError>>,
    pub(super) h_p2: std::sync::OnceLock<Result<SpeciesTable, EosError>>,
    pub(super) coexistence: Vec<CoexistencePoint>,
    pub(super) s_offset_h: f64,
    pub(super) s_offset_he: f64,
}

/// Name of the interpolated hydrogen table.
pub(super) const H_I_NAME: &str = "H_TAB_I.A";
/// Name of the helium table.
pub(super) const HE_NAME: &str = "HE_TAB_I.A";

/// The embedded files: (name, text).
pub(super) const FILES: [(&str, &str); 6] = [
    ("H_TAB_I.A", include_str!("../../data/scvh95/H_TAB_I.A")),
    ("HE_TAB_I.A", include_str!("../../data/scvh95/HE_TAB_I.A")),
    ("H_TAB_P1.A", include_str!("../../data/scvh95/H_TAB_P1.A")),
    ("H_TAB_P2.A", include_str!("../../data/scvh95/H_TAB_P2.A")),
    ("RHO_CRIT", include_str!("../../data/scvh95/RHO_CRIT")),
    ("README.scvh", include_str!("../../data/scvh95/README.scvh")),
];
/// SHA-256 checksums of the embedded SCvH95 tables (`sha256sum` format: digest, two spaces,
/// file name under `data/scvh95/`), checked by the test `embedded_tables_match_their_sha256sums`
/// and recorded in every run's provenance.
pub const SHA256SUMS: &str = include_str!("../../data/scvh95/SHA256SUMS");

/// Verifies `files` against a `sha256sum`-format list: every file listed, every hash equal.
pub fn verify_checksums(sums: &str, files: &[(&str, &str)]) -> Result<(), EosError> {
    for (name, text) in files {
        let listed = sums.lines().find_map(|l| {
            let mut it = l.split_whitespace();
            let h = it.next()?;
            let n = it.next()?;
            (n.trim_start_matches('*') == *name).then_some(h)
        });
        let Some(expected) = listed else {
            return Err(EosError::Table {
                table: (*name).to_string(),
                line: 0,
                reason: "not listed in SHA256SUMS".into(),
            });
        };
        let got: String = Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        if !got.eq_ignore_ascii_case(expected) {
            return Err(EosError::Table {
                table: (*name).to_string(),
                line: 0,
                reason: format!("SHA-256 {got} does not match SHA256SUMS ({expected})"),
            });
        }
    }
    Ok(())
}

impl Tables {
    pub(super) fn load() -> Result<Self, EosError> {
        // The files are compiled into the binary, so their SHA-256 is checked once, by the
        // test `embedded_tables_match_their_sha256sums`, not at every start (3 % of a
        // `kelvin evolve` process).
        let h_he = JointTable::embedded()?;
        let coexistence = parse_rho_crit("RHO_CRIT", FILES[4].1)?;
        let s_offset_h = s_offset(&h_he, 0, ideal::hydrogen)?;
        let s_offset_he = s_offset(&h_he, 1, ideal::helium)?;
        Ok(Self {
            h_he,
            h_p1: std::sync::OnceLock::new(),
            h_p2: std::sync::OnceLock::new(),
            coexistence,
            s_offset_h,
            s_offset_he,
        })
    }

    /// Phase table `H_TAB_P1.A` (`phase` 1) or `H_TAB_P2.A` (2), parsed on first use.
    pub(super) fn phase_table(&self, phase: usize) -> Result<&SpeciesTable, EosError> {
        let (cell, name, file) = if phase == 1 {
            (&self.h_p1, "H_TAB_P1.A", FILES[2].1)
        } else {
            (&self.h_p2, "H_TAB_P2.A", FILES[3].1)
        };
        cell.get_or_init(|| SpeciesTable::build(name, &parse_table(name, file)?, true))
            .as_ref()
            .map_err(Clone::clone)
    }
}

/// Table entropy minus ideal entropy at (log P, log T) = (4.0, [`LOG10_T_S_MATCH`]), for
/// species `sp` (0 = H, 1 = He) of the joint table.
pub(super) fn s_offset(
    table: &JointTable,
    sp: usize,
    ideal_fn: impl Fn(f64, f64) -> IdealSpecies,
) -> Result<f64, EosError> {
    let (lp, lt) = (LOG10_P_TABLE_MIN, LOG10_T_S_MATCH);
    let mut q = Sample::default();
    let mask = table.grid.eval(lt, lp, &mut q).unwrap_or(0);
    if mask & (1 << sp) == 0 {
        return Err(EosError::Table {
            table: [H_I_NAME, HE_NAME][sp].to_string(),
            line: 0,
            reason: format!("no entry at log P = {lp}, log T = {lt} for the entropy match"),
        });
    }
    let ide = ideal_fn(lp * LN_10, lt * LN_10);
    Ok(10f64.powf(View { q: &q, s: sp }.f(F_LS)) - ide.s.v)
}

/// The joint interpolant of `H_TAB_I.A` and `HE_TAB_I.A`, laid out ahead of time by
/// [`JointTable::build`] and `MultiGrid::to_bytes` ([`joint_grid_bytes`]) and read in place:
/// a process neither parses those two tables nor forms their node slopes (≈ 70 M
/// instructions and 5 MB of heap a start), and reads only the node data of the tiles it
/// forms. The test `embedded_joint_grid_is_the_one_built_from_the_text_tables` checks it
/// byte for byte against the text tables; regenerate it with
/// `cargo run --release -p kelvin-eos --example write_scvh_joint_grid`.
pub(super) const JOINT_GRID: &[u8] = include_bytes!("../../data/scvh95/joint_grid.bin");

/// File name of [`JOINT_GRID`] (for messages).
pub(super) const JOINT_GRID_NAME: &str = "joint_grid.bin";

impl JointTable {
    pub(super) fn embedded() -> Result<Self, EosError> {
        let err = |reason: String| EosError::Table {
            table: JOINT_GRID_NAME.to_string(),
            line: 0,
            reason,
        };
        let grid = MultiGrid::from_bytes(JOINT_GRID)
            .map_err(|e| err(format!("embedded layout does not match this build: {e}")))?;
        // The fields this module reads (26 and the table share), in the order of
        // `JointTable::build`: a layout with another count is from another version.
        if grid.fields() != NF2 + 1 {
            return Err(err(format!(
                "embedded layout has {} fields, this build reads {}",
                grid.fields(),
                NF2 + 1
            )));
        }
        Ok(Self { grid })
    }
}

/// The bytes of the joint H/He interpolant built from the embedded text tables (the
/// content of `data/scvh95/joint_grid.bin`, which the library reads at start-up). For the
/// generator example and the test that checks the embedded copy.
#[doc(hidden)]
pub fn joint_grid_bytes() -> Result<Vec<u8>, EosError> {
    let t = JointTable::build(
        &parse_table(H_I_NAME, FILES[0].1)?,
        &parse_table(HE_NAME, FILES[1].1)?,
    )?;
    t.grid.to_bytes().ok_or_else(|| EosError::Table {
        table: JOINT_GRID_NAME.to_string(),
        line: 0,
        reason: "the joint grid kept no node data".to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded copies of the SCvH95 files are the published ones (`data/scvh95/`'s
    /// `SHA256SUMS`, from the files' provenance); `Tables::load` relies on this test.
    #[test]
    fn embedded_tables_match_their_sha256sums() {
        assert!(verify_checksums(SHA256SUMS, &FILES).is_ok());
        assert!(FILES.len() >= 5);
    }

    /// The joint interpolant read at start-up is, byte for byte, the one the text tables
    /// give: node values, slopes, cross-derivatives and coverage.
    #[test]
    fn embedded_joint_grid_is_the_one_built_from_the_text_tables() {
        let built = joint_grid_bytes().unwrap();
        assert!(
            built == JOINT_GRID,
            "data/scvh95/{JOINT_GRID_NAME} is stale ({} bytes, built {}): regenerate it with \
             `cargo run --release -p kelvin-eos --example write_scvh_joint_grid`",
            JOINT_GRID.len(),
            built.len()
        );
        // Read back in place, it evaluates as the grid built from the text, also across
        // tile seams (tiles of 8 × 8 cells: every 0.08 × 8 dex in log T).
        let embedded = JointTable::embedded().unwrap();
        let from_text = JointTable::build(
            &parse_table(H_I_NAME, FILES[0].1).unwrap(),
            &parse_table(HE_NAME, FILES[1].1).unwrap(),
        )
        .unwrap();
        let (mut p, mut q) = (Sample::default(), Sample::default());
        let mut covered = 0;
        for i in 0..=300 {
            for j in 0..=200 {
                let (lt, lp) = (
                    2.1 + 4.9 * f64::from(i) / 300.0,
                    4.0 + 14.0 * f64::from(j) / 200.0,
                );
                let a = embedded.grid.eval(lt, lp, &mut p);
                assert_eq!(a, from_text.grid.eval(lt, lp, &mut q), "at {lt} {lp}");
                if a.is_some_and(|m| m == 3) {
                    covered += 1;
                    assert_eq!(format!("{p:?}"), format!("{q:?}"), "at {lt} {lp}");
                }
            }
        }
        assert!(covered > 30_000, "{covered}");
    }
}
