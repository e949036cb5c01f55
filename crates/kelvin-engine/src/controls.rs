//! Numerical controls of the engine (the `[controls]` config section).

use crate::error::InputError;
use crate::mlt::{Convection, MLT_ALPHA_DEFAULT};
use kelvin_api::docs::{Documented, FieldDoc};
use serde::{Deserialize, Serialize};

/// Largest step ratio Δt_n/Δt_{n−1} allowed with BDF2, below its zero-stability bound
/// 1 + √2 ≈ 2.414 (Grigorieff 1983).
pub const BDF2_MAX_STEP_RATIO: f64 = 2.4;

/// Numerical controls: mesh, Newton, time steps, retries, mass loss, stops, output cadence.
///
/// `Default` gives the values kelvin uses to reproduce CR16; every field is documented in
/// [`Documented::FIELDS`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Controls {
    /// Number of envelope zones of the initial mesh.
    pub num_zones: usize,
    /// Mass of the outermost zone as a fraction of the atmosphere's column mass above the
    /// boundary (4πR²P_b/g).
    pub mesh_top_column_fraction: f64,
    /// Weight of the mass-uniform part of the mesh function (0 = purely geometric zones).
    pub mesh_uniform_weight: f64,
    /// Remesh: split a zone whose mass exceeds this multiple of the ideal mesh's zone mass.
    pub remesh_split_ratio: f64,
    /// Remesh: merge a zone whose mass is below this fraction of the ideal mesh's zone mass.
    pub remesh_merge_ratio: f64,
    /// Maximum Newton iterations per time step.
    pub newton_max_iterations: usize,
    /// Maximum Newton iterations for a static (initial) model. 50: of the 35 000 static
    /// solves of CR16's Tables 1–3 and population, the slowest that converged took 33
    /// iterations and none took more; the 415 that did not converge ran to the cap (120
    /// before, ~3 % of the population's time), and their entropies are then tried as "no
    /// model", as before.
    pub static_max_iterations: usize,
    /// Newton convergence: largest scaled correction (Δ ln r, Δ ln P, Δ ln T, ΔL/L_scale).
    pub newton_tol_correction: f64,
    /// Newton convergence: largest scaled residual.
    pub newton_tol_residual: f64,
    /// Largest correction of a log variable applied in one Newton iteration (the whole
    /// correction vector is scaled down to respect it).
    pub newton_max_dln: f64,
    /// First time step [yr].
    pub dt_initial_yr: f64,
    /// Largest time step [yr].
    pub dt_max_yr: f64,
    /// Time discretisation of the energy equation's T ds/dt (and the core's c_v dT/dt).
    pub time_integrator: TimeIntegrator,
    /// Largest time step as a fraction of the current age.
    pub dt_max_age_fraction: f64,
    /// Largest growth factor of the time step from one step to the next.
    pub dt_max_growth: f64,
    /// Target largest change of ln T over the zones in one step.
    pub dt_target_dln_t: f64,
    /// Target change of ln R (outer face) in one step.
    pub dt_target_dln_r: f64,
    /// Target relative change of the surface luminosity in one step.
    pub dt_target_dl: f64,
    /// Target relative change of the envelope mass in one step (sets dt from Ṁ).
    pub dt_target_dm_env: f64,
    /// A converged step whose change exceeds this multiple of a target is redone with a
    /// smaller dt.
    pub dt_redo_ratio: f64,
    /// Factor applied to dt when a step is retried (Newton failure or physics error).
    pub dt_retry_factor: f64,
    /// Retries allowed within one step before the run stops with a numerical failure.
    pub max_retries_per_step: usize,
    /// Retries allowed over the whole run.
    pub max_retries_total: usize,
    /// Largest number of accepted steps.
    pub max_steps: usize,
    /// Age at which mass loss is switched on [yr] (CR16 §2.1, after Lopez et al. 2012).
    pub mass_loss_start_yr: f64,
    /// Envelope-stripped stop: f_env = M_env/M_p below this ends the run as a bare core.
    pub strip_f_env: f64,
    /// Envelope-unbound stop: τ = 2/3 radius beyond this multiple of the Hill radius.
    pub unbound_hill_fraction: f64,
    /// Envelope-unbound stop during the evolution: τ = 2/3 radius beyond this multiple of the
    /// Bondi radius G M_p μ m_u / (2 k_B T_eq), μ = 2.35 (the "boil-off" regime of Owen &
    /// Wu 2016, where a Parker wind removes the envelope on its sound-crossing time). The
    /// default 1 stops a run whose photosphere lies beyond the isothermal sonic point, where
    /// no hydrostatic envelope exists; it is kept above `initial_max_bondi_fraction` so that
    /// a marginal initial model is not stopped by its first small expansion.
    pub unbound_bondi_fraction: f64,
    /// Initial model: largest radius of an acceptable bound static model, as a fraction of
    /// the Hill radius (the hottest-bound search for M_p < 17 M⊕ uses it).
    pub initial_max_hill_fraction: f64,
    /// Initial model: largest radius of an acceptable bound static model, as a fraction of
    /// the Bondi radius G M_p μ m_u / (2 k_B T_eq) with μ = 2.35 (sound speed at T_eq equal
    /// to the escape speed: a hotter, larger envelope is not held by the planet).
    pub initial_max_bondi_fraction: f64,
    /// Initial model: largest radius of an acceptable bound static model, in core radii.
    pub initial_max_core_radii: f64,
    /// Initial model: lower end of the entropy search [k_B/baryon].
    pub initial_s_min_kb: f64,
    /// Initial model: precision of the hottest-bound entropy search [k_B/baryon].
    pub initial_s_tolerance_kb: f64,
    /// Write a profile every this many models (0 = only when the observer asks).
    pub profile_interval: usize,
    /// Convection where ∇_rad > ∇_ad (Schwarzschild): `adiabatic` (∇ = ∇_ad, the CR16
    /// default) or `mlt` (mixing-length theory, Kippenhahn, Weigert & Weiss 2012 §7.2).
    pub convection: Convection,
    /// Mixing length in pressure scale heights, α = l_m/H_P (only with `convection = "mlt"`;
    /// default 2, MESA's default `mixing_length_alpha`).
    pub mlt_alpha: f64,
}

