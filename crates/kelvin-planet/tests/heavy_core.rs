#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Tests of the inert core: radii, heat capacity, radiogenic heating.

use approx::assert_relative_eq;
use kelvin_api::constants::{GYR_S, M_EARTH_CGS, R_EARTH_CGS};
use kelvin_planet::heavy_core::{
    CoreError, CoreKind, HeavyCore, HeavyCoreParams, RadiogenicParams,
};

#[test]
fn rogers11_radii_at_1_5_20_earth_masses() {
    // CR16 §2.4: R = 0.97 M^0.28 (rocky), 1.27 M^0.27 (ice–rock); values by hand:
    // 0.97·5^0.28 = 1.52224, 0.97·20^0.28 = 2.24419, 1.27·5^0.27 = 1.96122,
    // 1.27·20^0.27 = 2.85156.
    let cases = [
        (CoreKind::Rocky, 1.0, 0.97),
        (CoreKind::Rocky, 5.0, 1.522_241),
        (CoreKind::Rocky, 20.0, 2.244_193),
        (CoreKind::IceRock, 1.0, 1.27),
        (CoreKind::IceRock, 5.0, 1.961_217),
        (CoreKind::IceRock, 20.0, 2.851_555),
    ];
    for (kind, m, r) in cases {
        assert_relative_eq!(kind.radius_rearth(m).unwrap(), r, max_relative = 1e-6);
        assert_relative_eq!(
            kind.radius_cm(m * M_EARTH_CGS).unwrap(),
            r * R_EARTH_CGS,
            max_relative = 1e-6
        );
    }
}

#[test]
fn fmb07_fifty_fifty_core_at_ten_earth_masses() {
    // docs/physics-params.md §7: FMB07 ice/rock relation with f = 0.5 gives 2.46 R⊕ at 10 M⊕
    // (and the CR16 ice–rock fit 2.37 R⊕).
    let r = CoreKind::IceRock5050.radius_rearth(10.0).unwrap();
    assert_relative_eq!(r, 2.46, max_relative = 2.5e-3);
    let r = CoreKind::IceRock.radius_rearth(10.0).unwrap();
    assert_relative_eq!(r, 2.37, max_relative = 2.5e-3);
    // Out of the relation's range: a typed error.
    assert!(matches!(
        CoreKind::IceRock5050.radius_rearth(1e-3),
        Err(CoreError::OutOfDomain { .. })
    ));
}

#[test]
fn core_kind_names() {
    for k in [CoreKind::Rocky, CoreKind::IceRock, CoreKind::IceRock5050] {
        assert_eq!(k.name().parse::<CoreKind>().unwrap(), k);
        assert_eq!(k.to_string(), k.name());
    }
    match "granite".parse::<CoreKind>() {
        Err(CoreError::UnknownKind { name }) => assert_eq!(name, "granite"),
        other => panic!("expected UnknownKind, got {other:?}"),
    }
}

#[test]
fn heat_capacities_are_cr16s() {
    // CR16 §2.4: 1.0 and 1.2 J K⁻¹ g⁻¹ = 1e7 and 1.2e7 erg K⁻¹ g⁻¹; χ = 1 and 0.33.
    assert_eq!(CoreKind::Rocky.specific_heat_erg_g_k(), 1.0e7);
    assert_eq!(CoreKind::IceRock.specific_heat_erg_g_k(), 1.2e7);
    assert_eq!(CoreKind::Rocky.chondritic_fraction(), 1.0);
    assert_eq!(CoreKind::IceRock.chondritic_fraction(), 0.33);
    let core = HeavyCore::new(&HeavyCoreParams::default(), 5.0 * M_EARTH_CGS).unwrap();
    assert_relative_eq!(
        core.heat_capacity_erg_k(),
        5.0 * M_EARTH_CGS * 1e7,
        max_relative = 1e-15
    );
}

#[test]
fn chondritic_heating_at_4p5_gyr() {
    // docs/physics-params.md §1b (from the CR16-lineage table): ΣH(4.5 Gyr) = 5.27e-12 W kg⁻¹
    // = 5.269e-8 erg g⁻¹ s⁻¹. Tolerance 2 %: CR16's text half-lives (used here) and the
    // code's decay constants differ by up to 1.1 % in ΣH.
    let rp = RadiogenicParams::default();
    let h = rp.specific_power_erg_g_s(4.5 * GYR_S).unwrap();
    let w_per_kg = h * 1e-4;
    assert_relative_eq!(w_per_kg, 5.27e-12, max_relative = 0.02);
    // The usual present-day chondritic value is ~5e-12 W/kg (docs/physics-params.md §1b); we are
    // within 7 % of it.
    assert_relative_eq!(w_per_kg, 5.0e-12, max_relative = 0.07);
    // Shares at 4.5 Gyr [1e-8 erg g⁻¹ s⁻¹]: K40 3.03, U235 0.055, U238 1.14, Th232 1.04.
    let by = rp.specific_power_by_isotope_erg_g_s(4.5 * GYR_S).unwrap();
    for (got, want) in by.iter().zip([3.03e-8, 0.055e-8, 1.14e-8, 1.04e-8]) {
        assert_relative_eq!(*got, want, max_relative = 0.02);
    }
}

