//! kelvin: evolution of planets with H/He envelopes.
pub use kelvin_api::constants;
