//! The host star's flux histories (CR16 §2.2–2.3).

use super::PhysicsError;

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
