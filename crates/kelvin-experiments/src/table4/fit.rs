//! CR16 §4.1 and Table 4: the quadratic fit of the envelope's radius contribution.
//!
//! Chen & Rogers (2016), ApJ 831, 180, §4.1, Eq. (5) (`eq:Rpfit`, the fifth numbered equation of
//! the LaTeX source):
//!
//! $$\log_{10}\left(\frac{R_p - R_{\rm core}}{R_\oplus}\right) = c_0 + \sum_{i=1}^{4} c_i x_i
//!   + \sum_{i=1}^{4}\sum_{j\ge i}^{4} c_{ij} x_i x_j,$$
//!
//! with $x_1 = \log_{10}(M_p/M_\oplus)$, $x_2 = \log_{10}(f_{\rm env}/0.05)$,
//! $x_3 = \log_{10}(F_p/F_\oplus)$, $x_4 = \log_{10}(t/5\,{\rm Gyr})$, valid for
//! $10^{-4} \le f_{\rm env} \le 0.2$, $1 \le M_p/M_\oplus \le 20$, $4 \le F_p/F_\oplus \le 400$
//! and $0.1 \le t/{\rm Gyr} \le 10$. The core radius is $R_{\rm core} \approx 0.97\,M_{\rm core}^{0.28}$
//! (rocky) or $1.27\,M_{\rm core}^{0.27}$ (ice–rock), Earth units, with
//! $M_{\rm core} = (1 - f_{\rm env}) M_p$ (CR16 Table 4, last row).
//!
//! This module reads the published coefficients, evaluates the fit, refits it by linear least
//! squares (Householder QR of the design matrix, no normal equations) to any set of
//! (mass, f_env, flux, age, radius) samples, and compares two fits coefficient by coefficient.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Number of fit parameters of CR16 Eq. (5): 1 constant, 4 linear and 10 quadratic terms.
pub const N_PARAMS: usize = 15;

/// Number of regressors (parameters other than the constant), the `p` of the adjusted R².
pub const N_REGRESSORS: usize = N_PARAMS - 1;

/// Coefficient names in the paper's order (CR16 Table 4, top to bottom), as in the reference CSV.
pub const COEFFICIENT_NAMES: [&str; N_PARAMS] = [
    "c_0", "c_1", "c_2", "c_3", "c_4", "c_12", "c_13", "c_14", "c_23", "c_24", "c_34", "c_11",
    "c_22", "c_33", "c_44",
];

/// Lower bound of the validity range in planet mass [M⊕] (CR16 §4.1).
pub const MASS_MIN_MEARTH: f64 = 1.0;
/// Upper bound of the validity range in planet mass [M⊕] (CR16 §4.1).
pub const MASS_MAX_MEARTH: f64 = 20.0;
/// Lower bound of the validity range in envelope mass fraction (CR16 §4.1).
pub const F_ENV_MIN: f64 = 1e-4;
/// Upper bound of the validity range in envelope mass fraction (CR16 §4.1).
pub const F_ENV_MAX: f64 = 0.2;
/// Lower bound of the validity range in bolometric flux [F⊕] (CR16 §4.1).
pub const FLUX_MIN_FEARTH: f64 = 4.0;
/// Upper bound of the validity range in bolometric flux [F⊕] (CR16 §4.1).
pub const FLUX_MAX_FEARTH: f64 = 400.0;
/// Lower bound of the validity range in age \[Gyr\] (CR16 §4.1: 100 Myr).
pub const AGE_MIN_GYR: f64 = 0.1;
/// Upper bound of the validity range in age \[Gyr\] (CR16 §4.1).
pub const AGE_MAX_GYR: f64 = 10.0;

/// Relative slack on the validity bounds, so that a bound reached through a round trip in
/// floating point (e.g. `10f64.powf(0.2f64.log10())`) still counts as inside. Not a clamp:
/// values are used as given.
pub const RANGE_REL_TOL: f64 = 1e-9;

/// Reference envelope fraction of x₂ (CR16 Eq. 5).
pub const F_ENV_PIVOT: f64 = 0.05;
/// Reference age of x₄ \[Gyr\] (CR16 Eq. 5).
pub const AGE_PIVOT_GYR: f64 = 5.0;

