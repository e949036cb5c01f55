//! CR16 §5–6 mass-loss experiments: mass–radius, low density, proxy, τ_env, population.
//!
//! (Being written: this module is a placeholder until its experiment lands.)
