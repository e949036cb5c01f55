//! `kelvin._kelvin`: the Python bindings of the kelvin library facade. Every entry point
//! calls the same functions as the `kelvin` program (configuration, runs, run directories,
//! grids); the pure-Python package `kelvin` wraps them into DataFrames.
//!
//! Errors reach Python as `kelvin.ConfigError` (a `ValueError`), `kelvin.PhysicsError` or
//! `kelvin.RunDirError` (an `OSError`); a Rust panic is caught at the boundary and raised as
//! `kelvin.PhysicsError`.

use kelvin::config::{sections, Config};
use kelvin::grid::{merge, run_grid, GridSpec, GridTable, RunOptions, RunPoint, RunResult};
use kelvin::gridrun::{point_config, run_point, validate_spec, GridRunError};
use kelvin::physics::{BuildError, SharedTables};
use kelvin::run::{evolve_and_write, RunError};
use kelvin::rundir::StagedRunDir;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::Arc;

mod infer;

pyo3::create_exception!(
    kelvin,
    ConfigError,
    PyValueError,
    "An invalid configuration: unknown key (with the nearest valid one), wrong type, value out of range."
);
pyo3::create_exception!(
    kelvin,
    PhysicsError,
    PyRuntimeError,
    "A run that cannot start or be computed (no bound initial model, tables, engine error)."
);
pyo3::create_exception!(
    kelvin,
    RunDirError,
    PyOSError,
    "A run directory that cannot be written (it holds a run, another process writes it, I/O)."
);

/// What a failed call reports, before it becomes a Python exception (built without the GIL).
enum Failure {
    Config(String),
    Physics(String),
    RunDir(String),
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Config(m) => ConfigError::new_err(m),
            Failure::Physics(m) => PhysicsError::new_err(m),
            Failure::RunDir(m) => RunDirError::new_err(m),
        }
    }
}

fn run_failure(e: RunError) -> Failure {
    let msg = e.to_string();
    match e {
        RunError::Build(BuildError::Config(_)) => Failure::Config(msg),
        RunError::Output(_) | RunError::RunDir(_) => Failure::RunDir(msg),
        _ => Failure::Physics(msg),
    }
}

/// Runs `f`, turning a panic into a `PhysicsError` (never a panic through to Python).
fn guarded<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            Err(Failure::Physics(format!(
                "internal error (a bug in kelvin, please report it): {what}"
            )))
        }
    }
}

/// The names of `kelvin evolve`'s flags (underscored) and the config keys they set.
const FLAG_KEYS: &[(&str, &str)] = &[
    ("mass_mearth", "planet.mass_mearth"),
    ("f_env", "planet.f_env"),
    ("a_au", "planet.a_au"),
    ("flux_fearth", "planet.flux_fearth"),
    ("core", "planet.core"),
    ("age_gyr", "run.age_gyr"),
    ("mass_loss", "run.mass_loss"),
    ("out", "run.out"),
    ("overwrite", "run.overwrite"),
    ("checkpoint_every", "run.checkpoint_every_steps"),
    ("host_lsun", "host.luminosity_lsun"),
    ("host_msun", "host.mass_msun"),
];

/// A keyword that names no config key, or a key of several sections ([`dotted`]).
#[derive(Debug, thiserror::Error)]
enum KeywordError {
    /// No flag, section key or `preset` has this name.
    #[error("unknown key `{name}` {}", match .nearest {
        Some(n) => format!("(did you mean `{n}`?)"),
        None => "(see kelvin.defaults(); a key of a section can also be written section.key)"
            .to_string(),
    })]
    Unknown {
        /// The keyword.
        name: String,
        /// The nearest valid keyword, if one is close.
        nearest: Option<String>,
    },
    /// A key that more than one section has.
    #[error("key `{name}` is in several sections ({}): write it as section.{name}", .sections.join(", "))]
    Ambiguous {
        /// The keyword.
        name: String,
        /// The sections that have it.
        sections: Vec<String>,
    },
}

/// The dotted config key (`planet.mass_mearth`) of a keyword: a flag name, `section.key`,
/// `preset`, or a key that exactly one section has.
fn dotted(name: &str) -> Result<String, KeywordError> {
    if name == "preset" || name.contains('.') {
        return Ok(name.to_string());
    }
    if let Some((_, k)) = FLAG_KEYS.iter().find(|(f, _)| *f == name) {
        return Ok(k.to_string());
    }
    let secs = sections();
    let owners: Vec<&str> = secs
        .iter()
        .filter(|(_, fields)| fields.iter().any(|f| f.key == name))
        .map(|(s, _)| *s)
        .collect();
    match owners.as_slice() {
        [s] => Ok(format!("{s}.{name}")),
        [] => {
            let mut all: Vec<&str> = FLAG_KEYS.iter().map(|(f, _)| *f).collect();
            all.push("preset");
            for (_, fields) in &secs {
                all.extend(fields.iter().map(|f| f.key));
            }
            Err(KeywordError::Unknown {
                name: name.to_string(),
                nearest: kelvin::suggest::nearest(name, all).map(str::to_string),
            })
        }
        many => Err(KeywordError::Ambiguous {
            name: name.to_string(),
            sections: many.iter().map(|s| s.to_string()).collect(),
        }),
    }
}

