//! Reading the tables: the data directory, each file's size and SHA-256, and the
//! constructors of [`Cms19`].

use super::error::{parse_err, Cms19Error};
use super::{Cms19, Cms19File, Cms19Grid, Cms19Options, Cms19Table, FileChecksum, KELVIN_DATA_ENV};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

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
