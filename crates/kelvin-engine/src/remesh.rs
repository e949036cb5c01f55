//! Mass removal from the top of the envelope and remeshing (split/merge).
//!
//! Mass loss: with m measured from the centre as the Lagrangian coordinate, Δm = Ṁ Δt is
//! taken from the outermost zones (whole zones first, then part of the next one), so every
//! other zone keeps its mass and its s⁰. The removal is an exact subtraction of zone masses:
//! Σ dm changes by Δm to round-off.
//!
//! Remeshing compares each zone with the ideal mesh ([`MeshFunction`]) at its exterior-mass
//! position: a zone heavier than `remesh_split_ratio` ideal zones is split along the ideal
//! mesh (children interpolated between the neighbouring zone centres, s⁰ taken from the
//! children's own interpolated state, so that the split conserves mass exactly and the
//! thermal energy to the accuracy of the interpolation); a zone lighter than
//! `remesh_merge_ratio` is merged with its lighter neighbour (mass-weighted ln P, ln T, s⁰).

use crate::controls::Controls;
use crate::model::{MeshFunction, Model};
use crate::physics::Physics;
use crate::solver;
use kelvin_api::Composition;

/// Removes `dm_remove` grams from the top of the model (and the matching entries of the
/// zone fields s⁰ and s⁰ − s⁻¹).
/// Returns the mass actually removed (equal to `dm_remove` unless fewer than two zones would
/// remain, in which case it stops there).
pub fn remove_mass(
    model: &mut Model,
    (s_prev, ds_prev): (&mut Vec<f64>, &mut Vec<f64>),
    dm_remove: f64,
) -> f64 {
    let mut rem = dm_remove;
    let mut removed = 0.0;
    // Whole outer zones used up, dropped at once below (one shift of each array, not one
    // per zone: a step of a mass-losing planet can use up dozens of the thin outer zones).
    let mut gone = 0;
    while rem > 0.0 && model.n() - gone > 2 {
        if model.dm[gone] > rem {
            model.dm[gone] -= rem;
            removed += rem;
            rem = 0.0;
        } else {
            rem -= model.dm[gone];
            removed += model.dm[gone];
            gone += 1;
        }
    }
    if gone > 0 {
        for v in [
            &mut model.dm,
            &mut model.ln_r,
            &mut model.l,
            &mut model.ln_p,
            &mut model.ln_t,
            s_prev,
            ds_prev,
        ] {
            v.drain(..gone);
        }
    }
    removed
}

/// After mass removal, re-derives the zone pressures from the discrete hydrostatic rows
/// integrated down from the boundary pressure `p_b` (the overburden that was removed no
/// longer weighs on the layers below), and shifts ln T along the local gradient of the old
/// structure, ∇_loc = Δ ln T / Δ ln P ∈ [0, 0.5]. Radii, masses and s⁰ are unchanged: this
/// only gives Newton a starting point close to the new hydrostatic state.
pub fn rebalance_pressure(model: &mut Model, p_b: f64) {
    use kelvin_api::constants::G_CGS;
    use std::f64::consts::PI;
    let n = model.n();
    let m_face = model.m_face();
    let old_p = model.ln_p.clone();
    let old_t = model.ln_t.clone();
    let mut p = p_b + G_CGS * m_face[0] * model.dm[0] / (8.0 * PI * model.ln_r[0].exp().powi(4));
    for k in 0..n {
        if k > 0 {
            let dmbar = 0.5 * (model.dm[k - 1] + model.dm[k]);
            p += G_CGS * m_face[k] * dmbar / (4.0 * PI * model.ln_r[k].exp().powi(4));
        }
        let lp = p.ln();
        if !lp.is_finite() {
            return;
        }
        let grad = if k + 1 < n && (old_p[k + 1] - old_p[k]).abs() > 1e-12 {
            ((old_t[k + 1] - old_t[k]) / (old_p[k + 1] - old_p[k])).clamp(0.0, 0.5)
        } else if k > 0 && (old_p[k] - old_p[k - 1]).abs() > 1e-12 {
            ((old_t[k] - old_t[k - 1]) / (old_p[k] - old_p[k - 1])).clamp(0.0, 0.5)
        } else {
            0.0
        };
        model.ln_t[k] = old_t[k] + grad * (lp - old_p[k]);
        model.ln_p[k] = lp;
    }
}