/// A Python value as a TOML value (`None` for Python's None: the key is left unset).
fn to_toml(v: &Bound<'_, PyAny>) -> PyResult<Option<toml::Value>> {
    if v.is_none() {
        return Ok(None);
    }
    if let Ok(b) = v.downcast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if v.downcast::<PyInt>().is_ok() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(Some(toml::Value::Integer(i))),
            Err(_) => Err(ConfigError::new_err(format!("integer {v} is out of range"))),
        };
    }
    if let Ok(f) = v.downcast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if let Ok(s) = v.downcast::<PyString>() {
        return Ok(Some(toml::Value::String(s.extract::<String>()?)));
    }
    if let Ok(d) = v.downcast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k.extract()?;
            if let Some(x) = to_toml(&x)? {
                t.insert(k, x);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if v.downcast::<PyList>().is_ok() || v.downcast::<PyTuple>().is_ok() {
        let mut a = Vec::new();
        for x in v.try_iter()? {
            if let Some(x) = to_toml(&x?)? {
                a.push(x);
            }
        }
        return Ok(Some(toml::Value::Array(a)));
    }
    // numpy scalars (np.float64 is a float, np.int64 and np.float32 are not)
    if let Ok(kind) = v
        .getattr("dtype")
        .and_then(|d| d.getattr("kind"))
        .and_then(|k| k.extract::<String>())
    {
        match kind.as_str() {
            "b" => return Ok(Some(toml::Value::Boolean(v.is_truthy()?))),
            "i" | "u" => return Ok(Some(toml::Value::Integer(v.extract::<i64>()?))),
            "f" => return Ok(Some(toml::Value::Float(v.extract::<f64>()?))),
            _ => {}
        }
    }
    Err(ConfigError::new_err(format!(
        "cannot use a value of type {} in a configuration",
        v.get_type().name()?
    )))
}

/// Sets `section.key` (or a top-level key) in a config table.
fn set_key(table: &mut toml::Table, key: &str, v: toml::Value) {
    match key.split_once('.') {
        Some((sec, k)) => {
            let entry = table
                .entry(sec)
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if !entry.is_table() {
                *entry = toml::Value::Table(toml::Table::new());
            }
            if let toml::Value::Table(t) = entry {
                t.insert(k.to_string(), v);
            }
        }
        None => {
            table.insert(key.to_string(), v);
        }
    }
}

/// Removes `section.key` from a config table.
fn remove_key(table: &mut toml::Table, key: &str) {
    if let Some((sec, k)) = key.split_once('.') {
        if let Some(toml::Value::Table(t)) = table.get_mut(sec) {
            t.remove(k);
        }
    }
}

/// A config table from a Python dict: sections as dicts, `section.key`, flag names and keys
/// that one section has.
fn table_from_dict(d: &Bound<'_, PyDict>, what: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract()?;
        let Some(v) = to_toml(&v)? else { continue };
        if let toml::Value::Table(sec) = v {
            for (kk, vv) in sec {
                set_key(&mut table, &format!("{k}.{kk}"), vv);
            }
            continue;
        }
        let key = dotted(&k).map_err(|m| ConfigError::new_err(format!("{what}: {m}")))?;
        set_key(&mut table, &key, normalise(&key, v));
    }
    Ok(table)
}

/// `mass_loss = "on"/"off"` as the CLI flag takes it.
fn normalise(key: &str, v: toml::Value) -> toml::Value {
    match (key, &v) {
        ("run.mass_loss", toml::Value::String(s)) if s == "on" => toml::Value::Boolean(true),
        ("run.mass_loss", toml::Value::String(s)) if s == "off" => toml::Value::Boolean(false),
        _ => v,
    }
}

/// The configuration of `kelvin.evolve(config, **keys)` as the CLI builds it from a file and
/// flags: the file (or dict) first, its preset, then the keywords (`a_au` and `flux_fearth`
/// replace each other, as the flags do); validated.
fn resolve(
    path: Option<&str>,
    table: Option<&Bound<'_, PyDict>>,
    overrides: &Bound<'_, PyDict>,
) -> PyResult<Config> {
    let (mut base, origin) = match (path, table) {
        (Some(p), _) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| ConfigError::new_err(format!("cannot read config {p}: {e}")))?;
            let t: toml::Table =
                toml::from_str(&text).map_err(|e| ConfigError::new_err(format!("{p}: {e}")))?;
            (t, p.to_string())
        }
        (None, Some(d)) => (table_from_dict(d, "config")?, "<config dict>".to_string()),
        (None, None) => (toml::Table::new(), "<keywords>".to_string()),
    };
    let over = table_from_dict(overrides, "evolve()")?;
    let has = |k: &str| over.get("planet").and_then(|p| p.get(k)).is_some();
    match (has("a_au"), has("flux_fearth")) {
        (true, true) => {
            return Err(ConfigError::new_err(
                "give a_au or flux_fearth, not both".to_string(),
            ))
        }
        (true, false) => remove_key(&mut base, "planet.flux_fearth"),
        (false, true) => remove_key(&mut base, "planet.a_au"),
        (false, false) => {}
    }
    kelvin::config::merge(&mut base, over);
    let config_err = |e: kelvin::config::ConfigError| ConfigError::new_err(e.to_string());
    let cfg = Config::from_table(base, &origin).map_err(config_err)?;
    cfg.required_planet().map_err(config_err)?;
    Ok(cfg)
}

