//! Output writers: MESA's text format (`history.data`, `profile<N>.data`, `profiles.index`,
//! readable by the `mesa_reader` Python package) and CSV with the same columns.
//!
//! MESA layout (star/private/history.f90): line 1 header column numbers, line 2 header names,
//! line 3 header values, line 4 blank, line 5 column numbers, line 6 column names, data from
//! line 7. Strings are quoted; numbers are written with 16 significant digits.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One table cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A real number (non-finite values are written as MESA's `-1d99` sentinel in MESA files,
    /// counted, and as `NaN` in CSV).
    F(f64),
    /// An integer.
    I(i64),
    /// A string (quoted in MESA files).
    S(String),
}

/// A MESA-style table: header (name, value) pairs, column names and rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Header entries (MESA lines 2–3).
    pub header: Vec<(String, Cell)>,
    /// Column names (MESA line 6).
    pub columns: Vec<String>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<Cell>>,
}

/// Errors writing output.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A row does not have one cell per column.
    #[error("{what}: row {row} has {got} cells for {expected} columns")]
    Shape {
        /// Which table.
        what: String,
        /// Row index.
        row: usize,
        /// Cells in the row.
        got: usize,
        /// Columns.
        expected: usize,
    },
}

/// `v` with 17 significant digits in the layout of `{:.16e}` (`-1.2500000000000000e-7`),
/// from the shortest decimal that reads back as `v` padded with zeros: the same number when
/// read, at a fraction of the cost of the exact 17-digit expansion (which took 7 % of a
/// Kepler-36c `kelvin evolve`, 36 657 profile numbers). The shortest digits come from
/// `zmij` (Schubfach), already a dependency of `serde_json`. `{v:e}` gives the same digits
/// at ~5× the cost, except where two shortest decimals lie equally close (1 number in ~10⁴):
/// there the last digit may differ, and both read back as `v`.
fn push_sci17(out: &mut String, v: f64) {
    let mut buf = zmij::Buffer::new();
    let shortest = buf.format_finite(v).as_bytes();
    // `shortest` is `[-]ddd.ddd` or `[-]d[.ddd]e±x`.
    let (negative, body) = match shortest.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, shortest),
    };
    let (mantissa, exp10) = match body.iter().position(|&b| b == b'e') {
        Some(k) => (&body[..k], parse_exponent(&body[k + 1..])),
        None => (body, 0),
    };
    let (int, frac) = match mantissa.iter().position(|&b| b == b'.') {
        Some(k) => (&mantissa[..k], &mantissa[k + 1..]),
        None => (mantissa, &[][..]),
    };
    // The significant digits split in two runs (before and after the point) and the decimal
    // exponent of the first one.
    let int_sig = int
        .iter()
        .position(|&b| b != b'0')
        .map_or(&[][..], |k| &int[k..]);
    let (first_run, second_run, exponent) = if int_sig.is_empty() {
        match frac.iter().position(|&b| b != b'0') {
            // 0.000ddd: the exponent counts the zeros after the point.
            Some(z) => (&frac[z..], &[][..], exp10 - 1 - z as i32),
            None => (&b"0"[..], &[][..], 0),
        }
    } else {
        (int_sig, frac, exp10 + int_sig.len() as i32 - 1)
    };
    // [-]d.dddddddddddddddde[-]x: at most 25 bytes; 17 significant digits padded with zeros.
    let mut o = [b'0'; 32];
    let mut len = 0;
    if negative {
        o[0] = b'-';
        len = 1;
    }
    o[len] = first_run[0];
    o[len + 1] = b'.';
    let mut digits = o[len + 2..len + 18].iter_mut();
    for (slot, &d) in (&mut digits).zip(first_run[1..].iter().chain(second_run)) {
        *slot = d;
    }
    len += 18;
    o[len] = b'e';
    len += 1;
    if exponent < 0 {
        o[len] = b'-';
        len += 1;
    }
    let magnitude = exponent.unsigned_abs();
    for place in [100, 10, 1] {
        if magnitude >= place || place == 1 {
            // A decimal digit: < 10.
            o[len] = b'0' + ((magnitude / place) % 10) as u8;
            len += 1;
        }
    }
    // Only ASCII was written.
    out.push_str(std::str::from_utf8(&o[..len]).unwrap_or("NaN"));
}