/// A column is declared collinear with the previous ones when the part of it orthogonal to
/// them is smaller than this fraction of its norm (sine of the angle to their span).
pub const SINGULAR_REL_TOL: f64 = 1e-10;

/// Errors of the Table 4 reader and of the fit.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FitError {
    /// The coefficient file could not be read.
    #[error("cannot read Table 4 coefficients {path}: {source}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A line of the coefficient file is malformed.
    #[error("{path}:{line}: {reason}")]
    Parse {
        /// Path (or label of the text).
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A required row is absent from the coefficient file.
    #[error("{path}: row `{row}` is missing")]
    MissingRow {
        /// Path (or label of the text).
        path: PathBuf,
        /// Row name (first column).
        row: String,
    },
    /// A sample has a non-finite field.
    #[error("fit sample {index}: {field} = {value} is not finite")]
    NonFiniteSample {
        /// 0-based index in the input slice.
        index: usize,
        /// Field name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The samples mix rocky and ice–rock cores (CR16 fits each kind separately).
    #[error("fit sample {index} has core {found:?}, but sample 0 has {expected:?}")]
    MixedCoreKinds {
        /// 0-based index of the first offending sample.
        index: usize,
        /// Core kind of sample 0.
        expected: CoreKindForFit,
        /// Core kind of the offending sample.
        found: CoreKindForFit,
    },
    /// Fewer usable samples than parameters (or exactly as many: no residual degree of freedom).
    #[error(
        "too few usable samples: {n_used} after dropping {n_dropped} (need more than {n_params})"
    )]
    TooFewSamples {
        /// Samples inside the validity range with R_p > R_core.
        n_used: usize,
        /// Samples dropped.
        n_dropped: usize,
        /// Number of parameters.
        n_params: usize,
    },
    /// The design matrix is rank deficient: a term is a combination of the previous ones.
    #[error("singular design matrix: column {column} ({name}) is collinear with earlier columns (relative residual norm {relative_norm:e})")]
    Singular {
        /// 0-based column (parameter) index.
        column: usize,
        /// Coefficient name.
        name: &'static str,
        /// Norm of the column's component orthogonal to the earlier columns, over its norm.
        relative_norm: f64,
    },
    /// An input of a checked evaluation is outside the validity range.
    #[error("{argument} = {value} is outside the CR16 Table 4 validity range [{min}, {max}]")]
    OutOfRange {
        /// Argument name.
        argument: &'static str,
        /// Its value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
}

/// Core composition of the fit (CR16 Table 4 columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CoreKindForFit {
    /// Earth-like rocky core: R_core ≈ 0.97 M_core^0.28 (CR16 Table 4).
    Rocky,
    /// Ice–rock core: R_core ≈ 1.27 M_core^0.27 (CR16 Table 4).
    IceRock,
}

impl CoreKindForFit {
    /// Prefactor and exponent of the core radius law R_core = a M_core^b [R⊕, M⊕]
    /// (CR16 Table 4, row R_core).
    pub fn radius_law(self) -> (f64, f64) {
        match self {
            Self::Rocky => (0.97, 0.28),
            Self::IceRock => (1.27, 0.27),
        }
    }

    /// Core radius [R⊕] of a planet of total mass `mass_mearth` [M⊕] and envelope fraction
    /// `f_env`: R_core = a ((1 − f_env) M_p)^b (CR16 Table 4, row R_core; §4.1).
    pub fn core_radius_rearth(self, mass_mearth: f64, f_env: f64) -> f64 {
        let (a, b) = self.radius_law();
        a * ((1.0 - f_env) * mass_mearth).powf(b)
    }

    /// Short label ("rocky", "icerock"), as in the reference CSV header.
    pub fn label(self) -> &'static str {
        match self {
            Self::Rocky => "rocky",
            Self::IceRock => "icerock",
        }
    }
}

/// The 15 coefficients of CR16 Eq. (5) in the paper's order
/// c0, c1, c2, c3, c4, c12, c13, c14, c23, c24, c34, c11, c22, c33, c44 (see [`COEFFICIENT_NAMES`]);
/// the same layout holds their 1σ errors. Dimensionless (dex per dex^k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table4Coefficients {
    /// Values in the paper's order.
    pub values: [f64; N_PARAMS],
}