fn config_text(cfg: &Config) -> PyResult<String> {
    toml::to_string(cfg).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// The resolved, validated configuration (TOML text) of a config file or dict and keywords.
#[pyfunction]
#[pyo3(signature = (path, table, overrides))]
fn resolve_config(
    path: Option<String>,
    table: Option<Bound<'_, PyDict>>,
    overrides: Bound<'_, PyDict>,
) -> PyResult<String> {
    config_text(&resolve(path.as_deref(), table.as_ref(), &overrides)?)
}

/// A configuration's TOML text as JSON (the struct's serde form), after checking it.
#[pyfunction]
fn config_json(text: &str, origin: &str) -> PyResult<String> {
    let cfg =
        Config::from_toml_str(text, origin).map_err(|e| ConfigError::new_err(e.to_string()))?;
    serde_json::to_string(&cfg).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// Evolves the planet of a resolved configuration and returns its track, held in memory
/// ([`kelvin::track::evolve_track`]): nothing is written. With `out`, the run directory is
/// written there as `kelvin evolve --out` writes it ([`kelvin::run::evolve_and_write`]:
/// staged, checkpointed while the run goes) and the same track is returned. The GIL is
/// released during the run.
#[pyfunction]
#[pyo3(signature = (config_toml, out=None, overwrite=false))]
fn evolve_track(
    py: Python<'_>,
    config_toml: &str,
    out: Option<PathBuf>,
    overwrite: bool,
) -> PyResult<TrackData> {
    let mut cfg = Config::from_toml_str(config_toml, "<resolved config>")
        .map_err(|e| ConfigError::new_err(e.to_string()))?;
    if let Some(out) = &out {
        cfg.run.out = out.clone();
        cfg.run.overwrite = overwrite;
    }
    let track = py.allow_threads(|| {
        guarded(|| {
            let tables = SharedTables::load(&cfg).map_err(|e| match e {
                kelvin::physics::PhysicsError::Config(c) => Failure::Config(c.to_string()),
                other => Failure::Physics(other.to_string()),
            })?;
            match out {
                Some(_) => evolve_and_write(&cfg, &tables, None).map(|(t, _)| t),
                None => kelvin::track::evolve_track(&cfg, &tables, None),
            }
            .map_err(run_failure)
        })
    })?;
    Ok(TrackData(track))
}

/// A track in memory (`kelvin::track::Track`): its history as numpy arrays, profiles,
/// summary, stop reason, header, and the run directory written from it.
#[pyclass(frozen, module = "kelvin._kelvin")]
struct TrackData(kelvin::track::Track);

/// A column's numbers as the CSV gives them back: non-finite values as NaN.
fn csv_floats(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|&x| if x.is_finite() { x } else { f64::NAN })
        .collect()
}

/// Table cells, one column each, as numpy arrays (integers int64, reals float64 with
/// non-finite values as NaN) or lists of str.
fn cell_columns<'py>(
    py: Python<'py>,
    names: &[&str],
    rows: &[Vec<kelvin::io::Cell>],
) -> PyResult<Bound<'py, PyList>> {
    use kelvin::io::Cell;
    use numpy::IntoPyArray;
    let out = PyList::empty(py);
    for (k, name) in names.iter().enumerate() {
        let cells = rows.iter().filter_map(|r| r.get(k));
        let col: Bound<'py, PyAny> = match rows.first().and_then(|r| r.get(k)) {
            Some(Cell::I(_)) => cells
                .map(|c| match c {
                    Cell::I(i) => *i,
                    _ => 0,
                })
                .collect::<Vec<i64>>()
                .into_pyarray(py)
                .into_any(),
            Some(Cell::S(_)) => PyList::new(
                py,
                cells
                    .map(|c| match c {
                        Cell::S(s) => s.clone(),
                        _ => String::new(),
                    })
                    .collect::<Vec<String>>(),
            )?
            .into_any(),
            _ => cells
                .map(|c| match c {
                    Cell::F(x) if x.is_finite() => *x,
                    _ => f64::NAN,
                })
                .collect::<Vec<f64>>()
                .into_pyarray(py)
                .into_any(),
        };
        out.append((*name, col))?;
    }
    Ok(out)
}

