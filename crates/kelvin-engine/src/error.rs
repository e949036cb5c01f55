//! Errors of the engine: invalid input (reported before anything runs), physics failures that
//! propagate from the microphysics, and failures to build an initial model.

use kelvin_api::{EosError, KapError};
use thiserror::Error;

/// A boxed error from a physics adapter (boundary, core, host, escape).
pub type BoxedError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// An error raised by one of the physics components the engine calls through its traits.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PhysicsError {
    /// The equation of state failed at a zone.
    #[error("EOS at zone {zone}: {source}")]
    Eos {
        /// Zone index (1 = surface; 0 when not zone-specific).
        zone: usize,
        /// The EOS error.
        #[source]
        source: EosError,
    },
    /// The opacity failed at a zone.
    #[error("opacity at zone {zone}: {source}")]
    Opacity {
        /// Zone index (1 = surface; 0 when not zone-specific).
        zone: usize,
        /// The opacity error.
        #[source]
        source: KapError,
    },
    /// The outer boundary (atmosphere) failed.
    #[error("outer boundary `{id}` at L = {l_erg_s:.4e} erg/s, R = {r_cm:.4e} cm: {source}")]
    Boundary {
        /// Boundary id.
        id: &'static str,
        /// Luminosity given [erg s⁻¹].
        l_erg_s: f64,
        /// Radius given [cm].
        r_cm: f64,
        /// The adapter's error.
        #[source]
        source: BoxedError,
    },
    /// The heavy-element core model failed.
    #[error("core model `{id}`: {source}")]
    Core {
        /// Core model id.
        id: &'static str,
        /// The adapter's error.
        #[source]
        source: BoxedError,
    },
    /// The host-star model failed.
    #[error("host star `{id}` at age {age_s:.4e} s: {source}")]
    Host {
        /// Host model id.
        id: &'static str,
        /// Age [s].
        age_s: f64,
        /// The adapter's error.
        #[source]
        source: BoxedError,
    },
    /// The escape (mass-loss) model failed.
    #[error("escape model `{id}`: {source}")]
    Escape {
        /// Escape model id.
        id: &'static str,
        /// The adapter's error.
        #[source]
        source: BoxedError,
    },
    /// The escape model reports Roche-lobe overflow (R_EUV ≥ R_Hill): the envelope is not
    /// bound; the engine turns this into [`crate::StopReason::EnvelopeUnbound`].
    #[error("Roche-lobe overflow: R_EUV = {r_euv_cm:.4e} cm >= R_Hill = {r_hill_cm:.4e} cm")]
    RocheLobeOverflow {
        /// R_EUV [cm].
        r_euv_cm: f64,
        /// R_Hill [cm].
        r_hill_cm: f64,
    },
    /// A physics component returned a non-finite or unphysical value.
    #[error("{component}: returned {what} = {value}, which is not finite or not physical")]
    BadValue {
        /// Which component.
        component: &'static str,
        /// Which quantity.
        what: &'static str,
        /// The value returned.
        value: f64,
    },
}

/// Input that does not describe a planet or a run the engine can attempt.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum InputError {
    /// A numeric field is out of its allowed range.
    #[error("invalid input: {field} = {value} ({reason})")]
    OutOfRange {
        /// The field name as in the config.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range or why it is wrong.
        reason: &'static str,
    },
    /// An integer control is out of range.
    #[error("invalid control: {field} = {value} ({reason})")]
    BadCount {
        /// The field name.
        field: &'static str,
        /// The value given.
        value: usize,
        /// The allowed range.
        reason: &'static str,
    },
}

/// Everything that can go wrong in [`crate::evolve`] outside the normal stop reasons.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EngineError {
    /// Invalid planet description or controls.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A physics component failed where no retry is possible (e.g. at set-up).
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// The initial model could not be built.
    #[error("initial model: {reason}")]
    InitialModel {
        /// What failed, with the numbers.
        reason: String,
    },
    /// A checkpoint could not be read or does not belong to the run it is resumed with.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// Why a [`crate::Checkpoint`] cannot be read or resumed.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The bytes do not start with the checkpoint header.
    #[error("not a kelvin checkpoint (header missing)")]
    NotACheckpoint,
    /// Written in a format version this build does not read.
    #[error("checkpoint format version {found}; this build reads version {supported}")]
    UnsupportedVersion {
        /// Version in the bytes.
        found: u32,
        /// Version this build reads and writes.
        supported: u32,
    },
    /// Truncated, damaged (checksum mismatch) or inconsistent contents.
    #[error("corrupt checkpoint: {reason}")]
    Corrupt {
        /// What is wrong.
        reason: String,
    },
    /// The checkpoint was written by a run with other inputs than the resumed one.
    #[error("checkpoint belongs to another run: its {what} differ")]
    Mismatch {
        /// Which input differs (`planet`, `controls` or `physics`).
        what: &'static str,
    },
}
