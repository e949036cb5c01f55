//! `kelvin eos`: every equation-of-state quantity at one point.

use clap::Args;
use kelvin::config::{parse_choice, EosConfig};
use kelvin::eos::s_kb_per_baryon;
use kelvin::physics::{build_eos, composition};
use std::f64::consts::LN_10;
use std::path::PathBuf;

/// Arguments of `kelvin eos`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct EosArgs {
    /// Pressure [bar] (1 bar = 1e6 dyn cm⁻²); give this or --rho-cgs.
    #[arg(long, conflicts_with = "rho_cgs", required_unless_present = "rho_cgs")]
    pub p_bar: Option<f64>,
    /// Density [g cm⁻³]; give this or --p-bar.
    #[arg(long)]
    pub rho_cgs: Option<f64>,
    /// Temperature [K].
    #[arg(long)]
    pub t_k: f64,
    /// Helium mass fraction Y.
    #[arg(long, default_value_t = 0.25)]
    pub y: f64,
    /// Metal mass fraction Z.
    #[arg(long, default_value_t = 0.03)]
    pub z: f64,
    /// EOS: scvh95, cms19 or cd21.
    #[arg(long, default_value = "scvh95")]
    pub eos: String,
    /// Metals in SCvH: as_helium or additive_volume.
    #[arg(long, default_value = "as_helium")]
    pub metals: String,
    /// Directory with the CMS19 tables (default: $KELVIN_DATA).
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
}

/// Runs `kelvin eos`.
pub fn run(a: &EosArgs) -> Result<(), Box<dyn std::error::Error>> {
    let cfg = EosConfig {
        id: parse_choice("eos", "id", &a.eos)?,
        y: a.y,
        z: a.z,
        metals: parse_choice("eos", "metals", &a.metals)?,
        data_dir: a.data_dir.clone(),
        // One point: the direct mixture (a table would only add its interpolation error).
        premixed: false,
    };
    let comp = composition(&cfg)?;
    let eos = build_eos(&cfg)?;
    for (name, v) in [
        ("--t-k", Some(a.t_k)),
        ("--p-bar", a.p_bar),
        ("--rho-cgs", a.rho_cgs),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::InvalidInput(format!(
                    "{name} = {v}: must be a positive finite number"
                ))
                .into());
            }
        }
    }
    let ln_t = a.t_k.ln();
    let st = match (a.p_bar, a.rho_cgs) {
        (Some(p), _) => eos.eval_pt(&comp, (p * 1.0e6).ln(), ln_t)?,
        (None, Some(rho)) => eos.eval_rho_t(&comp, rho.ln(), ln_t)?,
        (None, None) => return Err(crate::InvalidInput("give --p-bar or --rho-cgs".into()).into()),
    };
    let p = st.ln_p.exp();
    let rho = st.ln_rho.val.exp();
    println!(
        "{} EOS, X = {:.4}, Y = {:.4}, Z = {:.4} (metals: {})",
        eos.id(),
        comp.x,
        comp.y,
        comp.z,
        a.metals
    );
    let rows: Vec<(&str, String, &str)> = vec![
        ("P", format!("{:.6e}", p), "dyn cm^-2"),
        ("P", format!("{:.6e}", p / 1.0e6), "bar"),
        ("T", format!("{:.6e}", a.t_k), "K"),
        ("rho", format!("{:.6e}", rho), "g cm^-3"),
        ("s", format!("{:.6e}", st.s.val), "erg g^-1 K^-1"),
        (
            "s",
            format!("{:.6}", s_kb_per_baryon(st.s.val)),
            "k_B/baryon",
        ),
        ("u", format!("{:.6e}", st.u.val), "erg g^-1"),
        ("grad_ad", format!("{:.6}", st.grad_ad.val), ""),
        ("chi_rho", format!("{:.6}", st.chi_rho), ""),
        ("chi_T", format!("{:.6}", st.chi_t), ""),
        ("c_p", format!("{:.6e}", st.cp), "erg g^-1 K^-1"),
        ("c_v", format!("{:.6e}", st.cv), "erg g^-1 K^-1"),
        ("gamma1", format!("{:.6}", st.gamma1), ""),
        ("mu", format!("{:.6}", st.mu), "m_u"),
        (
            "frac_table",
            format!("{:.4}", st.frac_table),
            "(1 = tables, 0 = ideal gas)",
        ),
        ("dlnrho/dlnP|T", format!("{:.6}", st.ln_rho.d_ln_p), ""),
        ("dlnrho/dlnT|P", format!("{:.6}", st.ln_rho.d_ln_t), ""),
        ("ds/dlnP|T", format!("{:.6e}", st.s.d_ln_p), "erg g^-1 K^-1"),
        ("ds/dlnT|P", format!("{:.6e}", st.s.d_ln_t), "erg g^-1 K^-1"),
        ("dgrad_ad/dlnP|T", format!("{:.6}", st.grad_ad.d_ln_p), ""),
        ("dgrad_ad/dlnT|P", format!("{:.6}", st.grad_ad.d_ln_t), ""),
        ("log10 P", format!("{:.6}", st.ln_p / LN_10), "dyn cm^-2"),
        (
            "log10 rho",
            format!("{:.6}", st.ln_rho.val / LN_10),
            "g cm^-3",
        ),
    ];
    for (name, v, unit) in rows {
        println!("  {name:<16} {v:>16}  {unit}");
    }
    Ok(())
}