#[pymethods]
impl TrackData {
    /// The history: (name, column) pairs in history.csv's order; integer columns as int64
    /// arrays, real ones as float64 arrays (non-finite values as NaN, as history.csv writes
    /// them), text as lists of str. Built from the columns in memory.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        use kelvin::track::Column;
        use numpy::IntoPyArray;
        let h = self.0.history();
        let out = PyList::empty(py);
        for (name, c) in h.names().iter().zip(h.columns()) {
            let col: Bound<'py, PyAny> = match c {
                Column::Real(v) => csv_floats(v).into_pyarray(py).into_any(),
                Column::Count(v) => v
                    .iter()
                    .map(|&x| x as i64)
                    .collect::<Vec<i64>>()
                    .into_pyarray(py)
                    .into_any(),
                Column::Text(v) => PyList::new(py, v)?.into_any(),
            };
            out.append((*name, col))?;
        }
        Ok(out)
    }

    /// Number of profiles.
    fn profile_count(&self) -> usize {
        self.0.profiles().len()
    }

    /// Profile `i` (0-based): (model_number, star_age, [(name, column)]) with the columns of
    /// profile<N>.data (integers int64, reals float64 with non-finite values as NaN).
    fn profile<'py>(
        &self,
        py: Python<'py>,
        i: usize,
    ) -> PyResult<(usize, f64, Bound<'py, PyList>)> {
        let p =
            self.0.profiles().get(i).ok_or_else(|| {
                pyo3::exceptions::PyIndexError::new_err(format!("no profile {i}"))
            })?;
        let rows = kelvin::run::profile_cells(p);
        let cols = cell_columns(py, kelvin::run::PROFILE_COLUMNS, &rows)?;
        Ok((p.model_number, p.star_age, cols))
    }

    /// The summary: stop_reason, stop_detail, stop_description, steps, retries,
    /// newton_iterations, mass_lost_g, initial_entropy_kb, wall_time_s, history_rows, profiles.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.0.summary();
        let d = PyDict::new(py);
        d.set_item("stop_reason", s.stop.label())?;
        d.set_item("stop_detail", format!("{:?}", s.stop))?;
        d.set_item("stop_description", kelvin::run::describe_stop(&s.stop))?;
        d.set_item("steps", s.steps)?;
        d.set_item("retries", s.retries)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        d.set_item("mass_lost_g", s.mass_lost_g)?;
        d.set_item("initial_entropy_kb", s.initial_entropy_kb)?;
        d.set_item("wall_time_s", s.wall_time_s)?;
        d.set_item("history_rows", self.0.len())?;
        d.set_item("profiles", self.0.profiles().len())?;
        Ok(d)
    }

    /// history.csv's header lines as (name, value text) pairs, in order.
    fn header(&self) -> Vec<(String, String)> {
        self.0
            .provenance()
            .header
            .iter()
            .map(|(n, c)| (n.clone(), kelvin::io::csv_text(c)))
            .collect()
    }

    /// Writes the run directory `kelvin evolve --out DIR` writes, from the track in memory,
    /// whole or not at all (GIL released).
    fn write(&self, py: Python<'_>, dir: PathBuf, overwrite: bool) -> PyResult<()> {
        py.allow_threads(|| {
            guarded(|| {
                self.0
                    .write_dir(&dir, overwrite)
                    .map(|_| ())
                    .map_err(run_failure)
            })
        })?;
        Ok(())
    }
}

/// Writes the run directory `src` to `dst` through the facade's staged (atomic) run
/// directory, as if the run had been made with `run.out = dst`: `config.toml` and
/// `run.json` record `dst`, every other file is copied unchanged.
#[pyfunction]
fn copy_run(
    py: Python<'_>,
    src: PathBuf,
    dst: PathBuf,
    overwrite: bool,
    config_toml: &str,
) -> PyResult<()> {
    let mut cfg = Config::from_toml_str(config_toml, "<resolved config>")
        .map_err(|e| ConfigError::new_err(e.to_string()))?;
    cfg.run.out = dst.clone();
    let text = config_text(&cfg)?;
    let cfg_json = serde_json::to_value(&cfg).map_err(|e| ConfigError::new_err(e.to_string()))?;
    py.allow_threads(|| guarded(|| copy_files(&src, &dst, overwrite, &text, cfg_json)))?;
    Ok(())
}

fn copy_files(
    src: &Path,
    dst: &Path,
    overwrite: bool,
    config_toml: &str,
    config_json: serde_json::Value,
) -> Result<(), Failure> {
    let io = |e: std::io::Error, p: &Path| Failure::RunDir(format!("{}: {e}", p.display()));
    let mut names: Vec<String> = std::fs::read_dir(src)
        .map_err(|e| io(e, src))?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let staged = StagedRunDir::begin(dst, overwrite).map_err(|e| Failure::RunDir(e.to_string()))?;
    let write = |name: &str| -> Result<(), Failure> {
        let from = src.join(name);
        let bytes = match name {
            kelvin::run::STAGED_CONFIG_FILE => config_toml.as_bytes().to_vec(),
            "run.json" => {
                let text = std::fs::read_to_string(&from).map_err(|e| io(e, &from))?;
                let mut v: serde_json::Value = serde_json::from_str(&text)
                    .map_err(|e| Failure::RunDir(format!("{}: {e}", from.display())))?;
                if let Some(o) = v.as_object_mut() {
                    o.insert("config".into(), config_json.clone());
                }
                serde_json::to_string_pretty(&v)
                    .map_err(|e| Failure::RunDir(e.to_string()))?
                    .into_bytes()
            }
            _ => std::fs::read(&from).map_err(|e| io(e, &from))?,
        };
        kelvin::io::write_atomic_bytes(&staged.path().join(name), &bytes)
            .map_err(|e| Failure::RunDir(e.to_string()))
    };
    for n in &names {
        if let Err(e) = write(n) {
            staged.abandon();
            return Err(e);
        }
    }
    staged.commit().map_err(|e| Failure::RunDir(e.to_string()))
}

/// A grid file's TOML from a dict: `base` as a config dict (flag names, `section.key`),
/// axis keys as keywords.
fn grid_text_from_dict(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut doc = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract()?;
        match k.as_str() {
            "base" => {
                let b = v
                    .downcast::<PyDict>()
                    .map_err(|_| ConfigError::new_err("grid spec: `base` must be a dict"))?;
                doc.insert(k, toml::Value::Table(table_from_dict(b, "grid base")?));
            }
            "axis" | "axes" => {
                let mut axes = Vec::new();
                for a in v.try_iter()? {
                    let a = a?;
                    let Some(toml::Value::Table(mut t)) = to_toml(&a)? else {
                        return Err(ConfigError::new_err("grid spec: each axis must be a dict"));
                    };
                    if let Some(toml::Value::String(key)) = t.get("key").cloned() {
                        let key = dotted(&key)
                            .map_err(|m| ConfigError::new_err(format!("grid axis: {m}")))?;
                        t.insert("key".into(), toml::Value::String(key));
                    }
                    axes.push(toml::Value::Table(t));
                }
                doc.insert("axis".into(), toml::Value::Array(axes));
            }
            _ => {
                if let Some(x) = to_toml(&v)? {
                    doc.insert(k, x);
                }
            }
        }
    }
    toml::to_string(&doc).map_err(|e| ConfigError::new_err(e.to_string()))
}

