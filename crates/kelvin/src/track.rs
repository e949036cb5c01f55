//! One evolution in memory: its history as columns, its profiles, summary and stop reason
//! ([`Track`], made by [`evolve_track`]); the run directory is one sink of it
//! ([`Track::write_dir`], [`crate::run::evolve_to_dir`]).

use crate::config::Config;
use crate::io::Cell;
use crate::physics::SharedTables;
use crate::run::{history_cells, RunError, HISTORY_COLUMNS};
use kelvin_engine::{HistoryRow, Profile, RunSummary, StopReason};

/// One history column: a value per row.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Real numbers (non-finite values as computed: the MESA files write them as `-1d99`,
    /// the CSV as `NaN`).
    Real(Vec<f64>),
    /// Integers (model number, zones, iterations), held as exact `f64`s.
    Count(Vec<f64>),
    /// Text (the escape regime).
    Text(Vec<String>),
}

impl Column {
    fn empty_like(c: &Cell) -> Self {
        match c {
            Cell::F(_) => Column::Real(Vec::new()),
            Cell::I(_) => Column::Count(Vec::new()),
            Cell::S(_) => Column::Text(Vec::new()),
        }
    }

    fn push(&mut self, c: Cell) {
        match (self, c) {
            (Column::Real(v), Cell::F(x)) => v.push(x),
            (Column::Count(v), Cell::I(i)) => v.push(i as f64),
            (Column::Text(v), Cell::S(s)) => v.push(s),
            // `history_cells` gives every row the same kinds: not reached.
            (Column::Real(v) | Column::Count(v), _) => v.push(f64::NAN),
            (Column::Text(v), _) => v.push(String::new()),
        }
    }

    fn cell(&self, i: usize) -> Cell {
        match self {
            Column::Real(v) => Cell::F(v[i]),
            Column::Count(v) => Cell::I(v[i] as i64),
            Column::Text(v) => Cell::S(v[i].clone()),
        }
    }

    /// The numbers of a numeric column (`None` for text).
    pub fn values(&self) -> Option<&[f64]> {
        match self {
            Column::Real(v) | Column::Count(v) => Some(v),
            Column::Text(_) => None,
        }
    }
}

/// The history of a run as columns, in [`HISTORY_COLUMNS`] order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    columns: Vec<Column>,
    rows: usize,
}

impl History {
    /// Appends one row: the cells of `history.csv`'s row, computed once.
    pub fn push(&mut self, row: &HistoryRow) {
        let cells = history_cells(row);
        if self.columns.is_empty() {
            self.columns = cells.iter().map(Column::empty_like).collect();
        }
        for (c, x) in self.columns.iter_mut().zip(cells) {
            c.push(x);
        }
        self.rows += 1;
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The column names ([`HISTORY_COLUMNS`]).
    pub fn names(&self) -> &'static [&'static str] {
        HISTORY_COLUMNS
    }

    /// The columns, in [`HISTORY_COLUMNS`] order (none before the first row).
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// A column by name.
    pub fn get(&self, name: &str) -> Option<&Column> {
        let k = HISTORY_COLUMNS.iter().position(|n| *n == name)?;
        self.columns.get(k)
    }

    /// The cells of row `i` (what `history.csv` and `history.data` write).
    pub(crate) fn row_cells(&self, i: usize) -> Vec<Cell> {
        self.columns.iter().map(|c| c.cell(i)).collect()
    }

    /// The numeric values of row `i` by name: [`crate::run::history_values`] of the row.
    fn row_values(&self, i: usize) -> Vec<(&'static str, f64)> {
        HISTORY_COLUMNS
            .iter()
            .zip(&self.columns)
            .filter_map(|(n, c)| c.values().map(|v| (*n, v[i])))
            .collect()
    }
}

/// Provenance of a run: the header lines of its history and profiles (EOS, opacity,
/// composition, constants, stop reason) and the table ids `run.json` records.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// Header entries of history.csv, history.data and the profiles, in order.
    pub header: Vec<(String, Cell)>,
    /// The EOS id.
    pub eos: String,
    /// The opacity id.
    pub opacity: String,
}

/// One evolution in memory: the resolved configuration, the history as columns, the
/// profiles (initial model, each decade of age, the final age), the engine's summary with
/// its typed stop reason, provenance, and the run's final checkpoint (when checkpoints were
/// asked for, `run.checkpoint_every_steps > 0`: the `checkpoint.bin` of its run directory).
#[derive(Debug, Clone)]
pub struct Track {
    pub(crate) config: Config,
    pub(crate) provenance: Provenance,
    pub(crate) history: History,
    pub(crate) profiles: Vec<Profile>,
    pub(crate) summary: RunSummary,
    pub(crate) checkpoint: Option<Vec<u8>>,
}