impl Table4Coefficients {
    /// Value of the coefficient called `name` (e.g. `"c_13"`), if there is one.
    pub fn get(&self, name: &str) -> Option<f64> {
        COEFFICIENT_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|k| self.values[k])
    }
}

/// One column pair of CR16 Table 4: coefficients, their 1σ errors, adjusted R², rms, core law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table4 {
    /// Core kind of the column.
    pub core: CoreKindForFit,
    /// Best-fit coefficients.
    pub coefficients: Table4Coefficients,
    /// Their published 1σ errors.
    pub errors: Table4Coefficients,
    /// Adjusted R² of the published fit.
    pub adjusted_r_squared: f64,
    /// Root-mean-square residual of the published fit \[dex\].
    pub rms_dex: f64,
    /// Prefactor a of R_core ≈ a M_core^b [R⊕] as printed in the table.
    pub core_prefactor_rearth: f64,
    /// Exponent b of R_core ≈ a M_core^b as printed in the table.
    pub core_exponent: f64,
}

/// Reads CR16 Table 4 from a CSV with header `coefficient,rocky,rocky_err,icerock,icerock_err`
/// and rows `c_0`…`c_44`, `adjusted $R^2` (`$` signs optional), `rms error`, `R_core` (as in
/// `reference/table4_fit_coefficients.csv`). Returns (rocky, ice–rock).
pub fn read_table4(path: &Path) -> Result<(Table4, Table4), FitError> {
    let text = std::fs::read_to_string(path).map_err(|source| FitError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_table4(&text, path)
}

/// Columns of the Table 4 CSV.
const HEADER: [&str; 5] = [
    "coefficient",
    "rocky",
    "rocky_err",
    "icerock",
    "icerock_err",
];

/// Parses the text of a Table 4 CSV (format of [`read_table4`]); `source` names it in errors.
pub fn parse_table4(text: &str, source: &Path) -> Result<(Table4, Table4), FitError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (hline, header) = lines
        .next()
        .ok_or_else(|| parse_err(source, 1, "empty file (expected a header)".into()))?;
    let hfields: Vec<&str> = header.split(',').map(str::trim).collect();
    if hfields != HEADER {
        return Err(parse_err(
            source,
            hline,
            format!("header is `{header}`, expected `{}`", HEADER.join(",")),
        ));
    }
    let mut rows = Table4Rows::default();
    for (line, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        if f.len() != HEADER.len() {
            return Err(parse_err(
                source,
                line,
                format!("{} fields, expected {}", f.len(), HEADER.len()),
            ));
        }
        rows.read(source, line, &f)?;
    }
    rows.finish(source)
}

fn parse_err(source: &Path, line: usize, reason: String) -> FitError {
    FitError::Parse {
        path: source.to_path_buf(),
        line,
        reason,
    }
}

