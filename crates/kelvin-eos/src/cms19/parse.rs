//! [`Cms19Grid::parse`]: the text of one (log T, log P) table, checked line by line.

use super::error::{parse_err, Cms19Error};
use super::grid::{grid_index, grid_log10_p_gpa, grid_log10_t, Cms19Grid};
use super::{D_LOG10_P, D_LOG10_T, GRID_TOL, LOG10_P_GPA_MIN, LOG10_T_MIN, N_COLUMNS, N_P, N_T};

/// What [`Cms19Grid::parse`] has read so far.
struct Parser<'a> {
    /// The table's name, for messages.
    name: &'a str,
    rows: Vec<[f64; N_COLUMNS]>,
    /// Published-grid index of the first isotherm.
    i_t0: usize,
    /// Published-grid index of the first pressure.
    i_p0: usize,
    /// Rows per isotherm, fixed by the first isotherm.
    n_p: Option<usize>,
    /// Isotherm headers read.
    n_blocks: usize,
    /// Rows read in the current isotherm.
    in_block: usize,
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
        let mut p = Parser {
            name,
            rows: Vec::new(),
            i_t0: 0,
            i_p0: 0,
            n_p: None,
            n_blocks: 0,
            in_block: 0,
        };
        let mut last_line = 0usize;
        for (k, line) in text.lines().enumerate() {
            let lineno = k + 1;
            last_line = lineno;
            let t = line.trim();
            if t.is_empty() {
                continue;
            }
            if let Some(rest) = t.strip_prefix('#') {
                // Anything else after `#` is a column header or comment.
                if let Some(pos) = rest.find("log T=") {
                    p.isotherm_header(lineno, rest[pos + "log T=".len()..].trim())?;
                }
                continue;
            }
            p.data_row(lineno, t)?;
        }
        p.finish(last_line)
    }
}

impl Parser<'_> {
    fn err(&self, line: usize, reason: String) -> Cms19Error {
        parse_err(self.name, line, reason)
    }

    /// An isotherm header whose log T is `tok`: closes the isotherm before it and opens the
    /// next one of the published grid.
    fn isotherm_header(&mut self, lineno: usize, tok: &str) -> Result<(), Cms19Error> {
        if self.n_blocks > 0 {
            self.close_isotherm(lineno)?;
        }
        let v: f64 = tok
            .parse()
            .map_err(|_| self.err(lineno, format!("isotherm header: bad log T {tok:?}")))?;
        self.check_isotherm_t(lineno, v)?;
        self.n_blocks += 1;
        self.in_block = 0;
        Ok(())
    }

    /// The isotherm just read has rows, as many as the first one (which fixes the count).
    fn close_isotherm(&mut self, lineno: usize) -> Result<(), Cms19Error> {
        let (n_blocks, in_block) = (self.n_blocks, self.in_block);
        match self.n_p {
            None if in_block == 0 => Err(self.err(lineno, "isotherm 1 has no rows".into())),
            None => {
                self.n_p = Some(in_block);
                Ok(())
            }
            Some(n) if in_block != n => Err(self.err(
                lineno,
                format!("isotherm {n_blocks} has {in_block} rows, expected {n} (truncated?)"),
            )),
            Some(_) => Ok(()),
        }
    }

    /// The next isotherm's log T `v`: the first fixes where the table starts in the
    /// published grid, the others follow it one step at a time up to log T = 8.
    fn check_isotherm_t(&mut self, lineno: usize, v: f64) -> Result<(), Cms19Error> {
        let n_blocks = self.n_blocks;
        if n_blocks == 0 {
            self.i_t0 = grid_index(v, LOG10_T_MIN, D_LOG10_T, N_T).ok_or_else(|| {
                self.err(
                    lineno,
                    format!(
                        "isotherm 1 has log T = {v}, not an isotherm of the published \
                         grid (2.00 … 8.00, step 0.05)"
                    ),
                )
            })?;
            return Ok(());
        }
        if self.i_t0 + n_blocks == N_T {
            return Err(self.err(
                lineno,
                format!("more than {N_T} isotherms (beyond log T = 8)"),
            ));
        }
        let want = grid_log10_t(self.i_t0 + n_blocks);
        if (v - want).abs() > GRID_TOL {
            return Err(self.err(
                lineno,
                format!(
                    "isotherm {} has log T = {v}, expected {want:.2}",
                    n_blocks + 1
                ),
            ));
        }
        Ok(())
    }

    /// A data row `t` of the current isotherm, on the published grid where the isotherm's
    /// next pressure is.
    fn data_row(&mut self, lineno: usize, t: &str) -> Result<(), Cms19Error> {
        let (n_blocks, in_block) = (self.n_blocks, self.in_block);
        if n_blocks == 0 {
            return Err(self.err(lineno, "data row before the first isotherm header".into()));
        }
        let max_rows = self.n_p.unwrap_or(N_P - self.i_p0);
        if in_block == max_rows {
            return Err(self.err(
                lineno,
                format!("isotherm {n_blocks} has more than {max_rows} rows"),
            ));
        }
        let r = parse_numbers(self.name, lineno, t)?;
        if self.rows.is_empty() {
            // The first row fixes the first pressure of every isotherm.
            self.i_p0 = grid_index(r[1], LOG10_P_GPA_MIN, D_LOG10_P, N_P).ok_or_else(|| {
                self.err(
                    lineno,
                    format!(
                        "log P = {} is not a pressure of the published grid (-9.00 … 13.00 \
                         GPa, step 0.05)",
                        r[1]
                    ),
                )
            })?;
        }
        let want_t = grid_log10_t(self.i_t0 + n_blocks - 1);
        let want_p = grid_log10_p_gpa(self.i_p0 + in_block);
        if !((r[0] - want_t).abs() <= GRID_TOL && (r[1] - want_p).abs() <= GRID_TOL) {
            return Err(self.err(
                lineno,
                format!(
                    "(log T, log P) = ({}, {}) is off the grid, expected ({want_t:.2}, \
                     {want_p:.2})",
                    r[0], r[1]
                ),
            ));
        }
        self.rows.push(r);
        self.in_block += 1;
        Ok(())
    }

    /// At the end of the text: the last isotherm is complete and the table can be
    /// interpolated (at least 2 isotherms of 2 rows).
    fn finish(self, last_line: usize) -> Result<Cms19Grid, Cms19Error> {
        let (n_blocks, in_block) = (self.n_blocks, self.in_block);
        let n_p = self.n_p.unwrap_or(in_block);
        if n_blocks == 0 || in_block != n_p {
            return Err(self.err(
                last_line,
                format!(
                    "file ends in isotherm {n_blocks} after {in_block} of {n_p} rows (truncated)"
                ),
            ));
        }
        if n_blocks < 2 || n_p < 2 {
            return Err(self.err(
                last_line,
                format!(
                    "{n_blocks} isotherm(s) of {n_p} row(s): a table needs at least 2 of 2 to \
                     interpolate"
                ),
            ));
        }
        Cms19Grid::from_rows(
            self.name,
            self.rows,
            (self.i_t0, self.i_p0),
            (n_blocks, n_p),
        )
    }
}

/// The ten numbers of data row `t`.
fn parse_numbers(name: &str, lineno: usize, t: &str) -> Result<[f64; N_COLUMNS], Cms19Error> {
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
    Ok(r)
}
