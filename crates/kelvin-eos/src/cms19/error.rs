//! Errors loading or parsing the CMS19/CD21 tables, and their [`EosError`] form.

use kelvin_api::EosError;
use std::path::PathBuf;
use thiserror::Error;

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

pub(super) fn parse_err(file: &str, line: usize, reason: String) -> Cms19Error {
    Cms19Error::Parse {
        file: file.to_string(),
        line,
        reason,
    }
}
