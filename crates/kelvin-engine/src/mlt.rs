//! Mixing-length convection (Böhm-Vitense 1958 in the form of Cox & Giuli 1968 and
//! Kippenhahn, Weigert & Weiss 2012, "KWW", §7.1–7.2), an option of the transport rows
//! ([`crate::solver`]).
//!
//! With the mixing length l_m = α H_P, H_P = P/(ρ g) (KWW eq. 7.5 ff.) and
//! δ = −(∂ ln ρ/∂ ln T)_P (KWW eq. 4.8), the dimensionless quantity
//!
//! U = 3 a c T³ / (c_P ρ² κ l_m²) · √(8 H_P / (g δ))                     (KWW eq. 7.12)
//!
//! measures how inefficient convection is (radiative losses of a blob against its heat
//! content). With W = ∇_rad − ∇_ad and ξ² = ∇ − ∇_ad + U² (KWW eq. 7.17) the actual gradient
//! follows from the cubic
//!
//! (ξ − U)³ + (8U/9)(ξ² − U² − W) = 0                                     (KWW eq. 7.18).
//!
//! Check of the constants (our own derivation): with ζ = √(∇ − ∇_e) the blob's excess
//! gradient, KWW eq. 7.14 gives ∇_e − ∇_ad = 2Uζ, so ∇ − ∇_ad = ζ² + 2Uζ and ξ = ζ + U.
//! The convective flux (KWW eq. 7.6, F_conv = ρ c_P T √(gδ) l_m² H_P^{−3/2} ζ³ / (4√2))
//! divided by the radiative flux per unit gradient, 4acT⁴g/(3κP) (KWW eq. 7.8), is
//! 3κρ²c_P√(gδ) l_m² ζ³ /(16√2 a c T³ √H_P) = (9/(8U)) ζ³, so flux conservation
//! ∇_rad = ∇ + (9/(8U)) ζ³ (KWW eq. 7.9) becomes ζ³ = (8U/9)(∇_rad − ∇) =
//! (8U/9)(W − ζ² − 2Uζ), which is eq. 7.18 with ξ = ζ + U.
//!
//! kelvin solves the equivalent cubic in ζ ≥ 0,
//!
//! f(ζ) = ζ³ + (8U/9) ζ² + (16U²/9) ζ − (8U/9) W = 0,
//!
//! whose coefficients are all positive for U > 0: for W > 0 it has exactly one positive root
//! (f(0) < 0, f increasing and convex on ζ ≥ 0), found by Newton's method from an upper
//! bound (it then converges monotonically). ∇ = ∇_ad + ζ² + 2Uζ.
//!
//! Limits: U → 0 gives ζ → 0 and ∇ → ∇_ad (efficient, adiabatic convection); U → ∞ gives
//! ζ ≈ W/(2U) and ∇ → ∇_rad. At W → 0⁺, ζ ≈ W/(2U) and ∂∇/∂W → 1, the slope of the
//! radiative side ∇ = ∇_rad: the gradient is C¹ across the Schwarzschild boundary for any
//! U > 0, so no blending is needed (the transition narrows to a width ~U² in W as U → 0).

use crate::controls::Controls;
use kelvin_api::constants::{A_RAD_CGS, C_LIGHT_CGS};
use serde::{Deserialize, Serialize};

/// How convective regions (∇_rad > ∇_ad, the Schwarzschild criterion) are treated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convection {
    /// ∇ = ∇_ad where ∇_rad > ∇_ad (efficient convection), with the C¹ blend of
    /// [`crate::solver::schwarzschild_gradient`]. The CR16 default.
    #[default]
    Adiabatic,
    /// Mixing-length theory (KWW §7.2): ∇_ad < ∇ < ∇_rad from the cubic eq. 7.18.
    Mlt,
}

impl Convection {
    /// The config name (`"adiabatic"`, `"mlt"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Adiabatic => "adiabatic",
            Self::Mlt => "mlt",
        }
    }
}

/// The transport prescription the residuals are assembled with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transport {
    /// Convection treatment.
    pub convection: Convection,
    /// Mixing length in pressure scale heights, α = l_m / H_P (used by [`Convection::Mlt`]).
    pub mlt_alpha: f64,
}

/// Default mixing-length parameter α = l_m/H_P: 2, the default of MESA's
/// `mixing_length_alpha` control (the code CR16 ran, Paxton et al. 2011 §5.2; CR16 do not
/// state a value). Solar calibrations of the Böhm-Vitense MLT give α ≈ 1.5–2.
pub const MLT_ALPHA_DEFAULT: f64 = 2.0;

impl Default for Transport {
    fn default() -> Self {
        Self {
            convection: Convection::Adiabatic,
            mlt_alpha: MLT_ALPHA_DEFAULT,
        }
    }
}

impl Transport {
    /// The transport prescription of a set of controls.
    pub fn from_controls(c: &Controls) -> Self {
        Self {
            convection: c.convection,
            mlt_alpha: c.mlt_alpha,
        }
    }
}