/// ln of each zone centre's exterior mass (the mass column above it) [g].
fn ln_exterior_mass_of_centres(m: &Model) -> Vec<f64> {
    exterior_mass_of_faces(m)
        .iter()
        .zip(&m.dm)
        .map(|(q, dm)| (q + 0.5 * dm).ln())
        .collect()
}

/// Where `q` falls among the increasing abscissae `x` (at least two): (j, w) with the value
/// v[j] + w (v[j+1] − v[j]), w clamped to [0, 1] (the end value beyond the ends). `j` is a
/// search hint for queries in increasing order.
fn bracket(x: &[f64], q: f64, j: &mut usize) -> (usize, f64) {
    let n = x.len();
    while *j + 2 < n && x[*j + 1] <= q {
        *j += 1;
    }
    let w = ((q - x[*j]) / (x[*j + 1] - x[*j])).clamp(0.0, 1.0);
    (*j, w)
}

fn at((j, w): (usize, f64), v: &[f64]) -> f64 {
    v[j] + w * (v[j + 1] - v[j])
}

/// Newton's start after [`remove_mass`] and [`remesh`] (see the module docs): each zone
/// takes the ln P and ln T that the last converged structure `old` had at the zone's new
/// exterior mass (the column above it), interpolated linearly in ln(exterior mass) between
/// zone centres. The outer layers of an envelope are set by the column above them
/// (P ≈ G M q / 4πr⁴, and the atmosphere's T(P)), so a zone that is now under less gas
/// takes the state the old structure had under that much gas; deep down, where the column
/// hardly changes, this is nearly the zone's own state. Above the old top centre, the first
/// two centres' slopes are extrapolated (d ln P/d ln q ∈ [0, 1.5], d ln T/d ln q ∈ [0, 0.5]).
///
/// Removing 1–3 % of the envelope in a step lowers the pressure of the layers whose column
/// is comparable to it by factors of order unity: from the zones' own states (pressures
/// re-integrated by [`rebalance_pressure`]) Newton needed 6–8 damped iterations per
/// mass-loss step of Kepler-36c, from this start (and [`radii_from_densities`]) 3. Adding
/// the last step's change at fixed exterior mass (a time predictor) made it no better.
/// Newton's converged result does not depend on the start.
pub fn remap_to_exterior_mass(model: &mut Model, old: &Model) {
    let no = old.n();
    if no < 2 || model.n() == 0 {
        return;
    }
    let qo = ln_exterior_mass_of_centres(old);
    let qn = ln_exterior_mass_of_centres(model);
    let slope_p = ((old.ln_p[1] - old.ln_p[0]) / (qo[1] - qo[0])).clamp(0.0, 1.5);
    let slope_t = ((old.ln_t[1] - old.ln_t[0]) / (qo[1] - qo[0])).clamp(0.0, 0.5);
    let mut j = 0usize;
    for (k, &q) in qn.iter().enumerate() {
        if !q.is_finite() {
            continue;
        }
        if q < qo[0] {
            model.ln_p[k] = old.ln_p[0] + slope_p * (q - qo[0]);
            model.ln_t[k] = old.ln_t[0] + slope_t * (q - qo[0]);
        } else {
            let o = bracket(&qo, q, &mut j);
            model.ln_p[k] = at(o, &old.ln_p);
            model.ln_t[k] = at(o, &old.ln_t);
        }
    }
}