/// The decimal exponent `[±]x` of a shortest-decimal string.
fn parse_exponent(text: &[u8]) -> i32 {
    let (negative, digits) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, text),
    };
    let magnitude = digits.iter().fold(0i32, |acc, &d| {
        10 * acc + i32::from(d.wrapping_sub(b'0') % 10)
    });
    if negative {
        -magnitude
    } else {
        magnitude
    }
}

#[cfg(test)]
fn sci17(v: f64) -> String {
    let mut s = String::new();
    push_sci17(&mut s, v);
    s
}

/// MESA's column width: every entry right-aligned in 40 characters.
const MESA_WIDTH: usize = 40;

/// Right-aligns what was written to `out` since `start` in [`MESA_WIDTH`] characters.
fn right_align(out: &mut String, start: usize) {
    const SPACES: &str = "                                        ";
    let written = out[start..].chars().count();
    out.insert_str(start, &SPACES[..MESA_WIDTH.saturating_sub(written)]);
}

fn push_mesa(out: &mut String, c: &Cell, non_finite: &mut usize) {
    let start = out.len();
    match c {
        Cell::F(v) if v.is_finite() => push_sci17(out, *v),
        Cell::F(_) => {
            *non_finite += 1;
            out.push_str("-1.0000000000000000e+99");
        }
        Cell::I(i) => {
            let _ = write!(out, "{i}");
        }
        // mesa_reader splits header lines on whitespace: no blanks inside a string.
        Cell::S(s) => {
            out.push('"');
            out.extend(
                s.chars()
                    .map(|ch| if ch.is_whitespace() { '_' } else { ch }),
            );
            out.push('"');
        }
    }
    right_align(out, start);
}

fn push_csv(out: &mut String, c: &Cell) {
    match c {
        Cell::F(v) if v.is_finite() => push_sci17(out, *v),
        Cell::F(_) => out.push_str("NaN"),
        Cell::I(i) => {
            let _ = write!(out, "{i}");
        }
        Cell::S(s) if s.contains(',') || s.contains('"') => {
            out.push('"');
            out.push_str(&s.replace('"', "\"\""));
            out.push('"');
        }
        Cell::S(s) => out.push_str(s),
    }
}

/// A cell as history.csv writes it (header values and data: 17 significant digits,
/// `NaN` for a non-finite number, strings quoted when they hold a comma or a quote).
pub fn csv_text(c: &Cell) -> String {
    let mut s = String::new();
    push_csv(&mut s, c);
    s
}

impl Table {
    fn check(&self, what: &str) -> Result<(), OutputError> {
        for (row, r) in self.rows.iter().enumerate() {
            if r.len() != self.columns.len() {
                return Err(OutputError::Shape {
                    what: what.into(),
                    row,
                    got: r.len(),
                    expected: self.columns.len(),
                });
            }
        }
        Ok(())
    }

    /// The table in MESA text format; also returns how many non-finite numbers were written
    /// as the `-1d99` sentinel.
    pub fn to_mesa_string(&self) -> Result<(String, usize), OutputError> {
        self.check("mesa table")?;
        let mut nf = 0;
        let mut s = String::with_capacity(
            (MESA_WIDTH * (2 * self.header.len().max(self.columns.len()) + 1) + 1)
                * (self.rows.len() + 6),
        );
        let idx = |s: &mut String, n: usize| {
            for i in 1..=n {
                let _ = write!(s, "{i:>MESA_WIDTH$}");
            }
            s.push('\n');
        };
        let names = |s: &mut String, v: &mut dyn Iterator<Item = &String>| {
            for n in v {
                let _ = write!(s, "{n:>MESA_WIDTH$}");
            }
            s.push('\n');
        };
        idx(&mut s, self.header.len());
        names(&mut s, &mut self.header.iter().map(|(n, _)| n));
        for (_, c) in &self.header {
            push_mesa(&mut s, c, &mut nf);
        }
        s.push_str("\n\n");
        idx(&mut s, self.columns.len());
        names(&mut s, &mut self.columns.iter());
        for r in &self.rows {
            for c in r {
                push_mesa(&mut s, c, &mut nf);
            }
            s.push('\n');
        }
        Ok((s, nf))
    }

