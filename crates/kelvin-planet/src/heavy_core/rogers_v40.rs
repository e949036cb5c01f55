//! Rocky-core radii from the "Planet model v40" table (30 % Fe, 70 % silicate) at an
//! external pressure of 10 Pa, as the population driver of a public MESA driver of the CR16
//! code lineage reads it (docs/physics-params.md §8d; provenance in `data/README.md`).
//!
//! The table (embedded, `data/rogers_v40_fe30_si70.txt`) lists the core radius [R⊕] at
//! log₁₀(P_ext/Pa) = 1 … 11 for masses 0.1–100 M⊕; the first column (10 Pa) is used. Between
//! the tabulated masses the radius is interpolated in (log M, log R) by a monotone cubic
//! (Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17, 238), exact at the nodes. Masses outside
//! the table are refused ([`CoreError::OutOfDomain`]), never clamped. The 200 M⊕ row, which
//! carries a single radius without its P_ext, is not used. At 20 M⊕ the table gives 2.168 R⊕,
//! 3.5 % below CR16's 0.97 M^0.28 = 2.244 R⊕.

use super::CoreError;
use std::sync::OnceLock;

/// The embedded table text.
pub const TABLE_TEXT: &str = include_str!("../../data/rogers_v40_fe30_si70.txt");
/// Name used in errors.
pub const TABLE_NAME: &str = "rogers_v40_fe30_si70.txt";

/// The parsed 10 Pa column: ln M, ln R and the monotone node slopes d ln R / d ln M.
#[derive(Debug, Clone, PartialEq)]
pub struct RogersV40 {
    ln_m: Vec<f64>,
    ln_r: Vec<f64>,
    slope: Vec<f64>,
    mass_mearth: Vec<f64>,
    radius_rearth: Vec<f64>,
}

fn table_err(line: usize, reason: impl Into<String>) -> CoreError {
    CoreError::Table {
        table: TABLE_NAME,
        line,
        reason: reason.into(),
    }
}

fn number(tok: &str, line: usize, what: &str) -> Result<f64, CoreError> {
    let v: f64 = tok
        .parse()
        .map_err(|_| table_err(line, format!("{what} {tok:?} is not a number")))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(table_err(line, format!("{what} {tok:?} must be positive")));
    }
    Ok(v)
}

