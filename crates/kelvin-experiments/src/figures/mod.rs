//! The figures of CR16 §5 with mass loss: the mass–radius relations (Fig. 1, [`massradius`]),
//! ultra-low-density planets (Fig. 2, [`lowdensity`]), radius as a proxy of the envelope
//! fraction (Fig. 3, [`proxy`]) and the envelope lifetime τ_env = M_env/Ṁ (Fig. 5,
//! [`tauenv`]). Each evolves its grid with mass loss on ([`crate::common::run_points`]),
//! samples each track at the ages it needs and writes a CSV, a summary and figures.

pub mod lowdensity;
pub mod massradius;
pub mod proxy;
pub mod tauenv;