impl Track {
    /// The history column names ([`HISTORY_COLUMNS`]).
    pub fn names(&self) -> &'static [&'static str] {
        HISTORY_COLUMNS
    }

    /// The values of a numeric history column (`None` for an unknown or text column).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.history.get(name)?.values()
    }

    /// The history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Number of history rows.
    pub fn len(&self) -> usize {
        self.history.len()
    }

    /// Whether the history has no row.
    pub fn is_empty(&self) -> bool {
        self.history.is_empty()
    }

    /// The profiles, in order.
    pub fn profiles(&self) -> &[Profile] {
        &self.profiles
    }

    /// The engine's summary (steps, retries, Newton iterations, wall time, mass lost,
    /// initial entropy, final row).
    pub fn summary(&self) -> &RunSummary {
        &self.summary
    }

    /// Why the run stopped.
    pub fn stop(&self) -> &StopReason {
        &self.summary.stop
    }

    /// The configuration the track was run with.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Provenance (header lines, table ids).
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }

    /// The run's final checkpoint (`checkpoint.bin`), if checkpoints were made.
    pub fn checkpoint(&self) -> Option<&[u8]> {
        self.checkpoint.as_deref()
    }

    /// Every numeric history value at each age [yr], interpolated in ln(age) between the
    /// two rows that bracket it; `None` for an age the run did not reach. The same rows,
    /// weights and arithmetic as [`crate::gridrun::Sampler::values_at`] (one code path,
    /// [`Brackets`] and [`interpolate`]), so the numbers are the same to the bit.
    pub fn at(&self, ages_yr: &[f64]) -> Vec<Option<Vec<(&'static str, f64)>>> {
        let mut b = Brackets::new(ages_yr.to_vec());
        if let Some(age) = self.column("star_age") {
            for (i, &a) in age.iter().enumerate() {
                b.push(a, &i);
            }
        }
        (0..ages_yr.len())
            .map(|k| {
                let (&i0, &i1, w) = b.at(k)?;
                Some(interpolate(
                    &self.history.row_values(i0),
                    &self.history.row_values(i1),
                    w,
                ))
            })
            .collect()
    }

    /// Writes the run directory `target` (as `kelvin evolve --out target` does) through a
    /// staging directory moved into place at the end: whole or not at all. A directory that
    /// holds a run is replaced only with `overwrite`. `config.toml` and `run.json` record
    /// `target` as `run.out`; every other file is what the run wrote.
    pub fn write_dir(
        &self,
        target: &std::path::Path,
        overwrite: bool,
    ) -> Result<crate::run::RunOutput, RunError> {
        let mut cfg = self.config.clone();
        cfg.run.out = target.to_path_buf();
        let staged = crate::rundir::StagedRunDir::begin(target, overwrite)?;
        let result = (|| {
            crate::run::write_config(staged.path(), &cfg)?;
            if let Some(ck) = &self.checkpoint {
                let path = staged.path().join(crate::run::CHECKPOINT_FILE);
                crate::io::write_atomic_bytes(&path, ck)?;
            }
            crate::run::write_run_files(staged.path(), self, &cfg)
        })();
        staged.finish(result)
    }
}

/// Evolves the planet of `cfg` in memory and returns its [`Track`]; nothing is written.
/// `progress` sees every row. A run that stops before its first step is an error
/// ([`RunError::NotEvolved`]), as for [`crate::run::evolve_to_dir`].
pub fn evolve_track(
    cfg: &Config,
    tables: &SharedTables,
    progress: Option<&dyn Fn(&HistoryRow)>,
) -> Result<Track, RunError> {
    crate::run::evolve_collect(cfg, tables, progress)
}

/// The rows that bracket each requested age, from rows seen in order: for each age the
/// first two consecutive rows with `age₀ ≤ a ≤ age₁`. `R` is what a row is kept as (the
/// row itself for a run being observed, its index for a track in memory).
#[derive(Debug, Clone)]
pub struct Brackets<R> {
    ages_yr: Vec<f64>,
    prev: Option<(f64, R)>,
    found: Vec<Option<Bracket<R>>>,
}

/// Two consecutive rows with their ages [yr].
type Bracket<R> = ((f64, R), (f64, R));

impl<R: Clone> Brackets<R> {
    /// Brackets for the given ages [yr].
    pub fn new(ages_yr: Vec<f64>) -> Self {
        Self {
            found: vec![None; ages_yr.len()],
            ages_yr,
            prev: None,
        }
    }

    /// The next row, of age `age` [yr].
    pub fn push(&mut self, age: f64, row: &R) {
        if let Some((prev_age, prev)) = &self.prev {
            for (i, &a) in self.ages_yr.iter().enumerate() {
                if self.found[i].is_none() && *prev_age <= a && age >= a {
                    self.found[i] = Some(((*prev_age, prev.clone()), (age, row.clone())));
                }
            }
        }
        self.prev = Some((age, row.clone()));
    }

    /// For requested age `i`: the bracketing rows and the weight of the second, linear in
    /// ln(age) (1 when the first row is at age 0 or both have one age); `None` if the rows
    /// did not reach the age.
    pub fn at(&self, i: usize) -> Option<(&R, &R, f64)> {
        let ((a0, r0), (a1, r1)) = self.found.get(i)?.as_ref()?;
        let a = self.ages_yr[i];
        let w = if a1 > a0 && *a0 > 0.0 {
            (a.ln() - a0.ln()) / (a1.ln() - a0.ln())
        } else {
            1.0
        };
        Some((r0, r1, w))
    }
}

/// Linear interpolation between two rows' values with weight `w` of the second.
pub fn interpolate(
    a: &[(&'static str, f64)],
    b: &[(&'static str, f64)],
    w: f64,
) -> Vec<(&'static str, f64)> {
    a.iter()
        .zip(b)
        .map(|((n, x), (_, y))| (*n, x + w * (y - x)))
        .collect()
}