impl RogersV40 {
    /// Parses the table text (format of `data/rogers_v40_fe30_si70.txt`); line numbers in
    /// errors are 1-based.
    pub fn parse(text: &str) -> Result<Self, CoreError> {
        let mut columns_seen = false;
        let mut in_rows = false;
        let mut mass = Vec::new();
        let mut radius = Vec::new();
        let mut incomplete_row: Option<usize> = None;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let t = raw.trim();
            if t.is_empty() {
                continue;
            }
            if let Some(rest) = t.strip_prefix("logPext(Pa):") {
                let cols: Vec<&str> = rest.split_whitespace().collect();
                let expected: Vec<String> = (1..=11).map(|k| k.to_string()).collect();
                if cols != expected.iter().map(String::as_str).collect::<Vec<_>>() {
                    return Err(table_err(
                        line,
                        format!("expected the P_ext columns 1 … 11, found {cols:?}"),
                    ));
                }
                columns_seen = true;
                continue;
            }
            if t.starts_with("Mcore(Mearth)") {
                if !columns_seen {
                    return Err(table_err(line, "row header before the logPext(Pa) line"));
                }
                in_rows = true;
                continue;
            }
            if !in_rows {
                continue;
            }
            if let Some(prev) = incomplete_row {
                return Err(table_err(
                    line,
                    format!("row after the incomplete row of line {prev}"),
                ));
            }
            let toks: Vec<&str> = t.split_whitespace().collect();
            match toks.len() {
                12 => {
                    let m = number(toks[0], line, "mass")?;
                    let r = number(toks[1], line, "radius at 10 Pa")?;
                    for tok in &toks[2..] {
                        number(tok, line, "radius")?;
                    }
                    if let (Some(&pm), Some(&pr)) = (mass.last(), radius.last()) {
                        if m <= pm {
                            return Err(table_err(
                                line,
                                format!("mass {m} does not increase (previous {pm})"),
                            ));
                        }
                        if r <= pr {
                            return Err(table_err(
                                line,
                                format!("radius {r} does not increase with mass (previous {pr})"),
                            ));
                        }
                    }
                    mass.push(m);
                    radius.push(r);
                }
                // The last row (200 M⊕) carries one radius of unstated P_ext: not used.
                2 => incomplete_row = Some(line),
                n => {
                    return Err(table_err(
                        line,
                        format!("expected 12 fields (mass and 11 radii), found {n}"),
                    ))
                }
            }
        }
        if mass.len() < 2 {
            return Err(table_err(
                text.lines().count(),
                format!("{} complete rows, need at least 2", mass.len()),
            ));
        }
        let ln_m: Vec<f64> = mass.iter().map(|m| m.ln()).collect();
        let ln_r: Vec<f64> = radius.iter().map(|r| r.ln()).collect();
        let slope = fritsch_carlson_slopes(&ln_m, &ln_r);
        Ok(Self {
            ln_m,
            ln_r,
            slope,
            mass_mearth: mass,
            radius_rearth: radius,
        })
    }

    /// The embedded table, parsed once.
    pub fn embedded() -> Result<&'static Self, CoreError> {
        static TABLE: OnceLock<Result<RogersV40, CoreError>> = OnceLock::new();
        TABLE
            .get_or_init(|| Self::parse(TABLE_TEXT))
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Tabulated masses [M⊕].
    pub fn masses_mearth(&self) -> &[f64] {
        &self.mass_mearth
    }

    /// Tabulated radii at 10 Pa [R⊕].
    pub fn radii_rearth(&self) -> &[f64] {
        &self.radius_rearth
    }

    /// Core radius [R⊕] at mass [M⊕], inside the tabulated masses.
    pub fn radius_rearth(&self, mass_mearth: f64) -> Result<f64, CoreError> {
        let (lo, hi) = (
            self.mass_mearth[0],
            self.mass_mearth[self.mass_mearth.len() - 1],
        );
        if !(mass_mearth.is_finite() && (lo..=hi).contains(&mass_mearth)) {
            return Err(CoreError::OutOfDomain {
                relation: "rogers_v40 rocky core table at P_ext = 10 Pa",
                mass_mearth,
                min_mearth: lo,
                max_mearth: hi,
            });
        }
        let x = mass_mearth.ln();
        let n = self.ln_m.len();
        // Interval k with ln_m[k] <= x <= ln_m[k+1].
        let k = match self.ln_m.partition_point(|&v| v <= x) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        };
        // Tabulated masses return the tabulated radius exactly.
        for j in [k, k + 1] {
            if mass_mearth == self.mass_mearth[j] {
                return Ok(self.radius_rearth[j]);
            }
        }
        let h = self.ln_m[k + 1] - self.ln_m[k];
        let s = (x - self.ln_m[k]) / h;
        let (h00, h10, h01, h11) = (
            (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
            s * (1.0 - s) * (1.0 - s),
            s * s * (3.0 - 2.0 * s),
            s * s * (s - 1.0),
        );
        let y = h00 * self.ln_r[k]
            + h10 * h * self.slope[k]
            + h01 * self.ln_r[k + 1]
            + h11 * h * self.slope[k + 1];
        Ok(y.exp())
    }
}

/// Node slopes of the monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson 1980,
/// with the harmonic-mean interior slopes of Fritsch & Butland 1984 and one-sided ends).
fn fritsch_carlson_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let d: Vec<f64> = (0..n - 1)
        .map(|k| (y[k + 1] - y[k]) / (x[k + 1] - x[k]))
        .collect();
    let mut m = vec![0.0; n];
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for k in 1..n - 1 {
        if d[k - 1] * d[k] <= 0.0 {
            m[k] = 0.0;
        } else {
            let (h0, h1) = (x[k] - x[k - 1], x[k + 1] - x[k]);
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
        }
    }
    // Ends: keep the one-sided secant, limited to 3× the adjacent secant (monotone).
    for (i, j) in [(0, 0), (n - 1, n - 2)] {
        if m[i] * d[j] <= 0.0 {
            m[i] = 0.0;
        } else if m[i].abs() > 3.0 * d[j].abs() {
            m[i] = 3.0 * d[j];
        }
    }
    m
}