/// Time discretisation of the energy equation's T ds/dt and of the core's c_v M_c dT/dt.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeIntegrator {
    /// Variable-step BDF2 (Hairer & Wanner 1996, §III.5; zero-stable for step ratios below
    /// 1 + √2, and `dt_max_growth` is validated below that): second order in Δt. The first
    /// step of a run, with no step before it, is backward Euler.
    #[default]
    Bdf2,
    /// Backward Euler: first order in Δt (kelvin's integrator before issue 15).
    BackwardEuler,
}

impl Default for Controls {
    fn default() -> Self {
        Self {
            num_zones: 200,
            mesh_top_column_fraction: 0.1,
            mesh_uniform_weight: 1.0,
            remesh_split_ratio: 2.5,
            remesh_merge_ratio: 0.3,
            newton_max_iterations: 40,
            static_max_iterations: 50,
            newton_tol_correction: 1e-8,
            newton_tol_residual: 1e-8,
            newton_max_dln: 0.3,
            dt_initial_yr: 1.0,
            dt_max_yr: 1.0e9,
            time_integrator: TimeIntegrator::Bdf2,
            dt_max_age_fraction: 0.3,
            dt_max_growth: 1.5,
            dt_target_dln_t: 0.03,
            dt_target_dln_r: 0.015,
            dt_target_dl: 0.1,
            dt_target_dm_env: 0.05,
            dt_redo_ratio: 3.0,
            dt_retry_factor: 0.3,
            max_retries_per_step: 8,
            max_retries_total: 300,
            max_steps: 5000,
            mass_loss_start_yr: 1.0e7,
            strip_f_env: 1.0e-6,
            unbound_hill_fraction: 1.0,
            unbound_bondi_fraction: 1.0,
            initial_max_hill_fraction: 0.5,
            initial_max_bondi_fraction: 0.2,
            initial_max_core_radii: 20.0,
            initial_s_min_kb: 5.0,
            initial_s_tolerance_kb: 0.02,
            profile_interval: 0,
            convection: Convection::Adiabatic,
            mlt_alpha: MLT_ALPHA_DEFAULT,
        }
    }
}

