//! Atmospheric escape (CR16 §2.3 and the models beyond it).

use super::PhysicsError;

/// What the escape model is evaluated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeInput {
    /// Planet age [s].
    pub age_s: f64,
    /// Total planet mass [g].
    pub m_p_g: f64,
    /// Radius at τ_v = 1 [cm].
    pub r_visible_cm: f64,
    /// Pressure at τ_v = 1 [dyn cm⁻²].
    pub p_visible: f64,
    /// Temperature at τ_v = 1 [K].
    pub t_visible_k: f64,
    /// Radius at τ = 2/3 [cm].
    pub r_photo_cm: f64,
    /// XUV flux at the planet [erg cm⁻² s⁻¹].
    pub f_xuv_erg_cm2_s: f64,
    /// Orbital distance [cm].
    pub a_cm: f64,
    /// Host star mass [g].
    pub m_star_g: f64,
    /// Intrinsic luminosity at the top of the envelope L_int [erg s⁻¹] (core-powered loss).
    pub l_int_erg_s: f64,
    /// Planet equilibrium temperature [K] (core-powered loss, hydro-based escape).
    pub t_eq_k: f64,
    /// Core mass [g] (the energy limit of core-powered loss).
    pub m_core_g: f64,
    /// Core radius [cm] (the energy limit of core-powered loss).
    pub r_core_cm: f64,
}

/// Which escape regime set the rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum EscapeRegime {
    /// No mass loss (switched off, or before the mass-loss start age).
    #[default]
    None,
    /// Energy-limited escape (CR16 eq. 1).
    EnergyLimited,
    /// Radiation/recombination-limited escape (CR16 eq. 3, Murray-Clay et al. 2009 eq. 20).
    RecombinationLimited,
    /// Hydro-based approximation (Kubyshkina et al. 2018).
    HydroBased,
    /// Core-powered mass loss (Gupta & Schlichting 2019).
    CorePowered,
    /// Boil-off (Owen & Wu 2016).
    BoilOff,
}

impl EscapeRegime {
    /// The column string (`none`, `energy_limited`, `recombination_limited`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::None => "none",
            Self::EnergyLimited => "energy_limited",
            Self::RecombinationLimited => "recombination_limited",
            Self::HydroBased => "hydro_based",
            Self::CorePowered => "core_powered",
            Self::BoilOff => "boil_off",
        }
    }
}

/// A mass-loss rate and the regime that set it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeRate {
    /// Mass-loss rate |dM/dt| ≥ 0 [g s⁻¹].
    pub mdot_g_s: f64,
    /// Which regime set it.
    pub regime: EscapeRegime,
}

/// Photo-evaporative escape (CR16 §2.3).
pub trait MassLoss: Send + Sync {
    /// Prescription id, e.g. `"cr16"`.
    fn id(&self) -> &'static str;
    /// The mass-loss rate in the current state.
    fn rate(&self, input: &EscapeInput) -> Result<EscapeRate, PhysicsError>;
}
