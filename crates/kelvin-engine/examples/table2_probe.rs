//! Investigation of the CR16 Table 2 cell at 1000 F⊕ (5.5 M⊕, f_env 1 %, rocky, no mass
//! loss, 10 Gyr): what moves the 10 Gyr radius. Prints one line per variation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
use kelvin_engine::adapters::{Cr16Tables, Guillot10Boundary};
use kelvin_engine::*;
use kelvin_planet as kp;
use std::sync::Arc;

fn main() {
    let flux: f64 = std::env::args()
        .nth(1)
        .map_or(1000.0, |s| s.parse().unwrap());
    let mass: f64 = std::env::args().nth(2).map_or(5.5, |s| s.parse().unwrap());
    let fenv: f64 = std::env::args().nth(3).map_or(0.01, |s| s.parse().unwrap());
    let tables = Cr16Tables::load().unwrap();
    let base = PlanetSpec {
        a_au: None,
        flux_fearth: Some(flux),
        mass_loss: false,
        max_age_yr: 1e10,
        ..PlanetSpec::with_total_mass(mass, fenv)
    };
    let run = |label: &str, spec: &PlanetSpec, c: &Controls, atm: Option<kp::Guillot10Params>| {
        let mut phys = tables.physics_for(spec).unwrap();
        if let Some(p) = atm {
            phys.boundary = Arc::new(Guillot10Boundary(kp::Guillot10::new(p).unwrap()));
        }
        let mut rec = HistoryRecorder::default();
        match evolve(spec, &phys, c, &mut rec) {
            Ok(s) if s.final_row.is_none() => println!("{label:<34} {:?}", s.stop),
            Ok(s) => {
                let r = s.final_row.as_ref().unwrap();
                let at = |age: f64| {
                    rec.rows
                        .iter()
                        .find(|x| x.star_age >= age)
                        .map_or(f64::NAN, |x| x.radius_rearth)
                };
                println!(
                    "{label:<34} R10 {:.4}  R(1Gyr) {:.4} R(100Myr) {:.4} s0 {:.3} Rb {:.4} Teq {:.0} Tint {:.1} steps {} {}",
                    r.radius_rearth, at(1e9), at(1e8), s.initial_entropy_kb, r.boundary_radius_rearth,
                    r.t_eq_k, r.t_int_k, s.steps, s.stop.label()
                )
            }
            Err(e) => println!("{label:<34} error {e}"),
        }
    };
    let c0 = Controls::default();
    let g0 = kp::Guillot10Params::default();
    run("default", &base, &c0, None);
    run(
        "num_zones 400",
        &base,
        &Controls {
            num_zones: 400,
            ..c0.clone()
        },
        None,
    );
    run(
        "mesh_top_column_fraction 0.01",
        &base,
        &Controls {
            mesh_top_column_fraction: 0.01,
            ..c0.clone()
        },
        None,
    );
    for s in [7.5, 8.0, 8.5, 9.5] {
        run(
            &format!("initial s = {s}"),
            &PlanetSpec {
                initial: InitialState::EntropyKb(s),
                ..base.clone()
            },
            &c0,
            None,
        );
    }
    run(
        "bond_albedo 0.2",
        &PlanetSpec {
            bond_albedo: 0.2,
            ..base.clone()
        },
        &c0,
        None,
    );
    for tau in [10.0, 100.0] {
        run(
            &format!("tau_boundary {tau}"),
            &base,
            &c0,
            Some(kp::Guillot10Params {
                tau_boundary: tau,
                ..g0
            }),
        );
    }
    for kv in [4e-4, 4e-2] {
        run(
            &format!("kappa_v {kv}"),
            &base,
            &c0,
            Some(kp::Guillot10Params {
                kappa_v_cm2_g: kv,
                ..g0
            }),
        );
    }
}
