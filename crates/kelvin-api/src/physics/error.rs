//! Errors of the physics components, as the engine receives them.

use crate::{EosError, KapError};
use thiserror::Error;

/// A boxed error of a physics implementation (boundary, core, host, escape).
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
        /// The implementation's error.
        #[source]
        source: BoxedError,
    },
    /// The heavy-element core model failed.
    #[error("core model `{id}`: {source}")]
    Core {
        /// Core model id.
        id: &'static str,
        /// The implementation's error.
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
        /// The implementation's error.
        #[source]
        source: BoxedError,
    },
    /// The escape (mass-loss) model failed.
    #[error("escape model `{id}`: {source}")]
    Escape {
        /// Escape model id.
        id: &'static str,
        /// The implementation's error.
        #[source]
        source: BoxedError,
    },
    /// The escape model reports Roche-lobe overflow (R_EUV ≥ R_Hill): the envelope is not
    /// bound; the engine ends the track there (the envelope is unbound).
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
