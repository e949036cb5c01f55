//! The physics bundle of a run. The contract itself (outer boundary, core, host star,
//! escape, their inputs, outputs and errors) lives in [`kelvin_api::physics`] beside `Eos`
//! and `Opacity`; kelvin-planet implements it and the engine's tests implement stand-ins
//! ([`crate::testing`]).

pub use kelvin_api::physics::{
    Boundary, BoundaryInput, CoreModel, EscapeInput, EscapeRate, EscapeRegime, HostStar, MassLoss,
    OuterBoundary,
};
use kelvin_api::{Eos, Opacity};
use std::sync::Arc;

/// Every physics component of a run. Immutable and shareable between runs (grids in parallel).
#[derive(Clone)]
pub struct Physics {
    /// Equation of state.
    pub eos: Arc<dyn Eos>,
    /// Rosseland-mean opacity.
    pub opacity: Arc<dyn Opacity>,
    /// Outer boundary (atmosphere at fixed τ).
    pub boundary: Arc<dyn OuterBoundary>,
    /// Heavy-element core.
    pub core: Arc<dyn CoreModel>,
    /// Host star.
    pub host: Arc<dyn HostStar>,
    /// Escape model; `None` means no mass loss whatever the run description says.
    pub escape: Option<Arc<dyn MassLoss>>,
}

impl std::fmt::Debug for Physics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Physics")
            .field("eos", &self.eos.id())
            .field("opacity", &self.opacity.id())
            .field("boundary", &self.boundary.id())
            .field("core", &self.core.id())
            .field("host", &self.host.id())
            .field("escape", &self.escape.as_ref().map(|e| e.id()))
            .finish()
    }
}
