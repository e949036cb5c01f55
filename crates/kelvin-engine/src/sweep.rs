//! Robustness sweep: a coarse grid over the domain, run in parallel, outcomes counted.

use crate::controls::Controls;
use crate::error::EngineError;
use crate::evolve::{evolve, NullObserver, RunSummary};
use crate::physics::Physics;
use crate::planet::{CoreKind, PlanetSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The axes of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepGrid {
    /// Total masses [M⊕].
    pub mass_mearth: Vec<f64>,
    /// Envelope mass fractions.
    pub f_env: Vec<f64>,
    /// Fluxes [F⊕].
    pub flux_fearth: Vec<f64>,
    /// Core kinds.
    pub core_kind: Vec<CoreKind>,
    /// Final age [yr].
    pub max_age_yr: f64,
    /// Mass loss on.
    pub mass_loss: bool,
}

impl Default for SweepGrid {
    fn default() -> Self {
        Self {
            // 1–100 M⊕ and up to 11 M_J (≈ 3500 M⊕): the domain the engine promises to cover.
            mass_mearth: vec![1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 3500.0],
            f_env: vec![1e-4, 1e-3, 1e-2, 0.1, 0.5, 0.9],
            flux_fearth: vec![0.1, 10.0, 1000.0, 1e4],
            core_kind: vec![CoreKind::Rocky, CoreKind::IceRock],
            max_age_yr: 1e10,
            mass_loss: true,
        }
    }
}

impl SweepGrid {
    /// Every planet of the grid.
    pub fn planets(&self) -> Vec<PlanetSpec> {
        let mut out = Vec::new();
        for &m in &self.mass_mearth {
            for &f in &self.f_env {
                for &fl in &self.flux_fearth {
                    for &ck in &self.core_kind {
                        out.push(PlanetSpec {
                            mass_mearth: Some(m),
                            f_env: Some(f),
                            core_mass_mearth: None,
                            envelope_mass_mearth: None,
                            a_au: None,
                            flux_fearth: Some(fl),
                            core_kind: ck,
                            max_age_yr: self.max_age_yr,
                            mass_loss: self.mass_loss,
                            ..PlanetSpec::default()
                        });
                    }
                }
            }
        }
        out
    }
}

/// One sweep point and its outcome.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The planet.
    pub planet: PlanetSpec,
    /// Stop label (`max_age`, …) or `error`.
    pub outcome: String,
    /// The error message when the run returned an error.
    pub error: Option<String>,
    /// The run summary when it ran.
    pub summary: Option<RunSummary>,
}

/// Outcomes of a sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepReport {
    /// Count per outcome label.
    pub counts: BTreeMap<String, usize>,
    /// Every point.
    pub points: Vec<SweepPoint>,
}

/// Runs every planet of `grid` (in parallel) with the physics from `make_physics` and counts
/// the stop reasons. A failed run is recorded, never fatal.
pub fn sweep<F>(grid: &SweepGrid, controls: &Controls, make_physics: F) -> SweepReport
where
    F: Fn(&PlanetSpec) -> Result<Physics, EngineError> + Sync,
{
    let points: Vec<SweepPoint> = grid
        .planets()
        .into_par_iter()
        .map(|planet| {
            let res = make_physics(&planet)
                .and_then(|phys| evolve(&planet, &phys, controls, &mut NullObserver));
            match res {
                Ok(s) => SweepPoint {
                    planet,
                    outcome: s.stop.label().to_string(),
                    error: None,
                    summary: Some(s),
                },
                Err(e) => SweepPoint {
                    planet,
                    outcome: "error".to_string(),
                    error: Some(e.to_string()),
                    summary: None,
                },
            }
        })
        .collect();
    let mut counts = BTreeMap::new();
    for p in &points {
        *counts.entry(p.outcome.clone()).or_insert(0) += 1;
    }
    SweepReport { counts, points }
}
