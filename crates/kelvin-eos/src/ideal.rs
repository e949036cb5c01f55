//! The ideal-gas extension: H₂ ⇌ 2H hydrogen, atomic helium and a heavy "metal" component.
//!
//! These are the pure-species states that [`crate::scvh95`] uses where the SCvH tables end
//! (log P < 4, log T < 2.10) and blends into the tables above. Each species is evaluated at the
//! total (P, T), exactly like an SCvH table, so the mixture is formed the same way on both
//! sides of the blend (additive volume plus SCvH's ideal entropy of mixing).
//!
//! Physics (all cgs, per gram of the species):
//! - translational: Sackur–Tetrode, `s/k = ln(n_Q k T / (x_i P)) + 5/2` per particle with
//!   `n_Q = (2π m k T / h²)^{3/2}` (e.g. Landau & Lifshitz, *Statistical Physics*, §42);
//! - H₂ internal: equilibrium ortho/para rigid rotor (nuclear-spin weights 1 for even J, 3 for
//!   odd J, θ_rot = h c B₀ / k with B₀ = 59.322 cm⁻¹) times a harmonic oscillator with the
//!   observed fundamental 4161.17 cm⁻¹ (Huber & Herzberg 1979 constants);
//! - dissociation H₂ ⇌ 2H in equilibrium, law of mass action
//!   `K_p = P_H² / P_H₂ = k T (4 n_Q,H)² / (n_Q,H₂ q_int) · exp(−D₀ / k T)` with
//!   D₀ = 4.4781 eV from the ground state (Huber & Herzberg 1979), H atoms with statistical
//!   weight 4 (electron and nuclear spin), consistent with the nuclear weights in q_rot;
//! - no ions: [`h_ionisation_estimate`] gives the Saha fraction the caller uses to refuse
//!   points where this matters;
//! - energy zero: ground state of H₂ (v = 0, J = 0), resp. of the He atom, as in SCvH95.
//!
//! The absolute entropy includes the nuclear-spin entropy of hydrogen (k ln 2 per proton at
//! high T); SCvH's zero point may differ by a constant, which [`crate::scvh95`] matches at the
//! blend.

use crate::dual::D2;
use kelvin_api::constants::{
    C_LIGHT_CGS, EV_CGS, H_PLANCK_CGS, K_BOLTZMANN_CGS, M_ELECTRON_CGS, M_HELIUM_CGS,
    M_HYDROGEN_CGS, M_U_CGS,
};
use std::f64::consts::PI;

/// H₂ rotational constant of the ground vibrational level, B₀ = B_e − α_e/2 \[cm⁻¹\]
/// (Huber & Herzberg 1979: B_e = 60.853, α_e = 3.062).
pub const H2_B0_CM: f64 = 59.322;
/// H₂ vibrational fundamental ν(1←0) \[cm⁻¹\] (Huber & Herzberg 1979).
pub const H2_NU_VIB_CM: f64 = 4161.17;
/// H₂ dissociation energy from the ground state, D₀ \[eV\] (Huber & Herzberg 1979).
pub const H2_D0_EV: f64 = 4.4781;
/// Hydrogen ionisation energy \[eV\].
pub const H_CHI_EV: f64 = 13.598_434;
/// Statistical weight of a ground-state H atom counting electron and nuclear spin.
const G_H_ATOM: f64 = 4.0;

/// Second radiation constant h c / k \[cm K\].
fn c2_cm_k() -> f64 {
    H_PLANCK_CGS * C_LIGHT_CGS / K_BOLTZMANN_CGS
}

/// `ln n_Q − 1.5 ln T` for a particle of mass `m` \[g\]: `1.5 ln(2π m k / h²)`.
fn ln_nq0(m: f64) -> f64 {
    1.5 * (2.0 * PI * m * K_BOLTZMANN_CGS / (H_PLANCK_CGS * H_PLANCK_CGS)).ln()
}

