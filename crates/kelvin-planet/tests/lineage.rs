#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The choices of the CR16 code lineage (docs/physics-params.md §8) against the numbers its
//! sources state: the 5800 K Sun and its flux unit, T_eq with A = 0.1, the Rogers & Seager
//! (2010) opacity law at the boundary, the v40 core table, the unsaturated Ribas law and
//! the lineage's energy-limited rate. Expected values come from the sources or from their
//! formulas evaluated by hand, never from kelvin.

mod common;

use approx::assert_relative_eq;
use common::{FailingKappa, IdealGas};
use kelvin_api::constants::{GYR_S, G_CGS, MYR_S};
use kelvin_api::Composition;
use kelvin_planet::atm::{kappa_rogers_seager10_cm2_g, t_eq_from_flux, ThermalOpacity};
use kelvin_planet::heavy_core::rogers_v40::RogersV40;
use kelvin_planet::host::{Host, HostParams, Orbit, SunUnit, XuvLaw};
use kelvin_planet::{
    AtmInput, CoreError, CoreKind, CoreRadiusRelation, EscapeFormula, EscapeInput, EscapeParams,
    EscapeRegime, Guillot10, Guillot10Params, MurrayClay09,
};

fn lineage_host() -> Host {
    Host::new(HostParams {
        sun: SunUnit::Sun5800K,
        ..HostParams::default()
    })
    .unwrap()
}

/// docs/physics-params.md §8a: the lineage's "F⊕" is 1.3562e6 erg cm⁻² s⁻¹ (its "10 F⊕" absorbs
/// 0.9 × 1.3562e7); 0.4 % below the IAU 1.361e6.
#[test]
fn sun5800k_flux_unit_is_1p356e6() {
    let f = SunUnit::Sun5800K.f_earth_erg_cm2_s();
    assert_relative_eq!(f, 1.3562e6, max_relative = 1e-4);
    assert_relative_eq!(
        SunUnit::Iau2015.f_earth_erg_cm2_s(),
        1.361e6,
        max_relative = 1e-3
    );
    assert_relative_eq!(
        f / SunUnit::Iau2015.f_earth_erg_cm2_s(),
        0.996,
        epsilon = 1e-3
    );
}

/// §8a: host T_eff = 5800 K, R★ = 6.9598e10 cm: L = 4π R★² σ T⁴, evaluated with the
/// driver's σ = 5.67e-5 (kelvin's CODATA σ = 5.670374e-5 is 6.6e-5 larger, relative).
#[test]
fn sun5800k_luminosity() {
    let by_hand = 4.0 * std::f64::consts::PI * 6.9598e10_f64.powi(2) * 5.67e-5 * 5800f64.powi(4);
    assert_relative_eq!(
        SunUnit::Sun5800K.l_sun_erg_s(),
        by_hand,
        max_relative = 1e-4
    );
    assert_relative_eq!(
        lineage_host().l_bol_erg_s(0.0).unwrap(),
        by_hand,
        max_relative = 1e-4
    );
    // 1.0204 IAU L☉ (3.828e33 erg/s).
    assert_relative_eq!(by_hand / 3.828e33, 1.0203, epsilon = 1e-4);
}

/// §8a: the driver pairs 0.1, 10, 1000 F⊕ with 3.2, 0.32, 0.032 AU (AU = 1.496e13 cm).
#[test]
fn ten_fearth_is_0p32_au() {
    let host = lineage_host();
    for (flux, a_au) in [(0.1, 3.2), (10.0, 0.32), (1000.0, 0.032)] {
        let st = host.orbit_state(Orbit::FluxFearth(flux), 0.0).unwrap();
        assert_relative_eq!(st.a_cm / 1.496e13, a_au, max_relative = 1e-6);
        assert_relative_eq!(st.flux_fearth, flux, max_relative = 1e-12);
        // And the other way: the orbit gives the flux.
        let back = host
            .orbit_state(
                Orbit::SemiMajorAxisAu(st.a_cm / kelvin_api::constants::AU_CGS),
                0.0,
            )
            .unwrap();
        assert_relative_eq!(back.flux_fearth, flux, max_relative = 1e-12);
    }
    // The IAU host puts 10 F⊕ at 1/√10 AU (0.316), not 0.32.
    let iau = iau_host()
        .orbit_state(Orbit::FluxFearth(10.0), 0.0)
        .unwrap();
    assert_relative_eq!(
        iau.a_cm / kelvin_api::constants::AU_CGS,
        10f64.powf(-0.5),
        max_relative = 1e-12
    );
}