/// Solution of the MLT cubic at one face, with its partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MltGradient {
    /// ∇ = ∇_ad + ζ² + 2Uζ.
    pub grad: f64,
    /// ζ = ξ − U = √(∇ − ∇_e) ≥ 0 (KWW eq. 7.17 with 7.14).
    pub zeta: f64,
    /// ∂∇/∂W at fixed (∇_ad, U).
    pub dgrad_dw: f64,
    /// ∂∇/∂U at fixed (∇_ad, W).
    pub dgrad_du: f64,
}

/// Largest Newton iterations of the cubic solve (it converges in a handful).
const CUBIC_MAX_ITERATIONS: usize = 200;

/// Solves the MLT cubic (KWW eq. 7.18, in the ζ form of the module docs) for W = ∇_rad −
/// ∇_ad > 0 and U ≥ 0. Outside that domain (W ≤ 0: radiative; or non-finite input) it
/// returns ∇ = ∇_ad + W = ∇_rad with ∂∇/∂W = 1, ∂∇/∂U = 0 (∂∇/∂∇_ad at fixed W is always 1).
pub fn mlt_gradient(grad_ad: f64, w: f64, u: f64) -> MltGradient {
    let radiative = MltGradient {
        grad: grad_ad + w,
        zeta: 0.0,
        dgrad_dw: 1.0,
        dgrad_du: 0.0,
    };
    if !(w > 0.0 && w.is_finite() && u.is_finite()) {
        return radiative;
    }
    if !(u > 0.0) {
        // Perfectly efficient convection: ∇ = ∇_ad.
        return MltGradient {
            grad: grad_ad,
            zeta: 0.0,
            dgrad_dw: 0.0,
            dgrad_du: 0.0,
        };
    }
    let a2 = 8.0 * u / 9.0;
    let a1 = 16.0 * u * u / 9.0;
    let a0 = a2 * w;
    // Each term of f is positive, so the root lies below the root of each alone.
    let mut z = a0.cbrt().min(w / (2.0 * u)).min(w.sqrt());
    for _ in 0..CUBIC_MAX_ITERATIONS {
        let f = ((z + a2) * z + a1) * z - a0;
        let fp = (3.0 * z + 2.0 * a2) * z + a1;
        if !(fp > 0.0) {
            break;
        }
        let step = f / fp;
        let z_new = (z - step).max(0.0);
        let done = (z_new - z).abs() <= 4.0 * f64::EPSILON * z.abs();
        z = z_new;
        if done {
            break;
        }
    }
    // Implicit-function theorem on f(ζ; U, W) = 0.
    let f_z = (3.0 * z + 2.0 * a2) * z + a1;
    let f_w = -a2;
    // ∂f/∂U = (8/9) ζ² + (32U/9) ζ − (8/9) W.
    let f_u = (8.0 / 9.0) * (z * z + 4.0 * u * z - w);
    let (dz_dw, dz_du) = if f_z > 0.0 {
        (-f_w / f_z, -f_u / f_z)
    } else {
        (0.0, 0.0)
    };
    // ∇ = ∇_ad + ζ² + 2Uζ.
    let dg_dz = 2.0 * (z + u);
    MltGradient {
        // ∇ ≤ ∇_rad holds exactly; the sum can exceed it by an ulp where U ≫ 1.
        grad: (grad_ad + z * (z + 2.0 * u)).min(grad_ad + w),
        zeta: z,
        dgrad_dw: dg_dz * dz_dw,
        dgrad_du: dg_dz * dz_du + 2.0 * z,
    }
}

/// ln of the constant of U in the face variables: U = 3√8 a c T³ g /(α² c_P κ ρ^{1/2}
/// P^{3/2} δ^{1/2}), which is KWW eq. 7.12 with l_m = α H_P and H_P = P/(ρ g).
pub fn ln_u_constant(alpha: f64) -> f64 {
    (3.0 * 8.0_f64.sqrt() * A_RAD_CGS * C_LIGHT_CGS).ln() - 2.0 * alpha.ln()
}

/// U of KWW eq. 7.12 from local quantities (cgs): T [K], g [cm s⁻²], c_P [erg g⁻¹ K⁻¹],
/// κ [cm² g⁻¹], ρ [g cm⁻³], P [dyn cm⁻²], δ, α = l_m/H_P. Written out as in eq. 7.12
/// (for tests and diagnostics; the solver uses the logarithmic form of [`ln_u_constant`]).
pub fn u_parameter(
    t_k: f64,
    g_cgs: f64,
    cp: f64,
    kappa: f64,
    rho: f64,
    p: f64,
    delta: f64,
    alpha: f64,
) -> f64 {
    let h_p = p / (rho * g_cgs);
    let l_m = alpha * h_p;
    3.0 * A_RAD_CGS * C_LIGHT_CGS * t_k.powi(3) / (cp * rho * rho * kappa * l_m * l_m)
        * (8.0 * h_p / (g_cgs * delta)).sqrt()
}