impl Documented for Controls {
    const SECTION: &'static str = "controls";
    const FIELDS: &'static [FieldDoc] = &[
        FieldDoc { key: "num_zones", unit: "", doc: "number of envelope zones of the initial mesh" },
        FieldDoc { key: "mesh_top_column_fraction", unit: "", doc: "outermost zone mass / atmosphere column mass 4πR²P_b/g" },
        FieldDoc { key: "mesh_uniform_weight", unit: "", doc: "weight of the mass-uniform part of the mesh function (0 = geometric zones)" },
        FieldDoc { key: "remesh_split_ratio", unit: "", doc: "split a zone heavier than this multiple of the ideal zone mass" },
        FieldDoc { key: "remesh_merge_ratio", unit: "", doc: "merge a zone lighter than this fraction of the ideal zone mass" },
        FieldDoc { key: "newton_max_iterations", unit: "", doc: "largest number of Newton iterations per time step" },
        FieldDoc { key: "static_max_iterations", unit: "", doc: "largest number of Newton iterations for a static (initial) model" },
        FieldDoc { key: "newton_tol_correction", unit: "", doc: "convergence: largest scaled Newton correction (ln r, ln P, ln T, L/L_scale)" },
        FieldDoc { key: "newton_tol_residual", unit: "", doc: "convergence: largest scaled residual" },
        FieldDoc { key: "newton_max_dln", unit: "", doc: "largest change of a log variable in one Newton iteration" },
        FieldDoc { key: "dt_initial_yr", unit: "yr", doc: "first time step" },
        FieldDoc { key: "dt_max_yr", unit: "yr", doc: "largest time step" },
        FieldDoc { key: "time_integrator", unit: "", doc: "time discretisation of T ds/dt: \"bdf2\" (second order, variable step) or \"backward_euler\" (first order)" },
        FieldDoc { key: "dt_max_age_fraction", unit: "", doc: "largest time step as a fraction of the age" },
        FieldDoc { key: "dt_max_growth", unit: "", doc: "largest growth factor of dt between steps" },
        FieldDoc { key: "dt_target_dln_t", unit: "", doc: "target largest |Δ ln T| over the zones per step" },
        FieldDoc { key: "dt_target_dln_r", unit: "", doc: "target |Δ ln R| of the outer face per step" },
        FieldDoc { key: "dt_target_dl", unit: "", doc: "target relative change of the surface luminosity per step" },
        FieldDoc { key: "dt_target_dm_env", unit: "", doc: "target relative change of the envelope mass per step" },
        FieldDoc { key: "dt_redo_ratio", unit: "", doc: "redo a converged step whose change exceeds this multiple of a target" },
        FieldDoc { key: "dt_retry_factor", unit: "", doc: "dt factor on a retried step (Newton failure or physics error)" },
        FieldDoc { key: "max_retries_per_step", unit: "", doc: "retries allowed within one step before a numerical-failure stop" },
        FieldDoc { key: "max_retries_total", unit: "", doc: "retries allowed over the whole run" },
        FieldDoc { key: "max_steps", unit: "", doc: "largest number of accepted steps" },
        FieldDoc { key: "mass_loss_start_yr", unit: "yr", doc: "age at which mass loss starts (CR16 §2.1, after Lopez et al. 2012)" },
        FieldDoc { key: "strip_f_env", unit: "", doc: "stop as a bare core when f_env = M_env/M_p falls below this (CR16 §3.1: 1e-6)" },
        FieldDoc { key: "unbound_hill_fraction", unit: "", doc: "stop as unbound when R(τ=2/3) exceeds this multiple of the Hill radius" },
        FieldDoc { key: "unbound_bondi_fraction", unit: "", doc: "stop as unbound when R(τ=2/3) exceeds this multiple of the Bondi radius G M μ m_u/(2 k T_eq), μ = 2.35 (boil-off, Owen & Wu 2016)" },
        FieldDoc { key: "initial_max_hill_fraction", unit: "", doc: "initial model: largest radius of a bound static model / Hill radius" },
        FieldDoc { key: "initial_max_bondi_fraction", unit: "", doc: "initial model: largest radius of a bound static model / Bondi radius G M μ m_u/(2 k T_eq), μ = 2.35" },
        FieldDoc { key: "initial_max_core_radii", unit: "", doc: "initial model: largest radius of a bound static model in core radii" },
        FieldDoc { key: "initial_s_min_kb", unit: "k_B/baryon", doc: "initial model: lower end of the hottest-bound entropy search" },
        FieldDoc { key: "initial_s_tolerance_kb", unit: "k_B/baryon", doc: "initial model: precision of the hottest-bound entropy search" },
        FieldDoc { key: "profile_interval", unit: "", doc: "write a profile every this many models (0 = only when asked)" },
        FieldDoc { key: "convection", unit: "", doc: "convection where ∇_rad > ∇_ad: \"adiabatic\" (∇ = ∇_ad, CR16) or \"mlt\" (mixing length, KWW 2012 §7.2)" },
        FieldDoc { key: "mlt_alpha", unit: "H_P", doc: "mixing length / pressure scale height for convection = \"mlt\" (2: MESA's default mixing_length_alpha)" },
    ];
}