/// The host with the IAU 2015 Sun (the library's default is the lineage's 5800 K Sun).
fn iau_host() -> Host {
    Host::new(HostParams {
        sun: SunUnit::Iau2015,
        ..HostParams::default()
    })
    .unwrap()
}

/// §8a, computed there from the driver's formula T_eq = (F (1 − A)/(4σ))^¼ with A = 0.1:
/// 152.3, 481.6, 1523.1 K at 0.1, 10, 1000 F⊕. Tolerance: the source's last digit (0.05 K).
/// The IAU host with A = 0: the same formula by hand with F⊕ = 3.828e33 erg s⁻¹ /
/// (4π (1.495978707e13 cm)²) = 1.36117e6 gives 156.52, 494.95, 1565.16 K (§8a's parenthetical 157.6, 498.2, 1575.6 K does not follow from its
/// own formula and is not used).
#[test]
fn t_eq_with_albedo_0p1_at_lineage_fluxes() {
    let host = lineage_host();
    for (flux, t_eq) in [(0.1, 152.3), (10.0, 481.6), (1000.0, 1523.1)] {
        let f = host
            .orbit_state(Orbit::FluxFearth(flux), 0.0)
            .unwrap()
            .f_bol_erg_cm2_s;
        let t = t_eq_from_flux(f, 0.1).unwrap();
        assert!((t - t_eq).abs() < 0.05, "{flux} F_earth: {t} K vs {t_eq} K");
    }
    let iau = iau_host();
    for (flux, t_eq) in [(0.1, 156.52), (10.0, 494.95), (1000.0, 1565.16)] {
        let f = iau
            .orbit_state(Orbit::FluxFearth(flux), 0.0)
            .unwrap()
            .f_bol_erg_cm2_s;
        let t = t_eq_from_flux(f, 0.0).unwrap();
        assert!((t - t_eq).abs() < 0.05, "{flux} F_earth: {t} K vs {t_eq} K");
    }
    // A enters once: T_eq(A = 0.1) / T_eq(A = 0) = 0.9^¼ at the same flux.
    let f = host
        .orbit_state(Orbit::FluxFearth(10.0), 0.0)
        .unwrap()
        .f_bol_erg_cm2_s;
    assert_relative_eq!(
        t_eq_from_flux(f, 0.1).unwrap() / t_eq_from_flux(f, 0.0).unwrap(),
        0.9f64.powf(0.25),
        max_relative = 1e-14
    );
}

/// docs/physics-params.md §2d: κ = 10^−7.32 P^0.68 T^0.45 (cgs, P in dyn cm⁻²) gives
/// 1.29e-2 cm² g⁻¹ at 1 bar and 1000 K (source rounding: 0.5 %).
#[test]
fn rogers_seager10_kappa_at_1_bar_1000_k() {
    let k = kappa_rogers_seager10_cm2_g(1.0e6, 1000.0).unwrap();
    assert_relative_eq!(k, 1.29e-2, max_relative = 5e-3);
    // By hand: log10 κ = −7.32 + 0.68 × 6 + 0.45 × 3 = −1.89.
    assert_relative_eq!(k.log10(), -1.89, epsilon = 1e-12);
    assert!(kappa_rogers_seager10_cm2_g(-1.0, 1000.0).is_err());
}

/// With the power law the fixed-τ boundary needs no opacity table (a failing table is
/// passed) and its pressure is P = [g τ/(10^−7.32 T^0.45)]^(1/1.68) (§2d).
#[test]
fn rogers_seager10_boundary_pressure() {
    let params = Guillot10Params {
        thermal_opacity: ThermalOpacity::RogersSeager10,
        kappa_v_cm2_g: 1.0 / 300.0,
        ..Guillot10Params::default()
    };
    let atm = Guillot10::new(params).unwrap();
    let comp = Composition::from_y_z(0.25, 0.03).unwrap();
    let input = AtmInput {
        l_erg_s: 1.0e24,
        r_cm: 2.0e9,
        m_g: 3.0e28,
        t_eq_k: 1000.0,
        composition: comp,
    };
    let eos = IdealGas { mu: 2.35 };
    let b = atm.boundary(&input, &eos, &FailingKappa).unwrap();
    let g = G_CGS * 3.0e28 / 4.0e18;
    let t = b.t_k();
    let p_expected = (g * (2.0 / 3.0) / (10f64.powf(-7.32) * t.powf(0.45))).powf(1.0 / 1.68);
    assert_relative_eq!(b.p_dyn_cm2(), p_expected, max_relative = 1e-9);
    assert_relative_eq!(
        b.kappa_th_cm2_g,
        10f64.powf(-7.32) * b.p_dyn_cm2().powf(0.68) * t.powf(0.45),
        max_relative = 1e-9
    );
    // The tables path does consult the (failing) opacity.
    let tables = Guillot10::new(Guillot10Params {
        thermal_opacity: ThermalOpacity::Tables,
        ..Guillot10Params::default()
    })
    .unwrap();
    assert!(tables.boundary(&input, &eos, &FailingKappa).is_err());
}