    /// The table as CSV: header entries as `# name = value` comment lines, then the columns.
    pub fn to_csv_string(&self) -> Result<String, OutputError> {
        self.check("csv table")?;
        let mut s = String::with_capacity(25 * self.columns.len() * (self.rows.len() + 1));
        for (n, c) in &self.header {
            let _ = write!(s, "# {n} = ");
            push_csv(&mut s, c);
            s.push('\n');
        }
        s.push_str(&self.columns.join(","));
        s.push('\n');
        for r in &self.rows {
            for (k, c) in r.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                push_csv(&mut s, c);
            }
            s.push('\n');
        }
        Ok(s)
    }
}

/// Writes `text` to `path` atomically (a temporary file renamed into place), so a crash never
/// leaves a partial file that could be taken for a result.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), OutputError> {
    write_atomic_bytes(path, text.as_bytes())
}

/// Writes `bytes` to `path` through a unique temporary file in the same directory, synced and
/// renamed into place.
pub fn write_atomic_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let err = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let tmp = unique_temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// A temporary name beside `path`, unique per file, process and call:
/// `.<file name>.<pid>.<n>.tmp` (hidden, so a half-written file is never taken for a result).
pub fn unique_temp_path(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

/// `profiles.index` text for (model_number, profile_number) pairs (MESA format: a first line,
/// then `model_number priority profile_number` per line).
pub fn profiles_index(entries: &[(i64, i64)]) -> String {
    let mut s = format!(
        "{} models.    lines hold model number, priority, and profile number.\n",
        entries.len()
    );
    for (m, p) in entries {
        let _ = writeln!(s, "{m:>10} {:>10} {p:>10}", 1);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        Table {
            header: vec![
                ("version_number".into(), Cell::S("kelvin 0.1".into())),
                ("initial_mass".into(), Cell::F(5.0)),
            ],
            columns: vec!["model_number".into(), "star_age".into()],
            rows: vec![
                vec![Cell::I(1), Cell::F(1.0e6)],
                vec![Cell::I(2), Cell::F(f64::NAN)],
            ],
        }
    }

    /// `sci17` writes `{:.16e}`'s layout, and every number reads back bit for bit (shortest
    /// round-trip decimals, Steele & White 1990): powers of ten, subnormals, extremes and a
    /// pseudo-random sweep of bit patterns.
    #[test]
    fn sci17_has_the_layout_of_16e_and_reads_back_exactly() {
        assert_eq!(sci17(1.0), "1.0000000000000000e0");
        assert_eq!(sci17(-2.5e-7), "-2.5000000000000000e-7");
        assert_eq!(sci17(0.0), "0.0000000000000000e0");
        let mut values = vec![
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
            0.1,
            1.0 / 3.0,
        ];
        let mut bits: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            let v = f64::from_bits(bits);
            if v.is_finite() {
                values.push(v);
            }
        }
        for v in values {
            let s = sci17(v);
            let exact = format!("{v:.16e}");
            assert_eq!(s.len(), exact.len(), "{s} vs {exact}");
            assert_eq!(
                s.split_once('e').map(|p| p.1),
                exact.split_once('e').map(|p| p.1)
            );
            assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{s}");
        }
    }

    #[test]
    fn mesa_layout_has_names_on_lines_2_and_6_and_counts_sentinels() {
        let (s, nf) = table().to_mesa_string().unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert!(lines[1].contains("version_number") && lines[1].contains("initial_mass"));
        assert!(lines[2].contains("\"kelvin_0.1\""));
        assert!(lines[3].is_empty());
        assert!(lines[5].contains("model_number") && lines[5].contains("star_age"));
        assert_eq!(lines.len(), 8);
        assert_eq!(nf, 1);
    }

    #[test]
    fn ragged_rows_are_refused() {
        let mut t = table();
        t.rows[0].pop();
        assert!(t.to_csv_string().is_err());
        assert!(t.to_mesa_string().is_err());
    }
}
