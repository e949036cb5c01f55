//! The options of [`Scvh95`](super::Scvh95): how metals enter, and the plasma phase
//! transition's treatment ([`PptTreatment`], in [`super::ppt`]).

use super::ppt::PptTreatment;

/// How the metals Z enter the SCvH (H/He-only) tables.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MetalTreatment {
    /// Metals counted as helium, Y_eff = 1 − X (MESA r7623 in the SCvH region; shared
    /// docs/physics-params.md §5a). The default.
    AsHelium,
    /// Metals as a third additive-volume component, a Noble–Abel gas
    /// ([`crate::ideal::noble_abel`]) of molecular weight `mu_z` \[m_u\] and limiting density
    /// `rho0_cgs` \[g cm⁻³\], with its particles in the ideal entropy of mixing.
    AdditiveVolume {
        /// Molecular weight \[m_u\].
        mu_z: f64,
        /// Limiting (close-packed) density \[g cm⁻³\].
        rho0_cgs: f64,
    },
}

impl MetalTreatment {
    /// [`MetalTreatment::AdditiveVolume`] with water-like metals: μ_Z = 18.015 and
    /// ρ₀ = 2 g cm⁻³ (of the order of compressed water at 10–100 GPa). A rough model.
    pub const fn water_like() -> Self {
        Self::AdditiveVolume {
            mu_z: 18.015,
            rho0_cgs: 2.0,
        }
    }
}

/// Options of [`Scvh95`](super::Scvh95).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scvh95Options {
    /// Metals. Default [`MetalTreatment::AsHelium`].
    pub metals: MetalTreatment,
    /// PPT. Default [`PptTreatment::Smoothed`].
    pub ppt: PptTreatment,
}

impl Default for Scvh95Options {
    fn default() -> Self {
        Self {
            metals: MetalTreatment::AsHelium,
            ppt: PptTreatment::Smoothed,
        }
    }
}