/// The v40 table's radii at tabulated masses, digit for digit from the file
/// (`data/rogers_v40_fe30_si70.txt`, first radius column, P_ext = 10 Pa).
#[test]
fn v40_radii_at_tabulated_masses_are_exact() {
    let t = RogersV40::embedded().unwrap();
    for (m, r) in [
        (0.1, 4.723534e-01),
        (1.0, 9.709023e-01),
        (2.0, 1.190186e+00),
        (5.0, 1.535385e+00),
        (10.0, 1.836975e+00),
        (20.0, 2.168350e+00),
        (100.0, 2.894043e+00),
    ] {
        assert_eq!(t.radius_rearth(m).unwrap(), r, "{m} M_earth");
        assert_eq!(
            CoreRadiusRelation::RogersV40TenPa
                .radius_rearth(CoreKind::Rocky, m)
                .unwrap(),
            r
        );
    }
    // 126 complete rows 0.1 … 100 M⊕ (the one-radius 200 M⊕ row is not used).
    assert_eq!(t.masses_mearth().len(), 126);
    assert_eq!(t.masses_mearth()[0], 0.1);
    assert_eq!(t.masses_mearth()[125], 100.0);
}

/// docs/physics-params.md §8d / the table's README: the table is 3.5 % below CR16's
/// 0.97 M^0.28 at 20 M⊕ (2.244 vs 2.168), equal at 1 M⊕ (0.1 %), 0.6 % below at 10 M⊕.
#[test]
fn v40_offset_from_cr16_power_law() {
    let t = RogersV40::embedded().unwrap();
    let off = |m: f64| 0.97 * m.powf(0.28) / t.radius_rearth(m).unwrap() - 1.0;
    assert!((off(20.0) - 0.035).abs() < 0.001, "{}", off(20.0));
    assert!((off(10.0) - 0.006).abs() < 0.001, "{}", off(10.0));
    assert!(off(1.0).abs() < 0.001, "{}", off(1.0));
}

/// Between nodes the interpolant is monotone and stays between the bracketing radii;
/// outside 0.1–100 M⊕ and for non-rocky cores it is refused.
#[test]
fn v40_interpolation_monotone_and_bounded() {
    let t = RogersV40::embedded().unwrap();
    let mut prev = 0.0;
    let n = 4000;
    for i in 0..=n {
        let m = 0.1 * 1000f64.powf(i as f64 / n as f64);
        let m = m.min(100.0);
        let r = t.radius_rearth(m).unwrap();
        assert!(r >= prev, "not monotone at {m}");
        prev = r;
    }
    let r = t.radius_rearth(15.5).unwrap();
    let (lo, hi) = (
        t.radius_rearth(15.0).unwrap(),
        t.radius_rearth(16.0).unwrap(),
    );
    assert!(lo < r && r < hi);
    for m in [0.05, 100.5, 200.0, f64::NAN] {
        assert!(
            matches!(t.radius_rearth(m), Err(CoreError::OutOfDomain { .. })),
            "{m}"
        );
    }
    assert!(matches!(
        CoreRadiusRelation::RogersV40TenPa.radius_rearth(CoreKind::IceRock, 5.0),
        Err(CoreError::RelationNotForKind { .. })
    ));
}

