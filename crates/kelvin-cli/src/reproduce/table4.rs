//! `kelvin reproduce table4`: CR16 Table 4, the radius model refitted to kelvin's own grid
//! (rocky and ice–rock cores) and compared with the paper's coefficients.

use super::common::{base_config, jobs_or_cores, out_or_default, progress, ReproduceArgs};
use kelvin::config::CoreChoice;
use kelvin_experiments::reference::{ReferenceSource, TABLE4_FILE};
use kelvin_experiments::table4::reproduce_table4;

/// Runs `kelvin reproduce table4` for rocky and ice–rock cores.
pub fn run(a: &ReproduceArgs) -> Result<(), Box<dyn std::error::Error>> {
    let reference = ReferenceSource::or_embedded(a.reference.as_deref(), TABLE4_FILE);
    let base = base_config(a)?;
    let out = out_or_default(a, "table4");
    let jobs = jobs_or_cores(a.jobs);
    for core in [CoreChoice::Rocky, CoreChoice::Icerock] {
        let t0 = std::time::Instant::now();
        let o = reproduce_table4(core, &reference, &base, &out, jobs, progress())?;
        println!(
            "{:?} cores: {} tracks ({} reached 10 Gyr) in {:.1} s; {} samples fitted",
            core,
            o.tracks,
            o.tracks_complete,
            t0.elapsed().as_secs_f64(),
            o.fit.n_used
        );
        println!("{}", o.markdown);
    }
    println!(
        "written: {}/table4_{{rocky,icerock}}.{{csv,md,svg,png}}",
        out.display()
    );
    Ok(())
}
