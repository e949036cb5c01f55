//! Equations of state for H/He envelopes.
//!
//! - [`scvh95`]: Saumon, Chabrier & van Horn (1995) tables, embedded, mixed by the
//!   additive-volume rule, extended to an ideal gas where the tables end.
//! - [`cms19`]: Chabrier, Mazevet & Soubiran (2019) / Chabrier & Debras (2021) tables, read
//!   from a directory the user gives.
//! - [`ideal`]: the ideal H₂/He(+Z) gas used as the low-density extension.
#![deny(missing_docs)]

pub mod cms19;
pub mod ideal;
pub mod scvh95;