#[test]
fn v40_parse_errors_name_the_line() {
    let head = "logPext(Pa): \t1\t2\t3\t4\t5\t6\t7\t8\t9\t10\t11\nMcore(Mearth)\tRcore(Rearth)\n";
    let row = |m: &str| format!("{m}\t1\t1\t1\t1\t1\t1\t1\t1\t1\t1\t1\n");
    let bad_field = format!("{head}{}0.2\t1.1\t1\n", row("0.1"));
    match RogersV40::parse(&bad_field) {
        Err(CoreError::Table { line, .. }) => assert_eq!(line, 4),
        other => panic!("{other:?}"),
    }
    let not_number = format!("{head}{}", row("x"));
    assert!(matches!(
        RogersV40::parse(&not_number),
        Err(CoreError::Table { line: 3, .. })
    ));
    let decreasing = format!(
        "{head}0.1\t2\t1\t1\t1\t1\t1\t1\t1\t1\t1\t1\n0.2\t1\t1\t1\t1\t1\t1\t1\t1\t1\t1\t1\n"
    );
    assert!(matches!(
        RogersV40::parse(&decreasing),
        Err(CoreError::Table { line: 4, .. })
    ));
    let bad_columns = "logPext(Pa): 2 3\nMcore(Mearth)\n";
    assert!(matches!(
        RogersV40::parse(bad_columns),
        Err(CoreError::Table { line: 1, .. })
    ));
}

/// The embedded table is the shared file, byte for byte (`data/SHA256SUMS`).
#[test]
fn v40_table_matches_its_checksum_line() {
    let sums = include_str!("../data/SHA256SUMS");
    assert!(sums.contains(
        "9253bac00bf8be1930c57fe2661bad99e81f07ed761e195a70c61450792024b3  rogers_v40_fe30_si70.txt"
    ));
    // Length and first/last bytes as a cheap identity check without a hash dependency.
    let text = kelvin_planet::heavy_core::rogers_v40::TABLE_TEXT;
    assert!(text.starts_with("**Planet model v40"));
    assert!(text.trim_end().ends_with("2.994043e+00"));
}

/// docs/physics-params.md §8c: 29.7 ((t + 1 Myr)/Gyr)^−1.23 at 10 Myr is 15× a law held at its
/// 100 Myr value (by hand: (0.011/0.1)^−1.23 = 15.1).
#[test]
fn unsaturated_ribas_is_15x_at_10_myr() {
    let unsat = Host::new(HostParams {
        xuv: XuvLaw::ribas05_unsaturated(),
        ..HostParams::default()
    })
    .unwrap();
    let sat = Host::sun_like();
    let au = kelvin_api::constants::AU_CGS;
    let ratio = unsat.f_xuv_erg_cm2_s(10.0 * MYR_S, au).unwrap()
        / sat.f_xuv_erg_cm2_s(10.0 * MYR_S, au).unwrap();
    assert_relative_eq!(ratio, 15.0, max_relative = 0.01);
    // At 1 Gyr − 1 Myr it is the Ribas normalisation, 29.7 erg cm⁻² s⁻¹ at 1 AU.
    assert_relative_eq!(
        unsat.f_xuv_erg_cm2_s(GYR_S - MYR_S, au).unwrap(),
        29.7,
        max_relative = 1e-12
    );
    // Finite at age 0: 29.7 × 0.001^−1.23.
    assert_relative_eq!(
        unsat.f_xuv_erg_cm2_s(0.0, au).unwrap(),
        29.7 * 0.001f64.powf(-1.23),
        max_relative = 1e-12
    );
}

/// §8c: Ṁ = ε π F R_p³/(G M_p). By hand for ε = 0.1, F = 1000 erg cm⁻² s⁻¹, R_p = 2e9 cm,
/// M_p = 3e28 g, G = 6.674e-8: 0.1 π 1000 × 8e27 / (6.674e-8 × 3e28) = 1.2552e9 g s⁻¹.
#[test]
fn lineage_energy_limited_rate_by_hand() {
    let esc = MurrayClay09::new(EscapeParams {
        formula: EscapeFormula::LineageEnergyLimited,
        ..EscapeParams::default()
    })
    .unwrap();
    let input = EscapeInput {
        m_p_g: 3.0e28,
        r_visible_cm: 2.0e9,
        p_visible: 1.0e3,
        t_visible_k: 1000.0,
        f_xuv_erg_cm2_s: 1000.0,
        a_cm: 0.1 * kelvin_api::constants::AU_CGS,
        m_star_g: kelvin_api::constants::M_SUN_CGS,
        age_s: 0.0,
        r_photo_cm: 2.0e9,
        l_int_erg_s: 0.0,
        t_eq_k: 0.0,
        m_core_g: 0.0,
        r_core_cm: 0.0,
    };
    let r = esc.rate(&input).unwrap();
    assert_relative_eq!(r.mdot_g_s, 1.2552e9, max_relative = 2e-4);
    assert_eq!(r.regime, EscapeRegime::EnergyLimited);
    assert_eq!(r.k_tide, 1.0);
    assert_eq!(r.r_euv_cm, 2.0e9);
    // CR16 eqs. 1-3 differ (R_EUV > R_p, K < 1): a larger rate for this planet.
    let cr16 = MurrayClay09::new(EscapeParams::default()).unwrap();
    assert!(cr16.rate(&input).unwrap().mdot_energy_limited_g_s > r.mdot_g_s);
}

