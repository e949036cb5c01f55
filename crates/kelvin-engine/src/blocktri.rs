//! Block-tridiagonal linear solver with 4 × 4 blocks (the Henyey matrix).
//!
//! Solves A_k x_{k−1} + B_k x_k + C_k x_{k+1} = d_k, k = 0 … n−1, by block Gaussian elimination
//! (the block Thomas algorithm; Kippenhahn, Weigert & Weiss 2012, §12.2), with partial
//! pivoting inside each 4 × 4 diagonal block. Cost O(n · 4³).

/// A 4 × 4 block, row-major.
pub type Block = [[f64; 4]; 4];

/// The zero block.
pub const ZERO: Block = [[0.0; 4]; 4];

/// A 4 × 4 LU factorisation with row permutation.
#[derive(Clone, Copy)]
struct Lu4 {
    lu: Block,
    perm: [usize; 4],
}

impl Lu4 {
    /// Factorises `m`; `None` if a pivot vanishes (singular block).
    #[inline(always)]
    fn new(m: &Block) -> Option<Self> {
        let mut lu = *m;
        let mut perm = [0, 1, 2, 3];
        for col in 0..4 {
            let mut piv = col;
            let mut best = lu[col][col].abs();
            for row in (col + 1)..4 {
                if lu[row][col].abs() > best {
                    best = lu[row][col].abs();
                    piv = row;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return None;
            }
            if piv != col {
                lu.swap(piv, col);
                perm.swap(piv, col);
            }
            let d = lu[col][col];
            for row in (col + 1)..4 {
                let f = lu[row][col] / d;
                lu[row][col] = f;
                for j in (col + 1)..4 {
                    lu[row][j] -= f * lu[col][j];
                }
            }
        }
        Some(Self { lu, perm })
    }

    #[inline(always)]
    fn solve(&self, b: &[f64; 4]) -> [f64; 4] {
        let mut y = [0.0; 4];
        for i in 0..4 {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= self.lu[i][j] * y[j];
            }
            y[i] = s;
        }
        for i in (0..4).rev() {
            let mut s = y[i];
            for j in (i + 1)..4 {
                s -= self.lu[i][j] * y[j];
            }
            y[i] = s / self.lu[i][i];
        }
        y
    }

    /// LU⁻¹ m, all four columns at once: the substitutions of [`Lu4::solve`] row by row, each
    /// row a 4-vector over the columns (the same operations per element, in the same order).
    #[inline(always)]
    fn solve_mat(&self, m: &Block) -> Block {
        let mut y = ZERO;
        for i in 0..4 {
            let mut s = m[self.perm[i]];
            for j in 0..i {
                let f = self.lu[i][j];
                for c in 0..4 {
                    s[c] -= f * y[j][c];
                }
            }
            y[i] = s;
        }
        for i in (0..4).rev() {
            let mut s = y[i];
            for j in (i + 1)..4 {
                let f = self.lu[i][j];
                for c in 0..4 {
                    s[c] -= f * y[j][c];
                }
            }
            let d = self.lu[i][i];
            for v in &mut s {
                *v /= d;
            }
            y[i] = s;
        }
        y
    }
}

#[inline(always)]
fn mat_mul(a: &Block, b: &Block) -> Block {
    let mut out = ZERO;
    for i in 0..4 {
        for k in 0..4 {
            let aik = a[i][k];
            if aik != 0.0 {
                for j in 0..4 {
                    out[i][j] += aik * b[k][j];
                }
            }
        }
    }
    out
}

#[inline(always)]
fn mat_vec(a: &Block, x: &[f64; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for i in 0..4 {
        out[i] = a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2] + a[i][3] * x[3];
    }
    out
}

/// Solves the block-tridiagonal system in place of `d`. `a[0]` and `c[n−1]` are ignored.
/// Returns the zone index of a singular pivot block on failure.
pub fn solve(a: &[Block], b: &[Block], c: &[Block], d: &mut [[f64; 4]]) -> Result<(), usize> {
    solve_with(a, b, c, d, &mut Vec::new())
}

