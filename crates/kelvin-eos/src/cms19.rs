//! Chabrier, Mazevet & Soubiran (2019) and Chabrier & Debras (2021) H/He equation of state.
//!
//! Sources:
//! - Chabrier, Mazevet & Soubiran (2019), ApJ 872, 51 ("CMS19"): tables `TABLE_H_TP_v1`
//!   (pure hydrogen) and `TABLE_HE_TP_v1` (pure helium).
//! - Chabrier & Debras (2021), ApJ 917, 4 ("CD21"): H/He mixtures with H–He interactions,
//!   `TABLEEOS_2021_TP_Y0275_v1`, `_Y0292_v1`, `_Y0297_v1`.
//!
//! The tables are large (≈ 8 MB each) and are **not embedded**: they are read from a directory
//! the user names ([`Cms19::from_dir`]) or from the directory in the `KELVIN_DATA` environment
//! variable ([`Cms19::from_env`]), which may hold the files directly or in a `cms19/` folder.
//! Each file read is size-checked, hashed (SHA-256, exposed by [`Cms19::checksums`]) and, by
//! default, compared with the checksum of the published v1 file.
//!
//! # File format (README_DirEOS2019, README_DirEOS2021)
//! One header line, then NT = 121 isotherms (log₁₀ T = 2.00 … 8.00, step 0.05), each a comment
//! line `# I= n log T= …` (or `#iT= n log T= …`) followed by NP = 441 rows
//! (log₁₀ P = −9.00 … +13.00 \[GPa\], step 0.05) of ten numbers:
//! log T \[K\], log P \[GPa\], log ρ \[g cm⁻³\], log U \[MJ kg⁻¹\], log S \[MJ kg⁻¹ K⁻¹\],
//! (∂ log ρ/∂ log T)_P, (∂ log ρ/∂ log P)_T, (∂ log S/∂ log T)_P, (∂ log S/∂ log P)_T, ∇_ad.
//! All logarithms base 10. Converted to cgs: 1 GPa = 10¹⁰ dyn cm⁻², 1 MJ kg⁻¹ = 10¹⁰ erg g⁻¹,
//! 1 MJ kg⁻¹ K⁻¹ = 10¹⁰ erg g⁻¹ K⁻¹.
//!
//! [`Cms19Grid::parse`] also accepts a rectangular **sub-grid** of the published one in the same
//! format: consecutive isotherms of the published grid, each with the same consecutive run of
//! published pressures (for instance the test slices in `tests/data/cms19_slice/`, cut from the
//! published files line by line). The published files themselves are the full grid, which
//! loading with checksum verification (the default) guarantees; with verification off a
//! sub-grid loads too, and points outside it are [`EosError::OutOfDomain`] naming its range.
//!
//! # Missing / unphysical entries
//! The tables are rectangular and the READMEs warn that some entries are unphysical: those at
//! log₁₀ ρ < −8 in the (T, P) tables, and those in the solid phase or beyond the first-order
//! quantum correction for the ions. A node is treated as **missing** (NaN in every interpolated
//! field, so any cell touching it reports [`EosError::OutOfDomain`]) when
//! 1. any of its ten numbers is not finite, or
//! 2. log₁₀ ρ < −8 (README_DirEOS2019 warning, [`LOG10_RHO_MIN_PHYSICAL`]), or
//! 3. the central-difference slope of the tabulated log ρ along the isotherm,
//!    (∂ log ρ/∂ log P)_T, is ≤ 0, i.e. χ_ρ ≤ 0 (mechanically unstable), or
//! 4. the central-difference slope of the tabulated log S along the isobar,
//!    (∂ log S/∂ log T)_P, is ≤ 0, i.e. c_p ≤ 0 (thermally unstable).
//!
//! Rules 3–4 are thermodynamic-stability conditions (slopes taken after rules 1–2, one-sided
//! next to a missing node). In the published tables they flag the cold, very dense corner
//! (the solid / quantum-ion region of CMS19 Figs. 1 and 16) and scattered low-T nodes; they do
//! not touch a Jupiter adiabat. `Cms19Grid::n_masked` reports the count.
//!
//! # Interpolation
//! Only the primary columns log ρ, log U, log S are used (the derivative columns are
//! inconsistent with them in parts of the He table, and the printed ∇_ad is clipped to
//! \[0.1, 0.5\]; see `Cms19Grid::from_rows`). Each table gives three C¹ bicubic Hermite
//! interpolants ([`kelvin_api::math::Grid2`]) on (ln T, ln P): ln ρ, ln s and ln u, whose
//! analytic first derivatives are the partials returned. c_p = (∂s/∂ln T)_P and
//! ∇_ad = −(∂s/∂ln P)_T/(∂s/∂ln T)_P come from the mixture's entropy derivatives, so that an
//! adiabat integrated with ∇_ad conserves the tabulated entropy; the partials of ∇_ad (second
//! derivatives of ln s) are central differences with step [`GRAD_AD_FD_STEP`].
//!
//! # Two EOS
//! - [`Cms19Table::Ivl`], id `"cms19"`: pure H and pure He mixed at arbitrary Y by the
//!   additive-volume law with the ideal entropy of mixing (CMS19 Eqs. 8–11; see [`mixing_entropy`]).
//! - [`Cms19Table::Cd21`], id `"cd21"`: the tabulated CD21 mixtures, **nearest table only**:
//!   the composition's Y (+ Z, counted as helium by default) must lie within
//!   [`CD21_Y_TOLERANCE`] = 0.005 of a table's Y (0.275, 0.292, 0.297); there is no
//!   interpolation in Y.
//!
//! Outside the table (or in a cell with a missing corner) the evaluation returns
//! [`EosError::OutOfDomain`]; nothing is clamped or extrapolated.

use std::path::{Path, PathBuf};

use kelvin_api::constants::{K_BOLTZMANN_CGS, M_HELIUM_CGS, M_HYDROGEN_CGS, M_U_CGS};
use kelvin_api::math::Grid2;
use kelvin_api::{Composition, Dpt, Eos, EosError, EosState};
use sha2::{Digest, Sha256};
use thiserror::Error;

