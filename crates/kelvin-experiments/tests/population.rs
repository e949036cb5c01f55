//! CR16 §5.5 population synthesis: a small seeded population is reproducible (same seed,
//! same result, whatever the thread count) and every planet ends for a physical reason.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin_experiments::common::sampled::Track;
use kelvin_experiments::common::{flux_for_teq_fearth, SplitMix64};
use kelvin_experiments::population::{draw_population, run_population, PopulationSpec};

/// The reference SplitMix64 sequence (Steele, Lea & Flood 2014; Vigna's `splitmix64.c`)
/// starts, for seed 0, with 0xE220A8397B1DCDAF.
#[test]
fn splitmix64_matches_reference_sequence() {
    let mut r = SplitMix64::new(0);
    assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
    let x = SplitMix64::new(7).log_uniform(1.0, 100.0);
    assert!((1.0..100.0).contains(&x));
}

/// Zero-albedo, full-redistribution T_eq at 1 AU from the Sun is 278.6 K
/// (literature README §8: T = 278.6 K (a / 1 AU)^-1/2), i.e. 1 F⊕. Tolerance 0.2 % in T:
/// the quoted value carries 4 digits and older solar luminosities (3.846e33 vs the IAU
/// 3.828e33 erg/s) move T by 0.12 %.
#[test]
fn teq_to_flux() {
    let t_for_1_fearth = 278.6 / flux_for_teq_fearth(278.6).powf(0.25);
    assert!(
        (t_for_1_fearth / 278.6 - 1.0).abs() < 2e-3,
        "{t_for_1_fearth}"
    );
}

#[test]
fn draws_depend_on_the_seed_only() {
    let spec = PopulationSpec {
        n_per_orbit: 50,
        ..PopulationSpec::default()
    };
    let a = draw_population(&spec);
    let b = draw_population(&spec);
    assert_eq!(a, b);
    assert_eq!(a.len(), 150);
    for p in &a {
        assert!((1.0..100.0).contains(&p.mass0_mearth));
        assert!((0.001..0.9).contains(&p.f_env0));
    }
    let c = draw_population(&PopulationSpec {
        seed: spec.seed + 1,
        ..spec.clone()
    });
    assert_ne!(a, c);
}

/// The track without its wall time, as text (NaN compares equal to NaN there).
fn without_wall(t: &Track) -> String {
    format!(
        "{:?}",
        Track {
            wall_s: 0.0,
            ..t.clone()
        }
    )
}

/// 30 planets (10 per orbit) to 1 Gyr on 2 threads; the first orbit's 10 again on 1 thread
/// (draws are sequential, so they are the same planets): identical tracks. Each run ends
/// with the envelope kept (max_age), stripped or unbound.
#[test]
fn small_population_is_reproducible_and_physical() {
    let spec = PopulationSpec {
        n_per_orbit: 10,
        age_gyr: 1.0,
        seed: 42,
        ..PopulationSpec::default()
    };
    let base = Config::default();
    let tables = SharedTables::load(&base).unwrap();
    let two = run_population(&spec, &base, &tables, 2, false).unwrap();
    let first_orbit = PopulationSpec {
        orbits_au: vec![spec.orbits_au[0]],
        ..spec.clone()
    };
    let one = run_population(&first_orbit, &base, &tables, 1, false).unwrap();
    assert_eq!(two.len(), 30);
    assert_eq!(one.len(), 10);
    for (a, b) in two.iter().zip(&one) {
        assert_eq!(a.planet, b.planet);
        assert_eq!(without_wall(&a.track), without_wall(&b.track));
    }
    // Howard et al. (2010) weights: a distribution over each orbit's planets.
    for a in &spec.orbits_au {
        let w: f64 = two
            .iter()
            .filter(|m| m.planet.orbit_au == *a)
            .map(|m| m.howard_weight)
            .sum();
        assert!((w - 1.0).abs() < 1e-12, "weights at {a} AU sum to {w}");
    }
    let odd: Vec<String> = two
        .iter()
        .filter(|m| {
            !matches!(
                m.track.stop.as_str(),
                "max_age" | "envelope_stripped" | "envelope_unbound"
            )
        })
        .map(|m| {
            format!(
                "{} AU, M0 = {:.3}, f0 = {:.4}: {}",
                m.planet.orbit_au, m.planet.mass0_mearth, m.planet.f_env0, m.track.stop
            )
        })
        .collect();
    assert!(
        odd.is_empty(),
        "runs without a physical end:\n{}",
        odd.join("\n")
    );
}