/// The second part of Newton's start after mass removal: the change of the structure over
/// the last step at fixed exterior mass, extrapolated over this one by the factor `f`
/// (Δt / Δt⁻¹, bounded by the caller). Under steady mass loss a layer's state at a given
/// column above it changes smoothly from step to step, as a zone's own state does without
/// mass loss (the predictor). `model` holds `old` remapped to its zones' exterior masses
/// ([`remap_to_exterior_mass`]); its ln P and ln T move by `f` times their change from
/// `before` to `old` at the same exterior masses of the zone centres. Each inner face's
/// luminosity becomes `old`'s at that face's exterior mass plus `f` times its change since
/// `before`, the change left out where it exceeds `max_dl_fraction` of |L| (L near zero, where
/// Newton's corrections of L are near-null directions); the surface face keeps its own L.
pub fn extrapolate_at_exterior_mass(
    model: &mut Model,
    old: &Model,
    before: &Model,
    f: f64,
    max_dl_fraction: f64,
) {
    let n = model.n();
    if n < 2 || old.n() < 2 || before.n() < 2 || !(f.is_finite() && f > 0.0) {
        return;
    }
    let mut then = model.clone();
    remap_to_exterior_mass(&mut then, before);
    for k in 0..n {
        model.ln_p[k] += f * (model.ln_p[k] - then.ln_p[k]);
        model.ln_t[k] += f * (model.ln_t[k] - then.ln_t[k]);
    }
    let qn = exterior_mass_of_faces(model);
    let qo = exterior_mass_of_faces(old);
    let qb = exterior_mass_of_faces(before);
    let (mut jo, mut jb) = (0usize, 0usize);
    for k in 1..n {
        let l_old = at(bracket(&qo, qn[k], &mut jo), &old.l);
        let dl = f * (l_old - at(bracket(&qb, qn[k], &mut jb), &before.l));
        model.l[k] = if dl.abs() < max_dl_fraction * l_old.abs() {
            l_old + dl
        } else {
            l_old
        };
    }
}

/// Exterior mass of each zone's top face [g] (0 at the surface).
fn exterior_mass_of_faces(m: &Model) -> Vec<f64> {
    let mut acc = 0.0;
    m.dm.iter()
        .map(|&dm| {
            let q = acc;
            acc += dm;
            q
        })
        .collect()
}

/// Radii from the discrete mass-conservation rows, integrated outward from the core with
/// the EOS density at each zone's (P, T): r_k³ = r_{k+1}³ + 3 dm_k / (4π ρ_k) (row 0 of
/// [`solver`]). After [`remap_to_exterior_mass`] the zones' volumes then match their
/// densities (kept radii gave mass-conservation rows of order one, even crossed faces).
/// Returns false, with the radii left as they were, if the EOS fails at a zone.
pub fn radii_from_densities(model: &mut Model, phys: &Physics, comp: &Composition) -> bool {
    use std::f64::consts::PI;
    let n = model.n();
    let mut r3 = vec![0.0; n];
    let mut below = model.r_core_cm.powi(3);
    for k in (0..n).rev() {
        let Ok(st) = phys.eos.eval_pt(comp, model.ln_p[k], model.ln_t[k]) else {
            return false;
        };
        below += 3.0 * model.dm[k] / (4.0 * PI * st.ln_rho.val.exp());
        if !(below.is_finite() && below > 0.0) {
            return false;
        }
        r3[k] = below;
    }
    for (ln_r, r3) in model.ln_r.iter_mut().zip(&r3) {
        *ln_r = r3.ln() / 3.0;
    }
    true
}

/// The ideal mesh for the current model, given the boundary pressure.
pub fn ideal_mesh(model: &Model, p_b: f64, controls: &Controls) -> MeshFunction {
    let m_atm = model.atmosphere_column_g(p_b);
    let q0 = (controls.mesh_top_column_fraction * m_atm / model.m_env_g()).clamp(1e-14, 1e-2);
    MeshFunction::new(q0, controls.mesh_uniform_weight)
}

/// What a split of a zone needs besides the model: the ideal mesh, the envelope mass it is
/// measured in, the physics and the boundary values (ln P_b, ln T_b) used for interpolating
/// the children of zone 0.
struct Remesher<'a> {
    mesh: &'a MeshFunction,
    m_env: f64,
    phys: &'a Physics,
    comp: &'a Composition,
    boundary: (f64, f64),
    controls: &'a Controls,
}