/// The grid file's TOML for a dict spec (for `kelvin.distributed`: one text for every task).
#[pyfunction]
fn grid_toml(spec: Bound<'_, PyDict>) -> PyResult<String> {
    grid_text_from_dict(&spec)
}

fn grid_failure(e: kelvin::grid::GridError) -> Failure {
    let msg = e.to_string();
    match e {
        kelvin::grid::GridError::Io { .. } => Failure::RunDir(msg),
        _ => Failure::Config(msg),
    }
}

/// Progress of a grid or population running on other threads: the runs finished and in all,
/// read by the Python side to draw its own bar (a notebook cannot show the terminal bar), and
/// a cancel flag it sets on KeyboardInterrupt (the runs not yet started then fail at once).
/// The counters are `kelvin_infer::Progress`'s, shared (`Arc`) with an inference's options.
#[pyclass(frozen)]
#[derive(Default)]
struct Progress(Arc<kelvin_infer::Progress>);

#[pymethods]
impl Progress {
    #[new]
    fn new() -> Self {
        Self::default()
    }
    /// Runs finished so far.
    #[getter]
    fn done(&self) -> u64 {
        self.0.done.load(Ordering::Relaxed)
    }
    /// Runs in all (0 until the grid is read and validated).
    #[getter]
    fn total(&self) -> u64 {
        self.0.total.load(Ordering::Relaxed)
    }
    /// Asks the runs not yet started to fail at once with "cancelled".
    fn cancel(&self) {
        self.0.cancelled.store(true, Ordering::Relaxed);
    }
}