#[test]
fn chondritic_heating_table() {
    // docs/physics-params.md §1b: t = 0, 1, 10 Gyr → 4.490e-7, 2.601e-7, 1.424e-8 erg g⁻¹ s⁻¹
    // (2 %: half-life choice, as above).
    let rp = RadiogenicParams::default();
    for (t, want) in [(0.0, 4.49e-7), (1.0, 2.601e-7), (10.0, 1.424e-8)] {
        let h = rp.specific_power_erg_g_s(t * GYR_S).unwrap();
        assert_relative_eq!(h, want, max_relative = 0.02);
    }
    // L_radio(0) of a 1 M⊕ rocky core: 2.68e21 erg s⁻¹ (docs/physics-params.md §1b).
    let core = HeavyCore::new(&HeavyCoreParams::default(), M_EARTH_CGS).unwrap();
    assert_relative_eq!(
        core.l_radio_erg_s(0.0).unwrap(),
        2.68e21,
        max_relative = 2e-3
    );
    // Ice–rock: χ = 0.33.
    let ice = HeavyCore::new(
        &HeavyCoreParams {
            kind: CoreKind::IceRock,
            ..HeavyCoreParams::default()
        },
        M_EARTH_CGS,
    )
    .unwrap();
    assert_relative_eq!(
        ice.l_radio_erg_s(GYR_S).unwrap() / core.l_radio_erg_s(GYR_S).unwrap(),
        0.33,
        max_relative = 1e-14
    );
}

#[test]
fn core_luminosity_combines_inertia_and_decay() {
    // CR16 eq. 4: L_core = −c_v M dT/dt + L_radio; a cooling core (dT/dt < 0) adds light.
    let core = HeavyCore::new(&HeavyCoreParams::default(), 4.0 * M_EARTH_CGS).unwrap();
    let dtdt = -1e-14; // K/s
    let l = core.l_core_erg_s(GYR_S, dtdt).unwrap();
    let expect = -1e7 * 4.0 * M_EARTH_CGS * dtdt + core.l_radio_erg_s(GYR_S).unwrap();
    assert_relative_eq!(l, expect, max_relative = 1e-14);
    let off = HeavyCore::new(
        &HeavyCoreParams {
            radiogenic_heating: false,
            thermal_inertia: false,
            ..HeavyCoreParams::default()
        },
        4.0 * M_EARTH_CGS,
    )
    .unwrap();
    assert_eq!(off.l_core_erg_s(GYR_S, dtdt).unwrap(), 0.0);
}

#[test]
fn bad_core_input_is_a_typed_error() {
    let p = HeavyCoreParams::default();
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            HeavyCore::new(&p, m),
            Err(CoreError::InvalidInput {
                what: "core mass_g",
                ..
            })
        ));
        assert!(matches!(
            CoreKind::Rocky.radius_rearth(m),
            Err(CoreError::InvalidInput { .. })
        ));
    }
    let core = HeavyCore::new(&p, M_EARTH_CGS).unwrap();
    assert!(matches!(
        core.l_radio_erg_s(-1.0),
        Err(CoreError::InvalidInput { what: "age_s", .. })
    ));
    assert!(matches!(
        core.l_core_erg_s(1.0, f64::NAN),
        Err(CoreError::InvalidInput {
            what: "d_t_core_dt_k_s",
            ..
        })
    ));
    assert!(matches!(
        HeavyCore::new(
            &HeavyCoreParams {
                chondritic_fraction: Some(1.5),
                ..HeavyCoreParams::default()
            },
            M_EARTH_CGS
        ),
        Err(CoreError::InvalidInput {
            what: "chondritic_fraction",
            ..
        })
    ));
}

#[test]
fn core_params_round_trip_through_toml() {
    let p = HeavyCoreParams {
        kind: CoreKind::IceRock5050,
        ..HeavyCoreParams::default()
    };
    let s = toml::to_string(&p).unwrap();
    assert!(s.contains("ice_rock_5050"), "{s}");
    let q: HeavyCoreParams = toml::from_str(&s).unwrap();
    assert_eq!(p, q);
    assert!(toml::from_str::<HeavyCoreParams>("kind = \"granite\"").is_err());
}
