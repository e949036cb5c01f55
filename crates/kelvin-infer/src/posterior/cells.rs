//! The quadrature of the posterior on a cell grid in (ln M_core, ln f_env, age) (step 3 of
//! the method, crate docs): cell weights, the box that holds the posterior, one core's
//! posterior and draws from it.

use super::problem::Problem;
use super::Sample;
use crate::model::Emulator;
use crate::rng::SplitMix64 as Rng;
use crate::History;

/// Cells of the quadrature: a box in (ln M_core, ln f_env, age) cut into n cells per axis.
#[derive(Debug, Clone, Copy)]
pub(super) struct CellBox {
    pub(super) lo: [f64; 3],
    pub(super) hi: [f64; 3],
    pub(super) n: [usize; 3],
}

impl CellBox {
    pub(super) fn width(&self, a: usize) -> f64 {
        (self.hi[a] - self.lo[a]) / self.n[a] as f64
    }
    pub(super) fn centre(&self, a: usize, i: usize) -> f64 {
        self.lo[a] + (i as f64 + 0.5) * self.width(a)
    }
    pub(super) fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    pub(super) fn unflat(&self, c: usize) -> [usize; 3] {
        [
            c / (self.n[1] * self.n[2]),
            (c / self.n[2]) % self.n[1],
            c % self.n[2],
        ]
    }
}

/// ln weights of every cell (−∞ outside the emulator) and the smallest |z_R| among cells
/// whose mass and age are within 3σ.
pub(super) fn cell_weights(p: &Problem, em: &Emulator, b: &CellBox) -> (Vec<f64>, f64, f64) {
    let mut w = vec![f64::NEG_INFINITY; b.len()];
    let mut best_zr = f64::INFINITY;
    let mut best_zr_signed = f64::NAN;
    for (c, wc) in w.iter_mut().enumerate() {
        let [i, j, k] = b.unflat(c);
        if let Some((l, zr, zmt)) = p.ln_like(em, b.centre(0, i), b.centre(1, j), b.centre(2, k)) {
            *wc = l;
            if zmt <= 3.0 && zr.abs() < best_zr {
                best_zr = zr.abs();
                best_zr_signed = zr;
            }
        }
    }
    (w, best_zr, best_zr_signed)
}

pub(super) fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return f64::NEG_INFINITY;
    }
    m + v.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

/// The box of the cells whose ln weight is within `ln_drop` of the largest, one cell wider
/// on each side.
pub(super) fn shrink(b: &CellBox, w: &[f64], ln_drop: f64) -> CellBox {
    let m = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut lo = [usize::MAX; 3];
    let mut hi = [0usize; 3];
    for (c, &x) in w.iter().enumerate() {
        if x > m - ln_drop {
            let ijk = b.unflat(c);
            for a in 0..3 {
                lo[a] = lo[a].min(ijk[a]);
                hi[a] = hi[a].max(ijk[a]);
            }
        }
    }
    let mut out = *b;
    for a in 0..3 {
        let l = lo[a].saturating_sub(1);
        let h = (hi[a] + 1).min(b.n[a] - 1);
        out.lo[a] = b.lo[a] + l as f64 * b.width(a);
        out.hi[a] = b.lo[a] + (h + 1) as f64 * b.width(a);
    }
    out
}

/// One core's posterior on its cell grid.
pub(super) struct CorePosterior {
    pub(super) em: Emulator,
    /// `em` without the stripping refinement and the linear rule, with the refinement only,
    /// with the linear rule only ([`Emulator::variant`]).
    pub(super) em_variants: [Emulator; 3],
    pub(super) cells: CellBox,
    pub(super) ln_w: Vec<f64>,
    /// ln of ∫ L dV / V_prior (up to the constant shared by every core).
    pub(super) ln_z: f64,
}

/// Draws `n` samples from one core's cells: a cell by weight, a point uniform in it.
pub(super) fn draw(p: &Problem, c: &CorePosterior, n: usize, rng: &mut Rng) -> Vec<Sample> {
    let m = c.ln_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut cum = Vec::with_capacity(c.ln_w.len());
    let mut acc = 0.0;
    for &x in &c.ln_w {
        acc += (x - m).exp();
        cum.push(acc);
    }
    let mut out = Vec::with_capacity(n);
    let mut tries = 0;
    while out.len() < n && tries < 20 * n + 100 {
        tries += 1;
        let u = rng.next_f64() * acc;
        let cell = cum.partition_point(|&x| x < u).min(cum.len() - 1);
        let [i, j, k] = c.cells.unflat(cell);
        let x = [
            c.cells.lo[0] + (i as f64 + rng.next_f64()) * c.cells.width(0),
            c.cells.lo[1] + (j as f64 + rng.next_f64()) * c.cells.width(1),
            c.cells.lo[2] + (k as f64 + rng.next_f64()) * c.cells.width(2),
        ];
        let Some(e) = c.em.eval(x[0], x[1], x[2].ln()) else {
            continue;
        };
        let mc = x[0].exp();
        let f0 = x[1].exp();
        out.push(Sample {
            core: c.em.core,
            core_mass_mearth: mc,
            age_gyr: x[2],
            f_env: match p.opts.history {
                History::ConstantMass => f0,
                History::MassLoss => e.f_env,
            },
            mass_mearth: match p.opts.history {
                History::ConstantMass => mc / (1.0 - f0),
                History::MassLoss => mc / (1.0 - e.f_env),
            },
            initial_f_env: f0,
            initial_mass_mearth: mc / (1.0 - f0),
            radius_rearth: e.radius_rearth,
        });
    }
    out
}
