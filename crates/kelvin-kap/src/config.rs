//! `[kap]`: the opacity combination of a run, declared once (key, one line of meaning, unit,
//! default; docs/config.md has the sources).

kelvin_api::config_section! {
    /// `[kap]`: the opacity combination (MESA r7623: Freedman low-T tables blended into OPAL
    /// GS98).
    #[section = "kap"]
    pub struct KapConfig {
        /// lower edge of the low-T (Freedman) to OPAL blend (MESA: 3.80)
        #[unit = "log10 K"]
        pub blend_log10_t_lower: f64 = crate::Cr16Options::default().blend_log10_t_lower,
        /// upper edge of the blend (MESA: 3.88)
        #[unit = "log10 K"]
        pub blend_log10_t_upper: f64 = crate::Cr16Options::default().blend_log10_t_upper,
        /// Freedman table at Z != 0.02: freedman14_mesa_labels, freedman14_lodders03, unscaled
        #[unit = "-"]
        pub z_scaling: crate::FreedmanZScaling = crate::Cr16Options::default().z_scaling,
        /// evaluate the opacity from a grid re-tabulated for this composition (speed)
        #[unit = "bool"]
        pub tabulated: bool = true,
    }
}
