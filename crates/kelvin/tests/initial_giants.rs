//! Initial models of close-in gas giants on tiny cores (CR16 Table 1, 0.02 AU): the
//! hottest-bound search must find a hot start, so that the planet is as large at 0.3 Gyr as
//! CR16's.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::engine::*;
use kelvin_api::constants::{M_EARTH_CGS, M_JUPITER_CGS};

mod common;

/// CR16 Table 1 (the project's transcription in reference/table1_jovian_radii.csv):
/// radius [R⊕] at `age_gyr`, `a_au`, core `core_mearth`, total mass `mass_mjup`.
fn table1(age_gyr: f64, a_au: f64, core_mearth: f64, mass_mjup: f64) -> f64 {
    let key = [age_gyr, a_au, core_mearth, mass_mjup];
    common::reference_value("table1_jovian_radii.csv", &key, 4).unwrap_or_else(|| {
        panic!("no Table 1 cell for {age_gyr} Gyr, {a_au} AU, {core_mearth} M⊕, {mass_mjup} M_J")
    })
}

/// A coreless 1 M_J planet at 0.02 AU (the engine's 0.02 M⊕ stand-in core, as the Table 1
/// experiment uses; 50/50 ice–rock, L_core = 0, no mass loss) with the default controls,
/// hence with the cap of 20 core radii on the initial model, which the search must lift for
/// a core of 6e-5 of the planet's mass. Before the fixes of the search the start was cold
/// (s₀ ≈ 7.6 k_B/baryon, 12.9 R⊕ at 0.3 Gyr, −8 %) or, with the core-radii cap, missing.
/// Tolerance 5 %: kelvin's Table 1 radii of hot starts at 0.045–1 AU agree with CR16 to a
/// few per cent (physics differences, not the start).
#[test]
fn coreless_jupiter_at_0p02_au_starts_hot() {
    let m_mearth = M_JUPITER_CGS / M_EARTH_CGS;
    let core_mearth = 0.02;
    let run = common::printed_run::<String>(&[
        ("planet.mass_mearth", m_mearth.to_string()),
        ("planet.f_env", (1.0 - core_mearth / m_mearth).to_string()),
        ("planet.core", "\"icerock5050\"".into()),
        ("planet.core_luminosity", "false".into()),
        ("planet.a_au", "0.02".into()),
        ("run.mass_loss", "false".into()),
        ("run.age_gyr", "0.3".into()),
    ]);
    let s = common::evolve_quietly(&run, &Controls::default());
    assert_eq!(s.stop, StopReason::MaxAge, "{s:?}");
    let r = s.final_row.as_ref().unwrap().radius_rearth;
    let expected = table1(0.3, 0.02, 0.0, 1.0);
    println!(
        "coreless 1 M_J at 0.02 AU, 0.3 Gyr: kelvin {r:.3} vs CR16 {expected} R⊕, s0 = {:.3}",
        s.initial_entropy_kb
    );
    assert!((r / expected - 1.0).abs() < 0.05, "{r} vs {expected}");
}