/// Why a grid point of [`Progress::run`] failed (the `error` column of its rows).
#[derive(Debug, thiserror::Error)]
enum PointError {
    /// Not started: the grid was cancelled.
    #[error("cancelled")]
    Cancelled,
    /// The point's run failed.
    #[error(transparent)]
    Run(#[from] GridRunError),
}

impl Progress {
    /// `run_point` counted, or refused once cancelled.
    fn run(&self, p: &RunPoint, tables: &SharedTables) -> Result<RunResult, PointError> {
        if self.0.cancelled.load(Ordering::Relaxed) {
            return Err(PointError::Cancelled);
        }
        let r = run_point(p, tables);
        self.0.done.fetch_add(1, Ordering::Relaxed);
        Ok(r?)
    }
}

/// Runs a grid (a grid file's path, its TOML text or a dict) and returns its table as the
/// CSV text `kelvin grid` writes (`grid.csv`). The runs go in parallel on `jobs` threads with
/// the GIL released. `timing = False` leaves the `wall_s` column empty (`--no-timing`);
/// `shard = (k, n)` runs only the runs with `run_id % n == k`.
#[pyfunction]
#[pyo3(signature = (spec, is_path, jobs, progress, timing, shard=None, counter=None))]
#[allow(clippy::too_many_arguments)]
fn grid_csv(
    py: Python<'_>,
    spec: Bound<'_, PyAny>,
    is_path: bool,
    jobs: Option<usize>,
    progress: bool,
    timing: bool,
    shard: Option<(u64, u64)>,
    counter: Option<Py<Progress>>,
) -> PyResult<String> {
    let spec = if is_path {
        let p: PathBuf = spec.extract()?;
        GridSpec::from_path(&p).map_err(grid_failure)?
    } else if let Ok(d) = spec.downcast::<PyDict>() {
        let text = grid_text_from_dict(d)?;
        GridSpec::from_toml_str(&text, "<grid dict>").map_err(grid_failure)?
    } else {
        let text: String = spec.extract()?;
        GridSpec::from_toml_str(&text, "<grid text>").map_err(grid_failure)?
    };
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let counter = match counter {
        Some(c) => c,
        None => Py::new(py, Progress::default())?,
    };
    let counter = counter.get();
    let table =
        py.allow_threads(|| guarded(|| run_spec(&spec, jobs, progress, timing, shard, counter)))?;
    Ok(table.to_csv_string())
}

/// What `kelvin grid` does between reading the grid file and writing its table.
fn run_spec(
    spec: &GridSpec,
    jobs: usize,
    progress: bool,
    timing: bool,
    shard: Option<(u64, u64)>,
    counter: &Progress,
) -> Result<GridTable, Failure> {
    validate_spec(spec).map_err(grid_failure)?;
    let in_shard = |id: u64| shard.is_none_or(|(k, n)| id % n == k);
    let total = (0..spec.n_runs()).filter(|&id| in_shard(id)).count();
    counter.0.total.store(total as u64, Ordering::Relaxed);
    let first = match spec.run(0) {
        Some(p) => point_config(&p).map_err(|e| Failure::Config(e.to_string()))?,
        None => Config::default(),
    };
    if spec
        .axis_keys()
        .iter()
        .any(|k| k.starts_with("eos.") || k.starts_with("kap."))
    {
        for id in 1..spec.n_runs() {
            let Some(p) = spec.run(id) else { continue };
            let c = point_config(&p).map_err(|e| Failure::Config(e.to_string()))?;
            if c.eos != first.eos || c.kap != first.kap {
                return Err(Failure::Config(format!(
                    "the [eos] and [kap] sections must be the same for every grid point (one \
                     set of tables); run {id} differs from run 0"
                )));
            }
        }
    }
    let tables = SharedTables::load(&first).map_err(|e| Failure::Physics(e.to_string()))?;
    let opts = RunOptions {
        jobs,
        shard,
        resume_from: None,
        journal: None,
        progress,
        record_wall_time: timing,
        ..RunOptions::default()
    };
    run_grid(spec, &opts, &|p| Ok(counter.run(p, &tables)?)).map_err(grid_failure)
}

/// A planet value that is not a number, bool or string ([`axis_value`]).
#[derive(Debug, thiserror::Error)]
#[error("a planet value must be a number, bool or string, not {0}")]
struct NotAScalar(toml::Value);

/// A TOML scalar as a grid axis value.
fn axis_value(v: &toml::Value) -> Result<kelvin::grid::AxisValue, NotAScalar> {
    use kelvin::grid::AxisValue as A;
    Ok(match v {
        toml::Value::Float(x) => A::Float(*x),
        toml::Value::Integer(i) => A::Int(*i),
        toml::Value::Boolean(b) => A::Bool(*b),
        toml::Value::String(s) => A::Str(s.clone()),
        other => return Err(NotAScalar(other.clone())),
    })
}

/// A population: every planet (a dict of config keys, the same keys for all) with the shared
/// configuration `base`, sampled at `ages_gyr` (`None`: at the end of each planet's run, its
/// `run.age_gyr`), as a grid table whose axis columns are the
/// planets' keys and whose run ids are `offset + index`. Each planet is a one-run grid
/// (`kelvin grid` semantics: validated before anything runs, a failed run is a row); the
/// planets run on `jobs` threads with the GIL released. Returns the CSV text.
#[pyfunction]
#[pyo3(signature = (base, planets, ages_gyr, columns, jobs, timing, offset=0, check_only=false, counter=None))]
#[allow(clippy::too_many_arguments)]
fn population_csv(
    py: Python<'_>,
    base: Bound<'_, PyDict>,
    planets: Vec<Bound<'_, PyDict>>,
    ages_gyr: Option<Vec<f64>>,
    columns: Vec<String>,
    jobs: Option<usize>,
    timing: bool,
    offset: u64,
    check_only: bool,
    counter: Option<Py<Progress>>,
) -> PyResult<String> {
    use kelvin::grid::GridRow;
    let shared = table_from_dict(&base, "population config")?;
    let sample = |ages: &[f64]| {
        let mut sample = toml::Table::new();
        sample.insert(
            "ages_gyr".into(),
            toml::Value::Array(ages.iter().map(|a| toml::Value::Float(*a)).collect()),
        );
        sample.insert(
            "columns".into(),
            toml::Value::Array(
                columns
                    .iter()
                    .map(|c| toml::Value::String(c.clone()))
                    .collect(),
            ),
        );
        sample
    };
    let mut keys: Option<Vec<String>> = None;
    let mut specs = Vec::with_capacity(planets.len());
    let mut values = Vec::with_capacity(planets.len());
    for (i, p) in planets.iter().enumerate() {
        let id = offset + i as u64;
        let mut own = toml::Table::new();
        let mut these = Vec::new();
        let mut vals = Vec::new();
        for (k, v) in p.iter() {
            let k: String = k.extract()?;
            let key = dotted(&k).map_err(|m| ConfigError::new_err(format!("planet {id}: {m}")))?;
            let Some(v) = to_toml(&v)? else {
                return Err(ConfigError::new_err(format!(
                    "planet {id}: `{k}` has no value"
                )));
            };
            let v = normalise(&key, v);
            vals.push(
                axis_value(&v)
                    .map_err(|m| ConfigError::new_err(format!("planet {id}: `{k}`: {m}")))?,
            );
            set_key(&mut own, &key, v);
            these.push(key);
        }
        match &keys {
            None => keys = Some(these),
            Some(k) if *k == these => {}
            Some(k) => {
                return Err(ConfigError::new_err(format!(
                    "planet {id} has keys {these:?}, planet {offset} has {k:?}: every planet needs the same keys"
                )))
            }
        }
        let mut cfg = shared.clone();
        kelvin::config::merge(&mut cfg, own);
        let ages = match &ages_gyr {
            Some(a) => a.clone(),
            // the end of this planet's run: its configuration's run.age_gyr (an invalid
            // configuration is reported by the grid's check below, with the planet's id)
            None => vec![Config::from_table(cfg.clone(), &format!("planet {id}"))
                .map_or(Config::default().run.age_gyr, |c| c.run.age_gyr)],
        };
        let mut doc = toml::Table::new();
        doc.insert("base".into(), toml::Value::Table(cfg));
        doc.insert("sample".into(), toml::Value::Table(sample(&ages)));
        let text = toml::to_string(&doc).map_err(|e| ConfigError::new_err(e.to_string()))?;
        let spec = GridSpec::from_toml_str(&text, &format!("planet {id}"))
            .map_err(|e| PyErr::from(grid_failure(e)))?;
        validate_spec(&spec).map_err(|e| PyErr::from(grid_failure(e)))?;
        specs.push(spec);
        values.push(vals);
    }
    let keys = keys.unwrap_or_default();
    if check_only {
        return Ok(String::new());
    }
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let counter = match counter {
        Some(c) => c,
        None => Py::new(py, Progress::default())?,
    };
    let counter = counter.get();
    counter.0.total.store(specs.len() as u64, Ordering::Relaxed);
    let rows = py.allow_threads(|| {
        guarded(|| {
            let mut first: Option<Config> = None;
            for s in &specs {
                let c = match s.run(0) {
                    Some(p) => point_config(&p).map_err(|e| Failure::Config(e.to_string()))?,
                    None => Config::default(),
                };
                match &first {
                    None => first = Some(c),
                    Some(f) if f.eos != c.eos || f.kap != c.kap => {
                        return Err(Failure::Config(
                            "the [eos] and [kap] sections must be the same for every planet (one set of tables)".into(),
                        ))
                    }
                    Some(_) => {}
                }
            }
            let tables = SharedTables::load(&first.unwrap_or_default())
                .map_err(|e| Failure::Physics(e.to_string()))?;
            let opts = RunOptions {
                jobs: 1,
                shard: None,
                resume_from: None,
                journal: None,
                progress: false,
                record_wall_time: timing,
                ..RunOptions::default()
            };
            let pool = rayon_pool(jobs)?;
            let per: Vec<Result<Vec<GridRow>, Failure>> = pool.install(|| {
                use rayon::prelude::*;
                specs
                    .par_iter()
                    .with_max_len(1)
                    .map(|s| {
                        run_grid(s, &opts, &|p| Ok(counter.run(p, &tables)?))
                            .map(|t| t.rows)
                            .map_err(grid_failure)
                    })
                    .collect()
            });
            let mut rows = Vec::new();
            for (i, (r, vals)) in per.into_iter().zip(&values).enumerate() {
                for mut row in r? {
                    row.run_id = offset + i as u64;
                    row.axis_values = vals.clone();
                    rows.push(row);
                }
            }
            Ok(rows)
        })
    })?;
    let mut table = GridTable {
        axis_kinds: values
            .first()
            .map(|v| v.iter().map(|x| Some(x.kind())).collect())
            .unwrap_or_else(|| vec![None; keys.len()]),
        axis_keys: keys,
        columns,
        rows,
    };
    table.sort();
    Ok(table.to_csv_string())
}

fn rayon_pool(jobs: usize) -> Result<rayon::ThreadPool, Failure> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Failure::Physics(format!("cannot start {jobs} threads: {e}")))
}

