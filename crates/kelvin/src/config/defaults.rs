//! `kelvin defaults`: every key with its unit, default and one line of meaning, generated
//! from the sections' declarations (`kelvin_api::config_section!`); the sources, formulas and
//! ranges of every key are in docs/config.md.

use super::{sections, Config, PRESETS};
use kelvin_api::docs::FieldDoc;

/// Every key of every section with unit, default and meaning, as commented TOML.
pub fn defaults_toml() -> String {
    let defaults =
        toml::Value::try_from(Config::default()).unwrap_or(toml::Value::Table(toml::Table::new()));
    let mut out = String::from(
        "# kelvin configuration: every key with its unit, default and meaning.\n\
         # Generated from the config structs (`kelvin defaults`); the sources, formulas and\n\
         # ranges of every key are in docs/config.md.\n",
    );
    out.push_str(
        "\n# A named preset sets values before the file's and the flags' own keys are applied\n\
         # (explicit keys win): `preset = \"NAME\"` as a top-level key, or --preset NAME on\n\
         # `kelvin evolve` and `kelvin reproduce`. Presets:\n",
    );
    for p in PRESETS {
        out.push_str(&format!("#   {}: {}; sets\n", p.name, p.doc));
        for s in p.settings {
            out.push_str(&format!(
                "#     [{}] {} = {}   ({})\n",
                s.section, s.key, s.value, s.source
            ));
        }
    }
    out.push_str("# preset = (unset)\n");
    for (sec, fields) in sections() {
        out.push_str(&section_toml(sec, fields, defaults.get(sec)));
    }
    out
}

/// One section of [`defaults_toml`]: per key its meaning, unit and old names as a comment,
/// then its default (from `defaults`, the section's serialised `Default`) or "(unset)".
pub(super) fn section_toml(
    sec: &str,
    fields: &[FieldDoc],
    defaults: Option<&toml::Value>,
) -> String {
    let mut out = format!("\n[{sec}]\n");
    for f in fields {
        let unit = if f.unit.is_empty() { "1" } else { f.unit };
        let aliases = match f.aliases {
            [] => String::new(),
            names => format!(" (alias: {})", names.join(", ")),
        };
        out.push_str(&format!("# {} [{}]{}\n", f.doc, unit, aliases));
        match defaults.and_then(|s| s.get(f.key)) {
            Some(v) => out.push_str(&format!("{} = {}\n", f.key, v)),
            None => out.push_str(&format!("# {} = (unset)\n", f.key)),
        }
    }
    out
}