/// A finite number of a cell.
fn finite_cell(source: &Path, line: usize, row: &str, col: &str, s: &str) -> Result<f64, FitError> {
    let v: f64 = s.parse().map_err(|_| {
        parse_err(
            source,
            line,
            format!("row `{row}`, column `{col}`: `{s}` is not a number"),
        )
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(parse_err(
            source,
            line,
            format!("row `{row}`, column `{col}`: `{s}` is not finite"),
        ))
    }
}

/// The rows of Table 4 read so far.
#[derive(Default)]
struct Table4Rows {
    /// [rocky, rocky_err, icerock, icerock_err] per coefficient.
    coef: [Option<[f64; 4]>; N_PARAMS],
    adj_r2: Option<(f64, f64)>,
    rms: Option<(f64, f64)>,
    core_law: Option<((f64, f64), (f64, f64))>,
}

impl Table4Rows {
    /// Reads one row (its fields `f`, at `line`).
    fn read(&mut self, source: &Path, line: usize, f: &[&str]) -> Result<(), FitError> {
        let num = |row: &str, col: &str, s: &str| finite_cell(source, line, row, col, s);
        let row = f[0];
        let dup = || parse_err(source, line, format!("row `{row}` appears twice"));
        if let Some(k) = COEFFICIENT_NAMES.iter().position(|n| *n == row) {
            if self.coef[k].is_some() {
                return Err(dup());
            }
            let mut v = [0.0; 4];
            for (c, slot) in v.iter_mut().enumerate() {
                *slot = num(row, HEADER[c + 1], f[c + 1])?;
            }
            if v[1] < 0.0 || v[3] < 0.0 {
                return Err(parse_err(
                    source,
                    line,
                    format!("row `{row}`: negative error"),
                ));
            }
            self.coef[k] = Some(v);
        } else if row.replace('$', "") == "adjusted R^2" {
            if self.adj_r2.is_some() {
                return Err(dup());
            }
            self.adj_r2 = Some((num(row, "rocky", f[1])?, num(row, "icerock", f[3])?));
        } else if row == "rms error" {
            if self.rms.is_some() {
                return Err(dup());
            }
            self.rms = Some((num(row, "rocky", f[1])?, num(row, "icerock", f[3])?));
        } else if row == "R_core" {
            if self.core_law.is_some() {
                return Err(dup());
            }
            let law = |what: &str, s: &str| {
                parse_core_law(s).ok_or_else(|| {
                    parse_err(
                        source,
                        line,
                        format!(
                            "{what} core law `{s}` is not `\\approx<a>M_{{\\rm core}}^{{<b>}}`"
                        ),
                    )
                })
            };
            let r = law("rocky", f[1])?;
            let i = law("icerock", f[3])?;
            self.core_law = Some((r, i));
        } else {
            return Err(parse_err(source, line, format!("unknown row `{row}`")));
        }
        Ok(())
    }

    /// The two tables (rocky, ice–rock), or the first missing row.
    fn finish(self, source: &Path) -> Result<(Table4, Table4), FitError> {
        let missing = |row: &str| FitError::MissingRow {
            path: source.to_path_buf(),
            row: row.to_string(),
        };
        let mut values = [[0.0; N_PARAMS]; 4];
        for (k, c) in self.coef.iter().enumerate() {
            let v = c.ok_or_else(|| missing(COEFFICIENT_NAMES[k]))?;
            for (col, arr) in values.iter_mut().enumerate() {
                arr[k] = v[col];
            }
        }
        let adj_r2 = self.adj_r2.ok_or_else(|| missing("adjusted $R^2"))?;
        let rms = self.rms.ok_or_else(|| missing("rms error"))?;
        let core_law = self.core_law.ok_or_else(|| missing("R_core"))?;
        let make =
            |core, c: [f64; N_PARAMS], e: [f64; N_PARAMS], r2, rms_dex, law: (f64, f64)| Table4 {
                core,
                coefficients: Table4Coefficients { values: c },
                errors: Table4Coefficients { values: e },
                adjusted_r_squared: r2,
                rms_dex,
                core_prefactor_rearth: law.0,
                core_exponent: law.1,
            };
        Ok((
            make(
                CoreKindForFit::Rocky,
                values[0],
                values[1],
                adj_r2.0,
                rms.0,
                core_law.0,
            ),
            make(
                CoreKindForFit::IceRock,
                values[2],
                values[3],
                adj_r2.1,
                rms.1,
                core_law.1,
            ),
        ))
    }
}

/// Parses `\approx0.97M_{\rm core}^{0.28}` into (0.97, 0.28).
fn parse_core_law(s: &str) -> Option<(f64, f64)> {
    let rest = s.trim().strip_prefix("\\approx").unwrap_or(s.trim());
    let m = rest.find('M')?;
    let a: f64 = rest[..m].trim().parse().ok()?;
    let caret = rest.find("^{")?;
    let tail = &rest[caret + 2..];
    let close = tail.find('}')?;
    let b: f64 = tail[..close].trim().parse().ok()?;
    (a.is_finite() && b.is_finite()).then_some((a, b))
}

/// The regressors of CR16 Eq. (5) in the paper's coefficient order:
/// [1, x1, x2, x3, x4, x1x2, x1x3, x1x4, x2x3, x2x4, x3x4, x1², x2², x3², x4²], with
/// x1 = log10(M_p/M⊕), x2 = log10(f_env/0.05), x3 = log10(F_p/F⊕), x4 = log10(t/5 Gyr).
/// No range check; non-positive inputs give NaN entries.
pub fn design_row(mass_mearth: f64, f_env: f64, flux_fearth: f64, age_gyr: f64) -> [f64; 15] {
    let x1 = mass_mearth.log10();
    let x2 = (f_env / F_ENV_PIVOT).log10();
    let x3 = flux_fearth.log10();
    let x4 = (age_gyr / AGE_PIVOT_GYR).log10();
    [
        1.0,
        x1,
        x2,
        x3,
        x4,
        x1 * x2,
        x1 * x3,
        x1 * x4,
        x2 * x3,
        x2 * x4,
        x3 * x4,
        x1 * x1,
        x2 * x2,
        x3 * x3,
        x4 * x4,
    ]
}

/// log10((R_p − R_core)/R⊕) of CR16 Eq. (5): the dot product of the coefficients with
/// [`design_row`]. No range check.
pub fn log10_envelope_radius_rearth(
    coeffs: &Table4Coefficients,
    mass_mearth: f64,
    f_env: f64,
    flux_fearth: f64,
    age_gyr: f64,
) -> f64 {
    design_row(mass_mearth, f_env, flux_fearth, age_gyr)
        .iter()
        .zip(coeffs.values.iter())
        .map(|(x, c)| x * c)
        .sum()
}

/// Planet radius [R⊕] from CR16 Eq. (5): R_p = R_core + 10^poly, with R_core from
/// [`CoreKindForFit::core_radius_rearth`] (CR16 Table 4). Inputs: total mass [M⊕], envelope
/// mass fraction, flux [F⊕], age \[Gyr\]. No range check: outside the validity range this
/// extrapolates (the paper warns against it); use [`predict_radius_checked`] to refuse.
pub fn predict_radius_rearth(
    coeffs: &Table4Coefficients,
    core: CoreKindForFit,
    mass_mearth: f64,
    f_env: f64,
    flux_fearth: f64,
    age_gyr: f64,
) -> f64 {
    core.core_radius_rearth(mass_mearth, f_env)
        + 10f64.powf(log10_envelope_radius_rearth(
            coeffs,
            mass_mearth,
            f_env,
            flux_fearth,
            age_gyr,
        ))
}

/// [`predict_radius_rearth`] after checking every input against the CR16 §4.1 validity range.
pub fn predict_radius_checked(
    coeffs: &Table4Coefficients,
    core: CoreKindForFit,
    mass_mearth: f64,
    f_env: f64,
    flux_fearth: f64,
    age_gyr: f64,
) -> Result<f64, FitError> {
    check_validity(mass_mearth, f_env, flux_fearth, age_gyr)?;
    Ok(predict_radius_rearth(
        coeffs,
        core,
        mass_mearth,
        f_env,
        flux_fearth,
        age_gyr,
    ))
}

/// Checks (mass [M⊕], f_env, flux [F⊕], age \[Gyr\]) against the CR16 §4.1 validity range
/// (bounds inclusive, with relative slack [`RANGE_REL_TOL`]); the error names the first
/// offending argument.
pub fn check_validity(
    mass_mearth: f64,
    f_env: f64,
    flux_fearth: f64,
    age_gyr: f64,
) -> Result<(), FitError> {
    let checks = [
        ("mass_mearth", mass_mearth, MASS_MIN_MEARTH, MASS_MAX_MEARTH),
        ("f_env", f_env, F_ENV_MIN, F_ENV_MAX),
        ("flux_fearth", flux_fearth, FLUX_MIN_FEARTH, FLUX_MAX_FEARTH),
        ("age_gyr", age_gyr, AGE_MIN_GYR, AGE_MAX_GYR),
    ];
    for (argument, value, min, max) in checks {
        let inside = value >= min * (1.0 - RANGE_REL_TOL) && value <= max * (1.0 + RANGE_REL_TOL);
        if !inside {
            return Err(FitError::OutOfRange {
                argument,
                value,
                min,
                max,
            });
        }
    }
    Ok(())
}

/// One planet for the fit: inputs of CR16 Eq. (5) and the radius to fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSample {
    /// Total planet mass [M⊕].
    pub mass_mearth: f64,
    /// Envelope mass fraction.
    pub f_env: f64,
    /// Bolometric flux received [F⊕].
    pub flux_fearth: f64,
    /// Age \[Gyr\].
    pub age_gyr: f64,
    /// Planet radius [R⊕].
    pub radius_rearth: f64,
    /// Core kind (sets R_core).
    pub core: CoreKindForFit,
    /// The planet's own core radius [R⊕], when known (the run's `planet.core_radius`);
    /// `None`: CR16's R_core law of [`CoreKindForFit::core_radius_rearth`].
    pub core_radius_rearth: Option<f64>,
}