/// The environment variable naming the data directory (holding the tables or a `cms19/` folder).
pub const KELVIN_DATA_ENV: &str = "KELVIN_DATA";
/// Number of isotherms per published table (README_DirEOS2019).
pub const N_T: usize = 121;
/// Number of pressures per isotherm of a published table (README_DirEOS2019).
pub const N_P: usize = 441;
/// Number of columns per row.
pub const N_COLUMNS: usize = 10;
/// First isotherm, log₁₀ T \[K\].
pub const LOG10_T_MIN: f64 = 2.0;
/// Isotherm spacing in log₁₀ T.
pub const D_LOG10_T: f64 = 0.05;
/// First pressure, log₁₀ P \[GPa\].
pub const LOG10_P_GPA_MIN: f64 = -9.0;
/// Pressure spacing in log₁₀ P.
pub const D_LOG10_P: f64 = 0.05;
/// Entries below this log₁₀ ρ \[g cm⁻³\] are unphysical (README_DirEOS2019 warning).
pub const LOG10_RHO_MIN_PHYSICAL: f64 = -8.0;
/// Largest |Y − Y_table| accepted by the `"cd21"` EOS (nearest-table policy).
pub const CD21_Y_TOLERANCE: f64 = 0.005;
/// 1 GPa in dyn cm⁻².
const GPA_IN_DYN_CM2: f64 = 1.0e10;
/// 1 MJ kg⁻¹ in erg g⁻¹ (also 1 MJ kg⁻¹ K⁻¹ in erg g⁻¹ K⁻¹).
const MJ_KG_IN_ERG_G: f64 = 1.0e10;
/// Step in ln P and ln T of the central differences giving the partials of ∇_ad.
pub const GRAD_AD_FD_STEP: f64 = 1.0e-4;
/// Tolerance on the grid coordinates read from a file (the files print six digits).
const GRID_TOL: f64 = 1.0e-4;

/// One of the published (log T, log P) table files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cms19File {
    /// CMS19 pure hydrogen, `TABLE_H_TP_v1`.
    H,
    /// CMS19 pure helium, `TABLE_HE_TP_v1`.
    He,
    /// CD21 mixture Y = 0.275 (Z = 0), `TABLEEOS_2021_TP_Y0275_v1`.
    Cd21Y0275,
    /// CD21 mixture Y_eff = 0.292 (0.275 + Z_sol), `TABLEEOS_2021_TP_Y0292_v1`.
    Cd21Y0292,
    /// CD21 mixture Y_eff = 0.297 (0.280 + Z_sol), `TABLEEOS_2021_TP_Y0297_v1`.
    Cd21Y0297,
}

impl Cms19File {
    /// All five files.
    pub const ALL: [Cms19File; 5] = [
        Cms19File::H,
        Cms19File::He,
        Cms19File::Cd21Y0275,
        Cms19File::Cd21Y0292,
        Cms19File::Cd21Y0297,
    ];

    /// The file name as published.
    pub const fn file_name(self) -> &'static str {
        match self {
            Cms19File::H => "TABLE_H_TP_v1",
            Cms19File::He => "TABLE_HE_TP_v1",
            Cms19File::Cd21Y0275 => "TABLEEOS_2021_TP_Y0275_v1",
            Cms19File::Cd21Y0292 => "TABLEEOS_2021_TP_Y0292_v1",
            Cms19File::Cd21Y0297 => "TABLEEOS_2021_TP_Y0297_v1",
        }
    }

    /// Helium mass fraction of the table (0 for H, 1 for He; README_DirEOS2021 for CD21).
    pub const fn helium_fraction(self) -> f64 {
        match self {
            Cms19File::H => 0.0,
            Cms19File::He => 1.0,
            Cms19File::Cd21Y0275 => 0.275,
            Cms19File::Cd21Y0292 => 0.292,
            Cms19File::Cd21Y0297 => 0.297,
        }
    }

    /// SHA-256 (lower-case hex) of the published v1 file (also recorded in
    /// `tests/data/cms19_slice/README.md`).
    pub const fn sha256_v1(self) -> &'static str {
        match self {
            Cms19File::H => "0215333ff5d727e9059dc474ef2b615e3dee62af5a16a2dab037ee181a2ff892",
            Cms19File::He => "fae4720798f6189f5d10020a996c264b72d72406be40b15175a0b9799efc932b",
            Cms19File::Cd21Y0275 => {
                "c4995d114affedddf421b57b847ad4872699e9526f32b4b335013ffcbfb0b938"
            }
            Cms19File::Cd21Y0292 => {
                "436fe580aac6e8572159b59322bf7baf6afb43ec91630779239698bbeaf57a7d"
            }
            Cms19File::Cd21Y0297 => {
                "3a07460158c1b7feeea9484a94684148ac94ebc9b6df4b2f194f8024b1aa50bb"
            }
        }
    }

    /// Size in bytes of the published v1 file.
    pub const fn size_bytes_v1(self) -> u64 {
        match self {
            Cms19File::H => 8_060_201,
            Cms19File::He => 8_060_200,
            Cms19File::Cd21Y0275 | Cms19File::Cd21Y0292 | Cms19File::Cd21Y0297 => 8_060_321,
        }
    }
}

/// Which EOS to build from the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cms19Table {
    /// Pure H + pure He, additive volume law with ideal mixing entropy (id `"cms19"`).
    Ivl,
    /// The three CD21 mixture tables, nearest Y within [`CD21_Y_TOLERANCE`] (id `"cd21"`).
    Cd21,
}

impl Cms19Table {
    /// The files this EOS reads.
    pub const fn files(self) -> &'static [Cms19File] {
        match self {
            Cms19Table::Ivl => &[Cms19File::H, Cms19File::He],
            Cms19Table::Cd21 => &[
                Cms19File::Cd21Y0275,
                Cms19File::Cd21Y0292,
                Cms19File::Cd21Y0297,
            ],
        }
    }

    /// The EOS id (config string).
    pub const fn id(self) -> &'static str {
        match self {
            Cms19Table::Ivl => "cms19",
            Cms19Table::Cd21 => "cd21",
        }
    }
}

/// Options for loading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cms19Options {
    /// Compare each file's size and SHA-256 with the published v1 file (default true). Turn off
    /// only to read a later version of the tables or a sub-grid of them (module docs); the
    /// checksums are still recorded.
    pub verify_checksums: bool,
    /// Count the metals Z as helium, Y_eff = Y + Z (default true, as MESA does with SCvH;
    /// docs/physics-params.md §5a). When false, a composition with Z > 0 is an error.
    pub metals_as_helium: bool,
}

impl Default for Cms19Options {
    fn default() -> Self {
        Self {
            verify_checksums: true,
            metals_as_helium: true,
        }
    }
}

/// The record of one file read: path, size and SHA-256.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileChecksum {
    /// Which table.
    pub file: Cms19File,
    /// The path it was read from.
    pub path: PathBuf,
    /// Size in bytes.
    pub size_bytes: u64,
    /// SHA-256 of the bytes, lower-case hex.
    pub sha256_hex: String,
}

