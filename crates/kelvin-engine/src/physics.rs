//! The engine-side physics interfaces: outer boundary, core, host star, escape.
//!
//! The real implementations live in `kelvin-planet`; they plug in through thin adapters that
//! implement these traits. The engine orchestrates: physics modules never call each other
//! (docs/decisions.md, "Workspace split by physics package"), so the engine asks the host for
//! fluxes and passes them on.

use crate::error::PhysicsError;
use kelvin_api::{Composition, Eos, Opacity};
use std::sync::Arc;

/// What the outer boundary is evaluated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryInput {
    /// Net intrinsic luminosity at the top of the envelope, L₁ [erg s⁻¹], outward positive;
    /// negative when the envelope is heated through its surface (T_int⁴ = L/(4πσR²) < 0,
    /// e.g. outer layers decompressing under mass loss). Boundaries must accept either sign.
    pub l_erg_s: f64,
    /// Radius of the top face of the outermost zone [cm].
    pub r_cm: f64,
    /// Total planet mass [g].
    pub m_g: f64,
    /// Planet age [s].
    pub age_s: f64,
    /// Bolometric stellar flux at the orbit (normal incidence, before albedo) [erg cm⁻² s⁻¹].
    pub f_bol_erg_cm2_s: f64,
    /// Bond albedo of the planet.
    pub bond_albedo: f64,
    /// A starting point (ln P_b, ln T_b) for an iterative boundary solve, e.g. the previous
    /// step's boundary; `None` for a cold start.
    pub guess: Option<(f64, f64)>,
}

/// Pressure and temperature at the base of the atmosphere (the top of zone 1), with the
/// partials the first block row of the Jacobian needs, and the derived radii.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Boundary {
    /// ln P_b [dyn cm⁻²].
    pub ln_p: f64,
    /// ln T_b [K].
    pub ln_t: f64,
    /// ∂ ln P_b / ∂L [(erg s⁻¹)⁻¹] (with respect to L itself, regular at L = 0).
    pub d_ln_p_d_l: f64,
    /// ∂ ln P_b / ∂ ln R.
    pub d_ln_p_d_ln_r: f64,
    /// ∂ ln T_b / ∂L [(erg s⁻¹)⁻¹] (with respect to L itself, regular at L = 0).
    pub d_ln_t_d_l: f64,
    /// ∂ ln T_b / ∂ ln R.
    pub d_ln_t_d_ln_r: f64,
    /// Radius at thermal optical depth τ = 2/3 (the reported planet radius) [cm].
    pub r_photo_cm: f64,
    /// Radius at visible optical depth τ_v = 1 (the mass-loss R_p of CR16 §2.3) [cm].
    pub r_visible_cm: f64,
    /// Pressure at τ_v = 1 [dyn cm⁻²].
    pub p_visible: f64,
    /// Temperature at τ_v = 1 [K].
    pub t_visible_k: f64,
    /// Planet equilibrium temperature [K].
    pub t_eq_k: f64,
}

/// The outer boundary condition at a fixed optical depth (CR16 §2.2).
pub trait OuterBoundary: Send + Sync {
    /// Prescription id, e.g. `"guillot10"`.
    fn id(&self) -> &'static str;
    /// P_b, T_b and partials for the given luminosity, radius, mass and irradiation.
    fn eval(
        &self,
        input: &BoundaryInput,
        eos: &dyn Eos,
        kap: &dyn Opacity,
        comp: &Composition,
    ) -> Result<Boundary, PhysicsError>;

    /// The τ = 2/3 and τ_v = 1 levels above a solved boundary, written into a copy of it
    /// (`r_photo_cm`, `r_visible_cm`, `p_visible`, `t_visible_k`). Called once per accepted
    /// model, not inside Newton. The default takes the boundary itself for both levels.
    /// A τ_v = 1 level below the boundary (`p_visible` > P_b) that the atmosphere model
    /// cannot reach may be returned with NaN `r_visible_cm` and `t_visible_k`: the engine
    /// then takes them from the envelope model at P = `p_visible`.
    fn photospheres(
        &self,
        input: &BoundaryInput,
        b: &Boundary,
        _eos: &dyn Eos,
        _kap: &dyn Opacity,
        _comp: &Composition,
    ) -> Result<Boundary, PhysicsError> {
        Ok(Boundary {
            r_photo_cm: input.r_cm,
            r_visible_cm: input.r_cm,
            p_visible: b.ln_p.exp(),
            t_visible_k: b.ln_t.exp(),
            ..*b
        })
    }
}

/// The inert heavy-element core (CR16 §2.4).
pub trait CoreModel: Send + Sync {
    /// Prescription id, e.g. `"rogers11"`.
    fn id(&self) -> &'static str;
    /// Core radius [cm] for a core mass [g].
    fn radius_cm(&self, m_core_g: f64) -> Result<f64, PhysicsError>;
    /// Effective specific heat c_v [erg g⁻¹ K⁻¹] of CR16 eq. (4).
    fn heat_capacity_erg_g_k(&self) -> f64;
    /// Radiogenic luminosity L_radio(t) [erg s⁻¹] of a core of mass m_core_g at age t.
    fn l_radio_erg_s(&self, m_core_g: f64, age_s: f64) -> Result<f64, PhysicsError>;
}

/// The host star: bolometric and XUV flux histories at an orbit.
pub trait HostStar: Send + Sync {
    /// Prescription id, e.g. `"ribas05"`.
    fn id(&self) -> &'static str;
    /// Stellar mass [g] (for the Hill radius).
    fn mass_g(&self) -> f64;
    /// Bolometric flux [erg cm⁻² s⁻¹] at distance `a_cm` and age `age_s`.
    fn f_bol_erg_cm2_s(&self, age_s: f64, a_cm: f64) -> Result<f64, PhysicsError>;
    /// XUV flux [erg cm⁻² s⁻¹] at distance `a_cm` and age `age_s`.
    fn f_xuv_erg_cm2_s(&self, age_s: f64, a_cm: f64) -> Result<f64, PhysicsError>;
    /// The orbit [cm] that receives bolometric flux `flux_erg_cm2_s` at age `age_s`.
    fn equivalent_orbit_cm(&self, age_s: f64, flux_erg_cm2_s: f64) -> Result<f64, PhysicsError>;
}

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

/// Every physics component of a run. Immutable and shareable between runs (grids in parallel).
#[derive(Clone)]
pub struct Physics {
    /// Equation of state.
    pub eos: Arc<dyn Eos>,
    /// Rosseland-mean opacity.
    pub opacity: Arc<dyn Opacity>,
    /// Outer boundary (atmosphere at fixed τ).
    pub boundary: Arc<dyn OuterBoundary>,
    /// Heavy-element core.
    pub core: Arc<dyn CoreModel>,
    /// Host star.
    pub host: Arc<dyn HostStar>,
    /// Escape model; `None` means no mass loss whatever the run description says.
    pub escape: Option<Arc<dyn MassLoss>>,
}

impl std::fmt::Debug for Physics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Physics")
            .field("eos", &self.eos.id())
            .field("opacity", &self.opacity.id())
            .field("boundary", &self.boundary.id())
            .field("core", &self.core.id())
            .field("host", &self.host.id())
            .field("escape", &self.escape.as_ref().map(|e| e.id()))
            .finish()
    }
}
