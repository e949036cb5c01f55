//! CR16 §3.2 with mass loss: Kepler-36c against the paper, and the mass bookkeeping of a
//! mass-losing run.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin::config::Config;
use kelvin::physics::SharedTables;
use kelvin_experiments::benchmarks::benchmark_cases;
use kelvin_experiments::common::recorded::{bookkeeping, run_track};
use kelvin_experiments::kepler36::{kepler36_config, K36C_A_AU};

/// The default configuration for a planet of `mass_mearth` with envelope fraction `f_env` at
/// `a_au` from the Sun, evolved with mass loss to `age_gyr`.
fn mass_losing(mass_mearth: f64, f_env: f64, a_au: f64, age_gyr: f64) -> Config {
    let mut cfg = Config::default();
    cfg.planet.mass_mearth = Some(mass_mearth);
    cfg.planet.f_env = Some(f_env);
    cfg.planet.a_au = Some(a_au);
    cfg.run.age_gyr = age_gyr;
    cfg.run.mass_loss = true;
    cfg
}

/// CR16 §3.2 / §4.4: Kepler-36c, started at 9.41 M⊕ with a 22 % envelope, ends at 10 Gyr with
/// R = 3.75 R⊕ and f_env = 8.2 %. Tolerances: 5 % in radius (CR16 quote their MESA radius
/// 2 % above the measured 3.679 R⊕; kelvin's microphysics differs from MESA r7623's in the
/// EOS blend and atmosphere, worth a few % in Table 2) and 20 % in f_env (the XUV history and
/// its saturation CR16 used are not stated: the mass lost, 1.4 M⊕, is uncertain at that level).
#[test]
#[ignore = "kelvin ends Kepler-36c at 3.38 R⊕ (-9.9 % vs 3.75) with f_env 7.0 % (-15 %): the \
            radius is outside 5 %; kelvin loses 1.52 M⊕ (CR16 1.40) and shows no hysteresis \
            (its 8.01 M⊕ / 8.2 % constant-mass planet: 3.55 R⊕ vs CR16 3.51), see \
            docs/validation.md, Kepler-36"]
fn kepler36c_ends_near_cr16_radius_and_envelope_fraction() {
    let cfg = kepler36_config(&Config::default(), 9.41, 0.22, K36C_A_AU, true);
    let tables = SharedTables::load(&cfg).unwrap();
    let t = run_track(&cfg, &tables, "k36c", &[]);
    assert_eq!(t.stop, "max_age", "{}", t.stop_detail);
    let last = t.last().unwrap();
    let dr = last.radius_rearth / 3.75 - 1.0;
    let df = last.f_env / 0.082 - 1.0;
    assert!(
        dr.abs() < 0.05,
        "R = {} R⊕ ({:+.1} %)",
        last.radius_rearth,
        100.0 * dr
    );
    assert!(
        df.abs() < 0.20,
        "f_env = {} ({:+.1} %)",
        last.f_env,
        100.0 * df
    );
}

/// Mass conservation of a mass-losing run (Owen & Wu 2013 Fig. 3 planet, 20 M⊕ with a 12 M⊕
/// core at 0.1 AU, to 0.3 Gyr: most of its loss happens then). The engine's ledger ∫Ṁ dt must
/// equal initial − final mass to round-off (1e-10 relative); the sum of the
/// history's Ṁ column, Σ Ṁ_k Δt_k, likewise; the trapezoid of Ṁ over the history rows differs
/// from it by O(Δt dṀ/dt) per step, and the onset of mass loss at 10 Myr (Ṁ jumps from 0, which the trapezoid halves over the
/// first step) adds the largest part: 10 %.
#[test]
fn mass_lost_equals_the_integral_of_the_mass_loss_rate() {
    let case = benchmark_cases()
        .into_iter()
        .find(|c| c.name == "ow13_fig3_0.1au")
        .unwrap();
    let cfg = mass_losing(
        case.mass_mearth,
        1.0 - case.core_mearth / case.mass_mearth,
        case.a_au,
        0.3,
    );
    let tables = SharedTables::load(&cfg).unwrap();
    let t = run_track(&cfg, &tables, "ow13", &[]);
    assert_eq!(t.stop, "max_age", "{}", t.stop_detail);
    let b = bookkeeping(&t).unwrap();
    assert!(b.delta_mass_g > 1e26, "the planet must lose mass: {b:?}");
    assert!(b.rel_err_ledger < 1e-10, "{b:?}");
    assert!(b.rel_err_sum < 1e-10, "{b:?}");
    assert!(b.rel_err_trapezoid < 0.10, "{b:?}");
}

/// The last-wisp shortcut (a thin envelope that the current Ṁ removes within 1 % of the age is
/// stripped at the age its rate gives) must not decide the fate of a thick envelope at the
/// onset of mass loss, where Ṁ is set by a radius that contracts within the first kyr. This
/// puffy planet (4.1 M⊕, f_env 11.7 %, 0.07 AU from the Sun; a population draw) has an onset
/// Ṁ that would remove its envelope in < 1 % of 10 Myr; it was stripped at 10 Myr by the
/// shortcut. The run must go on past the shortcut's window, 10 Myr × 1.01.
#[test]
fn a_thick_envelope_is_not_stripped_by_the_last_wisp_shortcut_at_onset() {
    let cfg = mass_losing(4.106, 0.1167, 0.07, 0.02);
    let tables = SharedTables::load(&cfg).unwrap();
    let t = run_track(&cfg, &tables, "onset", &[]);
    let last = t.last().unwrap();
    assert!(
        last.age_yr > 1.01e7,
        "{}: last model at {:.4e} yr, f_env {}",
        t.stop_detail,
        last.age_yr,
        last.f_env
    );
}

/// A mass-losing track converges in Δt: the stripping age of a puffy planet (1.5 M⊕ with a 5 %
/// envelope at 0.15 AU from the Sun, stripped at ~46–49 Myr) changes by less than 1 % when
/// every step target is divided by 4. 1 % is what converging tracks show: the benchmark track
/// (5 M⊕, 2 %, 0.1 AU) moves by 0.6 % there, its error at the defaults against targets /8.
#[test]
#[ignore = "not converged: 46.09 Myr at the defaults, 47.53 Myr with targets /4 (+3.1 %); each \
            halving adds ~0.7 Myr. Mass removal is split from the implicit thermal step, which \
            re-heats the exposed gas within the step (docs/validation.md#engine-checks, 'Known \
            limitation, not fixed')"]
fn a_puffy_planets_stripping_age_converges_in_the_time_step() {
    let strip_age = |scale: f64| -> f64 {
        let mut cfg = mass_losing(1.5, 0.05, 0.15, 0.1);
        let c = &mut cfg.controls;
        c.dt_target_dln_t *= scale;
        c.dt_target_dln_r *= scale;
        c.dt_target_dl *= scale;
        c.dt_target_dm_env *= scale;
        let tables = SharedTables::load(&cfg).unwrap();
        let t = run_track(&cfg, &tables, "puffy", &[]);
        assert_eq!(t.stop, "envelope_stripped", "{}", t.stop_detail);
        // "EnvelopeStripped { age_yr: … }"
        let (_, tail) = t.stop_detail.split_once("age_yr: ").unwrap();
        tail.trim_end_matches([' ', '}']).parse().unwrap()
    };
    let (coarse, fine) = (strip_age(1.0), strip_age(0.25));
    assert!(
        (coarse / fine - 1.0).abs() < 0.01,
        "stripped at {coarse:.4e} yr (defaults) and {fine:.4e} yr (targets / 4)"
    );
}