/// Errors loading or parsing the CMS19/CD21 tables.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum Cms19Error {
    /// The data-directory environment variable is not set (or not valid Unicode).
    #[error(
        "cms19: environment variable {var} is not set; it must name a directory holding the \
         CMS19/CD21 tables or a `cms19/` folder with them"
    )]
    EnvNotSet {
        /// The variable name.
        var: &'static str,
    },
    /// The directory does not exist or is not a directory.
    #[error("cms19: data directory {} does not exist or is not a directory{}", .path.display(), env_hint(*.env_var))]
    MissingDir {
        /// The directory.
        path: PathBuf,
        /// The environment variable it came from, if any.
        env_var: Option<&'static str>,
    },
    /// A table file is not in the directory.
    #[error("cms19: table file {} not found{}", .path.display(), env_hint(*.env_var))]
    MissingFile {
        /// The expected path.
        path: PathBuf,
        /// The environment variable the directory came from, if any.
        env_var: Option<&'static str>,
    },
    /// The file could not be read.
    #[error("cms19: cannot read {}: {reason}", .path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The OS error.
        reason: String,
    },
    /// The file size differs from the published v1 file.
    #[error(
        "cms19: {} has {got} bytes, the published v1 file has {expected} (truncated or another \
         version?)", .path.display()
    )]
    Size {
        /// The path.
        path: PathBuf,
        /// Expected size.
        expected: u64,
        /// Size found.
        got: u64,
    },
    /// The SHA-256 differs from the published v1 file.
    #[error("cms19: {} has SHA-256 {got}, the published v1 file has {expected}", .path.display())]
    Checksum {
        /// The path.
        path: PathBuf,
        /// Expected hex digest.
        expected: &'static str,
        /// Digest found.
        got: String,
    },
    /// The text is malformed or truncated.
    #[error("cms19: {file}: line {line}: {reason}")]
    Parse {
        /// File name or path.
        file: String,
        /// 1-based line number (the last line read for a truncated file).
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

fn env_hint(var: Option<&'static str>) -> String {
    match var {
        Some(v) => format!(" (directory taken from the environment variable {v})"),
        None => String::new(),
    }
}

impl From<Cms19Error> for EosError {
    fn from(e: Cms19Error) -> Self {
        let (table, line) = match &e {
            Cms19Error::Parse { file, line, .. } => (file.clone(), *line),
            Cms19Error::EnvNotSet { var } => ((*var).to_string(), 0),
            Cms19Error::MissingDir { path, .. }
            | Cms19Error::MissingFile { path, .. }
            | Cms19Error::Io { path, .. }
            | Cms19Error::Size { path, .. }
            | Cms19Error::Checksum { path, .. } => (path.display().to_string(), 0),
        };
        EosError::Table {
            table,
            line,
            reason: e.to_string(),
        }
    }
}

/// One parsed (log T, log P) table with its interpolants.
///
/// Grid axes: x = ln T \[K\] (121 points for a published file), y = ln P \[dyn cm⁻²\] (441
/// points); a sub-grid has fewer (module docs).
#[derive(Debug, Clone)]
pub struct Cms19Grid {
    name: String,
    /// Index in the published grid of the first isotherm (log T = 2 + 0.05 i) and first
    /// pressure (log P \[GPa\] = −9 + 0.05 j).
    i_t0: usize,
    i_p0: usize,
    /// Number of isotherms and of pressures per isotherm.
    n_t: usize,
    n_p: usize,
    /// The rows as printed (log₁₀ units of the file), isotherm-major.
    rows: Vec<[f64; N_COLUMNS]>,
    /// Per node: true when the node is treated as missing (see the module docs).
    masked: Vec<bool>,
    ln_rho: Grid2,
    ln_s: Grid2,
    ln_u: Grid2,
}

/// Values and (ln T, ln P) partials of one table at one point, cgs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cms19Point {
    /// ln ρ with partials.
    pub ln_rho: Dpt,
    /// s \[erg g⁻¹ K⁻¹\] with partials.
    pub s: Dpt,
    /// u \[erg g⁻¹\] with partials.
    pub u: Dpt,
}

/// Why a table could not give a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Miss {
    /// log T outside the table (\[2, 8\] for a published file).
    TRange,
    /// log P outside the table (\[−9, 13\] GPa for a published file).
    PRange,
    /// A corner of the cell is a missing/unphysical node.
    Masked,
}

fn parse_err(file: &str, line: usize, reason: String) -> Cms19Error {
    Cms19Error::Parse {
        file: file.to_string(),
        line,
        reason,
    }
}

/// Grid steps per dex (1 / 0.05) of both axes.
const STEPS_PER_DEX: f64 = 20.0;

/// The grid value of log₁₀ T at isotherm `i`, computed as (40 + i)/20: an exact numerator and
/// one rounding, so that it is the double nearest the printed value (2 + 0.05 i can be an ulp
/// off, which would put a node on a sub-grid's edge outside its table).
fn grid_log10_t(i: usize) -> f64 {
    (LOG10_T_MIN * STEPS_PER_DEX + i as f64) / STEPS_PER_DEX
}

/// The grid value of log₁₀ P \[GPa\] at pressure index `j`, (−180 + j)/20 (as for T).
fn grid_log10_p_gpa(j: usize) -> f64 {
    (LOG10_P_GPA_MIN * STEPS_PER_DEX + j as f64) / STEPS_PER_DEX
}

/// e^q with partials.
fn exp_of(q: Dpt) -> Dpt {
    let v = q.val.exp();
    Dpt {
        val: v,
        d_ln_p: v * q.d_ln_p,
        d_ln_t: v * q.d_ln_t,
    }
}

/// Rules 1–2 of the module docs: a non-finite number or log₁₀ ρ < −8.
fn is_unphysical_row(r: &[f64; N_COLUMNS]) -> bool {
    r.iter().any(|v| !v.is_finite()) || r[2] < LOG10_RHO_MIN_PHYSICAL
}

/// Node slopes df/dx of samples `f` on a uniform grid of spacing `h`, by the three-point rule
/// every kelvin interpolant uses ([`kelvin_api::math::node_slopes`]), so the stability rules
/// 3–4 judge the slopes the interpolants themselves use.
fn uniform_slopes(f: &[f64], h: f64) -> Vec<f64> {
    let x: Vec<f64> = (0..f.len()).map(|i| i as f64 * h).collect();
    kelvin_api::math::node_slopes(&x, f)
}

