//! The opacity interface: Rosseland-mean κ(ρ, T; composition) with partials.

use crate::composition::Composition;
use thiserror::Error;

/// A Rosseland-mean opacity with its logarithmic partials.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KapState {
    /// ln κ [cm² g⁻¹].
    pub ln_kappa: f64,
    /// ∂ ln κ / ∂ ln ρ at constant T.
    pub d_ln_kappa_d_ln_rho: f64,
    /// ∂ ln κ / ∂ ln T at constant ρ.
    pub d_ln_kappa_d_ln_t: f64,
    /// Fraction of κ taken from the low-temperature (molecular) tables; 1 − this is from
    /// the high-temperature (OPAL) tables or the analytic extension, as MESA reports it.
    pub frac_lowt: f64,
}

impl KapState {
    /// κ [cm² g⁻¹].
    pub fn kappa(&self) -> f64 {
        self.ln_kappa.exp()
    }
}

/// Errors of an opacity.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum KapError {
    /// The input is NaN, infinite or unphysical.
    #[error("{kap}: invalid input {what} = {value}")]
    InvalidInput {
        /// Opacity id.
        kap: &'static str,
        /// Which argument.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The point lies outside every table and extension that can be justified.
    #[error("{kap}: point log10 rho = {log10_rho:.4}, log10 T = {log10_t:.4} is outside the domain: {reason}")]
    OutOfDomain {
        /// Opacity id.
        kap: &'static str,
        /// log10 ρ [g cm⁻³].
        log10_rho: f64,
        /// log10 T [K].
        log10_t: f64,
        /// What edge was crossed.
        reason: String,
    },
    /// A table could not be read or parsed.
    #[error("{table}: line {line}: {reason}")]
    Table {
        /// Table name or file path.
        table: String,
        /// 1-based line number (0 when not line-specific).
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

/// A Rosseland-mean opacity.
pub trait Opacity: Send + Sync {
    /// Prescription id (the config string), e.g. `"freedman08"`.
    fn id(&self) -> &'static str;

    /// κ and its partials at (ln ρ, ln T).
    fn kappa(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<KapState, KapError>;

    /// As [`Opacity::kappa`], for callers that read only κ and its partials (the structure
    /// equations and the atmosphere): an implementation may leave
    /// [`KapState::frac_lowt`] NaN where forming it costs time. By default, [`Opacity::kappa`].
    fn kappa_without_fraction(
        &self,
        comp: &Composition,
        ln_rho: f64,
        ln_t: f64,
    ) -> Result<KapState, KapError> {
        self.kappa(comp, ln_rho, ln_t)
    }
}
