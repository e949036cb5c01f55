#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Known-physics checks of the SCvH95 EOS with its ideal-gas extension, and the PPT procedure.

mod scvh95_support;
use kelvin_api::{Composition, Eos};
use kelvin_eos::scvh95::{parse::*, parse_rho_crit, HydrogenTable};
use kelvin_eos::{ideal, MetalTreatment, PptTreatment, Scvh95, Scvh95Options};
use scvh95_support::*;
use std::f64::consts::LN_10;

fn at(eos: &Scvh95, c: &Composition, log_p: f64, t_k: f64) -> kelvin_api::EosState {
    eos.eval_pt(c, log_p * LN_10, t_k.ln()).unwrap()
}

/// Molecular H₂ + He with Y = 0.25 (Z = 0): μ = 1/(X/2.016 + Y/4.003) = 2.30 (within 2 %),
/// in the ideal region (log P = 2), the blend and the table (log P = 6), at 300–1000 K.
#[test]
fn molecular_mu_is_2_3_for_y_0_25() {
    let eos = Scvh95::new().unwrap();
    let c = Composition::from_y_z(0.25, 0.0).unwrap();
    for lp in [2.0, 4.3, 6.0] {
        for t in [300.0, 1000.0] {
            let s = at(&eos, &c, lp, t);
            assert!(
                (s.mu / 2.3 - 1.0).abs() < 0.02,
                "log P {lp} T {t}: mu {}",
                s.mu
            );
            // ideal-gas law with that μ: ρ = P μ m_u / (k T), within 0.5 % at these densities
            let rho_ideal = 10f64.powf(lp) * s.mu * kelvin_api::constants::M_U_CGS
                / (kelvin_api::constants::K_BOLTZMANN_CGS * t);
            assert!((s.ln_rho.val.exp() / rho_ideal - 1.0).abs() < 5e-3);
        }
    }
}