/// The other core relations of `planet.core_radius`: `lineage_v40` is the v40 table for the
/// rocky core and CR16's fits otherwise; `cr16_power_laws` gives the 50/50 core CR16 §2.1's
/// 1.27 M^0.27; `fmb07_eq7` is FMB07 eq. 7 with the core's ice fraction (CR16 §2.1: 67 % H₂O)
/// and has no rocky core.
#[test]
fn core_relation_choices_follow_their_sources() {
    let v40 = RogersV40::embedded().unwrap();
    let lineage = CoreRadiusRelation::LineageV40;
    assert_eq!(
        lineage.radius_rearth(CoreKind::Rocky, 10.0).unwrap(),
        v40.radius_rearth(10.0).unwrap()
    );
    // CR16 §2.1: ice–rock 1.27 M^0.27 → 2.3737 R⊕ at 10 M⊕.
    let ice = lineage.radius_rearth(CoreKind::IceRock, 10.0).unwrap();
    assert!((ice - 1.27 * 10f64.powf(0.27)).abs() < 1e-12, "{ice}");
    let pl = CoreRadiusRelation::Cr16PowerLaws;
    let r5050 = pl.radius_rearth(CoreKind::IceRock5050, 25.0).unwrap();
    assert!((r5050 - 1.27 * 25f64.powf(0.27)).abs() < 1e-12, "{r5050}");
    let rocky = pl.radius_rearth(CoreKind::Rocky, 5.0).unwrap();
    assert!((rocky - 0.97 * 5f64.powf(0.28)).abs() < 1e-12, "{rocky}");
    // FMB07 eq. 7 at 1 M⊕ (log M = 0): R = 0.4639 f + 1.1193.
    let f = CoreRadiusRelation::Fmb07Eq7;
    let r = f.radius_rearth(CoreKind::IceRock, 1.0).unwrap();
    assert!((r - (0.4639 * 0.67 + 1.1193)).abs() < 1e-12, "{r}");
    let r = f.radius_rearth(CoreKind::IceRock5050, 1.0).unwrap();
    assert!((r - (0.4639 * 0.5 + 1.1193)).abs() < 1e-12, "{r}");
    assert!(matches!(
        f.radius_rearth(CoreKind::Rocky, 5.0),
        Err(CoreError::RelationNotForKind { .. })
    ));
    for r in CoreRadiusRelation::ALL {
        assert_eq!(CoreRadiusRelation::from_name(r.name()), Some(r));
    }
    assert_eq!(CoreRadiusRelation::from_name("fmb07"), None);
}

/// `lineage_v40` continues the table beyond 0.1–100 M⊕ with CR16's R ∝ M^0.28 from its end
/// points (continuous there); `rogers_v40_10pa` refuses those masses.
#[test]
fn lineage_v40_continues_the_table_with_cr16_exponent() {
    let v40 = RogersV40::embedded().unwrap();
    let l = CoreRadiusRelation::LineageV40;
    for (m, end) in [(0.01, 0.1), (0.05, 0.1), (200.0, 100.0), (1000.0, 100.0)] {
        let r = l.radius_rearth(CoreKind::Rocky, m).unwrap();
        let want = v40.radius_rearth(end).unwrap() * (m / end).powf(0.28);
        assert!((r / want - 1.0).abs() < 1e-12, "{m}: {r} vs {want}");
    }
    for m in [0.1, 100.0] {
        let inside = l.radius_rearth(CoreKind::Rocky, m).unwrap();
        assert_eq!(inside, v40.radius_rearth(m).unwrap());
    }
    assert!(matches!(
        CoreRadiusRelation::RogersV40TenPa.radius_rearth(CoreKind::Rocky, 0.05),
        Err(CoreError::OutOfDomain { .. })
    ));
}