/// The children of a split zone, top down.
struct Children {
    dm: Vec<f64>,
    ln_r: Vec<f64>,
    l: Vec<f64>,
    ln_p: Vec<f64>,
    ln_t: Vec<f64>,
    s: Vec<f64>,
}

/// Splits and merges zones towards the ideal mesh. Returns the number of zones changed.
/// `ln_p_b`, `ln_t_b` are the boundary values used for interpolating children of zone 0.
#[allow(clippy::too_many_arguments)]
pub fn remesh(
    model: &mut Model,
    (s_prev, ds_prev): (&mut Vec<f64>, &mut Vec<f64>),
    phys: &Physics,
    comp: &Composition,
    ln_p_b: f64,
    ln_t_b: f64,
    controls: &Controls,
) -> usize {
    let mesh = ideal_mesh(model, ln_p_b.exp(), controls);
    let rm = Remesher {
        mesh: &mesh,
        m_env: model.m_env_g(),
        phys,
        comp,
        boundary: (ln_p_b, ln_t_b),
        controls,
    };
    let split = rm.split_pass(model, s_prev, ds_prev);
    split + rm.merge_pass(model, s_prev, ds_prev)
}

impl Remesher<'_> {
    /// Splits every zone more than `remesh_split_ratio` times its ideal mass (top down).
    fn split_pass(
        &self,
        model: &mut Model,
        s_prev: &mut Vec<f64>,
        ds_prev: &mut Vec<f64>,
    ) -> usize {
        let n_target = self.controls.num_zones;
        let m_env = self.m_env;
        let mut changed = 0;
        let mut k = 0;
        let mut q_top = 0.0;
        while k < model.n() {
            let dm = model.dm[k];
            let q_bot = (q_top + dm / m_env).min(1.0);
            let qc = 0.5 * (q_top + q_bot);
            let ideal = self.mesh.ideal_dq(qc, n_target) * m_env;
            if dm > self.controls.remesh_split_ratio * ideal && model.n() < 4 * n_target {
                if let Some(c) = self.split_zone(model, k, q_top, q_bot) {
                    let pieces = c.dm.len();
                    // Replace zone k by its children.
                    model.dm.splice(k..=k, c.dm);
                    model.ln_r.splice(k..=k, c.ln_r);
                    model.l.splice(k..=k, c.l);
                    model.ln_p.splice(k..=k, c.ln_p);
                    model.ln_t.splice(k..=k, c.ln_t);
                    s_prev.splice(k..=k, c.s);
                    // The children inherit their parent's entropy change of the last step.
                    let ds_parent = ds_prev[k];
                    ds_prev.splice(k..=k, std::iter::repeat_n(ds_parent, pieces));
                    changed += 1;
                    q_top = q_bot;
                    k += pieces;
                    continue;
                }
            }
            q_top = q_bot;
            k += 1;
        }
        changed
    }

    /// The children of zone k (between mass coordinates q_top and q_bot of the envelope),
    /// faces uniform in the mesh coordinate y, or `None` when a child's mass or state is not
    /// physical.
    fn split_zone(&self, model: &Model, k: usize, q_top: f64, q_bot: f64) -> Option<Children> {
        let (m_env, mesh) = (self.m_env, self.mesh);
        let dm = model.dm[k];
        let qc = 0.5 * (q_top + q_bot);
        let dy = mesh.y_max() / self.controls.num_zones as f64;
        let y_top = mesh.y(q_top);
        let y_bot = mesh.y(q_bot);
        let pieces = (((y_bot - y_top) / dy).round() as usize).clamp(2, 64);
        // Child faces uniform in y.
        let mut qf = Vec::with_capacity(pieces + 1);
        qf.push(q_top);
        for j in 1..pieces {
            let y = y_top + (y_bot - y_top) * j as f64 / pieces as f64;
            qf.push(mesh.q_of_y(y, *qf.last().unwrap_or(&q_top)));
        }
        qf.push(q_bot);
        let interp = self.interpolation(model, k, (q_top, qc, q_bot));
        let r_bot = if k + 1 < model.n() {
            model.ln_r[k + 1].exp()
        } else {
            model.r_core_cm
        };
        let l_top = model.l[k];
        let l_bot = if k + 1 < model.n() {
            model.l[k + 1]
        } else {
            model.l[k]
        };
        let mut c = Children {
            dm: Vec::with_capacity(pieces),
            ln_r: vec![0.0; pieces],
            l: Vec::with_capacity(pieces),
            ln_p: Vec::with_capacity(pieces),
            ln_t: Vec::with_capacity(pieces),
            s: Vec::with_capacity(pieces),
        };
        let mut rho: Vec<f64> = Vec::with_capacity(pieces);
        let mut acc = 0.0;
        for j in 0..pieces {
            let d = if j + 1 == pieces {
                dm - acc
            } else {
                (qf[j + 1] - qf[j]) * m_env
            };
            if !(d > 0.0) {
                return None;
            }
            acc += d;
            let w_face = (qf[j] - q_top) / (q_bot - q_top);
            c.l.push(l_top + w_face * (l_bot - l_top));
            let (lp, lt) = interp(0.5 * (qf[j] + qf[j + 1]));
            c.ln_p.push(lp);
            c.ln_t.push(lt);
            let z = solver::zone_state(self.phys, self.comp, lp, lt, k + 1).ok()?;
            c.s.push(z.s);
            rho.push(z.ln_rho.exp());
            c.dm.push(d);
        }
        // Face radii from the children's densities, integrating the mass equation up from
        // the parent's bottom face: r_j³ = r_{j+1}³ + 3 dm_j / (4π ρ_j).
        let mut r3 = r_bot.powi(3);
        for j in (0..pieces).rev() {
            r3 += 3.0 * c.dm[j] / (4.0 * std::f64::consts::PI * rho[j]);
            c.ln_r[j] = r3.cbrt().ln();
        }
        Some(c)
    }

    /// (ln P, ln T) inside zone k at envelope mass coordinate q: P piecewise linear in q
    /// (hydrostatic: dP/dq ∝ g/4πr², slowly varying) through the neighbour centres and the
    /// zone's own (zone 0 uses the boundary above it), ln T linear in ln P.
    fn interpolation(
        &self,
        model: &Model,
        k: usize,
        (q_top, qc, q_bot): (f64, f64, f64),
    ) -> impl Fn(f64) -> (f64, f64) {
        let m_env = self.m_env;
        let (ln_p_b, ln_t_b) = self.boundary;
        let (q_up, p_up, t_up) = if k == 0 {
            (0.0, ln_p_b, ln_t_b)
        } else {
            (
                q_top - 0.5 * model.dm[k - 1] / m_env,
                model.ln_p[k - 1],
                model.ln_t[k - 1],
            )
        };
        let (q_dn, p_dn, t_dn) = if k + 1 < model.n() {
            (
                q_bot + 0.5 * model.dm[k + 1] / m_env,
                model.ln_p[k + 1],
                model.ln_t[k + 1],
            )
        } else {
            (qc, model.ln_p[k], model.ln_t[k])
        };
        let (p_c, t_c) = (model.ln_p[k], model.ln_t[k]);
        move |q: f64| -> (f64, f64) {
            let (qa, pa, ta, qb, pb, tb) = if q <= qc {
                (q_up, p_up, t_up, qc, p_c, t_c)
            } else {
                (qc, p_c, t_c, q_dn, p_dn, t_dn)
            };
            let w = if qb > qa {
                ((q - qa) / (qb - qa)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = pa.exp() + w * (pb.exp() - pa.exp());
            let lp = p.ln();
            let wt = if (pb - pa).abs() > 1e-12 {
                (lp - pa) / (pb - pa)
            } else {
                w
            };
            (lp, ta + wt * (tb - ta))
        }
    }

    /// Merges every zone below `remesh_merge_ratio` times its ideal mass with the one below
    /// (mass-weighted P, T and entropies), while more than half the target zones remain.
    fn merge_pass(
        &self,
        model: &mut Model,
        s_prev: &mut Vec<f64>,
        ds_prev: &mut Vec<f64>,
    ) -> usize {
        let n_target = self.controls.num_zones;
        let m_env = self.m_env;
        let mut changed = 0;
        let mut k = 0;
        let mut q_top = 0.0;
        while k + 1 < model.n() && model.n() > n_target / 2 {
            let dm = model.dm[k];
            let qc = q_top + 0.5 * dm / m_env;
            let ideal = self.mesh.ideal_dq(qc, n_target) * m_env;
            if dm < self.controls.remesh_merge_ratio * ideal {
                let j = k + 1;
                let (d1, d2) = (model.dm[k], model.dm[j]);
                let w1 = d1 / (d1 + d2);
                let w2 = 1.0 - w1;
                model.dm[k] = d1 + d2;
                model.ln_p[k] = w1 * model.ln_p[k] + w2 * model.ln_p[j];
                model.ln_t[k] = w1 * model.ln_t[k] + w2 * model.ln_t[j];
                s_prev[k] = w1 * s_prev[k] + w2 * s_prev[j];
                ds_prev[k] = w1 * ds_prev[k] + w2 * ds_prev[j];
                model.dm.remove(j);
                model.ln_r.remove(j);
                model.l.remove(j);
                model.ln_p.remove(j);
                model.ln_t.remove(j);
                s_prev.remove(j);
                ds_prev.remove(j);
                changed += 1;
                continue;
            }
            q_top += dm / m_env;
            k += 1;
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model of `n` equal zones of 1 g whose ln P, ln T and L are linear in the exterior
    /// mass q of centres and faces, plus `shift`.
    fn linear_model(n: usize, shift: f64) -> Model {
        let q_centre = |k: usize| (k as f64 + 0.5).ln();
        Model {
            m_core_g: 1.0,
            r_core_cm: 1.0,
            dm: vec![1.0; n],
            ln_r: (0..n).map(|k| 10.0 - 0.01 * k as f64).collect(),
            l: (0..n).map(|k| 100.0 + k as f64 + 10.0 * shift).collect(),
            ln_p: (0..n).map(|k| 2.0 * q_centre(k) + shift).collect(),
            ln_t: (0..n).map(|k| 0.5 * q_centre(k) - shift).collect(),
            age_s: 0.0,
        }
    }

    /// Two states that differ by a uniform shift at every exterior mass extrapolate to the
    /// next shift: ln P, ln T and the inner faces' L move by f times the change, the surface
    /// face keeps its L; a change of L beyond the allowed fraction is left out.
    #[test]
    fn extrapolation_at_exterior_mass_continues_a_uniform_change() {
        let (before, old) = (linear_model(8, 0.0), linear_model(8, 0.1));
        let mut m = old.clone();
        m.l[0] = 7.0;
        remap_to_exterior_mass(&mut m, &old);
        extrapolate_at_exterior_mass(&mut m, &old, &before, 0.5, 0.3);
        for k in 0..8 {
            assert!(
                (m.ln_p[k] - (old.ln_p[k] + 0.05)).abs() < 1e-12,
                "ln P at {k}"
            );
            assert!(
                (m.ln_t[k] - (old.ln_t[k] - 0.05)).abs() < 1e-12,
                "ln T at {k}"
            );
        }
        assert_eq!(m.l[0], 7.0);
        for k in 1..8 {
            assert!((m.l[k] - (old.l[k] + 0.5)).abs() < 1e-12, "L at {k}");
        }
        let mut tight = old.clone();
        extrapolate_at_exterior_mass(&mut tight, &old, &before, 0.5, 1e-3);
        for k in 1..8 {
            assert!((tight.l[k] - old.l[k]).abs() < 1e-12, "L at {k} unchanged");
        }
    }
}