impl Controls {
    /// Checks every control for a usable value.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.num_zones < 20 || self.num_zones > 20_000 {
            return Err(InputError::BadCount {
                field: "num_zones",
                value: self.num_zones,
                reason: "must be in [20, 20000]",
            });
        }
        for (field, value) in [
            ("newton_max_iterations", self.newton_max_iterations),
            ("static_max_iterations", self.static_max_iterations),
            ("max_steps", self.max_steps),
        ] {
            if value == 0 {
                return Err(InputError::BadCount {
                    field,
                    value,
                    reason: "must be at least 1",
                });
            }
        }
        let positive = [
            ("mesh_top_column_fraction", self.mesh_top_column_fraction),
            ("newton_tol_correction", self.newton_tol_correction),
            ("newton_tol_residual", self.newton_tol_residual),
            ("newton_max_dln", self.newton_max_dln),
            ("dt_initial_yr", self.dt_initial_yr),
            ("dt_max_yr", self.dt_max_yr),
            ("dt_max_age_fraction", self.dt_max_age_fraction),
            ("dt_target_dln_t", self.dt_target_dln_t),
            ("dt_target_dln_r", self.dt_target_dln_r),
            ("dt_target_dl", self.dt_target_dl),
            ("dt_target_dm_env", self.dt_target_dm_env),
            ("strip_f_env", self.strip_f_env),
            ("unbound_hill_fraction", self.unbound_hill_fraction),
            ("unbound_bondi_fraction", self.unbound_bondi_fraction),
            ("initial_max_hill_fraction", self.initial_max_hill_fraction),
            (
                "initial_max_bondi_fraction",
                self.initial_max_bondi_fraction,
            ),
            ("initial_max_core_radii", self.initial_max_core_radii),
            ("initial_s_tolerance_kb", self.initial_s_tolerance_kb),
            ("mlt_alpha", self.mlt_alpha),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(InputError::OutOfRange {
                    field,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        if !(self.mesh_uniform_weight.is_finite() && self.mesh_uniform_weight >= 0.0) {
            return Err(InputError::OutOfRange {
                field: "mesh_uniform_weight",
                value: self.mesh_uniform_weight,
                reason: "must be finite and >= 0",
            });
        }
        if !(self.dt_max_growth.is_finite() && self.dt_max_growth > 1.0) {
            return Err(InputError::OutOfRange {
                field: "dt_max_growth",
                value: self.dt_max_growth,
                reason: "must be > 1",
            });
        }
        if self.time_integrator == TimeIntegrator::Bdf2 && self.dt_max_growth >= BDF2_MAX_STEP_RATIO
        {
            return Err(InputError::OutOfRange {
                field: "dt_max_growth",
                value: self.dt_max_growth,
                reason: "must be < 2.4 with time_integrator = \"bdf2\" (zero stability needs step ratios below 1 + √2)",
            });
        }
        if !(self.dt_retry_factor > 0.0 && self.dt_retry_factor < 1.0) {
            return Err(InputError::OutOfRange {
                field: "dt_retry_factor",
                value: self.dt_retry_factor,
                reason: "must be in (0, 1)",
            });
        }
        if !(self.dt_redo_ratio.is_finite() && self.dt_redo_ratio > 1.0) {
            return Err(InputError::OutOfRange {
                field: "dt_redo_ratio",
                value: self.dt_redo_ratio,
                reason: "must be > 1",
            });
        }
        if !(self.remesh_split_ratio > 1.5 && self.remesh_split_ratio.is_finite()) {
            return Err(InputError::OutOfRange {
                field: "remesh_split_ratio",
                value: self.remesh_split_ratio,
                reason: "must be > 1.5",
            });
        }
        if !(self.remesh_merge_ratio > 0.0 && self.remesh_merge_ratio < 0.5) {
            return Err(InputError::OutOfRange {
                field: "remesh_merge_ratio",
                value: self.remesh_merge_ratio,
                reason: "must be in (0, 0.5)",
            });
        }
        if !(self.mass_loss_start_yr.is_finite() && self.mass_loss_start_yr >= 0.0) {
            return Err(InputError::OutOfRange {
                field: "mass_loss_start_yr",
                value: self.mass_loss_start_yr,
                reason: "must be finite and >= 0",
            });
        }
        if !self.initial_s_min_kb.is_finite() || self.initial_s_min_kb <= 0.0 {
            return Err(InputError::OutOfRange {
                field: "initial_s_min_kb",
                value: self.initial_s_min_kb,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn documented(key: &str) -> bool {
        Controls::FIELDS.iter().any(|f| f.key == key)
    }

    #[test]
    fn every_toml_key_is_documented_and_every_doc_is_a_key() {
        let text = toml::to_string(&Controls::default()).unwrap();
        let table: toml::Table = text.parse().unwrap();
        for key in table.keys() {
            assert!(documented(key), "undocumented control `{key}`");
        }
        for f in Controls::FIELDS {
            assert!(
                table.contains_key(f.key),
                "documented key `{}` does not exist",
                f.key
            );
            assert!(!f.doc.is_empty());
        }
        assert_eq!(table.len(), Controls::FIELDS.len());
    }

    #[test]
    fn every_json_key_is_documented() {
        let v = serde_json::to_value(Controls::default()).unwrap();
        let obj = v.as_object().unwrap();
        for key in obj.keys() {
            assert!(documented(key), "undocumented control `{key}`");
        }
    }

    #[test]
    fn unknown_keys_are_rejected_and_defaults_fill_in() {
        let err = toml::from_str::<Controls>("num_zone = 3").unwrap_err();
        assert!(err.to_string().contains("num_zone"));
        let c: Controls = toml::from_str("num_zones = 300").unwrap();
        assert_eq!(c.num_zones, 300);
        assert_eq!(c.strip_f_env, Controls::default().strip_f_env);
    }

    #[test]
    fn defaults_validate_and_bad_values_do_not() {
        Controls::default().validate().unwrap();
        let c = Controls {
            dt_retry_factor: 1.5,
            ..Controls::default()
        };
        assert!(c.validate().is_err());
        let c = Controls {
            num_zones: 3,
            ..Controls::default()
        };
        assert!(c.validate().is_err());
        let c = Controls {
            mlt_alpha: 0.0,
            ..Controls::default()
        };
        assert!(c.validate().is_err());
    }

    #[test]
    fn convection_is_read_by_name() {
        let c: Controls = toml::from_str("convection = \"mlt\"\nmlt_alpha = 1.8").unwrap();
        assert_eq!(c.convection, Convection::Mlt);
        assert_eq!(c.mlt_alpha, 1.8);
        assert_eq!(Controls::default().convection, Convection::Adiabatic);
        assert!(toml::from_str::<Controls>("convection = \"ledoux\"").is_err());
    }
}
