//! The envelope model on its Lagrangian mesh, and the mesh function.
//!
//! Zones k = 0 (surface) … n−1 (base) in memory; zone 1 … N in output (MESA's order, surface
//! first; Paxton et al. 2011 §6). Face quantities (ln r, L) belong to the top face of their
//! zone; the face below zone n−1 is the core surface r = R_core, L = L_core.

use kelvin_api::constants::G_CGS;
use serde::{Deserialize, Serialize};

/// The structure of the envelope at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Core mass [g].
    pub m_core_g: f64,
    /// Core radius [cm].
    pub r_core_cm: f64,
    /// Zone masses [g], surface first.
    pub dm: Vec<f64>,
    /// ln r of each zone's top face [cm].
    pub ln_r: Vec<f64>,
    /// Luminosity through each zone's top face [erg s⁻¹].
    pub l: Vec<f64>,
    /// ln P at each zone centre [dyn cm⁻²].
    pub ln_p: Vec<f64>,
    /// ln T at each zone centre [K].
    pub ln_t: Vec<f64>,
    /// Age [s].
    pub age_s: f64,
}

impl Model {
    /// Number of zones.
    pub fn n(&self) -> usize {
        self.dm.len()
    }

    /// Envelope mass Σ dm [g].
    pub fn m_env_g(&self) -> f64 {
        // Sum from the base up (small zones last would lose them; sum small first).
        self.dm.iter().sum()
    }

    /// Total mass [g].
    pub fn m_total_g(&self) -> f64 {
        self.m_core_g + self.m_env_g()
    }

    /// Mass inside the top face of every zone [g] (m_1 = M_p … m_N = M_core + dm_N).
    pub fn m_face(&self) -> Vec<f64> {
        let n = self.n();
        let mut m = vec![0.0; n];
        let mut acc = self.m_core_g;
        for k in (0..n).rev() {
            acc += self.dm[k];
            m[k] = acc;
        }
        m
    }

    /// Radius of the top face of zone 1 [cm].
    pub fn r_surface_cm(&self) -> f64 {
        self.ln_r.first().map_or(self.r_core_cm, |x| x.exp())
    }

    /// Checks shapes and finiteness (an internal invariant, never user input).
    pub fn is_consistent(&self) -> bool {
        let n = self.n();
        n >= 2
            && self.ln_r.len() == n
            && self.l.len() == n
            && self.ln_p.len() == n
            && self.ln_t.len() == n
            && self.dm.iter().all(|x| x.is_finite() && *x > 0.0)
            && self
                .ln_r
                .iter()
                .chain(&self.l)
                .chain(&self.ln_p)
                .chain(&self.ln_t)
                .all(|x| x.is_finite())
    }

    /// Column mass of the atmosphere above the boundary, 4πR²P_b/g = 4πR⁴P_b/(G M) [g].
    pub fn atmosphere_column_g(&self, p_b: f64) -> f64 {
        let r = self.r_surface_cm();
        4.0 * std::f64::consts::PI * r.powi(4) * p_b / (G_CGS * self.m_total_g())
    }
}

/// The mesh function y(q) = ln(1 + q/q₀) + w ln(1 + 1/q₀) q of the exterior envelope mass
/// fraction q: zones are uniform in y, hence geometric (dm ∝ q₀ + q) near the surface and
/// uniform in mass deep down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshFunction {
    /// q₀: exterior mass fraction below which zones stop shrinking.
    q0: f64,
    /// Slope of the mass-uniform part.
    k: f64,
    /// y(1), the mesh function at the centre (formed once: every zone of a remesh needs it).
    y_max: f64,
}

impl MeshFunction {
    /// The mesh function for surface scale q₀ and uniform weight w.
    pub fn new(q0: f64, w: f64) -> Self {
        let mut f = Self {
            q0,
            k: w * (1.0 + 1.0 / q0).ln(),
            y_max: f64::NAN,
        };
        f.y_max = f.y(1.0);
        f
    }

    /// y(1): the value at the centre.
    pub fn y_max(&self) -> f64 {
        self.y_max
    }

    /// q₀: the exterior mass fraction below which zones stop shrinking.
    pub fn q0(&self) -> f64 {
        self.q0
    }

    /// y(q).
    pub fn y(&self, q: f64) -> f64 {
        (q / self.q0).ln_1p() + self.k * q
    }

    /// dy/dq.
    pub fn dy_dq(&self, q: f64) -> f64 {
        1.0 / (self.q0 + q) + self.k
    }

    /// q(y) by Newton from a lower starting point (y is increasing and concave, so Newton
    /// from below converges monotonically).
    pub fn q_of_y(&self, y: f64, q_start: f64) -> f64 {
        let mut q = q_start.clamp(0.0, 1.0);
        for _ in 0..100 {
            let f = self.y(q) - y;
            let step = f / self.dy_dq(q);
            q -= step;
            if step.abs() <= 1e-15 * (q.abs() + self.q0) {
                break;
            }
        }
        q
    }

    /// Face exterior-mass fractions q_0 = 0 … q_n = 1 of an n-zone ideal mesh.
    pub fn faces(&self, n: usize) -> Vec<f64> {
        let y_max = self.y_max;
        let mut q = vec![0.0; n + 1];
        for j in 1..n {
            q[j] = self.q_of_y(y_max * j as f64 / n as f64, q[j - 1]);
        }
        q[n] = 1.0;
        q
    }

    /// Ideal zone mass fraction at exterior mass fraction q for an n-zone mesh.
    pub fn ideal_dq(&self, q: f64, n: usize) -> f64 {
        self.y_max / n as f64 / self.dy_dq(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_faces_are_monotone_and_end_at_one() {
        let f = MeshFunction::new(1e-8, 1.0);
        let q = f.faces(200);
        assert_eq!(q[0], 0.0);
        assert_eq!(q[200], 1.0);
        for w in q.windows(2) {
            assert!(w[1] > w[0]);
        }
        // Near the surface the zones are about q0 · Δy; deep down about Δy / K.
        let dy = f.y(1.0) / 200.0;
        assert!((q[1] / (f.q0 * dy.exp_m1()) - 1.0).abs() < 0.05);
        let last = q[200] - q[199];
        assert!((last / (dy / f.dy_dq(1.0)) - 1.0).abs() < 0.05);
    }
}
