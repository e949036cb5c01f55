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

mod error;
mod grid;
mod load;
mod mixture;
mod parse;

pub use error::Cms19Error;
pub use grid::{Cms19Grid, Cms19Point};
pub use mixture::mixing_entropy;

use kelvin_api::{Composition, Eos, EosError, EosState};
use std::path::PathBuf;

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

impl Eos for Cms19 {
    fn id(&self) -> &'static str {
        self.table.id()
    }

    fn eval_pt(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError> {
        let y = self.helium_fraction_of(comp)?;
        self.eval_pt_y(y, ln_p, ln_t)
    }
}