/// A pure species evaluated at (ln P, ln T), with exact first and second partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealSpecies {
    /// ln ρ \[g cm⁻³\].
    pub ln_rho: D2,
    /// Specific entropy \[erg g⁻¹ K⁻¹\].
    pub s: D2,
    /// Specific internal energy \[erg g⁻¹\].
    pub u: D2,
    /// Free particles (molecules, atoms) per nucleus: 1/2 for H₂, 1 for H or He atoms.
    pub particles_per_nucleus: D2,
    /// Fraction of H nuclei in atoms (dissociation degree α; 0 for non-hydrogen species).
    pub dissociation: f64,
}

/// ln q_int of H₂ (rotation × vibration) as a function of ln T, and E_int / (k T) =
/// d ln q / d ln T, both to second order in ln T.
fn h2_internal(ln_t: f64) -> (D2, D2) {
    let t = ln_t.exp();
    let theta_rot = c2_cm_k() * H2_B0_CM;
    // Rotation: sums S_n = Σ g (2J+1) ε^n e^{−ε}, ε = θ J (J+1) / T.
    let j_max = ((60.0 * t / theta_rot).sqrt() as usize) + 2;
    let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
    // e^{−ε_J} by recurrence, e^{−ε_{J+1}} = e^{−ε_J} a^{J+1} with a = e^{−2θ/T}: one exp
    // per call instead of one per level (the relative round-off grows like J · 1e-16).
    let a = (-2.0 * theta_rot / t).exp();
    let mut boltz = 1.0; // e^{−ε_J}
    let mut a_pow = a; // a^{J+1}
    for j in 0..=j_max {
        let jf = j as f64;
        let eps = theta_rot * jf * (jf + 1.0) / t;
        let g = if j % 2 == 0 { 1.0 } else { 3.0 } * (2.0 * jf + 1.0);
        let w = g * boltz;
        boltz *= a_pow;
        a_pow *= a;
        s0 += w;
        s1 += w * eps;
        s2 += w * eps * eps;
        s3 += w * eps * eps * eps;
    }
    // d/dlnT of ε^n e^{−ε} = (ε^{n+1} − n ε^n) e^{−ε}.
    let m1 = s1 / s0;
    let m1_t = (s2 - s1) / s0 - m1 * m1;
    let m1_tt = (s3 - 3.0 * s2 + s1) / s0 - (s2 - s1) * m1 / s0 - 2.0 * m1 * m1_t;
    let ln_q_rot = D2 {
        v: s0.ln(),
        t: m1,
        tt: m1_t,
        ..D2::default()
    };
    let e_rot = D2 {
        v: m1,
        t: m1_t,
        tt: m1_tt,
        ..D2::default()
    };
    // Vibration (harmonic, from v = 0): ln q = −ln(1 − e^{−x}), E/kT = x / (e^x − 1).
    let x = D2::ln_t(ln_t)
        .scale(-1.0)
        .add_const((c2_cm_k() * H2_NU_VIB_CM).ln())
        .exp();
    let emx = (-x).exp();
    let ln_q_vib = -(D2::constant(1.0) - emx).ln();
    let e_vib = x * emx / (D2::constant(1.0) - emx);
    (ln_q_rot + ln_q_vib, e_rot + e_vib)
}