/// Merges grid tables (CSV texts of shards) into one, as `kelvin grid merge`.
#[pyfunction]
fn merge_csv(texts: Vec<String>) -> PyResult<String> {
    let tables = texts
        .iter()
        .map(|t| GridTable::from_csv_str(t, Path::new("<shard>")))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| PyErr::from(grid_failure(e)))?;
    let merged = merge(&tables).map_err(|e| PyErr::from(grid_failure(e)))?;
    Ok(merged.to_csv_string())
}

/// The dotted config key of a keyword (`mass_mearth` → `planet.mass_mearth`), checked.
#[pyfunction]
fn dotted_key(name: &str) -> PyResult<String> {
    let key = dotted(name).map_err(|e| ConfigError::new_err(e.to_string()))?;
    if key != "preset" {
        kelvin::gridrun::validate_key(&key).map_err(|e| ConfigError::new_err(e.to_string()))?;
    }
    Ok(key)
}

/// Every key: (section, key, unit, default as a TOML literal or None when unset, meaning).
#[pyfunction]
fn defaults() -> Vec<(String, String, String, Option<String>, String)> {
    let d =
        toml::Value::try_from(Config::default()).unwrap_or(toml::Value::Table(toml::Table::new()));
    let mut out = Vec::new();
    for (sec, fields) in sections() {
        for f in fields {
            let unit = if f.unit.is_empty() { "1" } else { f.unit };
            out.push((
                sec.to_string(),
                f.key.to_string(),
                unit.to_string(),
                d.get(sec).and_then(|s| s.get(f.key)).map(|v| v.to_string()),
                f.doc.to_string(),
            ));
        }
    }
    out
}

/// What `kelvin defaults` prints.
#[pyfunction]
fn defaults_toml() -> String {
    kelvin::config::defaults_toml()
}

/// Quantities of [`eos_eval`], in order.
const EOS_COLUMNS: &[&str] = &[
    "p_dyn_cm2",
    "rho_cgs",
    "s_kb",
    "s_cgs",
    "u_erg_g",
    "grad_ad",
    "chi_rho",
    "chi_t",
    "c_p",
    "c_v",
    "gamma1",
    "mu",
    "frac_table",
];

