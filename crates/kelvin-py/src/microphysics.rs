//! Point values of the microphysics: the EOS as `kelvin eos` evaluates it, and the opacity.

use crate::errors::{guarded, ConfigError, Failure};
use kelvin::config::Config;
use kelvin::physics::SharedTables;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Quantities of [`eos_eval`], in order.
pub(crate) const EOS_COLUMNS: &[&str] = &[
    "p_dyn_cm2",
    "rho_cgs",
    "s_kb",
    "s_cgs",
    "u_erg_g",
    "grad_ad",
    "chi_rho",
    "chi_t",
    "c_p",
    "c_v",
    "gamma1",
    "mu",
    "frac_table",
];

/// The EOS at each (P [bar], T [K]) point, as `kelvin eos` evaluates one: the direct
/// mixture of `[eos]` (id, y, z, metals). A point the EOS refuses (or a non-positive or
/// non-finite input) gives NaN. Returns (column names, one list per column).
#[pyfunction]
#[pyo3(signature = (p_bar, t_k, y, z, eos, metals))]
pub(crate) fn eos_eval(
    py: Python<'_>,
    p_bar: Vec<f64>,
    t_k: Vec<f64>,
    y: f64,
    z: f64,
    eos: String,
    metals: String,
) -> PyResult<(Vec<&'static str>, Vec<Vec<f64>>)> {
    if p_bar.len() != t_k.len() {
        return Err(PyValueError::new_err("p_bar and t_k differ in length"));
    }
    let config_err = |e: kelvin::config::ConfigError| ConfigError::new_err(e.to_string());
    let cfg = kelvin::config::EosConfig {
        id: kelvin::config::parse_choice("eos", "id", &eos).map_err(config_err)?,
        y,
        z,
        metals: kelvin::config::parse_choice("eos", "metals", &metals).map_err(config_err)?,
        premixed: false,
        ..kelvin::config::EosConfig::default()
    };
    let cols = py.allow_threads(|| {
        guarded(|| {
            let comp =
                kelvin::physics::composition(&cfg).map_err(|e| Failure::Config(e.to_string()))?;
            let e =
                kelvin::physics::build_eos(&cfg).map_err(|e| Failure::Physics(e.to_string()))?;
            let mut cols: Vec<Vec<f64>> = (0..EOS_COLUMNS.len())
                .map(|_| Vec::with_capacity(p_bar.len()))
                .collect();
            for (&p, &t) in p_bar.iter().zip(&t_k) {
                let ok = p.is_finite() && p > 0.0 && t.is_finite() && t > 0.0;
                let row = match ok.then(|| e.eval_pt(&comp, (p * 1.0e6).ln(), t.ln())) {
                    Some(Ok(st)) => vec![
                        st.ln_p.exp(),
                        st.ln_rho.val.exp(),
                        kelvin::eos::s_kb_per_baryon(st.s.val),
                        st.s.val,
                        st.u.val,
                        st.grad_ad.val,
                        st.chi_rho,
                        st.chi_t,
                        st.cp,
                        st.cv,
                        st.gamma1,
                        st.mu,
                        st.frac_table,
                    ],
                    _ => vec![f64::NAN; EOS_COLUMNS.len()],
                };
                for (c, v) in cols.iter_mut().zip(row) {
                    c.push(v);
                }
            }
            Ok(cols)
        })
    })?;
    Ok((EOS_COLUMNS.to_vec(), cols))
}

/// The opacity of a run (`[kap]` defaults: the MESA r7623 blend) at each (rho [g cm^-3],
/// T [K]) point for mass fractions (y, z): κ [cm² g⁻¹], its logarithmic partials and the
/// low-temperature table's share. A refused point gives NaN.
#[pyfunction]
pub(crate) fn opacity_eval(
    py: Python<'_>,
    rho_cgs: Vec<f64>,
    t_k: Vec<f64>,
    y: f64,
    z: f64,
) -> PyResult<(Vec<&'static str>, Vec<Vec<f64>>)> {
    if rho_cgs.len() != t_k.len() {
        return Err(PyValueError::new_err("rho_cgs and t_k differ in length"));
    }
    let names = vec![
        "kappa_cm2_g",
        "dlnkappa_dlnrho",
        "dlnkappa_dlnt",
        "frac_lowt",
    ];
    let cols = py.allow_threads(|| {
        guarded(|| {
            let mut cfg = Config::default();
            cfg.eos.y = y;
            cfg.eos.z = z;
            // Point values: the combination itself, not the grid re-tabulated from it.
            cfg.kap.tabulated = false;
            let comp = kelvin::physics::composition(&cfg.eos)
                .map_err(|e| Failure::Config(e.to_string()))?;
            let tables = SharedTables::load(&cfg).map_err(|e| Failure::Physics(e.to_string()))?;
            let mut cols: Vec<Vec<f64>> =
                (0..4).map(|_| Vec::with_capacity(rho_cgs.len())).collect();
            for (&r, &t) in rho_cgs.iter().zip(&t_k) {
                let ok = r.is_finite() && r > 0.0 && t.is_finite() && t > 0.0;
                let row = match ok.then(|| tables.opacity.kappa(&comp, r.ln(), t.ln())) {
                    Some(Ok(k)) => vec![
                        k.ln_kappa.exp(),
                        k.d_ln_kappa_d_ln_rho,
                        k.d_ln_kappa_d_ln_t,
                        k.frac_lowt,
                    ],
                    _ => vec![f64::NAN; 4],
                };
                for (c, v) in cols.iter_mut().zip(row) {
                    c.push(v);
                }
            }
            Ok(cols)
        })
    })?;
    Ok((names, cols))
}