/// Slopes along T (∂/∂ln T at fixed P) of an isotherm-major field with `n_p` pressures.
fn slopes_along_t(f: &[f64], n_p: usize, h: f64) -> Vec<f64> {
    let n_t = f.len() / n_p;
    let mut out = vec![f64::NAN; f.len()];
    for j in 0..n_p {
        let col: Vec<f64> = (0..n_t).map(|i| f[i * n_p + j]).collect();
        for (i, v) in uniform_slopes(&col, h).into_iter().enumerate() {
            out[i * n_p + j] = v;
        }
    }
    out
}

/// Slopes along P (∂/∂ln P at fixed T) of an isotherm-major field with `n_p` pressures.
fn slopes_along_p(f: &[f64], n_p: usize, h: f64) -> Vec<f64> {
    f.chunks(n_p)
        .flat_map(|row| uniform_slopes(row, h))
        .collect()
}

/// The index of `v` in the published grid `min + step i` (i < n), if `v` is on it.
fn grid_index(v: f64, min: f64, step: f64, n: usize) -> Option<usize> {
    let i = ((v - min) / step).round();
    (i >= 0.0 && i < n as f64 && (v - (min + step * i)).abs() <= GRID_TOL).then_some(i as usize)
}

impl Cms19Grid {
    /// Parses the text of one (log T, log P) table; `name` is used in error messages.
    ///
    /// Checks the structure line by line: isotherm headers (`… log T= v`) on consecutive
    /// published isotherms (121 for a published file, from log T = 2), each followed by the same
    /// number of rows of ten numbers whose log T and log P lie on the published grid, the
    /// pressures consecutive and starting where the first isotherm's do (441 from log P = −9
    /// GPa for a published file; fewer for a sub-grid, see the module docs). At least two
    /// isotherms of two rows. A file ending inside an isotherm is reported at its last line as
    /// truncated.
    pub fn parse(name: &str, text: &str) -> Result<Self, Cms19Error> {
        let mut rows: Vec<[f64; N_COLUMNS]> = Vec::new();
        // Published-grid indices of the first isotherm and the first pressure.
        let mut i_t0 = 0usize;
        let mut i_p0 = 0usize;
        // Rows per isotherm, fixed by the first isotherm.
        let mut n_p: Option<usize> = None;
        let mut n_blocks = 0usize;
        let mut in_block = 0usize;
        let mut last_line = 0usize;
        for (k, line) in text.lines().enumerate() {
            let lineno = k + 1;
            last_line = lineno;
            let t = line.trim();
            if t.is_empty() {
                continue;
            }
            if let Some(rest) = t.strip_prefix('#') {
                let Some(pos) = rest.find("log T=") else {
                    continue; // column header or comment
                };
                if n_blocks > 0 {
                    match n_p {
                        None if in_block == 0 => {
                            return Err(parse_err(name, lineno, "isotherm 1 has no rows".into()))
                        }
                        None => n_p = Some(in_block),
                        Some(n) if in_block != n => {
                            return Err(parse_err(
                                name,
                                lineno,
                                format!(
                                    "isotherm {n_blocks} has {in_block} rows, expected {n} \
                                     (truncated?)"
                                ),
                            ))
                        }
                        Some(_) => {}
                    }
                }
                let tok = rest[pos + "log T=".len()..].trim();
                let v: f64 = tok.parse().map_err(|_| {
                    parse_err(name, lineno, format!("isotherm header: bad log T {tok:?}"))
                })?;
                if n_blocks == 0 {
                    i_t0 = grid_index(v, LOG10_T_MIN, D_LOG10_T, N_T).ok_or_else(|| {
                        parse_err(
                            name,
                            lineno,
                            format!(
                                "isotherm 1 has log T = {v}, not an isotherm of the published \
                                 grid (2.00 … 8.00, step 0.05)"
                            ),
                        )
                    })?;
                } else {
                    if i_t0 + n_blocks == N_T {
                        return Err(parse_err(
                            name,
                            lineno,
                            format!("more than {N_T} isotherms (beyond log T = 8)"),
                        ));
                    }
                    let want = grid_log10_t(i_t0 + n_blocks);
                    if (v - want).abs() > GRID_TOL {
                        return Err(parse_err(
                            name,
                            lineno,
                            format!(
                                "isotherm {} has log T = {v}, expected {want:.2}",
                                n_blocks + 1
                            ),
                        ));
                    }
                }
                n_blocks += 1;
                in_block = 0;
                continue;
            }
            if n_blocks == 0 {
                return Err(parse_err(
                    name,
                    lineno,
                    "data row before the first isotherm header".into(),
                ));
            }
            let max_rows = n_p.unwrap_or(N_P - i_p0);
            if in_block == max_rows {
                return Err(parse_err(
                    name,
                    lineno,
                    format!("isotherm {n_blocks} has more than {max_rows} rows"),
                ));
            }
            let mut r = [0.0; N_COLUMNS];
            let mut n = 0usize;
            for tok in t.split_whitespace() {
                if n == N_COLUMNS {
                    return Err(parse_err(
                        name,
                        lineno,
                        format!("more than {N_COLUMNS} numbers"),
                    ));
                }
                r[n] = tok.parse().map_err(|_| {
                    parse_err(
                        name,
                        lineno,
                        format!("column {}: {tok:?} is not a number", n + 1),
                    )
                })?;
                n += 1;
            }
            if n != N_COLUMNS {
                return Err(parse_err(
                    name,
                    lineno,
                    format!("{n} numbers, expected {N_COLUMNS}"),
                ));
            }
            if rows.is_empty() {
                // The first row fixes the first pressure of every isotherm.
                i_p0 = grid_index(r[1], LOG10_P_GPA_MIN, D_LOG10_P, N_P).ok_or_else(|| {
                    parse_err(
                        name,
                        lineno,
                        format!(
                            "log P = {} is not a pressure of the published grid (-9.00 … 13.00 \
                             GPa, step 0.05)",
                            r[1]
                        ),
                    )
                })?;
            }
            let want_t = grid_log10_t(i_t0 + n_blocks - 1);
            let want_p = grid_log10_p_gpa(i_p0 + in_block);
            if !((r[0] - want_t).abs() <= GRID_TOL && (r[1] - want_p).abs() <= GRID_TOL) {
                return Err(parse_err(
                    name,
                    lineno,
                    format!(
                        "(log T, log P) = ({}, {}) is off the grid, expected ({want_t:.2}, \
                         {want_p:.2})",
                        r[0], r[1]
                    ),
                ));
            }
            rows.push(r);
            in_block += 1;
        }
        let n_p = n_p.unwrap_or(in_block);
        if n_blocks == 0 || in_block != n_p {
            return Err(parse_err(
                name,
                last_line,
                format!(
                    "file ends in isotherm {n_blocks} after {in_block} of {n_p} rows (truncated)"
                ),
            ));
        }
        if n_blocks < 2 || n_p < 2 {
            return Err(parse_err(
                name,
                last_line,
                format!(
                    "{n_blocks} isotherm(s) of {n_p} row(s): a table needs at least 2 of 2 to \
                     interpolate"
                ),
            ));
        }
        Self::from_rows(name, rows, (i_t0, i_p0), (n_blocks, n_p))
    }

