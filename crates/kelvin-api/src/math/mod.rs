//! Numerical kernels shared by the physics crates and the solver.

pub mod interp;

pub use interp::{node_slopes, Axis, Grid2, Hermite1, InterpError};
