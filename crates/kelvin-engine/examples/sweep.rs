//! The robustness sweep over the domain with the CR16 physics; prints the outcome table.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]
use kelvin_engine::adapters::Cr16Tables;
use kelvin_engine::*;

fn main() {
    let tables = Cr16Tables::load().unwrap();
    let grid = SweepGrid::default();
    let t = std::time::Instant::now();
    let rep = sweep(&grid, &Controls::default(), |p| tables.physics_for(p));
    for p in &rep.points {
        let (steps, retries, r) = p.summary.as_ref().map_or((0, 0, f64::NAN), |s| {
            (
                s.steps,
                s.retries,
                s.final_row.as_ref().map_or(f64::NAN, |r| r.radius_rearth),
            )
        });
        println!(
            "M {:>6} f {:>7} F {:>7} {:?}: {} steps {} retries {} R {:.3} {}",
            p.planet.mass_mearth.unwrap(),
            p.planet.f_env.unwrap(),
            p.planet.flux_fearth.unwrap(),
            p.planet.core_kind,
            p.outcome,
            steps,
            retries,
            r,
            match (&p.error, p.summary.as_ref().map(|s| &s.stop)) {
                (Some(e), _) => e.clone(),
                (None, Some(StopReason::NumericalFailure { reason, age_yr, .. })) =>
                    format!("{age_yr:.3e} yr: {reason}"),
                (None, Some(StopReason::OutsideMicrophysicsDomain { detail, age_yr })) =>
                    format!("{age_yr:.3e} yr: {detail}"),
                (None, Some(StopReason::EnvelopeStripped { age_yr })) => format!("{age_yr:.3e} yr"),
                (None, Some(StopReason::EnvelopeUnbound { age_yr, reason })) =>
                    format!("{age_yr:.3e} yr: {reason:?}"),
                _ => String::new(),
            }
        );
    }
    println!(
        "counts: {:?}  ({} runs, {:.1} s)",
        rep.counts,
        rep.points.len(),
        t.elapsed().as_secs_f64()
    );
}