/// Pure hydrogen as an ideal H₂/H gas in dissociation equilibrium (no ions), per gram.
///
/// α = √(κ / (4 + κ)) with κ = K_p / P (law of mass action for pure hydrogen); particles per
/// proton (1 + α)/2; ρ = 2 P m_H / ((1 + α) k T); u = [(1 − α)/2 (3/2 kT + E_int) + α (3/2 kT +
/// D₀/2)] / m_H; s from Sackur–Tetrode per species with mole fractions x_H₂ = (1 − α)/(1 + α),
/// x_H = 2α/(1 + α). Valid where ionisation is negligible (see [`h_ionisation_estimate`]) and
/// the gas is ideal (low density).
pub fn hydrogen(ln_p: f64, ln_t: f64) -> IdealSpecies {
    let k = K_BOLTZMANN_CGS;
    let m_h = M_HYDROGEN_CGS;
    let lp = D2::ln_p(ln_p);
    let lt = D2::ln_t(ln_t);
    let t = lt.exp();
    let (ln_q_int, e_int) = h2_internal(ln_t);
    let ln_nq_h = lt.scale(1.5).add_const(ln_nq0(m_h));
    let ln_nq_h2 = lt.scale(1.5).add_const(ln_nq0(2.0 * m_h));
    let d0_over_k = H2_D0_EV * EV_CGS / k;
    // ln K_p = ln(kT) + 2 ln(4 n_Q,H) − ln n_Q,H2 − ln q_int − D0/kT
    let ln_kp = lt.add_const(k.ln()) + (ln_nq_h.add_const(G_H_ATOM.ln())).scale(2.0)
        - ln_nq_h2
        - ln_q_int
        - t.recip().scale(d0_over_k);
    let ln_kappa = ln_kp - lp;
    let kappa = ln_kappa.exp();
    // ln(4 + κ) without overflow for large κ.
    let ln_4pk = if ln_kappa.v > 30.0 {
        ln_kappa + (D2::constant(1.0) + (-ln_kappa).exp().scale(4.0)).ln()
    } else {
        (kappa.add_const(4.0)).ln()
    };
    let ln_alpha = (ln_kappa - ln_4pk).scale(0.5);
    let alpha = ln_alpha.exp();
    let one = D2::constant(1.0);
    let one_p_a = one + alpha;
    let ln_one_p_a = one_p_a.ln();
    // 1 − α² = 4 / (4 + κ)  ⇒  ln(1 − α) = ln 4 − ln(4 + κ) − ln(1 + α)
    let ln_one_m_a = (-ln_4pk).add_const(4f64.ln()) - ln_one_p_a;
    let one_m_a = ln_one_m_a.exp();
    let a = one_p_a.scale(0.5);
    let ln_rho = lp - lt - a.ln() + D2::constant((m_h / k).ln());
    let kt = t.scale(k);
    let u = (one_m_a.scale(0.5) * (kt.scale(1.5) + kt * e_int)
        + alpha * (kt.scale(1.5).add_const(0.5 * H2_D0_EV * EV_CGS)))
    .scale(1.0 / m_h);
    // ln(n_Q k T / P) per species; ln(1/x): x_H2 = (1−α)/(1+α), x_H = 2α/(1+α).
    let ln_kt_over_p = lt.add_const(k.ln()) - lp;
    let s_h2 =
        ln_nq_h2 + ln_kt_over_p + ln_one_p_a - ln_one_m_a + ln_q_int + e_int + D2::constant(2.5);
    let s_h = ln_nq_h + ln_kt_over_p + ln_one_p_a - ln_alpha.add_const(2f64.ln())
        + D2::constant(G_H_ATOM.ln() + 2.5);
    let s = (one_m_a.scale(0.5) * s_h2 + alpha * s_h).scale(k / m_h);
    IdealSpecies {
        ln_rho,
        s,
        u,
        particles_per_nucleus: a,
        dissociation: alpha.v,
    }
}

/// Pure atomic helium as an ideal monatomic gas, per gram: ρ = P m_He / (k T),
/// u = (3/2) k T / m_He, s = (k / m_He) [ln(n_Q k T / P) + 5/2]. No excitation or
/// ionisation (first excited level at 19.8 eV).
pub fn helium(ln_p: f64, ln_t: f64) -> IdealSpecies {
    monatomic_like(ln_p, ln_t, M_HELIUM_CGS, 0.0, 0.0)
}

/// A heavy component as a Noble–Abel gas, per gram: specific volume
/// v = k T / (P m) + 1/ρ₀ (ideal gas plus a covolume), u = c_v T with c_v = 3 k / m (3
/// translational + 3 rotational degrees of freedom of a non-linear molecule), and
/// s = (k/m) [ln(n_Q k T / P) + 5/2 + (3/2)(ln T + 1)], which satisfies the Maxwell relation
/// (∂s/∂P)_T = −(∂v/∂T)_P. The rotational zero point is arbitrary (no molecular constants):
/// only entropy differences of this component are meaningful.
///
/// `mu` is the molecular weight in m_u, `rho0_cgs` the limiting (close-packed) density.
pub fn noble_abel(ln_p: f64, ln_t: f64, mu: f64, rho0_cgs: f64) -> IdealSpecies {
    monatomic_like(ln_p, ln_t, mu * M_U_CGS, 1.5, 1.0 / rho0_cgs)
}

