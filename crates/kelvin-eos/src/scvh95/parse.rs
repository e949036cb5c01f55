//! Parsers for the SCvH95 table files (format of the authors' README, §2 and §3).

use kelvin_api::EosError;

/// Columns of one table row (SCvH95 README §2), all base-10 logs except the concentrations:
/// log P, X(H2) [X(He)], X(H) [X(He⁺)], log ρ, log S, log U, dlogρ/dlogT|P, dlogρ/dlogP|T,
/// dlogS/dlogT|P, dlogS/dlogP|T, ∇_ad.
pub const N_COLUMNS: usize = 11;

/// Column index of log P.
pub const COL_LOG_P: usize = 0;
/// Column index of X(H2) (hydrogen) or X(He) (helium), number concentration.
pub const COL_X_MOL: usize = 1;
/// Column index of X(H) (hydrogen) or X(He⁺) (helium), number concentration.
pub const COL_X_ATOM: usize = 2;
/// Column index of log ρ \[g cm⁻³\].
pub const COL_LOG_RHO: usize = 3;
/// Column index of log S \[erg g⁻¹ K⁻¹\].
pub const COL_LOG_S: usize = 4;
/// Column index of log U \[erg g⁻¹\].
pub const COL_LOG_U: usize = 5;
/// Column index of dlogρ/dlogT at constant P.
pub const COL_DRHO_DT: usize = 6;
/// Column index of dlogρ/dlogP at constant T.
pub const COL_DRHO_DP: usize = 7;
/// Column index of dlogS/dlogT at constant P.
pub const COL_DS_DT: usize = 8;
/// Column index of dlogS/dlogP at constant T.
pub const COL_DS_DP: usize = 9;
/// Column index of ∇_ad = dlogT/dlogP at constant S.
pub const COL_GRAD_AD: usize = 10;

/// One isotherm of an SCvH table.
#[derive(Debug, Clone, PartialEq)]
pub struct Isotherm {
    /// log10 T \[K\].
    pub log10_t: f64,
    /// The rows, in increasing log P.
    pub rows: Vec<[f64; N_COLUMNS]>,
}

/// A parsed SCvH table: isotherms in increasing T, each on the common log P step.
#[derive(Debug, Clone, PartialEq)]
pub struct RawTable {
    /// Table name (for messages).
    pub name: String,
    /// The isotherms.
    pub isotherms: Vec<Isotherm>,
    /// The log P spacing shared by every isotherm.
    pub log10_p_step: f64,
    /// The first log P, shared by every isotherm.
    pub log10_p_first: f64,
}

/// Relative tolerance for the uniform log P step (the files print log P to 2 decimals).
const STEP_TOL: f64 = 1e-6;

fn err(table: &str, line: usize, reason: String) -> EosError {
    EosError::Table {
        table: table.to_string(),
        line,
        reason,
    }
}

/// `tok` as a finite number; `what` names it in the error (formatted only on error).
fn number(
    table: &str,
    line: usize,
    tok: &str,
    what: impl std::fmt::Display,
) -> Result<f64, EosError> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(err(
            table,
            line,
            format!("{what}: '{tok}' is not a finite number"),
        )),
    }
}