/// The EOS at each (P [bar], T [K]) point, as `kelvin eos` evaluates one: the direct
/// mixture of `[eos]` (id, y, z, metals). A point the EOS refuses (or a non-positive or
/// non-finite input) gives NaN. Returns (column names, one list per column).
#[pyfunction]
#[pyo3(signature = (p_bar, t_k, y, z, eos, metals))]
fn eos_eval(
    py: Python<'_>,
    p_bar: Vec<f64>,
    t_k: Vec<f64>,
    y: f64,
    z: f64,
    eos: String,
    metals: String,
) -> PyResult<(Vec<&'static str>, Vec<Vec<f64>>)> {
    if p_bar.len() != t_k.len() {
        return Err(PyValueError::new_err("p_bar and t_k differ in length"));
    }
    let config_err = |e: kelvin::config::ConfigError| ConfigError::new_err(e.to_string());
    let cfg = kelvin::config::EosConfig {
        id: kelvin::config::parse_choice("eos", "id", &eos).map_err(config_err)?,
        y,
        z,
        metals: kelvin::config::parse_choice("eos", "metals", &metals).map_err(config_err)?,
        premixed: false,
        ..kelvin::config::EosConfig::default()
    };
    let cols = py.allow_threads(|| {
        guarded(|| {
            let comp =
                kelvin::physics::composition(&cfg).map_err(|e| Failure::Config(e.to_string()))?;
            let e =
                kelvin::physics::build_eos(&cfg).map_err(|e| Failure::Physics(e.to_string()))?;
            let mut cols: Vec<Vec<f64>> = (0..EOS_COLUMNS.len())
                .map(|_| Vec::with_capacity(p_bar.len()))
                .collect();
            for (&p, &t) in p_bar.iter().zip(&t_k) {
                let ok = p.is_finite() && p > 0.0 && t.is_finite() && t > 0.0;
                let row = match ok.then(|| e.eval_pt(&comp, (p * 1.0e6).ln(), t.ln())) {
                    Some(Ok(st)) => vec![
                        st.ln_p.exp(),
                        st.ln_rho.val.exp(),
                        kelvin::eos::s_kb_per_baryon(st.s.val),
                        st.s.val,
                        st.u.val,
                        st.grad_ad.val,
                        st.chi_rho,
                        st.chi_t,
                        st.cp,
                        st.cv,
                        st.gamma1,
                        st.mu,
                        st.frac_table,
                    ],
                    _ => vec![f64::NAN; EOS_COLUMNS.len()],
                };
                for (c, v) in cols.iter_mut().zip(row) {
                    c.push(v);
                }
            }
            Ok(cols)
        })
    })?;
    Ok((EOS_COLUMNS.to_vec(), cols))
}

/// The opacity of a run (`[kap]` defaults: the MESA r7623 blend) at each (rho [g cm^-3],
/// T [K]) point for mass fractions (y, z): κ [cm² g⁻¹], its logarithmic partials and the
/// low-temperature table's share. A refused point gives NaN.
#[pyfunction]
fn opacity_eval(
    py: Python<'_>,
    rho_cgs: Vec<f64>,
    t_k: Vec<f64>,
    y: f64,
    z: f64,
) -> PyResult<(Vec<&'static str>, Vec<Vec<f64>>)> {
    if rho_cgs.len() != t_k.len() {
        return Err(PyValueError::new_err("rho_cgs and t_k differ in length"));
    }
    let names = vec![
        "kappa_cm2_g",
        "dlnkappa_dlnrho",
        "dlnkappa_dlnt",
        "frac_lowt",
    ];
    let cols = py.allow_threads(|| {
        guarded(|| {
            let mut cfg = Config::default();
            cfg.eos.y = y;
            cfg.eos.z = z;
            // Point values: the combination itself, not the grid re-tabulated from it.
            cfg.kap.tabulated = false;
            let comp = kelvin::physics::composition(&cfg.eos)
                .map_err(|e| Failure::Config(e.to_string()))?;
            let tables = SharedTables::load(&cfg).map_err(|e| Failure::Physics(e.to_string()))?;
            let mut cols: Vec<Vec<f64>> =
                (0..4).map(|_| Vec::with_capacity(rho_cgs.len())).collect();
            for (&r, &t) in rho_cgs.iter().zip(&t_k) {
                let ok = r.is_finite() && r > 0.0 && t.is_finite() && t > 0.0;
                let row = match ok.then(|| tables.opacity.kappa(&comp, r.ln(), t.ln())) {
                    Some(Ok(k)) => vec![
                        k.ln_kappa.exp(),
                        k.d_ln_kappa_d_ln_rho,
                        k.d_ln_kappa_d_ln_t,
                        k.frac_lowt,
                    ],
                    _ => vec![f64::NAN; 4],
                };
                for (c, v) in cols.iter_mut().zip(row) {
                    c.push(v);
                }
            }
            Ok(cols)
        })
    })?;
    Ok((names, cols))
}

/// The crate's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The extension module.
#[pymodule]
fn _kelvin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("PhysicsError", py.get_type::<PhysicsError>())?;
    m.add("RunDirError", py.get_type::<RunDirError>())?;
    m.add_function(wrap_pyfunction!(resolve_config, m)?)?;
    m.add_function(wrap_pyfunction!(config_json, m)?)?;
    m.add_function(wrap_pyfunction!(evolve_track, m)?)?;
    m.add_class::<TrackData>()?;
    m.add_function(wrap_pyfunction!(copy_run, m)?)?;
    m.add_function(wrap_pyfunction!(grid_toml, m)?)?;
    m.add_class::<Progress>()?;
    m.add_function(wrap_pyfunction!(grid_csv, m)?)?;
    m.add_function(wrap_pyfunction!(merge_csv, m)?)?;
    m.add_function(wrap_pyfunction!(population_csv, m)?)?;
    m.add_function(wrap_pyfunction!(dotted_key, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(defaults_toml, m)?)?;
    m.add_function(wrap_pyfunction!(eos_eval, m)?)?;
    m.add_function(wrap_pyfunction!(opacity_eval, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_class::<infer::InferResult>()?;
    m.add_function(wrap_pyfunction!(infer::infer_run, m)?)?;
    Ok(())
}