/// ∇_ad of molecular hydrogen with rotation excited and vibration frozen: 2/7 (c_p = 7/2 k per
/// molecule); for the Y = 0.25 mixture (c_p = 7/2 per H₂, 5/2 per He) ∇_ad = 0.2966. Within 2 %
/// at 400–700 K, at low P (ideal extension, log P = 2) and in the table (log P = 6).
#[test]
fn grad_ad_is_two_sevenths_for_cool_h2() {
    let eos = Scvh95::new().unwrap();
    let h = Composition {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    let mix = Composition::from_y_z(0.25, 0.0).unwrap();
    let n_h2 = 0.75 / 2.016;
    let n_he = 0.25 / 4.0026;
    let g_mix = (n_h2 + n_he) / (3.5 * n_h2 + 2.5 * n_he);
    for lp in [2.0, 6.0] {
        for t in [400.0, 550.0, 700.0] {
            let g = at(&eos, &h, lp, t).grad_ad.val;
            assert!(
                (g / (2.0 / 7.0) - 1.0).abs() < 0.02,
                "H2 log P {lp} T {t}: {g}"
            );
            let g = at(&eos, &mix, lp, t).grad_ad.val;
            assert!(
                (g / g_mix - 1.0).abs() < 0.02,
                "mix log P {lp} T {t}: {g} vs {g_mix}"
            );
        }
    }
}

/// H₂ dissociation raises c_p: along log P = 5 (inside the table) c_p of the Y = 0.25 mixture
/// peaks between 2000 and 4000 K, at more than 3× its 1000 K value.
#[test]
fn cp_peaks_at_h2_dissociation() {
    let eos = Scvh95::new().unwrap();
    let c = Composition::from_y_z(0.25, 0.0).unwrap();
    let (mut best_t, mut best) = (0.0, 0.0);
    let mut lt = 2.9;
    while lt < 3.9 {
        let s = at(&eos, &c, 5.0, 10f64.powf(lt));
        if s.cp > best {
            best = s.cp;
            best_t = 10f64.powf(lt);
        }
        lt += 0.01;
    }
    let cp1000 = at(&eos, &c, 5.0, 1000.0).cp;
    println!("c_p peak {best:.3e} at {best_t:.0} K; c_p(1000 K) = {cp1000:.3e}");
    assert!((2000.0..4000.0).contains(&best_t), "{best_t}");
    assert!(best > 3.0 * cp1000);
}

/// The ideal extension's H₂ dissociation degree against the table's concentrations at
/// log P = 4 (the table's lowest pressure): fraction of H nuclei in atoms
/// X(H)/(X(H) + 2 X(H2)) (ions negligible there) agrees within 0.03 absolute over
/// 1660–3500 K, where it rises from 0.05 % to 94 %.
#[test]
fn ideal_dissociation_matches_the_table_at_its_edge() {
    let raw = reference_table("H_TAB_I.A");
    for iso in raw
        .isotherms
        .iter()
        .filter(|i| (3.22..=3.55).contains(&i.log10_t))
    {
        let r = &iso.rows[0];
        assert_eq!(r[COL_LOG_P], 4.0);
        let alpha_tab = r[COL_X_ATOM] / (r[COL_X_ATOM] + 2.0 * r[COL_X_MOL]);
        let alpha = ideal::hydrogen(4.0 * LN_10, iso.log10_t * LN_10).dissociation;
        println!(
            "log T {}: alpha table {alpha_tab:.4} ideal {alpha:.4}",
            iso.log10_t
        );
        assert!((alpha - alpha_tab).abs() < 0.03);
    }
}

/// Degenerate limit: pure H at log P = 18.9 and 1.6·10⁵–10⁶ K (ρ ≳ 10² g cm⁻³, T ≪ T_F ≈ 10⁷ K)
/// has χ_T < 0.05 and χ_ρ within 3 % of the non-relativistic degenerate value 5/3
/// (Coulomb corrections lower it), i.e. P ∝ ρ^(5/3)-ish.
#[test]
fn degenerate_hydrogen_has_p_proportional_to_rho_to_five_thirds() {
    let eos = Scvh95::new().unwrap();
    let h = Composition {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    for lt in [5.2, 5.6, 6.0] {
        let s = eos.eval_pt(&h, 18.9 * LN_10, lt * LN_10).unwrap();
        println!(
            "log T {lt}: rho {:.3e} chi_rho {:.4} chi_T {:.4}",
            s.ln_rho.val.exp(),
            s.chi_rho,
            s.chi_t
        );
        assert!(s.ln_rho.val.exp() > 100.0);
        assert!(s.chi_t < 0.05, "{}", s.chi_t);
        assert!(
            (s.chi_rho / (5.0 / 3.0) - 1.0).abs() < 0.03,
            "{}",
            s.chi_rho
        );
    }
}

/// Ideal-gas law check of the metal options at low density (log P = 2, 500 K): ρ ∝ μ, so the
/// density ratio of the two metal treatments equals their μ ratio (the Noble–Abel covolume is
/// negligible there: b P / (k T / m) ~ 10⁻¹⁰).
#[test]
fn metal_treatments_differ_by_their_mean_molecular_weight_at_low_density() {
    let a = Scvh95::new().unwrap();
    let b = a.with_shared_tables(Scvh95Options {
        metals: MetalTreatment::water_like(),
        ..Default::default()
    });
    let c = Composition::cr16();
    let sa = at(&a, &c, 2.0, 500.0);
    let sb = at(&b, &c, 2.0, 500.0);
    let r_rho = (sb.ln_rho.val - sa.ln_rho.val).exp();
    assert!((r_rho / (sb.mu / sa.mu) - 1.0).abs() < 1e-9);
    // and both μ equal the fully molecular values
    assert!((sa.mu / ideal::mu_molecular(0.72, 0.28, 0.0, 18.0) - 1.0).abs() < 1e-6);
    assert!((sb.mu / ideal::mu_molecular(0.72, 0.25, 0.03, 18.015) - 1.0).abs() < 1e-6);
}

/// PPT (README §3): at log T = 3.78 the transition is at log P = 12.289 (RHO_CRIT). Just below
/// it hydrogen is phase 1, just above phase 2, and the densities there equal RHO_CRIT's
/// coexistence densities (−0.1522 and −0.0551) within 0.01 dex (the P1/P2 interpolation
/// between their 0.05-dex nodes). Phase-table nodes are reproduced exactly.
#[test]
fn ppt_uses_the_phase_table_on_each_side_of_the_transition() {
    let eos = Scvh95::with_options(Scvh95Options {
        ppt: PptTreatment::PhaseTables,
        ..Scvh95Options::default()
    })
    .unwrap();
    let h = Composition {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    let crit = parse_rho_crit("RHO_CRIT", &reference_text("RHO_CRIT")).unwrap();
    let c = crit
        .iter()
        .find(|c| (c.log10_t - 3.78).abs() < 1e-9)
        .unwrap();
    let pt = eos.ppt_transition_log10_p(3.78).unwrap();
    assert!((pt - c.log10_p).abs() < 1e-12);
    let below = pt - 1e-4;
    let above = pt + 1e-4;
    assert_eq!(eos.hydrogen_table(3.78, below), HydrogenTable::Phase1);
    assert_eq!(eos.hydrogen_table(3.78, above), HydrogenTable::Phase2);
    let s1 = eos.eval_pt(&h, below * LN_10, 3.78 * LN_10).unwrap();
    let s2 = eos.eval_pt(&h, above * LN_10, 3.78 * LN_10).unwrap();
    let (l1, l2) = (s1.ln_rho.val / LN_10, s2.ln_rho.val / LN_10);
    println!(
        "log rho phase 1 {l1:.4} (RHO_CRIT {}), phase 2 {l2:.4} ({})",
        c.log10_rho_1, c.log10_rho_2
    );
    assert!((l1 - c.log10_rho_1).abs() < 0.01);
    assert!((l2 - c.log10_rho_2).abs() < 0.01);
    // nodes of the phase tables
    for (name, lp) in [("H_TAB_P1.A", 12.2), ("H_TAB_P2.A", 12.35)] {
        let raw = reference_table(name);
        let iso = raw
            .isotherms
            .iter()
            .find(|i| (i.log10_t - 3.78).abs() < 1e-9)
            .unwrap();
        let row = iso
            .rows
            .iter()
            .find(|r| (r[COL_LOG_P] - lp).abs() < 1e-9)
            .unwrap();
        let s = eos.eval_pt(&h, lp * LN_10, 3.78 * LN_10).unwrap();
        assert!(
            (s.ln_rho.val / LN_10 - row[COL_LOG_RHO]).abs() < 1e-9,
            "{name}"
        );
        assert!((s.s.val.log10() - row[COL_LOG_S]).abs() < 1e-9, "{name}");
    }
    // above the critical temperature the transition pressure is 11.75
    assert_eq!(eos.ppt_transition_log10_p(4.3), Some(11.75));
    assert_eq!(eos.hydrogen_table(4.3, 11.7), HydrogenTable::Phase1);
    assert_eq!(eos.hydrogen_table(4.3, 11.8), HydrogenTable::Phase2);
    // outside the box, and with the smoothed option, H_TAB_I
    assert_eq!(eos.hydrogen_table(3.5, 12.0), HydrogenTable::Interpolated);
    assert_eq!(eos.hydrogen_table(3.78, 14.2), HydrogenTable::Interpolated);
    let smooth = eos.with_shared_tables(Scvh95Options {
        ppt: PptTreatment::Smoothed,
        ..Default::default()
    });
    assert_eq!(
        smooth.hydrogen_table(3.78, above),
        HydrogenTable::Interpolated
    );
}

/// The ideal gas is matched to the table where they meet: across the blend band (log P 4–4.6)
/// at 300–2000 K the table and ideal H and He states differ by < 0.1 % in ρ and < 0.6 % in s,
/// and the blended state lies between them (checked through continuity at the band edges).
#[test]
fn blend_band_is_continuous_at_its_edges() {
    let eos = Scvh95::new().unwrap();
    let c = Composition::cr16();
    for t in [150.0, 300.0, 1000.0, 2000.0, 4000.0] {
        for lp in [4.0, 4.6] {
            let a = eos.eval_pt(&c, lp * LN_10 - 1e-9, f64::ln(t)).unwrap();
            let b = eos.eval_pt(&c, lp * LN_10 + 1e-9, f64::ln(t)).unwrap();
            for (x, y) in [
                (a.ln_rho.val, b.ln_rho.val),
                (a.s.val, b.s.val),
                (a.grad_ad.val, b.grad_ad.val),
                (a.ln_rho.d_ln_p, b.ln_rho.d_ln_p),
                (a.s.d_ln_t, b.s.d_ln_t),
                (a.cp, b.cp),
            ] {
                assert!(
                    (x - y).abs() <= 1e-6 * x.abs().max(1e-3),
                    "T {t} log P {lp}: {x} vs {y}"
                );
            }
        }
    }
    // low-T band edge at log T = 2.10 and 2.26 (log P 5)
    for lt in [2.10, 2.26] {
        let a = eos.eval_pt(&c, 5.0 * LN_10, lt * LN_10 - 1e-9).unwrap();
        let b = eos.eval_pt(&c, 5.0 * LN_10, lt * LN_10 + 1e-9).unwrap();
        assert!((a.s.val - b.s.val).abs() < 1e-6 * a.s.val);
        assert!((a.grad_ad.val - b.grad_ad.val).abs() < 1e-6);
    }
}

/// The cold dense extension (`extend_cold_dense`): below log T = 3.62 and above log P = 11.4
/// SCvH95 tabulate nothing; kelvin extends each pressure row by eight isotherms (to log T 2.98).
/// In this dense molecular fluid the density barely depends on T at fixed P
/// (|∂ log ρ/∂ log T|_P ≲ 0.1 at the coolest tabulated nodes), so over 0.31 dex log ρ must stay
/// within 0.05 dex of the tabulated node, the state must be thermodynamically sane, and one step
/// beyond the extension must still be out of domain.
#[test]
fn cold_dense_extension_is_sane_and_bounded() {
    let eos = Scvh95::new().unwrap();
    let h = Composition {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    let ln10 = std::f64::consts::LN_10;
    let tab = eos.eval_pt(&h, 12.0 * ln10, 3.62 * ln10).unwrap();
    let ext = eos.eval_pt(&h, 12.0 * ln10, 3.31 * ln10).unwrap();
    let d = (ext.ln_rho.val - tab.ln_rho.val) / ln10;
    assert!(d.abs() < 0.05, "log rho moved by {d} dex");
    assert!(ext.cp > ext.cv && ext.cv > 0.0);
    assert!(ext.grad_ad.val > 0.0 && ext.grad_ad.val < 1.0);
    assert!(eos.eval_pt(&h, 12.0 * ln10, 2.90 * ln10).is_err());
}
