#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Property tests: analytic partials against central finite differences over the domain
//! (tables, blend bands, ideal region), thermodynamic consistency and bounds.

use kelvin_api::{Composition, Eos};
use kelvin_eos::{MetalTreatment, PptTreatment, Scvh95, Scvh95Options};
use proptest::prelude::*;

mod scvh95_support;
use std::f64::consts::LN_10;
use std::sync::OnceLock;

fn eos() -> &'static Scvh95 {
    static E: OnceLock<Scvh95> = OnceLock::new();
    E.get_or_init(|| Scvh95::new().unwrap())
}

/// Central difference with step h in ln P or ln T. The interpolant is C¹ (piecewise cubic):
/// across a cell edge inside the stencil the FD error is ≤ h·|jump of the 2nd derivative|,
/// i.e. ~1e-6 relative with h = 1e-6 on 0.2-dex (0.46 in ln) cells; far smaller inside a cell.
const H: f64 = 1e-6;

// The tolerance of the partials check (`scvh95_support::check_fd_partials`):
// |analytic − FD| ≤ 2e-4 |analytic| + 1e-4 of the quantity's natural scale (1 for ln ρ and
// ∇_ad partials, s and u themselves for theirs), which covers FD round-off (ε·value/h ≈ 1e-10
// value) with margin; values at cells straddled by the stencil are smooth only to C¹, which
// the relative term covers.

fn check_partials(e: &Scvh95, c: &Composition, lp: f64, lt: f64) -> Result<bool, TestCaseError> {
    let (x, y) = (lp * LN_10, lt * LN_10);
    let Ok(s) = e.eval_pt(c, x, y) else {
        return Ok(false); // outside the domain: not a partials question
    };
    let ev = |a: f64, b: f64| e.eval_pt(c, a, b).ok();
    let (Some(pp), Some(pm), Some(tp), Some(tm)) =
        (ev(x + H, y), ev(x - H, y), ev(x, y + H), ev(x, y - H))
    else {
        return Ok(false); // stencil touches the domain edge
    };
    // Skip stencils that straddle a deliberate discontinuity (PPT edges, phase switch).
    let phase = |a: f64, b: f64| e.hydrogen_table(b / LN_10, a / LN_10);
    if [(x + H, y), (x - H, y), (x, y + H), (x, y - H)]
        .iter()
        .any(|&(a, b)| phase(a, b) != phase(x, y))
    {
        return Ok(false);
    }
    scvh95_support::check_fd_partials(&s, &pp, &pm, &tp, &tm, H, lp, lt)?;
    Ok(true)
}

/// Bounds and the identities that are not built in:
/// - c_p > c_v > 0, 0 < ∇_ad < 1, χ_ρ > 0 and Γ₁ > 1 (Γ₁ > 0 in the PPT phase tables,
///   where near the critical point χ_ρ < 1), on every returned state;
/// - Maxwell/Γ₁: Γ₁ = χ_ρ c_p / c_v within 4 % where log T ≤ 4, log P ≤ 11 (the tables' own
///   consistency is 1.5 % per species, scvh95_tables.rs; the measured worst, 3.5 %, is in the
///   ideal-gas blend band during H₂ dissociation, where the blend weight's derivative times the
///   table–ideal mismatch enters s_P);
/// - the exact (∂ln ρ/∂ln P)_T agrees with 1/χ_ρ (interpolated value vs interpolated derivative
///   column) within 2.5 % there (measured worst 2.0 %), and (∂s/∂ln T)_P with c_p within 5 %
///   for log T ≤ 3.2, below H₂ dissociation (5.9 % at log T 3.28, log P 4.5; in the tail, log T 3.5–3.7 at
///   log P < 7, the two differ by up to 44 %: the 0.08-dex isotherm spacing does not resolve
///   the c_p drop, so the cubic through the S values and the S-derivative column disagree.)
fn check_consistency(e: &Scvh95, c: &Composition, lp: f64, lt: f64) -> Result<(), TestCaseError> {
    let Ok(s) = e.eval_pt(c, lp * LN_10, lt * LN_10) else {
        return Ok(());
    };
    prop_assert!(s.cp > s.cv && s.cv > 0.0);
    prop_assert!(s.grad_ad.val > 0.0 && s.grad_ad.val < 1.0);
    // Γ₁ < 1 (χ_ρ < 1) occurs legitimately only near the PPT critical point (χ_ρ → 0 there).
    let g1_min = if e.hydrogen_table(lt, lp) == kelvin_eos::scvh95::HydrogenTable::Interpolated {
        1.0
    } else {
        0.0
    };
    prop_assert!(
        s.gamma1 > g1_min && s.chi_rho > 0.0,
        "G1 {} chi_rho {} at {lp} {lt}",
        s.gamma1,
        s.chi_rho
    );
    prop_assert!((0.0..=1.0).contains(&s.frac_table));
    if lt <= 4.0 && lp <= 11.0 {
        let m = (s.gamma1 / (s.chi_rho * s.cp / s.cv) - 1.0).abs();
        prop_assert!(m < 0.04, "Maxwell {m} at {lp} {lt}");
        let r = (s.ln_rho.d_ln_p * s.chi_rho - 1.0).abs();
        prop_assert!(r < 0.025, "dlnrho/dlnP vs 1/chi_rho: {r} at {lp} {lt}");
    }
    if lt <= 3.2 && lp <= 11.0 {
        let q = (s.s.d_ln_t / s.cp - 1.0).abs();
        prop_assert!(q < 0.05, "ds/dlnT vs c_p: {q} at {lp} {lt}");
    }
    Ok(())
}

