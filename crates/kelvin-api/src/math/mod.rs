//! Numerical kernels shared by the physics crates and the solver.

pub mod interp;
pub mod rng;

pub use interp::{
    bicubic_power_coefficients, cross_derivative_from_slopes, hermite_node, node_slopes,
    slopes_along_x, slopes_along_y, Axis, Grid2, Hermite1, InterpError,
};
