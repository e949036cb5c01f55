//! CR16 §3.2 mass-loss benchmarks, Kepler-36 and the hysteresis experiment.
//!
//! (Being written: this module is a placeholder until its experiment lands.)
