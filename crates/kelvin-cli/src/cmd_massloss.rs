//! `kelvin reproduce` for the experiments of this module (placeholder until they land).

use crate::cmd_reproduce::ReproduceArgs;

/// Runs the experiment named in `a`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    Err(format!("`kelvin reproduce {:?}` is not built yet", a.experiment).into())
}
