//! Builds the microphysics objects named in a [`Config`](crate::config::Config).

use crate::config::{ConfigError, EosConfig};
use kelvin_api::{Composition, Eos};
use kelvin_eos::cms19::{Cms19, Cms19Table};
use kelvin_eos::{MetalTreatment, Scvh95, Scvh95Options};
use std::sync::Arc;
use thiserror::Error;

/// Errors building the physics of a run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PhysicsError {
    /// The configuration names something that does not exist.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An EOS could not be built (table missing, checksum mismatch, …).
    #[error("building the EOS: {0}")]
    Eos(#[from] kelvin_api::EosError),
    /// The CMS19 tables could not be loaded.
    #[error("loading the CMS19 tables: {0}")]
    Cms19(#[from] kelvin_eos::cms19::Cms19Error),
    /// An opacity could not be built.
    #[error("building the opacity: {0}")]
    Kap(#[from] kelvin_api::KapError),
    /// The composition is not a set of mass fractions.
    #[error("[eos] composition: {0}")]
    Composition(#[from] kelvin_api::CompositionError),
}

/// The envelope composition of an `[eos]` section.
pub fn composition(cfg: &EosConfig) -> Result<Composition, PhysicsError> {
    Ok(Composition::from_y_z(cfg.y, cfg.z)?)
}

/// The EOS named by an `[eos]` section.
pub fn build_eos(cfg: &EosConfig) -> Result<Arc<dyn Eos>, PhysicsError> {
    let metals = match cfg.metals.as_str() {
        "as_helium" => MetalTreatment::AsHelium,
        "additive_volume" => MetalTreatment::water_like(),
        other => {
            return Err(ConfigError::Invalid {
                section: "eos",
                key: "metals",
                value: other.into(),
                reason: "expected as_helium or additive_volume".into(),
            }
            .into())
        }
    };
    match cfg.id.as_str() {
        "scvh95" => Ok(Arc::new(Scvh95::with_options(Scvh95Options {
            metals,
            ..Scvh95Options::default()
        })?)),
        "cms19" | "cd21" => {
            let table = if cfg.id == "cms19" {
                Cms19Table::Ivl
            } else {
                Cms19Table::Cd21
            };
            let eos = match &cfg.data_dir {
                Some(dir) => Cms19::from_dir(dir, table)?,
                None => Cms19::from_env(table)?,
            };
            Ok(Arc::new(eos))
        }
        other => Err(ConfigError::Invalid {
            section: "eos",
            key: "id",
            value: other.into(),
            reason: "expected scvh95, cms19 or cd21".into(),
        }
        .into()),
    }
}