fn comps() -> impl Strategy<Value = Composition> {
    (0.0f64..0.6, 0.0f64..0.1).prop_map(|(y, z)| Composition::from_y_z(y, z).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Whole domain, CR16-like and random compositions, default options.
    #[test]
    fn partials_match_finite_differences(lp in -2.0f64..19.0, lt in 1.5f64..7.06, c in comps()) {
        check_partials(eos(), &c, lp, lt)?;
    }

    /// Concentrated on the blend bands and the ideal region.
    #[test]
    fn partials_match_in_the_blend_bands(lp in 2.0f64..5.5, lt in 1.6f64..3.7) {
        check_partials(eos(), &Composition::cr16(), lp, lt)?;
    }

    /// The metals-as-volume option and the smoothed PPT.
    #[test]
    fn partials_match_with_other_options(lp in -1.0f64..14.0, lt in 1.6f64..5.0) {
        let e = eos().with_shared_tables(Scvh95Options {
            metals: MetalTreatment::water_like(),
            ppt: PptTreatment::Smoothed,
        });
        check_partials(&e, &Composition::cr16(), lp, lt)?;
    }

    #[test]
    fn consistency_relations_hold(lp in -2.0f64..19.0, lt in 1.5f64..7.06, c in comps()) {
        check_consistency(eos(), &c, lp, lt)?;
    }
}

/// Interior of the table region for the CR16 mixture evaluates everywhere: every point of a
/// 0.013 × 0.037-dex lattice over log T 2.3–4.5, log P 4.7 up to 0.05 dex below the lower of
/// the two bounding isotherms' last pressure (read from the H table file) succeeds — except
/// the isotherm cells around the PPT critical point (log T 4.10–4.26), where the phase-1 table
/// itself lists ∇_ad < 0 (e.g. −0.20 at log T 4.18, log P 11.75) and such states are refused.
#[test]
fn table_interior_has_no_holes() {
    let raw = scvh95_support::reference_table("H_TAB_I.A");
    let c = Composition::cr16();
    let mut n = 0;
    for w in raw.isotherms.windows(2) {
        if w[0].log10_t < 2.3 || w[1].log10_t > 4.5 || (w[1].log10_t > 4.1 && w[0].log10_t < 4.25) {
            continue;
        }
        let last = |i: &kelvin_eos::scvh95::Isotherm| i.rows[i.rows.len() - 1][0];
        let pmax = last(&w[0]).min(last(&w[1])) - 0.05;
        let mut lt = w[0].log10_t + 0.005;
        while lt < w[1].log10_t {
            let mut lp = 4.7;
            while lp < pmax {
                eos()
                    .eval_pt(&c, lp * LN_10, lt * LN_10)
                    .unwrap_or_else(|e| panic!("log P {lp} log T {lt}: {e}"));
                n += 1;
                lp += 0.037;
            }
            lt += 0.013;
        }
    }
    assert!(n > 10_000, "{n}");
}

/// The same partials check on a deterministic lattice (log P −2…19 × log T 1.5…7.06 in
/// 0.0937 × 0.0411 dex, CR16 composition), asserting that most in-domain points were checked.
#[test]
fn partials_match_on_a_lattice() {
    let c = Composition::cr16();
    let (mut n, mut checked) = (0, 0);
    let mut lp = -2.0;
    while lp < 19.0 {
        let mut lt = 1.5;
        while lt < 7.06 {
            n += 1;
            if check_partials(eos(), &c, lp, lt).unwrap() {
                checked += 1;
            }
            lt += 0.0411;
        }
        lp += 0.0937;
    }
    println!("{checked} of {n} lattice points checked");
    assert!(checked > 10_000, "{checked} of {n}");
}