/// Ideal monatomic gas with `n_rot` extra classical quadratic half-pairs (c_v += n_rot k) and
/// covolume `b` \[cm³ g⁻¹\].
fn monatomic_like(ln_p: f64, ln_t: f64, m: f64, n_rot: f64, b: f64) -> IdealSpecies {
    let k = K_BOLTZMANN_CGS;
    let lp = D2::ln_p(ln_p);
    let lt = D2::ln_t(ln_t);
    let t = lt.exp();
    // v = kT/(P m) + b
    let v_ideal = (lt - lp).add_const((k / m).ln()).exp();
    let ln_rho = -(v_ideal.add_const(b)).ln();
    let u = t.scale((1.5 + n_rot) * k / m);
    let s = (lt
        .scale(1.5 + n_rot)
        .add_const(ln_nq0(m) + k.ln() + 2.5 + n_rot)
        + lt
        - lp)
        .scale(k / m);
    IdealSpecies {
        ln_rho,
        s,
        u,
        particles_per_nucleus: D2::constant(1.0),
        dissociation: 0.0,
    }
}

/// Saha estimate of the ionised fraction of atomic hydrogen at (P, T):
/// x = √(S / (S + n)), S = (2π m_e k T / h²)^{3/2} exp(−χ_H / k T), n = P / k T
/// (statistical weights g_p g_e / g_H = 1). An upper bound for the true fraction in an H₂/H
/// mixture; used only to decide where an ion-free ideal gas is acceptable.
pub fn h_ionisation_estimate(ln_p: f64, ln_t: f64) -> f64 {
    let k = K_BOLTZMANN_CGS;
    let t = ln_t.exp();
    let ln_s = ln_nq0(M_ELECTRON_CGS) + 1.5 * ln_t - H_CHI_EV * EV_CGS / (k * t);
    let ln_n = ln_p - (k * t).ln();
    // x = 1/√(1 + n/S)
    1.0 / (1.0 + (ln_n - ln_s).exp()).sqrt()
}

/// Mean molecular weight of a fully molecular H₂ + He + metals gas (mass fractions x, y, z,
/// metals with molecular weight `mu_z`): 1/μ = X/(2 A_H) + Y/A_He + Z/μ_Z.
pub fn mu_molecular(x: f64, y: f64, z: f64, mu_z: f64) -> f64 {
    let a_h = M_HYDROGEN_CGS / M_U_CGS;
    let a_he = M_HELIUM_CGS / M_U_CGS;
    1.0 / (x / (2.0 * a_h) + y / a_he + z / mu_z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ln of the ortho/para-weighted rotational sum Σ g_J (2J+1) e^{−θ J(J+1)/T}, each
    /// Boltzmann factor evaluated directly (the definition the recurrence must reproduce).
    fn ln_q_rot_direct(t: f64) -> f64 {
        let theta = c2_cm_k() * H2_B0_CM;
        let j_max = ((60.0 * t / theta).sqrt() as usize) + 2;
        (0..=j_max)
            .map(|j| {
                let jf = j as f64;
                let g = if j % 2 == 0 { 1.0 } else { 3.0 };
                g * (2.0 * jf + 1.0) * (-theta * jf * (jf + 1.0) / t).exp()
            })
            .sum::<f64>()
            .ln()
    }

    #[test]
    fn rotational_sum_by_recurrence_equals_the_direct_sum() {
        for t in [30.0, 126.0, 300.0, 1000.0, 3000.0, 10_000.0] {
            let (ln_q, _) = h2_internal(f64::ln(t));
            // ln q_int = ln q_rot + ln q_vib, with ln q_vib = −ln(1 − e^{−θ_vib/T}).
            let x = c2_cm_k() * H2_NU_VIB_CM / t;
            let ln_q_vib = -(1.0 - (-x).exp()).ln();
            let err = (ln_q.v - ln_q_vib - ln_q_rot_direct(t)).abs();
            assert!(err < 1e-12, "T = {t} K: |Δ ln q_rot| = {err:e}");
        }
    }
}
