//! Mixing-length convection with the physics `kelvin evolve` runs (SCvH95 tables, MESA r7623
//! opacities, Guillot 2010 boundary): the analytic Jacobian against central differences, and
//! MLT against adiabatic convection over an evolution.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use kelvin::api::irradiation::Irradiation;
use kelvin::engine::mlt::Convection;
use kelvin::engine::solver::{Context, Mode, PlanetPhysics};
use kelvin::engine::testing::checks::{check_efficient_and_weak, setup_static};
use kelvin::engine::*;
use kelvin::physics::RunSetup;

/// The 5 M⊕, 2 % planet at 0.1 AU without mass loss to `age_gyr`, as `kelvin evolve` runs it.
fn planet(age_gyr: f64) -> RunSetup {
    common::default_run(&[
        ("planet.mass_mearth", "5.0".to_string()),
        ("planet.f_env", "0.02".into()),
        ("planet.a_au", "0.1".into()),
        ("run.mass_loss", "false".into()),
        ("run.age_gyr", age_gyr.to_string()),
    ])
}

#[test]
fn analytic_jacobian_matches_finite_differences_with_mlt_and_scvh() {
    // The same check with the SCvH95 tables, where c_P and δ vary and their partials
    // come from the central differences of `solver::MLT_FD_STEP`.
    let run = planet(1.0);
    let (phys, comp) = (run.physics, run.spec.composition);
    let c = Controls {
        num_zones: 40,
        convection: Convection::Mlt,
        ..Controls::default()
    };
    let sm = setup_static(&phys, &comp, &c, 8.0);
    let model = sm.model.clone();
    let ctx = Context {
        planet: PlanetPhysics {
            phys: &phys,
            comp: &comp,
            irradiation: Irradiation {
                f_bol_erg_cm2_s: phys
                    .host
                    .f_bol_erg_cm2_s(0.0, 0.1 * kelvin::constants::AU_CGS)
                    .unwrap(),
                bond_albedo: 0.0,
            },
        },
        age_s: 0.0,
        l_scale: model.l[0].abs(),
        mode: Mode::StaticEntropy(8.0 * kelvin::engine::solver::S_UNIT),
        boundary_guess: None,
    };
    // Looser than the stand-in's 1e-5: the tables are C¹ only, so c_P and δ (first
    // derivatives of the tabulated fields) have kinks at cell edges.
    // With U ≫ 1 the finite-difference partials of c_P and δ (`solver::MLT_FD_STEP`)
    // enter the Jacobian.
    let conv = check_efficient_and_weak(&ctx, &model, 1e-3);
    assert!(conv > 10);
}

/// Keeps the history and the profile of the last accepted model.
#[derive(Default)]
struct LastProfile {
    rows: Vec<HistoryRow>,
    last: Option<Profile>,
}

impl Observer for LastProfile {
    fn on_step(&mut self, row: &HistoryRow) {
        self.rows.push(row.clone());
    }
    fn wants_profile(&self, _row: &HistoryRow) -> bool {
        true
    }
    fn on_profile(&mut self, _row: &HistoryRow, profile: &Profile) {
        self.last = Some(profile.clone());
    }
}

/// The run summary, history and final profile of the 5 M⊕ planet.
fn run(convection: Convection, age_gyr: f64) -> (RunSummary, Vec<HistoryRow>, Profile) {
    let RunSetup {
        spec: sp,
        physics: phys,
        ..
    } = planet(age_gyr);
    let c = Controls {
        convection,
        ..Controls::default()
    };
    let mut rec = LastProfile::default();
    let s = evolve(&sp, &phys, &c, &mut rec).unwrap();
    assert_eq!(s.stop, StopReason::MaxAge, "{convection:?}: {s:?}");
    (s, rec.rows, rec.last.unwrap())
}

/// Radius [R⊕] of a history at the first row at or beyond `age_yr`.
fn radius_at(rows: &[HistoryRow], age_yr: f64) -> f64 {
    rows.iter()
        .find(|r| r.star_age >= age_yr * (1.0 - 1e-9))
        .map(|r| r.radius_rearth)
        .unwrap()
}

#[test]
fn mlt_evolution_stays_close_to_adiabatic_convection() {
    let age_gyr = 1.0;
    let (sa, _, _) = run(Convection::Adiabatic, age_gyr);
    let (sm, _, prof) = run(Convection::Mlt, age_gyr);
    let ra = sa.final_row.as_ref().unwrap().radius_rearth;
    let rm = sm.final_row.as_ref().unwrap().radius_rearth;
    let rel = rm / ra - 1.0;
    println!(
        "5 M⊕, 2 %, 0.1 AU at {:.1e} yr: R_adiabatic = {ra:.5} R⊕, R_mlt = {rm:.5} R⊕ \
         ({:+.3} %); steps {} vs {}, Newton iterations {} vs {}, retries {} vs {}",
        age_gyr * 1e9,
        100.0 * rel,
        sa.steps,
        sm.steps,
        sa.newton_iterations,
        sm.newton_iterations,
        sa.retries,
        sm.retries
    );
    // MLT convective faces are superadiabatic, never steeper than radiative.
    let mut conv = 0;
    for k in 1..prof.grad.len() {
        let (g, gad, grad_rad) = (prof.grad[k], prof.grad_ad[k], prof.grad_rad[k]);
        if grad_rad > gad {
            conv += 1;
            assert!(
                g >= gad && g <= grad_rad,
                "face {k}: ∇ {g}, ∇_ad {gad}, ∇_rad {grad_rad}"
            );
        }
    }
    assert!(conv > 0);
    // Superadiabatic gradients raise the temperature of a given entropy's envelope
    // only near the top of the convection zone, where U is not small; the deep interior
    // convects almost adiabatically (U ≪ 1), so the radius barely moves. 5 % bounds the
    // effect of a modest change in the outer envelope's T–P relation.
    assert!(rel.abs() < 0.05, "radius changed by {:.2} %", 100.0 * rel);
}

/// The numbers of the report: radii at 0.1, 1 and 10 Gyr with and without MLT
/// (`cargo test --release -p kelvin --test mlt -- --ignored --nocapture`).
#[test]
#[ignore = "two 10 Gyr evolutions; run by hand for the report"]
fn mlt_against_adiabatic_to_10_gyr() {
    let (sa, ra, _) = run(Convection::Adiabatic, 10.0);
    let (sm, rm, _) = run(Convection::Mlt, 10.0);
    for age in [1e7, 1e8, 1e9, 1e10] {
        let (a, m) = (radius_at(&ra, age), radius_at(&rm, age));
        println!(
            "{age:.0e} yr: adiabatic {a:.5} R⊕, MLT {m:.5} R⊕ ({:+.3} %)",
            100.0 * (m / a - 1.0)
        );
        assert!((m / a - 1.0).abs() < 0.05);
    }
    println!(
        "steps {} vs {}, Newton iterations {} vs {}, retries {} vs {}, wall {:.2} s vs {:.2} s",
        sa.steps,
        sm.steps,
        sa.newton_iterations,
        sm.newton_iterations,
        sa.retries,
        sm.retries,
        sa.wall_time_s,
        sm.wall_time_s
    );
}