/// A least-squares fit of CR16 Eq. (5).
#[derive(Debug, Clone, PartialEq)]
pub struct FitResult {
    /// Core kind of the samples.
    pub core: CoreKindForFit,
    /// Best-fit coefficients.
    pub coefficients: Table4Coefficients,
    /// Standard errors: sqrt of the diagonal of σ² (XᵀX)⁻¹, σ² = RSS/(n − 15).
    pub std_errors: Table4Coefficients,
    /// Root-mean-square residual sqrt(RSS/n) \[dex\].
    pub rms_dex: f64,
    /// Residual standard error σ = sqrt(RSS/(n − 15)) \[dex\].
    pub residual_sigma_dex: f64,
    /// Coefficient of determination 1 − RSS/TSS.
    pub r_squared: f64,
    /// Adjusted R²: 1 − (1 − R²)(n − 1)/(n − p − 1), p = 14 regressors.
    pub adjusted_r_squared: f64,
    /// Samples used.
    pub n_used: usize,
    /// Samples dropped because outside the validity range.
    pub n_dropped_out_of_range: usize,
    /// Samples dropped because R_p ≤ R_core (log undefined).
    pub n_dropped_below_core: usize,
}

impl FitResult {
    /// Total samples dropped.
    pub fn n_dropped(&self) -> usize {
        self.n_dropped_out_of_range + self.n_dropped_below_core
    }
}

