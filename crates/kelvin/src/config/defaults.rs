//! `kelvin defaults`: every key with its unit, default and meaning, generated from the
//! config structs' defaults and their [`Documented`](kelvin_api::docs::Documented) key docs.

use super::{sections, Config, PRESETS};

/// Every key of every section with unit, default and meaning, as commented TOML.
pub fn defaults_toml() -> String {
    let defaults =
        toml::Value::try_from(Config::default()).unwrap_or(toml::Value::Table(toml::Table::new()));
    let mut out = String::from(
        "# kelvin configuration: every key with its unit, default and meaning.\n\
         # Generated from the config structs (`kelvin defaults`).\n",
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
        out.push_str(&format!("\n[{sec}]\n"));
        for f in fields {
            let unit = if f.unit.is_empty() { "1" } else { f.unit };
            out.push_str(&format!("# {} [{}]\n", f.doc, unit));
            match defaults.get(sec).and_then(|s| s.get(f.key)) {
                Some(v) => out.push_str(&format!("{} = {}\n", f.key, v)),
                None => out.push_str(&format!("# {} = (unset)\n", f.key)),
            }
        }
    }
    out
}