    /// Builds the interpolants from the rows (already checked to be the `n_t` × `n_p` block of
    /// the published grid starting at the published indices `first`).
    ///
    /// Only the primary columns (log ρ, log U, log S) are used. The derivative columns are not:
    /// in the helium table they disagree with the tabulated ρ and S themselves (e.g. at
    /// log T = 3.3, log P = 1 \[GPa\] the printed ∂log ρ/∂log P is 0.158 while the tabulated ρ
    /// gives 0.48 by central difference), and the printed ∇_ad is clipped to \[0.1, 0.5\].
    fn from_rows(
        name: &str,
        rows: Vec<[f64; N_COLUMNS]>,
        first: (usize, usize),
        shape: (usize, usize),
    ) -> Result<Self, Cms19Error> {
        let ((i_t0, i_p0), (n_t, n_p)) = (first, shape);
        let ln10 = std::f64::consts::LN_10;
        let ln_cgs = MJ_KG_IN_ERG_G.ln();
        let n = rows.len();
        let h_t = D_LOG10_T * ln10;
        let h_p = D_LOG10_P * ln10;
        // Rules 1–2.
        let mut masked: Vec<bool> = rows.iter().map(is_unphysical_row).collect();
        let field = |col: usize, offset: f64, masked: &[bool]| -> Vec<f64> {
            rows.iter()
                .zip(masked)
                .map(|(r, m)| if *m { f64::NAN } else { r[col] * ln10 + offset })
                .collect()
        };
        // Rules 3–4: χ_ρ ≤ 0 or c_p ≤ 0, judged on the slopes of the tabulated ln ρ and ln s.
        let pre_rho = field(2, 0.0, &masked);
        let pre_s = field(4, ln_cgs, &masked);
        let d_rho_d_p = slopes_along_p(&pre_rho, n_p, h_p);
        let d_s_d_t = slopes_along_t(&pre_s, n_p, h_t);
        for k in 0..n {
            let stable = d_rho_d_p[k] > 0.0 && d_s_d_t[k] > 0.0;
            if !stable {
                masked[k] = true;
            }
        }
        let f_rho = field(2, 0.0, &masked);
        let f_s = field(4, ln_cgs, &masked);
        let f_u = field(3, ln_cgs, &masked);
        let x: Vec<f64> = (i_t0..i_t0 + n_t).map(|i| grid_log10_t(i) * ln10).collect();
        let y: Vec<f64> = (i_p0..i_p0 + n_p)
            .map(|j| grid_log10_p_gpa(j) * ln10 + GPA_IN_DYN_CM2.ln())
            .collect();
        let grid = |f: Vec<f64>, what: &str| {
            Grid2::new(x.clone(), y.clone(), f)
                .map_err(|e| parse_err(name, 0, format!("building the {what} interpolant: {e}")))
        };
        Ok(Self {
            name: name.to_string(),
            i_t0,
            i_p0,
            n_t,
            n_p,
            ln_rho: grid(f_rho, "ln rho")?,
            ln_s: grid(f_s, "ln s")?,
            ln_u: grid(f_u, "ln u")?,
            rows,
            masked,
        })
    }

    /// The name given at parse time (file path or label).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Position in `rows` of the node with published indices (i_t, i_p), if the table has it.
    fn offset(&self, i_t: usize, i_p: usize) -> Option<usize> {
        let (it, ip) = (i_t.checked_sub(self.i_t0)?, i_p.checked_sub(self.i_p0)?);
        (it < self.n_t && ip < self.n_p).then_some(it * self.n_p + ip)
    }

    /// The row of isotherm `i_t` (0-based index in the published grid, log T = 2 + 0.05 i_t)
    /// and pressure `i_p` (0-based, log P\[GPa\] = −9 + 0.05 i_p), as printed in the file;
    /// `None` outside the table.
    pub fn raw_row(&self, i_t: usize, i_p: usize) -> Option<&[f64; N_COLUMNS]> {
        self.offset(i_t, i_p).map(|k| &self.rows[k])
    }

    /// Whether node (i_t, i_p) (published-grid indices) is treated as missing (module docs,
    /// rules 1–4); false outside the table.
    pub fn is_masked(&self, i_t: usize, i_p: usize) -> bool {
        self.offset(i_t, i_p).is_some_and(|k| self.masked[k])
    }

    /// The range of log₁₀ T \[K\] of the table's isotherms, (2, 8) for a published file.
    pub fn log10_t_range(&self) -> (f64, f64) {
        (
            grid_log10_t(self.i_t0),
            grid_log10_t(self.i_t0 + self.n_t - 1),
        )
    }

    /// The range of log₁₀ P \[GPa\] of the table's rows, (−9, 13) for a published file.
    pub fn log10_p_gpa_range(&self) -> (f64, f64) {
        (
            grid_log10_p_gpa(self.i_p0),
            grid_log10_p_gpa(self.i_p0 + self.n_p - 1),
        )
    }

    /// Whether the table is the whole published grid (121 × 441) rather than a sub-grid.
    pub fn is_full_grid(&self) -> bool {
        (self.n_t, self.n_p) == (N_T, N_P)
    }

    /// Number of nodes treated as missing.
    pub fn n_masked(&self) -> usize {
        self.masked.iter().filter(|m| **m).count()
    }

    /// Checks the axis ranges, then evaluates one interpolant as a [`Dpt`].
    fn eval_grid(&self, grid: &Grid2, ln_p: f64, ln_t: f64) -> Result<Dpt, Miss> {
        let ax = grid.x_axis();
        let ay = grid.y_axis();
        if !(ln_t >= ax.min() && ln_t <= ax.max()) {
            return Err(Miss::TRange);
        }
        if !(ln_p >= ay.min() && ln_p <= ay.max()) {
            return Err(Miss::PRange);
        }
        grid.eval(ln_t, ln_p)
            .map(|(v, d_t, d_p)| Dpt {
                val: v,
                d_ln_p: d_p,
                d_ln_t: d_t,
            })
            .ok_or(Miss::Masked)
    }