/// Fits CR16 Eq. (5) by linear least squares to `samples`, all of one core kind.
///
/// Samples outside the §4.1 validity range or with R_p ≤ R_core are dropped and counted.
/// Any non-finite field is an error (not a drop). The design matrix is factored by Householder
/// QR, so conditioning is that of X, not of XᵀX. Errors: [`FitError::NonFiniteSample`],
/// [`FitError::MixedCoreKinds`], [`FitError::TooFewSamples`] (n ≤ 15), [`FitError::Singular`].
pub fn fit(samples: &[FitSample]) -> Result<FitResult, FitError> {
    let core = samples.first().map_or(CoreKindForFit::Rocky, |s| s.core);
    let mut rows: Vec<[f64; N_PARAMS]> = Vec::with_capacity(samples.len());
    let mut y: Vec<f64> = Vec::with_capacity(samples.len());
    let mut n_out = 0;
    let mut n_below = 0;
    for (index, s) in samples.iter().enumerate() {
        for (field, value) in [
            ("mass_mearth", s.mass_mearth),
            ("f_env", s.f_env),
            ("flux_fearth", s.flux_fearth),
            ("age_gyr", s.age_gyr),
            ("radius_rearth", s.radius_rearth),
        ] {
            if !value.is_finite() {
                return Err(FitError::NonFiniteSample {
                    index,
                    field,
                    value,
                });
            }
        }
        if s.core != core {
            return Err(FitError::MixedCoreKinds {
                index,
                expected: core,
                found: s.core,
            });
        }
        if check_validity(s.mass_mearth, s.f_env, s.flux_fearth, s.age_gyr).is_err() {
            n_out += 1;
            continue;
        }
        // R_env = R_p − R_core (CR16 §4.1), with the planet's own core where it is known.
        let r_core = s
            .core_radius_rearth
            .unwrap_or_else(|| core.core_radius_rearth(s.mass_mearth, s.f_env));
        let r_env = s.radius_rearth - r_core;
        if r_env <= 0.0 {
            n_below += 1;
            continue;
        }
        rows.push(design_row(s.mass_mearth, s.f_env, s.flux_fearth, s.age_gyr));
        y.push(r_env.log10());
    }
    let n = rows.len();
    if n <= N_PARAMS {
        return Err(FitError::TooFewSamples {
            n_used: n,
            n_dropped: n_out + n_below,
            n_params: N_PARAMS,
        });
    }

    let ls = least_squares_qr(&rows, &y)?;
    let beta = ls.beta;
    let rss: f64 = rows
        .iter()
        .zip(y.iter())
        .map(|(row, yi)| {
            let pred: f64 = row.iter().zip(beta.iter()).map(|(x, b)| x * b).sum();
            (yi - pred).powi(2)
        })
        .sum();
    let n_f = n as f64;
    let mean = y.iter().sum::<f64>() / n_f;
    let tss: f64 = y.iter().map(|yi| (yi - mean).powi(2)).sum();
    let sigma2 = rss / (n - N_PARAMS) as f64;
    let mut se = [0.0; N_PARAMS];
    for (k, s) in se.iter_mut().enumerate() {
        *s = (sigma2 * ls.xtx_inv_diag[k]).sqrt();
    }
    let r_squared = 1.0 - rss / tss;
    let adjusted_r_squared =
        1.0 - (1.0 - r_squared) * (n_f - 1.0) / (n_f - N_REGRESSORS as f64 - 1.0);
    Ok(FitResult {
        core,
        coefficients: Table4Coefficients { values: beta },
        std_errors: Table4Coefficients { values: se },
        rms_dex: (rss / n_f).sqrt(),
        residual_sigma_dex: sigma2.sqrt(),
        r_squared,
        adjusted_r_squared,
        n_used: n,
        n_dropped_out_of_range: n_out,
        n_dropped_below_core: n_below,
    })
}

