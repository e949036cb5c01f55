//! The inert heavy-element core (CR16 §2.4).

use super::PhysicsError;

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