    /// s \[erg g⁻¹ K⁻¹\] with partials, from the ln s interpolant.
    fn eval_s(&self, ln_p: f64, ln_t: f64) -> Result<Dpt, Miss> {
        self.eval_grid(&self.ln_s, ln_p, ln_t).map(exp_of)
    }

    /// Interpolates ln ρ, s, u at (ln P \[dyn cm⁻²\], ln T \[K\]).
    fn eval(&self, ln_p: f64, ln_t: f64) -> Result<Cms19Point, Miss> {
        Ok(Cms19Point {
            ln_rho: self.eval_grid(&self.ln_rho, ln_p, ln_t)?,
            s: self.eval_s(ln_p, ln_t)?,
            u: self.eval_grid(&self.ln_u, ln_p, ln_t).map(exp_of)?,
        })
    }

    /// Values and partials at (ln P \[dyn cm⁻²\], ln T \[K\]), or `None` outside the table or in a
    /// cell with a missing corner.
    pub fn point(&self, ln_p: f64, ln_t: f64) -> Option<Cms19Point> {
        self.eval(ln_p, ln_t).ok()
    }
}

/// Ideal entropy of mixing of an H/He mixture with helium mass fraction `y` \[erg g⁻¹ K⁻¹\].
///
/// $$ s_{\rm mix} = -\frac{k_B}{m_u}\left(n_{\rm H}\ln x_{\rm H} + n_{\rm He}\ln x_{\rm He}\right),
/// \quad x_i = \frac{n_i}{n_{\rm H}+n_{\rm He}},\ n_{\rm H} = \frac{X}{A_{\rm H}},\
/// n_{\rm He} = \frac{Y}{A_{\rm He}}, $$
///
/// with X = 1 − Y and A the atomic masses: the ideal mixing entropy of the two nuclear species,
/// independent of P and T, as in the additive-volume mixture of Chabrier, Mazevet & Soubiran
/// (2019), ApJ 872, 51, Eqs. (8)–(11) (the equation range README_DirEOS2021 cites for the
/// mixing procedure). This form (rather than the electron- and molecule-counting form of
/// Saumon, Chabrier & van Horn 1995, §5) is what the published CD21 Y = 0.275 table contains
/// wherever H–He interactions vanish: s_CD21 − (X s_H + Y s_He) = 0.2332 k_B/m_u there, this
/// formula's value (checked by `tests/cms19_tables.rs`). Zero for y = 0 or 1.
pub fn mixing_entropy(y: f64) -> f64 {
    let x = 1.0 - y;
    let n_h = x * M_U_CGS / M_HYDROGEN_CGS;
    let n_he = y * M_U_CGS / M_HELIUM_CGS;
    let n = n_h + n_he;
    let term = |ni: f64| if ni > 0.0 { -ni * (ni / n).ln() } else { 0.0 };
    (term(n_h) + term(n_he)) * K_BOLTZMANN_CGS / M_U_CGS
}

/// The CMS19 (`"cms19"`) or CD21 (`"cd21"`) equation of state, read from a directory.
///
/// Implements [`kelvin_api::Eos`]; see the module docs for the mixing rule, the masking of
/// unphysical entries and the CD21 nearest-table policy.
#[derive(Debug, Clone)]
pub struct Cms19 {
    table: Cms19Table,
    /// The grids, in the order of `table.files()`.
    grids: Vec<Cms19Grid>,
    checksums: Vec<FileChecksum>,
    opts: Cms19Options,
}

/// Finds the directory that holds the files: `dir` itself or `dir/cms19`.
fn resolve_dir(
    dir: &Path,
    table: Cms19Table,
    env_var: Option<&'static str>,
) -> Result<PathBuf, Cms19Error> {
    if !dir.is_dir() {
        return Err(Cms19Error::MissingDir {
            path: dir.to_path_buf(),
            env_var,
        });
    }
    let first = table.files()[0].file_name();
    let sub = dir.join("cms19");
    if !dir.join(first).exists() && sub.join(first).exists() {
        return Ok(sub);
    }
    Ok(dir.to_path_buf())
}

/// Reads, checks, hashes and parses one file.
fn load_file(
    dir: &Path,
    file: Cms19File,
    opts: &Cms19Options,
    env_var: Option<&'static str>,
) -> Result<(Cms19Grid, FileChecksum), Cms19Error> {
    let path = dir.join(file.file_name());
    if !path.is_file() {
        return Err(Cms19Error::MissingFile { path, env_var });
    }
    let bytes = std::fs::read(&path).map_err(|e| Cms19Error::Io {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    let size_bytes = bytes.len() as u64;
    let sha256_hex = format!("{:x}", Sha256::digest(&bytes));
    if opts.verify_checksums {
        if size_bytes != file.size_bytes_v1() {
            return Err(Cms19Error::Size {
                path,
                expected: file.size_bytes_v1(),
                got: size_bytes,
            });
        }
        if sha256_hex != file.sha256_v1() {
            return Err(Cms19Error::Checksum {
                path,
                expected: file.sha256_v1(),
                got: sha256_hex,
            });
        }
    }
    let name = path.display().to_string();
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1;
        parse_err(&name, line, "not ASCII/UTF-8 text".into())
    })?;
    let grid = Cms19Grid::parse(&name, text)?;
    Ok((
        grid,
        FileChecksum {
            file,
            path,
            size_bytes,
            sha256_hex,
        },
    ))
}

impl Cms19 {
    /// Loads the tables of `table` from `dir` (the files directly, or a `cms19/` folder in it)
    /// with the default options (checksums verified, metals counted as helium).
    pub fn from_dir(dir: impl AsRef<Path>, table: Cms19Table) -> Result<Self, Cms19Error> {
        Self::from_dir_with(dir, table, Cms19Options::default())
    }

    /// As [`Cms19::from_dir`] with explicit options.
    pub fn from_dir_with(
        dir: impl AsRef<Path>,
        table: Cms19Table,
        opts: Cms19Options,
    ) -> Result<Self, Cms19Error> {
        Self::load(dir.as_ref(), table, opts, None)
    }

    /// Loads from the directory named by the `KELVIN_DATA` environment variable
    /// ([`KELVIN_DATA_ENV`]), which holds the files or a `cms19/` folder with them.
    pub fn from_env(table: Cms19Table) -> Result<Self, Cms19Error> {
        Self::from_env_with(table, Cms19Options::default())
    }

