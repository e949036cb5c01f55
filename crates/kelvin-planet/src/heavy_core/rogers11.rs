//! Core mass–radius fits of CR16 §2.4 from the Rogers et al. (2011, ApJ 738, 59) models.
//!
//! CR16 quote (Earth units, M in M⊕, R in R⊕):
//! - rocky (70 % silicate, 30 % Fe): R_c = 0.97 M_c^0.28;
//! - ice–rock (67 % H₂O, 23 % silicate, 10 % Fe): R_c = 1.27 M_c^0.27.
//!
//! CR16 apply them to the low-mass cores of their sub-Neptune grids (1–20 M⊕ planets); they
//! are power laws and are evaluated for any positive mass, without compression by the
//! envelope (CR16 §2.4 neglect it).

/// Exponent of the rocky core's mass–radius power law (CR16 §2.1).
pub const ROCKY_EXPONENT: f64 = 0.28;

/// Rocky core radius [R⊕] for mass [M⊕]: 0.97 M^0.28 (CR16 §2.4, Rogers et al. 2011).
pub fn radius_rocky_rearth(mass_mearth: f64) -> f64 {
    0.97 * mass_mearth.powf(ROCKY_EXPONENT)
}

/// Ice–rock core radius [R⊕] for mass [M⊕]: 1.27 M^0.27 (CR16 §2.4, Rogers et al. 2011).
pub fn radius_ice_rock_rearth(mass_mearth: f64) -> f64 {
    1.27 * mass_mearth.powf(0.27)
}