/// [`solve`] with the elimination's G blocks in `g` (resized as needed; kept by a caller
/// that solves many systems of one size, e.g. a Newton iteration).
pub fn solve_with(
    a: &[Block],
    b: &[Block],
    c: &[Block],
    d: &mut [[f64; 4]],
    g: &mut Vec<Block>,
) -> Result<(), usize> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of a
            // `#[target_feature(enable = "avx2")]` function. The code is the same safe Rust
            // as the portable path; AVX2 only lets the compiler treat a block row (four
            // f64) as one vector. Without FMA enabled, every product and sum is rounded as
            // in the portable code, so the results are bit-for-bit the same.
            return unsafe { solve_with_avx2(a, b, c, d, g) };
        }
    }
    solve_with_portable(a, b, c, d, g)
}

/// [`solve_with_portable`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn solve_with_avx2(
    a: &[Block],
    b: &[Block],
    c: &[Block],
    d: &mut [[f64; 4]],
    g: &mut Vec<Block>,
) -> Result<(), usize> {
    solve_with_portable(a, b, c, d, g)
}

#[inline(always)]
fn solve_with_portable(
    a: &[Block],
    b: &[Block],
    c: &[Block],
    d: &mut [[f64; 4]],
    g: &mut Vec<Block>,
) -> Result<(), usize> {
    let n = b.len();
    if n == 0 {
        return Ok(());
    }
    g.clear();
    g.resize(n, ZERO);
    // Forward elimination: B'_k = B_k − A_k G_{k−1}, d'_k = d_k − A_k y_{k−1}.
    for k in 0..n {
        let mut bk = b[k];
        let mut dk = d[k];
        if k > 0 {
            let ag = mat_mul(&a[k], &g[k - 1]);
            for i in 0..4 {
                for j in 0..4 {
                    bk[i][j] -= ag[i][j];
                }
            }
            let ay = mat_vec(&a[k], &d[k - 1]);
            for i in 0..4 {
                dk[i] -= ay[i];
            }
        }
        let lu = Lu4::new(&bk).ok_or(k)?;
        if k + 1 < n {
            g[k] = lu.solve_mat(&c[k]);
        }
        d[k] = lu.solve(&dk);
    }
    // Back substitution: x_k = y_k − G_k x_{k+1}.
    for k in (0..n.saturating_sub(1)).rev() {
        let gx = mat_vec(&g[k], &d[k + 1]);
        for i in 0..4 {
            d[k][i] -= gx[i];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_random_diagonally_dominant_system() {
        // Build a deterministic system, multiply a known x, and recover it.
        let n = 7;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut a = vec![ZERO; n];
        let mut b = vec![ZERO; n];
        let mut c = vec![ZERO; n];
        for k in 0..n {
            for i in 0..4 {
                for j in 0..4 {
                    a[k][i][j] = rnd();
                    b[k][i][j] = rnd();
                    c[k][i][j] = rnd();
                }
                b[k][i][i] += 4.0;
            }
        }
        let x: Vec<[f64; 4]> = (0..n).map(|_| [rnd(), rnd(), rnd(), rnd()]).collect();
        let mut d = vec![[0.0; 4]; n];
        for k in 0..n {
            let mut v = mat_vec(&b[k], &x[k]);
            if k > 0 {
                let w = mat_vec(&a[k], &x[k - 1]);
                for i in 0..4 {
                    v[i] += w[i];
                }
            }
            if k + 1 < n {
                let w = mat_vec(&c[k], &x[k + 1]);
                for i in 0..4 {
                    v[i] += w[i];
                }
            }
            d[k] = v;
        }
        solve(&a, &b, &c, &mut d).unwrap();
        for k in 0..n {
            for i in 0..4 {
                assert!((d[k][i] - x[k][i]).abs() < 1e-12, "{k} {i}");
            }
        }
    }

    #[test]
    fn singular_block_is_reported() {
        let b = vec![ZERO; 2];
        let mut d = vec![[1.0; 4]; 2];
        assert_eq!(solve(&[ZERO; 2], &b, &[ZERO; 2], &mut d), Err(0));
    }
}
