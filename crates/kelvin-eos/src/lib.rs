//! Equations of state for H/He envelopes.
//!
//! - [`scvh95`]: Saumon, Chabrier & van Horn (1995) tables, embedded, mixed by the
//!   additive-volume rule, extended to an ideal gas where the tables end.
//! - [`cms19`]: Chabrier, Mazevet & Soubiran (2019) / Chabrier & Debras (2021) tables, read
//!   from a directory the user gives.
//! - [`premixed`]: any of them pre-mixed for one composition on a lazily built table (speed).
//! - [`ideal`]: the ideal H₂/He(+Z) gas used as the low-density extension.
//! - [`dual`]: second-order forward-mode derivatives in (ln P, ln T) used by [`ideal`].
//!
//! Entropy convention: every `s` is the specific entropy in erg g⁻¹ K⁻¹. CR16's s_max law is in
//! k_B per baryon; convert with [`s_kb_per_baryon`] / [`s_cgs_from_kb_per_baryon`].
#![deny(missing_docs)]

pub mod cms19;
pub mod config;
pub mod dual;
pub mod ideal;
pub mod premixed;
pub mod scvh95;

pub use premixed::{Premixed, PremixedGrid};
pub use scvh95::{MetalTreatment, PptTreatment, Scvh95, Scvh95Options};

use kelvin_api::constants::{K_BOLTZMANN_CGS, M_U_CGS};
use serde::{Deserialize, Serialize};

/// The equation of state a run configuration names (`eos.id`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum EosId {
    /// [`Scvh95`], embedded (CR16 §2).
    #[default]
    Scvh95,
    /// [`cms19::Cms19`] from the CMS19 pure-H and pure-He tables ([`cms19::Cms19Table::Ivl`]).
    Cms19,
    /// [`cms19::Cms19`] from the CD21 mixture tables ([`cms19::Cms19Table::Cd21`]).
    Cd21,
}

impl EosId {
    /// Config name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Scvh95 => "scvh95",
            Self::Cms19 => "cms19",
            Self::Cd21 => "cd21",
        }
    }
}

/// How metals enter the SCvH EOS, as a run configuration names it (`eos.metals`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Metals {
    /// [`MetalTreatment::AsHelium`] (MESA r7623).
    #[default]
    AsHelium,
    /// [`MetalTreatment::water_like`]: a third additive-volume component.
    AdditiveVolume,
}

impl Metals {
    /// Config name.
    pub fn name(self) -> &'static str {
        match self {
            Self::AsHelium => "as_helium",
            Self::AdditiveVolume => "additive_volume",
        }
    }

    /// The treatment [`Scvh95`] applies.
    pub fn treatment(self) -> MetalTreatment {
        match self {
            Self::AsHelium => MetalTreatment::AsHelium,
            Self::AdditiveVolume => MetalTreatment::water_like(),
        }
    }
}

/// Specific entropy in k_B per baryon from erg g⁻¹ K⁻¹: s m_u / k_B (a baryon counted as one
/// atomic mass unit, as MESA's `s / (N_A k_B)`).
pub fn s_kb_per_baryon(s_cgs: f64) -> f64 {
    s_cgs * M_U_CGS / K_BOLTZMANN_CGS
}

/// Inverse of [`s_kb_per_baryon`]: erg g⁻¹ K⁻¹ from k_B per baryon.
pub fn s_cgs_from_kb_per_baryon(s_kb: f64) -> f64 {
    s_kb * K_BOLTZMANN_CGS / M_U_CGS
}