    /// As [`Cms19::from_env`] with explicit options.
    pub fn from_env_with(table: Cms19Table, opts: Cms19Options) -> Result<Self, Cms19Error> {
        let dir = std::env::var_os(KELVIN_DATA_ENV)
            .filter(|v| !v.is_empty())
            .ok_or(Cms19Error::EnvNotSet {
                var: KELVIN_DATA_ENV,
            })?;
        Self::load(Path::new(&dir), table, opts, Some(KELVIN_DATA_ENV))
    }

    fn load(
        dir: &Path,
        table: Cms19Table,
        opts: Cms19Options,
        env_var: Option<&'static str>,
    ) -> Result<Self, Cms19Error> {
        let dir = resolve_dir(dir, table, env_var)?;
        let mut grids = Vec::with_capacity(table.files().len());
        let mut checksums = Vec::with_capacity(table.files().len());
        for &file in table.files() {
            let (g, c) = load_file(&dir, file, &opts, env_var)?;
            grids.push(g);
            checksums.push(c);
        }
        Ok(Self {
            table,
            grids,
            checksums,
            opts,
        })
    }

    /// Which EOS this is.
    pub fn table(&self) -> Cms19Table {
        self.table
    }

    /// The options it was loaded with.
    pub fn options(&self) -> Cms19Options {
        self.opts
    }

    /// Path, size and SHA-256 of every file read, for the run header.
    pub fn checksums(&self) -> &[FileChecksum] {
        &self.checksums
    }

    /// The parsed grid of one file, if this EOS read it.
    pub fn grid(&self, file: Cms19File) -> Option<&Cms19Grid> {
        self.table
            .files()
            .iter()
            .position(|f| *f == file)
            .and_then(|k| self.grids.get(k))
    }
}

/// A mixture's interpolated fields before the derived quantities.
struct Mix {
    ln_rho: Dpt,
    s: Dpt,
    u: Dpt,
}

/// Additive-volume mixture of table points with mass fractions `w_i` (Σ w_i = 1), plus a
/// constant mixing entropy: 1/ρ = Σ w_i/ρ_i, s = Σ w_i s_i + s_mix, u = Σ w_i u_i
/// (Chabrier, Mazevet & Soubiran 2019, ApJ 872, 51, Eqs. 8–11). With φ_i = (w_i/ρ_i)ρ the
/// volume fractions, ∂ln ρ = Σ φ_i ∂ln ρ_i.
fn additive_volume(parts: &[(f64, Cms19Point)], s_mix: f64) -> Mix {
    let v: f64 = parts.iter().map(|(w, p)| w * (-p.ln_rho.val).exp()).sum();
    let mut ln_rho = Dpt::constant(-v.ln());
    let mut s = Dpt::constant(s_mix);
    let mut u = Dpt::constant(0.0);
    let add = |acc: &mut Dpt, c: f64, q: Dpt| {
        acc.val += c * q.val;
        acc.d_ln_p += c * q.d_ln_p;
        acc.d_ln_t += c * q.d_ln_t;
    };
    for (w, p) in parts {
        let phi = w * (-p.ln_rho.val).exp() / v;
        ln_rho.d_ln_p += phi * p.ln_rho.d_ln_p;
        ln_rho.d_ln_t += phi * p.ln_rho.d_ln_t;
        add(&mut s, *w, p.s);
        add(&mut u, *w, p.u);
    }
    Mix { ln_rho, s, u }
}

