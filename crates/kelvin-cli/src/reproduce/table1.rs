//! `kelvin reproduce table1`: CR16 Table 1 (gas giants with 50/50 ice–rock cores, L_core = 0,
//! no mass loss, radii at 0.3, 1 and 4.5 Gyr), computed and compared with the paper.

use super::common::{base_config, jobs_or_cores, out_or_default, progress, ReproduceArgs};
use kelvin_experiments::reference::{ReferenceSource, TABLE1_FILE};
use kelvin_experiments::table1::reproduce_table1;

/// Runs `kelvin reproduce table1 [--reference F] [--config F] [--out DIR] [--jobs N]`.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let reference = ReferenceSource::or_embedded(a.reference.as_deref(), TABLE1_FILE);
    let base = base_config(a)?;
    let out = out_or_default(a, "table1");
    let jobs = jobs_or_cores(a.jobs);
    let o = reproduce_table1(&reference, &base, &out, jobs, progress())?;
    print!("{}", o.text);
    let names: Vec<String> = o.files.iter().map(|p| p.display().to_string()).collect();
    println!("written: {}", names.join(", "));
    Ok(())
}