/// Parses an SCvH isotherm table (`H_TAB_I.A`, `HE_TAB_I.A`, `H_TAB_P1.A`, `H_TAB_P2.A`).
///
/// Checks: each isotherm header is `log T  n` with n ≥ 2; exactly n rows of 11 finite numbers
/// follow; log T increases from isotherm to isotherm; within and across isotherms log P starts
/// at the same value and increases by the same step. Errors name the table and the 1-based line.
pub fn parse_table(name: &str, text: &str) -> Result<RawTable, EosError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim_ascii().is_empty());
    let mut isotherms: Vec<Isotherm> = Vec::new();
    let mut step: Option<f64> = None;
    let mut first: Option<f64> = None;
    while let Some((ln, header)) = lines.next() {
        let toks: Vec<&str> = header.split_ascii_whitespace().collect();
        if toks.len() != 2 {
            return Err(err(
                name,
                ln,
                format!(
                    "expected an isotherm header 'log T  n', found {} fields",
                    toks.len()
                ),
            ));
        }
        let log10_t = number(name, ln, toks[0], "log T")?;
        let n: usize = toks[1].parse().map_err(|_| {
            err(
                name,
                ln,
                format!("point count '{}' is not an integer", toks[1]),
            )
        })?;
        if n < 2 {
            return Err(err(
                name,
                ln,
                format!("isotherm log T = {log10_t} has {n} < 2 points"),
            ));
        }
        if let Some(prev) = isotherms.last() {
            if log10_t <= prev.log10_t {
                return Err(err(
                    name,
                    ln,
                    format!(
                        "log T = {log10_t} does not increase (previous {})",
                        prev.log10_t
                    ),
                ));
            }
        }
        // The count comes from the file: reserve no more rows than the text can hold (each
        // row is at least 11 one-character numbers and their separators).
        let mut rows = Vec::with_capacity(n.min(text.len() / (2 * N_COLUMNS)));
        for k in 0..n {
            let Some((rl, row)) = lines.next() else {
                return Err(err(
                    name,
                    0,
                    format!(
                        "truncated: isotherm log T = {log10_t} announces {n} rows, the text ends \
                         after {k}"
                    ),
                ));
            };
            // The tables are ASCII: ASCII whitespace splits them (several times faster than
            // the Unicode-aware split, which dominated the parse).
            let mut r = [0.0; N_COLUMNS];
            let mut count = 0;
            for t in row.split_ascii_whitespace() {
                if let Some(slot) = r.get_mut(count) {
                    *slot = number(name, rl, t, format_args!("column {}", count + 1))?;
                }
                count += 1;
            }
            if count != N_COLUMNS {
                return Err(err(
                    name,
                    rl,
                    format!(
                        "row {} of isotherm log T = {log10_t}: expected {N_COLUMNS} columns, found {count}",
                        k + 1,
                    ),
                ));
            }
            if k == 0 {
                match first {
                    None => first = Some(r[COL_LOG_P]),
                    Some(f) if (r[COL_LOG_P] - f).abs() > 1e-9 => {
                        return Err(err(
                            name,
                            rl,
                            format!(
                                "isotherm log T = {log10_t} starts at log P = {}, the table at {f}",
                                r[COL_LOG_P]
                            ),
                        ))
                    }
                    Some(_) => {}
                }
            } else {
                let prev: &[f64; N_COLUMNS] = &rows[k - 1];
                let d = r[COL_LOG_P] - prev[COL_LOG_P];
                match step {
                    None if d > 0.0 => step = Some(d),
                    Some(s) if (d - s).abs() <= STEP_TOL.max(1e-4 * s) => {}
                    _ => {
                        return Err(err(
                            name,
                            rl,
                            format!(
                                "log P = {} after {}: not the table's uniform increasing step",
                                r[COL_LOG_P], prev[COL_LOG_P]
                            ),
                        ))
                    }
                }
            }
            rows.push(r);
        }
        isotherms.push(Isotherm { log10_t, rows });
    }
    match (isotherms.len(), step, first) {
        (n, Some(s), Some(f)) if n >= 2 => Ok(RawTable {
            name: name.to_string(),
            isotherms,
            log10_p_step: s,
            log10_p_first: f,
        }),
        (n, _, _) => Err(err(
            name,
            0,
            format!("{n} isotherms found, at least 2 needed"),
        )),
    }
}

/// One point of the PPT coexistence curve (`RHO_CRIT`, SCvH95 README §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoexistencePoint {
    /// log10 T \[K\].
    pub log10_t: f64,
    /// log10 P of the transition \[dyn cm⁻²\].
    pub log10_p: f64,
    /// log10 ρ of phase 1 (low density) \[g cm⁻³\].
    pub log10_rho_1: f64,
    /// log10 ρ of phase 2 (high density) \[g cm⁻³\].
    pub log10_rho_2: f64,
}

/// Parses `RHO_CRIT`: rows of 4 numbers, log T strictly increasing, at least 2 rows.
pub fn parse_rho_crit(name: &str, text: &str) -> Result<Vec<CoexistencePoint>, EosError> {
    let mut out: Vec<CoexistencePoint> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        if line.trim().is_empty() {
            continue;
        }
        let toks: Vec<&str> = line.split_whitespace().collect();
        if toks.len() != 4 {
            return Err(err(
                name,
                ln,
                format!("expected 4 columns, found {}", toks.len()),
            ));
        }
        let p = CoexistencePoint {
            log10_t: number(name, ln, toks[0], "log T")?,
            log10_p: number(name, ln, toks[1], "log P")?,
            log10_rho_1: number(name, ln, toks[2], "log rho (phase 1)")?,
            log10_rho_2: number(name, ln, toks[3], "log rho (phase 2)")?,
        };
        if let Some(prev) = out.last() {
            if p.log10_t <= prev.log10_t {
                return Err(err(
                    name,
                    ln,
                    format!("log T = {} does not increase", p.log10_t),
                ));
            }
        }
        out.push(p);
    }
    if out.len() < 2 {
        return Err(err(
            name,
            0,
            format!("{} rows found, at least 2 needed", out.len()),
        ));
    }
    Ok(out)
}
