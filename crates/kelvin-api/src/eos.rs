//! The equation-of-state interface.
//!
//! An EOS is evaluated at (ln P, ln T) — the solver's zone variables and the axes of the SCvH
//! tables — and returns every quantity with its partials in ln P and ln T. A (ln ρ, ln T) form
//! is provided on top of it; [`EosState::d_d_ln_rho_at_t`] and friends change basis.

use crate::composition::Composition;
use thiserror::Error;

/// A value and its partial derivatives with respect to ln P (at constant T) and ln T (at
/// constant P).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dpt {
    /// The value.
    pub val: f64,
    /// ∂ val / ∂ ln P at constant T.
    pub d_ln_p: f64,
    /// ∂ val / ∂ ln T at constant P.
    pub d_ln_t: f64,
}

impl Dpt {
    /// A constant (zero partials).
    pub const fn constant(val: f64) -> Self {
        Self {
            val,
            d_ln_p: 0.0,
            d_ln_t: 0.0,
        }
    }
}

/// The thermodynamic state at one (P, T) point, cgs, with partials in (ln P, ln T).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EosState {
    /// ln P [dyn cm⁻²] (the input, or the solution of a ρ–T inversion).
    pub ln_p: f64,
    /// ln T [K].
    pub ln_t: f64,
    /// ln ρ [g cm⁻³].
    pub ln_rho: Dpt,
    /// Specific entropy s [erg g⁻¹ K⁻¹].
    pub s: Dpt,
    /// Specific internal energy u [erg g⁻¹].
    pub u: Dpt,
    /// Adiabatic gradient ∇_ad = (∂ ln T / ∂ ln P)_s.
    pub grad_ad: Dpt,
    /// χ_ρ = (∂ ln P / ∂ ln ρ)_T.
    pub chi_rho: f64,
    /// χ_T = (∂ ln P / ∂ ln T)_ρ.
    pub chi_t: f64,
    /// Specific heat at constant pressure c_p [erg g⁻¹ K⁻¹].
    pub cp: f64,
    /// Specific heat at constant volume c_v [erg g⁻¹ K⁻¹].
    pub cv: f64,
    /// First adiabatic exponent Γ₁ = (∂ ln P / ∂ ln ρ)_s.
    pub gamma1: f64,
    /// Mean molecular weight μ (mass per particle in units of m_u), free electrons counted.
    pub mu: f64,
    /// Fraction of the result that came from the primary tables (1 = tables only,
    /// 0 = the ideal-gas extension only), as MESA reports its EOS blend fractions.
    pub frac_table: f64,
}

impl EosState {
    /// Converts a partial pair from the (ln P, ln T) basis to ∂/∂ ln ρ at constant T.
    pub fn d_d_ln_rho_at_t(&self, q: Dpt) -> f64 {
        q.d_ln_p * self.chi_rho
    }

    /// Converts a partial pair from the (ln P, ln T) basis to ∂/∂ ln T at constant ρ.
    pub fn d_d_ln_t_at_rho(&self, q: Dpt) -> f64 {
        q.d_ln_t + q.d_ln_p * self.chi_t
    }
}

/// Errors of an equation of state.
#[derive(Debug, Clone, Error, PartialEq)]
#[non_exhaustive]
pub enum EosError {
    /// The input point is NaN, infinite, or otherwise not a state (e.g. a negative density).
    #[error("{eos}: invalid input {what} = {value}")]
    InvalidInput {
        /// EOS id.
        eos: &'static str,
        /// Which argument.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The point lies outside the region the EOS can justify (tables plus extension).
    #[error(
        "{eos}: point log10 P = {log10_p:.4}, log10 T = {log10_t:.4} (Y = {y:.3}) is outside \
         the domain: {reason}"
    )]
    OutOfDomain {
        /// EOS id.
        eos: &'static str,
        /// log10 P [dyn cm⁻²].
        log10_p: f64,
        /// log10 T [K].
        log10_t: f64,
        /// Helium fraction used.
        y: f64,
        /// What edge was crossed.
        reason: String,
    },
    /// A ρ–T evaluation could not find the pressure.
    #[error(
        "{eos}: no pressure found for log10 rho = {log10_rho:.4}, log10 T = {log10_t:.4}: {reason}"
    )]
    Inversion {
        /// EOS id.
        eos: &'static str,
        /// log10 ρ [g cm⁻³].
        log10_rho: f64,
        /// log10 T [K].
        log10_t: f64,
        /// Why it failed.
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
    /// The composition is not supported by this EOS.
    #[error("{eos}: unsupported composition X = {x}, Y = {y}, Z = {z}: {reason}")]
    Composition {
        /// EOS id.
        eos: &'static str,
        /// Hydrogen fraction.
        x: f64,
        /// Helium fraction.
        y: f64,
        /// Metal fraction.
        z: f64,
        /// Why.
        reason: String,
    },
}

/// An equation of state for H/He(/Z) mixtures.
pub trait Eos: Send + Sync {
    /// Prescription id (the config string), e.g. `"scvh95"`.
    fn id(&self) -> &'static str;

    /// The state at (ln P, ln T) for the given composition.
    fn eval_pt(&self, comp: &Composition, ln_p: f64, ln_t: f64) -> Result<EosState, EosError>;

    /// The state at (ln ρ, ln T): solves ln ρ(ln P, ln T) = ln ρ for ln P by safeguarded Newton,
    /// starting from the ideal-gas pressure with μ = 2.3.
    fn eval_rho_t(&self, comp: &Composition, ln_rho: f64, ln_t: f64) -> Result<EosState, EosError> {
        invert_rho_t(self, comp, ln_rho, ln_t)
    }
}

/// Newton inversion of ln ρ(ln P, ln T) used by the default [`Eos::eval_rho_t`].
fn invert_rho_t<E: Eos + ?Sized>(
    eos: &E,
    comp: &Composition,
    ln_rho: f64,
    ln_t: f64,
) -> Result<EosState, EosError> {
    use crate::constants::{K_BOLTZMANN_CGS, M_U_CGS};
    if !ln_rho.is_finite() {
        return Err(EosError::InvalidInput {
            eos: eos.id(),
            what: "ln_rho",
            value: ln_rho,
        });
    }
    if !ln_t.is_finite() {
        return Err(EosError::InvalidInput {
            eos: eos.id(),
            what: "ln_t",
            value: ln_t,
        });
    }
    let fail = |reason: String| EosError::Inversion {
        eos: eos.id(),
        log10_rho: ln_rho / std::f64::consts::LN_10,
        log10_t: ln_t / std::f64::consts::LN_10,
        reason,
    };
    // Ideal-gas first guess, P = ρ k T / (μ m_u) with μ = 2.3.
    let mut ln_p = ln_rho + ln_t + (K_BOLTZMANN_CGS / (2.3 * M_U_CGS)).ln();
    for _ in 0..60 {
        let st = eos.eval_pt(comp, ln_p, ln_t)?;
        let f = st.ln_rho.val - ln_rho;
        if f.abs() < 1e-12 {
            return Ok(st);
        }
        let dfdp = st.ln_rho.d_ln_p;
        if !(dfdp.is_finite() && dfdp > 0.0) {
            return Err(fail(format!("d ln rho / d ln P = {dfdp} is not positive")));
        }
        let step = (-f / dfdp).clamp(-2.0, 2.0);
        ln_p += step;
    }
    Err(fail("Newton did not converge in 60 iterations".into()))
}
