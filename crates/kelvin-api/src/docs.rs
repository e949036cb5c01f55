//! Self-documentation of configuration sections, the single source for `kelvin defaults`.
//!
//! Each config section is declared once with [`config_section!`](crate::config_section): per
//! key its one-line meaning, unit, type and default (and serde attributes, old names). The
//! macro generates the struct, its `Default` and its [`Documented`] keys, so the three cannot
//! drift apart; the long explanations (sources, formulas, ranges) are in docs/config.md.

/// One configuration key: its name, unit, meaning and accepted old names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldDoc {
    /// The TOML key.
    pub key: &'static str,
    /// Unit ("1" or "" when dimensionless, "-" for a choice among names).
    pub unit: &'static str,
    /// One short line of meaning (the sources and formulas are in docs/config.md).
    pub doc: &'static str,
    /// Earlier names of the key, still accepted when a file is read.
    pub aliases: &'static [&'static str],
}

impl FieldDoc {
    /// Whether `name` is this key or one of its old names.
    pub fn accepts(&self, name: &str) -> bool {
        self.key == name || self.aliases.contains(&name)
    }
}

/// A documented configuration section.
pub trait Documented {
    /// The TOML table name, e.g. `"controls"`.
    const SECTION: &'static str;
    /// The documentation of every key, in the order of the struct's fields.
    const FIELDS: &'static [FieldDoc];
}

/// Declares a configuration section once: the struct (serde `default, deny_unknown_fields`,
/// each field's meaning as its rustdoc), its `Default` and its [`Documented`] keys.
///
/// Per field, in this order: one `///` line of meaning (exactly one: the long explanation
/// belongs in docs/config.md), optionally `#[aliases = ["old_name", ...]]` (old names,
/// accepted on reading and listed by `kelvin defaults`), `#[unit = "..."]` (`"1"` when
/// dimensionless, `"-"` for a choice among names), any `#[serde(...)]` attributes, then
/// `pub name: Type = default_expression,`. The section: its `///` lines,
/// `#[section = "name"]`, any further attributes (e.g. derives), `pub struct Name { ... }`.
/// The struct derives `Debug, Clone, PartialEq, Serialize, Deserialize`; the calling crate
/// depends on `serde` with its derive feature.
///
/// ```
/// kelvin_api::config_section! {
///     /// `[demo]`: an example section.
///     #[section = "demo"]
///     pub struct Demo {
///         /// the age at which the run stops
///         #[aliases = ["age"]]
///         #[unit = "Gyr"]
///         pub age_gyr: f64 = 10.0,
///         /// an optional flux
///         #[unit = "F_earth"]
///         #[serde(skip_serializing_if = "Option::is_none")]
///         pub flux_fearth: Option<f64> = None,
///     }
/// }
/// use kelvin_api::docs::Documented;
/// assert_eq!(Demo::default().age_gyr, 10.0);
/// assert_eq!(Demo::SECTION, "demo");
/// assert_eq!(Demo::FIELDS[0].key, "age_gyr");
/// assert_eq!(Demo::FIELDS[0].doc, "the age at which the run stops");
/// assert_eq!(Demo::FIELDS[0].aliases, &["age"]);
/// assert_eq!(Demo::FIELDS[1].unit, "F_earth");
/// ```
#[macro_export]
macro_rules! config_section {
    (
        $(#[doc = $sdoc:literal])*
        #[section = $section:literal]
        $(#[$smeta:meta])*
        pub struct $name:ident {
            $(
                #[doc = $doc:literal]
                $(#[aliases = [$($alias:literal),+ $(,)?]])?
                #[unit = $unit:literal]
                $(#[serde($($serde:tt)*)])*
                pub $field:ident : $ty:ty = $default:expr
            ),* $(,)?
        }
    ) => {
        $(#[doc = $sdoc])*
        #[doc = ""]
        #[doc = concat!(
            "Declared with `kelvin_api::config_section!`: every key's unit, default and meaning \
             are printed by `kelvin defaults`; their sources are in docs/config.md, `[",
            $section,
            "]`."
        )]
        #[derive(Debug, Clone, PartialEq, ::serde::Serialize, ::serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        $(#[$smeta])*
        pub struct $name {
            $(
                #[doc = $doc]
                #[doc = ""]
                #[doc = concat!("Unit `", $unit, "`; default `", stringify!($default), "`.")]
                $($(#[doc = concat!("Old name `", $alias, "`, still accepted.")])+)?
                $($(#[serde(alias = $alias)])+)?
                $(#[serde($($serde)*)])*
                pub $field: $ty,
            )*
        }

        impl ::core::default::Default for $name {
            fn default() -> Self {
                Self {
                    $($field: $default,)*
                }
            }
        }

        impl $crate::docs::Documented for $name {
            const SECTION: &'static str = $section;
            const FIELDS: &'static [$crate::docs::FieldDoc] = &[
                $(
                    $crate::docs::FieldDoc {
                        key: stringify!($field),
                        unit: $unit,
                        doc: $doc.trim_ascii(),
                        aliases: &[$($($alias),+)?],
                    },
                )*
            ];
        }
    };
}

#[cfg(test)]
mod tests {
    use super::{Documented, FieldDoc};
    use serde::de::value::{Error, MapDeserializer};
    use serde::Deserialize;

    crate::config_section! {
        /// A test-only section with a renamed key.
        #[section = "test_only"]
        pub struct TestOnly {
            /// the first key, renamed from `first`
            #[aliases = ["first", "first_key"]]
            #[unit = "yr"]
            pub first_yr: f64 = 1.5,
            /// the second key
            #[unit = "1"]
            pub second: f64 = 2.0 * 3.0,
        }
    }

    fn read(pairs: &[(&'static str, f64)]) -> Result<TestOnly, Error> {
        TestOnly::deserialize(MapDeserializer::<_, Error>::new(pairs.iter().copied()))
    }

    #[test]
    fn defaults_and_docs_come_from_the_one_declaration() {
        assert_eq!(
            TestOnly::default(),
            TestOnly {
                first_yr: 1.5,
                second: 6.0
            }
        );
        assert_eq!(TestOnly::SECTION, "test_only");
        assert_eq!(
            TestOnly::FIELDS,
            &[
                FieldDoc {
                    key: "first_yr",
                    unit: "yr",
                    doc: "the first key, renamed from `first`",
                    aliases: &["first", "first_key"],
                },
                FieldDoc {
                    key: "second",
                    unit: "1",
                    doc: "the second key",
                    aliases: &[],
                },
            ]
        );
    }

    #[test]
    fn an_old_name_is_read_into_the_new_key() {
        assert_eq!(read(&[("first", 4.0)]).map(|t| t.first_yr).ok(), Some(4.0));
        assert_eq!(
            read(&[("first_key", 5.0)]).map(|t| t.first_yr).ok(),
            Some(5.0)
        );
        assert_eq!(
            read(&[("first_yr", 6.0)]).map(|t| t.first_yr).ok(),
            Some(6.0)
        );
        // Missing keys take their defaults; unknown keys are refused.
        assert_eq!(read(&[]).ok(), Some(TestOnly::default()));
        assert!(read(&[("third", 1.0)]).is_err());
        assert!(TestOnly::FIELDS[0].accepts("first"));
        assert!(TestOnly::FIELDS[0].accepts("first_yr"));
        assert!(!TestOnly::FIELDS[1].accepts("first"));
    }
}