/// Least-squares solution and diag((XᵀX)⁻¹).
struct LeastSquares {
    beta: [f64; N_PARAMS],
    xtx_inv_diag: [f64; N_PARAMS],
}

/// Householder QR of the n×15 design matrix X (n > 15): X = Q R, β = R⁻¹ (Qᵀy)[..15],
/// (XᵀX)⁻¹ = R⁻¹ R⁻ᵀ (Golub & Van Loan, Matrix Computations, 4th ed., §5.2.2 and §5.3.3).
fn least_squares_qr(rows: &[[f64; N_PARAMS]], y: &[f64]) -> Result<LeastSquares, FitError> {
    let p = N_PARAMS;
    // Column-major copy of X, and of y (transformed to Qᵀy in place).
    let mut a: Vec<Vec<f64>> = (0..p)
        .map(|j| rows.iter().map(|r| r[j]).collect())
        .collect();
    let col_norm: Vec<f64> = a.iter().map(|c| norm2(c)).collect();
    let mut qty = y.to_vec();
    let mut r = [[0.0; N_PARAMS]; N_PARAMS];
    for k in 0..p {
        // Householder vector v zeroing a[k][k+1..n].
        let alpha_norm = norm2(&a[k][k..]);
        let relative_norm = if col_norm[k] > 0.0 {
            alpha_norm / col_norm[k]
        } else {
            0.0
        };
        if relative_norm <= SINGULAR_REL_TOL || !relative_norm.is_finite() {
            return Err(FitError::Singular {
                column: k,
                name: COEFFICIENT_NAMES[k],
                relative_norm,
            });
        }
        let alpha = if a[k][k] > 0.0 {
            -alpha_norm
        } else {
            alpha_norm
        };
        let mut v: Vec<f64> = a[k][k..].to_vec();
        v[0] -= alpha;
        let vtv: f64 = v.iter().map(|x| x * x).sum();
        // Apply H = I − 2 v vᵀ / vᵀv to the remaining columns and to y.
        let reflect = |col: &mut [f64]| {
            let dot: f64 = v.iter().zip(col.iter()).map(|(vi, ci)| vi * ci).sum();
            let s = 2.0 * dot / vtv;
            for (ci, vi) in col.iter_mut().zip(v.iter()) {
                *ci -= s * vi;
            }
        };
        r[k][k] = alpha;
        for j in (k + 1)..p {
            reflect(&mut a[j][k..]);
            r[k][j] = a[j][k];
        }
        reflect(&mut qty[k..]);
    }
    // Back substitution R β = (Qᵀy)[..p].
    let mut beta = [0.0; N_PARAMS];
    for i in (0..p).rev() {
        let s: f64 = ((i + 1)..p).map(|j| r[i][j] * beta[j]).sum();
        beta[i] = (qty[i] - s) / r[i][i];
    }
    // Columns of R⁻¹ (upper triangular): R · col_j = e_j, by back substitution.
    let mut rinv_cols = [[0.0; N_PARAMS]; N_PARAMS];
    for (j, col) in rinv_cols.iter_mut().enumerate() {
        for i in (0..=j).rev() {
            let rhs = if i == j { 1.0 } else { 0.0 };
            let s: f64 = ((i + 1)..=j).map(|m| r[i][m] * col[m]).sum();
            col[i] = (rhs - s) / r[i][i];
        }
    }
    // diag(R⁻¹ R⁻ᵀ)_i = Σ_j (R⁻¹)_ij².
    let mut xtx_inv_diag = [0.0; N_PARAMS];
    for (i, d) in xtx_inv_diag.iter_mut().enumerate() {
        *d = rinv_cols.iter().map(|col| col[i].powi(2)).sum();
    }
    Ok(LeastSquares { beta, xtx_inv_diag })
}

