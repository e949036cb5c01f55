//! Second-order forward-mode derivatives in (ln P, ln T).
//!
//! [`D2`] carries a value with its gradient and Hessian with respect to the EOS coordinates
//! (ln P, ln T). The ideal-gas extension is written once in terms of it, so every partial the
//! solver needs (including the partials of ∇_ad, which are second derivatives of the entropy)
//! is exact for the formulas coded, with no finite differences.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value with its first and second partial derivatives in (ln P, ln T).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct D2 {
    /// Value.
    pub v: f64,
    /// ∂/∂ ln P.
    pub p: f64,
    /// ∂/∂ ln T.
    pub t: f64,
    /// ∂²/∂ ln P².
    pub pp: f64,
    /// ∂²/∂ ln P ∂ ln T.
    pub pt: f64,
    /// ∂²/∂ ln T².
    pub tt: f64,
}

impl D2 {
    /// A constant.
    pub const fn constant(v: f64) -> Self {
        Self {
            v,
            p: 0.0,
            t: 0.0,
            pp: 0.0,
            pt: 0.0,
            tt: 0.0,
        }
    }

    /// The coordinate ln P itself.
    pub const fn ln_p(v: f64) -> Self {
        Self {
            v,
            p: 1.0,
            t: 0.0,
            pp: 0.0,
            pt: 0.0,
            tt: 0.0,
        }
    }

    /// The coordinate ln T itself.
    pub const fn ln_t(v: f64) -> Self {
        Self {
            v,
            p: 0.0,
            t: 1.0,
            pp: 0.0,
            pt: 0.0,
            tt: 0.0,
        }
    }

    /// Applies a scalar function with derivatives `f0 = f(v)`, `f1 = f'(v)`, `f2 = f''(v)`
    /// (chain rule to second order).
    #[inline]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        Self {
            v: f0,
            p: f1 * self.p,
            t: f1 * self.t,
            pp: f1 * self.pp + f2 * self.p * self.p,
            pt: f1 * self.pt + f2 * self.p * self.t,
            tt: f1 * self.tt + f2 * self.t * self.t,
        }
    }

    /// Natural logarithm.
    #[inline]
    pub fn ln(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(self.v.ln(), r, -r * r)
    }

    /// Exponential.
    #[inline]
    pub fn exp(self) -> Self {
        let e = self.v.exp();
        self.chain(e, e, e)
    }

    /// Square root.
    #[inline]
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }

    /// Reciprocal.
    #[inline]
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    /// Scales by a constant.
    #[inline]
    pub fn scale(self, c: f64) -> Self {
        Self {
            v: c * self.v,
            p: c * self.p,
            t: c * self.t,
            pp: c * self.pp,
            pt: c * self.pt,
            tt: c * self.tt,
        }
    }

    /// Adds a constant.
    #[inline]
    pub fn add_const(self, c: f64) -> Self {
        Self {
            v: self.v + c,
            ..self
        }
    }
}

impl Add for D2 {
    type Output = D2;
    #[inline]
    fn add(self, o: D2) -> D2 {
        D2 {
            v: self.v + o.v,
            p: self.p + o.p,
            t: self.t + o.t,
            pp: self.pp + o.pp,
            pt: self.pt + o.pt,
            tt: self.tt + o.tt,
        }
    }
}

impl Sub for D2 {
    type Output = D2;
    #[inline]
    fn sub(self, o: D2) -> D2 {
        self + (-o)
    }
}

impl Neg for D2 {
    type Output = D2;
    #[inline]
    fn neg(self) -> D2 {
        self.scale(-1.0)
    }
}

impl Mul for D2 {
    type Output = D2;
    #[inline]
    fn mul(self, o: D2) -> D2 {
        D2 {
            v: self.v * o.v,
            p: self.p * o.v + self.v * o.p,
            t: self.t * o.v + self.v * o.t,
            pp: self.pp * o.v + 2.0 * self.p * o.p + self.v * o.pp,
            pt: self.pt * o.v + self.p * o.t + self.t * o.p + self.v * o.pt,
            tt: self.tt * o.v + 2.0 * self.t * o.t + self.v * o.tt,
        }
    }
}

impl Div for D2 {
    type Output = D2;
    #[inline]
    fn div(self, o: D2) -> D2 {
        let r = o.recip();
        Mul::mul(self, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_rule_matches_closed_forms() {
        // f = exp(2 lnP) / sqrt(lnT) * ln(lnP + lnT) at (1.3, 0.7)
        let (a, b) = (1.3_f64, 0.7_f64);
        let x = D2::ln_p(a);
        let y = D2::ln_t(b);
        let f = (x.scale(2.0)).exp() / y.sqrt() * (x + y).ln();
        let g = |a: f64, b: f64| (2.0 * a).exp() / b.sqrt() * (a + b).ln();
        let h = 1e-4;
        let fp = (g(a + h, b) - g(a - h, b)) / (2.0 * h);
        let ft = (g(a, b + h) - g(a, b - h)) / (2.0 * h);
        let fpp = (g(a + h, b) - 2.0 * g(a, b) + g(a - h, b)) / (h * h);
        let ftt = (g(a, b + h) - 2.0 * g(a, b) + g(a, b - h)) / (h * h);
        let fpt =
            (g(a + h, b + h) - g(a + h, b - h) - g(a - h, b + h) + g(a - h, b - h)) / (4.0 * h * h);
        assert!((f.v - g(a, b)).abs() < 1e-12 * f.v.abs());
        for (an, fd) in [(f.p, fp), (f.t, ft), (f.pp, fpp), (f.pt, fpt), (f.tt, ftt)] {
            assert!((an - fd).abs() < 1e-5 * an.abs().max(1.0), "{an} vs {fd}");
        }
    }
}
