//! Probe of one CR16 Table 2 cell: default initial state and fixed initial entropies.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
use kelvin_engine::adapters::Cr16Tables;
use kelvin_engine::*;

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (flux, mass, fenv) = (a[0], a[1], a[2]);
    let tables = Cr16Tables::load().unwrap();
    let base = PlanetSpec {
        a_au: None,
        flux_fearth: Some(flux),
        mass_loss: false,
        max_age_yr: 1e10,
        ..PlanetSpec::with_total_mass(mass, fenv)
    };
    let c0 = Controls::default();
    let mut inits = vec![InitialState::Default];
    for s in &a[3..] {
        inits.push(InitialState::EntropyKb(*s));
    }
    for init in inits {
        let spec = PlanetSpec {
            initial: init,
            ..base.clone()
        };
        let phys = tables.physics_for(&spec).unwrap();
        let mut rec = HistoryRecorder::default();
        match evolve(&spec, &phys, &c0, &mut rec) {
            Ok(s) => {
                let r0 = rec.rows.first().map_or(f64::NAN, |x| x.radius_rearth);
                let r = s.final_row.as_ref().map_or(f64::NAN, |x| x.radius_rearth);
                let first: Vec<String> = rec
                    .rows
                    .iter()
                    .take(6)
                    .map(|x| format!("{:.2e}:{:.3}", x.star_age, x.radius_rearth))
                    .collect();
                println!(
                    "{init:?} s0 {:.3} R0 {r0:.3} R {r:.4} steps {} {:?} first {:?}",
                    s.initial_entropy_kb, s.steps, s.stop, first
                );
            }
            Err(e) => println!("{init:?} error {e}"),
        }
    }
}