/// Euclidean norm, scaled against overflow.
fn norm2(x: &[f64]) -> f64 {
    let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    scale * x.iter().map(|v| (v / scale).powi(2)).sum::<f64>().sqrt()
}

/// One coefficient of our fit against the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoefficientComparison {
    /// Coefficient name (`c_0` … `c_44`).
    pub name: &'static str,
    /// The paper's value (CR16 Table 4).
    pub paper: f64,
    /// The paper's 1σ error.
    pub paper_err: f64,
    /// Our value.
    pub ours: f64,
    /// Our standard error.
    pub ours_err: f64,
    /// (ours − paper) / sqrt(σ_ours² + σ_paper²); 0 if both the difference and σ vanish,
    /// ±∞ if only σ does.
    pub delta_over_sigma: f64,
    /// |Δ/σ| ≤ 3.
    pub within_3_sigma: bool,
}

/// Compares our fit with a column of CR16 Table 4, coefficient by coefficient, in units of the
/// combined standard error sqrt(σ_ours² + σ_paper²).
pub fn compare(ours: &FitResult, paper: &Table4) -> Vec<CoefficientComparison> {
    (0..N_PARAMS)
        .map(|k| {
            let o = ours.coefficients.values[k];
            let oe = ours.std_errors.values[k];
            let pv = paper.coefficients.values[k];
            let pe = paper.errors.values[k];
            let sigma = oe.hypot(pe);
            let diff = o - pv;
            let d = if sigma > 0.0 {
                diff / sigma
            } else if diff == 0.0 {
                0.0
            } else {
                diff.signum() * f64::INFINITY
            };
            CoefficientComparison {
                name: COEFFICIENT_NAMES[k],
                paper: pv,
                paper_err: pe,
                ours: o,
                ours_err: oe,
                delta_over_sigma: d,
                within_3_sigma: d.abs() <= 3.0,
            }
        })
        .collect()
}

/// A Markdown side-by-side table of our fit against CR16 Table 4: one row per coefficient
/// (name, paper ± err, kelvin ± err, Δ/σ, within 3σ), then rms \[dex\], adjusted R² and sample
/// counts.
pub fn comparison_markdown(ours: &FitResult, paper: &Table4) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "CR16 Table 4 ({} core) vs kelvin fit (n = {}, dropped {}: {} out of range, {} with R_p ≤ R_core)\n",
        paper.core.label(),
        ours.n_used,
        ours.n_dropped(),
        ours.n_dropped_out_of_range,
        ours.n_dropped_below_core
    );
    let _ = writeln!(s, "| coefficient | CR16 | kelvin | Δ/σ | within 3σ |");
    let _ = writeln!(s, "|---|---|---|---|---|");
    for c in compare(ours, paper) {
        let _ = writeln!(
            s,
            "| {} | {:.3} ± {:.3} | {:.4} ± {:.4} | {:+.2} | {} |",
            c.name,
            c.paper,
            c.paper_err,
            c.ours,
            c.ours_err,
            c.delta_over_sigma,
            if c.within_3_sigma { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        s,
        "| rms error [dex] | {:.3} | {:.4} | | |",
        paper.rms_dex, ours.rms_dex
    );
    let _ = writeln!(
        s,
        "| adjusted R² | {:.3} | {:.4} | | |",
        paper.adjusted_r_squared, ours.adjusted_r_squared
    );
    s
}