impl Cms19 {
    /// The effective helium fraction of `comp` (Y + Z when metals count as helium).
    fn helium_fraction_of(&self, comp: &Composition) -> Result<f64, EosError> {
        let bad = |reason: String| EosError::Composition {
            eos: self.table.id(),
            x: comp.x,
            y: comp.y,
            z: comp.z,
            reason,
        };
        for v in [comp.x, comp.y, comp.z] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(bad("mass fractions must be finite and in [0, 1]".into()));
            }
        }
        if comp.z > 0.0 && !self.opts.metals_as_helium {
            return Err(bad(
                "Z > 0 with metals_as_helium = false: the tables hold only H and He".into(),
            ));
        }
        let y = if self.opts.metals_as_helium {
            comp.y + comp.z
        } else {
            comp.y
        };
        if y > 1.0 + 1e-12 {
            return Err(bad(format!("Y_eff = {y} exceeds 1")));
        }
        Ok(y.min(1.0))
    }

    fn domain_err(&self, miss: Miss, k: usize, ln_p: f64, ln_t: f64, y: f64) -> EosError {
        let name = self.table.files()[k].file_name();
        let grid = &self.grids[k];
        let reason = match miss {
            Miss::TRange => {
                let (lo, hi) = grid.log10_t_range();
                format!("log10 T outside the range [{lo:.2}, {hi:.2}] of {name}")
            }
            Miss::PRange => {
                let (lo, hi) = grid.log10_p_gpa_range();
                format!(
                    "log10 P outside the range [{lo:.2}, {hi:.2}] GPa (= [{:.2}, {:.2}] in cgs) \
                     of {name}",
                    lo + 10.0,
                    hi + 10.0
                )
            }
            Miss::Masked => format!(
                "the table cell touches a missing or unphysical entry of {name} (masked: \
                 non-finite, log10 rho < -8, chi_rho <= 0 or c_p <= 0)"
            ),
        };
        EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        }
    }

    /// The state at (ln P \[dyn cm⁻²\], ln T \[K\]) for an effective helium fraction `y`
    /// (metals already folded in): the additive-volume mixture for `"cms19"`, the nearest
    /// table (|Y − Y_table| ≤ [`CD21_Y_TOLERANCE`]) for `"cd21"`.
    pub fn eval_pt_y(&self, y: f64, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        let id = self.table.id();
        for (what, value) in [("ln_p", ln_p), ("ln_t", ln_t), ("y", y)] {
            if !value.is_finite() {
                return Err(EosError::InvalidInput {
                    eos: id,
                    what,
                    value,
                });
            }
        }
        if !(0.0..=1.0).contains(&y) {
            return Err(EosError::InvalidInput {
                eos: id,
                what: "y",
                value: y,
            });
        }
        // (grid index, mass fraction) of the components, and the mixing entropy.
        let (parts, s_mix): (Vec<(usize, f64)>, f64) = match self.table {
            Cms19Table::Ivl => (
                [(0usize, 1.0 - y), (1usize, y)]
                    .into_iter()
                    .filter(|(_, w)| *w > 0.0)
                    .collect(),
                mixing_entropy(y),
            ),
            Cms19Table::Cd21 => {
                let mut best: Option<(usize, f64)> = None;
                for (k, f) in self.table.files().iter().enumerate() {
                    let d = (f.helium_fraction() - y).abs();
                    best = match best {
                        Some((_, bd)) if bd <= d => best,
                        _ => Some((k, d)),
                    };
                }
                match best {
                    Some((k, d)) if d <= CD21_Y_TOLERANCE + 1e-9 => (vec![(k, 1.0)], 0.0),
                    _ => {
                        return Err(EosError::Composition {
                            eos: id,
                            x: 1.0 - y,
                            y,
                            z: 0.0,
                            reason: format!(
                                "cd21 tables exist for Y = 0.275, 0.292, 0.297 only and are \
                                 used within |dY| <= {CD21_Y_TOLERANCE} (no interpolation in Y)"
                            ),
                        })
                    }
                }
            }
        };
        let mut points = Vec::with_capacity(parts.len());
        for &(k, w) in &parts {
            let p = self.grids[k]
                .eval(ln_p, ln_t)
                .map_err(|m| self.domain_err(m, k, ln_p, ln_t, y))?;
            points.push((w, p));
        }
        let mix = additive_volume(&points, s_mix);
        let grad_ad = self.grad_ad(&parts, &mix, ln_p, ln_t, y)?;
        self.finish(mix, grad_ad, ln_p, ln_t, y)
    }

    /// ∇_ad = −(∂s/∂ln P)_T / (∂s/∂ln T)_P of the mixture at a point, or `None` outside the
    /// usable table or where c_p ≤ 0.
    fn grad_ad_value(&self, parts: &[(usize, f64)], ln_p: f64, ln_t: f64) -> Option<f64> {
        let (mut s_p, mut s_t) = (0.0, 0.0);
        for &(k, w) in parts {
            let s = self.grids[k].eval_s(ln_p, ln_t).ok()?;
            s_p += w * s.d_ln_p;
            s_t += w * s.d_ln_t;
        }
        (s_t > 0.0).then_some(-s_p / s_t)
    }

    /// ∇_ad from the mixture's entropy derivatives (the mixing entropy is constant):
    /// (∂s/∂ln P)_T dln P + (∂s/∂ln T)_P dln T = 0 ⇒ ∇_ad = −(∂s/∂ln P)_T/(∂s/∂ln T)_P.
    /// Its partials need second derivatives of the ln s interpolant, which `Grid2` does not
    /// give: they are central differences of ∇_ad with step [`GRAD_AD_FD_STEP`] (one-sided
    /// at a table edge).
    fn grad_ad(
        &self,
        parts: &[(usize, f64)],
        mix: &Mix,
        ln_p: f64,
        ln_t: f64,
        y: f64,
    ) -> Result<Dpt, EosError> {
        let fail = |reason: String| EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        };
        let st = mix.s.d_ln_t;
        if !(st > 0.0 && st.is_finite()) {
            return Err(fail(format!("interpolated c_p = {st} is not positive")));
        }
        let val = -mix.s.d_ln_p / st;
        let h = GRAD_AD_FD_STEP;
        let diff = |plus: Option<f64>, minus: Option<f64>| match (plus, minus) {
            (Some(a), Some(b)) => Some((a - b) / (2.0 * h)),
            (Some(a), None) => Some((a - val) / h),
            (None, Some(b)) => Some((val - b) / h),
            (None, None) => None,
        };
        let d_ln_p = diff(
            self.grad_ad_value(parts, ln_p + h, ln_t),
            self.grad_ad_value(parts, ln_p - h, ln_t),
        )
        .ok_or_else(|| fail("no neighbour in ln P to differentiate grad_ad".into()))?;
        let d_ln_t = diff(
            self.grad_ad_value(parts, ln_p, ln_t + h),
            self.grad_ad_value(parts, ln_p, ln_t - h),
        )
        .ok_or_else(|| fail("no neighbour in ln T to differentiate grad_ad".into()))?;
        Ok(Dpt {
            val,
            d_ln_p,
            d_ln_t,
        })
    }

    /// Derived quantities from the interpolated fields.
    ///
    /// χ_ρ = 1/(∂ln ρ/∂ln P)_T, χ_T = −(∂ln ρ/∂ln T)_P/(∂ln ρ/∂ln P)_T; c_p = (∂s/∂ln T)_P;
    /// Γ₁ = χ_ρ/(1 − χ_T ∇_ad); c_v = c_p χ_ρ/Γ₁ (Cox & Giuli 1968, §9.14–9.15).
    /// μ = ρ k_B T/(P m_u) is the *ideal-gas estimate* (the tables give no particle numbers):
    /// exact for an ideal gas, meaningless once the gas is dense or degenerate.
    fn finish(
        &self,
        m: Mix,
        grad_ad: Dpt,
        ln_p: f64,
        ln_t: f64,
        y: f64,
    ) -> Result<EosState, EosError> {
        let fail = |reason: String| EosError::OutOfDomain {
            eos: self.table.id(),
            log10_p: ln_p / std::f64::consts::LN_10,
            log10_t: ln_t / std::f64::consts::LN_10,
            y,
            reason,
        };
        let dp = m.ln_rho.d_ln_p;
        if !(dp > 0.0 && dp.is_finite()) {
            return Err(fail(format!(
                "interpolated (d ln rho / d ln P)_T = {dp} is not positive"
            )));
        }
        let chi_rho = 1.0 / dp;
        let chi_t = -m.ln_rho.d_ln_t / dp;
        let cp = m.s.d_ln_t;
        let gamma1 = chi_rho / (1.0 - chi_t * grad_ad.val);
        let cv = cp * chi_rho / gamma1;
        let mu = (m.ln_rho.val + ln_t - ln_p).exp() * K_BOLTZMANN_CGS / M_U_CGS;
        let state = EosState {
            ln_p,
            ln_t,
            ln_rho: m.ln_rho,
            s: m.s,
            u: m.u,
            grad_ad,
            chi_rho,
            chi_t,
            cp,
            cv,
            gamma1,
            mu,
            frac_table: 1.0,
        };
        let all = [
            state.ln_rho.val,
            state.ln_rho.d_ln_p,
            state.ln_rho.d_ln_t,
            state.s.val,
            state.s.d_ln_p,
            state.s.d_ln_t,
            state.u.val,
            state.u.d_ln_p,
            state.u.d_ln_t,
            grad_ad.val,
            grad_ad.d_ln_p,
            grad_ad.d_ln_t,
            chi_t,
            gamma1,
            cv,
            mu,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(fail("non-finite result".into()));
        }
        Ok(state)
    }
}

impl Eos for Cms19 {
    fn id(&self) -> &'static str {
        self.table.id()
    }

    fn eval_pt(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        let y = self.helium_fraction_of(comp)?;
        self.eval_pt_y(y, ln_p, ln_t)
    }
}
