//! Starting models of puffy, low-mass, strongly irradiated planets (no mass loss): the start
//! must be an envelope that cools (CR16 §2.1: a hot start that then cools), not the
//! entropy search's floor, colder than its equilibrium with the core and irradiation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::{Config, CoreChoice};
use kelvin::physics::SharedTables;
use kelvin::run::evolve_in_memory;
use kelvin_engine::{HistoryRow, Observer, RunSummary, StopReason};

/// First row's (L_int, L_radio) and the radius at the last rows up to 10 Myr and at the end.
struct Rec {
    first: Option<(f64, f64)>,
    r_10myr: f64,
    r_max_after_10myr: f64,
}

impl Observer for Rec {
    fn on_step(&mut self, row: &HistoryRow) {
        if self.first.is_none() {
            self.first = Some((row.l_int_erg_s, row.l_radio_erg_s));
        }
        if row.star_age <= 1e7 {
            self.r_10myr = row.radius_rearth;
        } else {
            self.r_max_after_10myr = self.r_max_after_10myr.max(row.radius_rearth);
        }
    }
}

fn run(mass: f64, f_env: f64, flux: f64) -> (RunSummary, Rec) {
    let mut cfg = Config::default();
    cfg.planet.mass_mearth = Some(mass);
    cfg.planet.f_env = Some(f_env);
    cfg.planet.flux_fearth = Some(flux);
    cfg.planet.a_au = None;
    cfg.planet.core = CoreChoice::Rocky;
    cfg.run.age_gyr = 10.0;
    cfg.run.mass_loss = false;
    let tables = SharedTables::load(&cfg).unwrap();
    let mut rec = Rec {
        first: None,
        r_10myr: f64::NAN,
        r_max_after_10myr: 0.0,
    };
    let s = evolve_in_memory(&cfg, &tables, &mut rec).unwrap();
    (s, rec)
}

/// 1 M⊕, f_env = 1e-4 at 1000 F⊕ (CR16 Table 2: 2.18 R⊕). No static envelope lies below
/// the initial-model cap (0.2 R_Bondi = 1.13 R⊕); the start used to be the floor s = 5,
/// T_base = 213 K under T_eq = 1565 K, L_int = −2.3e23 erg/s, heating to s = 7.87 by
/// 60 Myr. A start that cools has L_int ≥ L_radio(0), and without mass loss a cooling
/// envelope does not expand.
#[test]
fn thin_envelope_at_1000_fearth_starts_cooling() {
    let (s, rec) = run(1.0, 1e-4, 1000.0);
    assert_eq!(s.stop, StopReason::MaxAge, "{s:?}");
    let (l_int, l_radio) = rec.first.unwrap();
    println!(
        "s0 = {} k_B/baryon, L_int = {l_int:.3e}, L_radio = {l_radio:.3e} erg/s, R(10 Myr) = {}, max R after = {}",
        s.initial_entropy_kb, rec.r_10myr, rec.r_max_after_10myr
    );
    assert!(
        l_int >= l_radio,
        "start heats up: L_int {l_int:e} < L_radio {l_radio:e}"
    );
    assert!(s.initial_entropy_kb > 5.0 + 1e-9, "start at the floor");
    assert!(
        rec.r_max_after_10myr <= rec.r_10myr * (1.0 + 1e-6),
        "{} > {}",
        rec.r_max_after_10myr,
        rec.r_10myr
    );
}

/// 5.5 M⊕, f_env = 0.2 at 1000 F⊕: CR16 Table 2 lists 6.8 R⊕; kelvin found no start,
/// because its coldest static envelope (8.0 R⊕ at s = 4, 0.61 R_Hill) is beyond the
/// shooting search's 0.5 R_Hill, though inside the Roche lobe (0.70 R_Hill) and the
/// evolution's bound limits. It must build, cool and reach 10 Gyr. Tolerance 40 %: kelvin's
/// 1000 F⊕ radii exceed CR16's by an amount growing with f_env (5.5 M⊕: +11 % at 5 %,
/// +16 % at 10 %; 8.5 M⊕: +14 % at 20 %, measured when the default Bond albedo was 0; the
/// test runs today's defaults, A = 0.1), the known 1000 F⊕ offset (docs/validation.md, "What
/// the CR16 tables can and cannot confirm"), not the start.
#[test]
fn cr16_cell_5p5_mearth_20_percent_1000_fearth_builds() {
    let (s, rec) = run(5.5, 0.2, 1000.0);
    assert_eq!(s.stop, StopReason::MaxAge, "{s:?}");
    let r = s.final_row.as_ref().unwrap().radius_rearth;
    println!("5.5 M⊕, 20 %, 1000 F⊕: kelvin {r:.3} vs CR16 6.8 R⊕");
    assert!((r / 6.8 - 1.0).abs() < 0.4, "{r}");
    let (l_int, l_radio) = rec.first.unwrap();
    assert!(
        l_int >= l_radio,
        "start heats up: L_int {l_int:e} < L_radio {l_radio:e}"
    );
    assert!(rec.r_max_after_10myr <= rec.r_10myr * (1.0 + 1e-6));
}
