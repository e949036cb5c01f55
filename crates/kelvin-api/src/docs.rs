//! Self-documentation of configuration sections, the single source for `kelvin defaults`.
//!
//! Each config struct lists its keys with unit and meaning next to its `Default` impl; the
//! default values themselves are taken from `Default` by serialising it, and a test in each
//! crate checks that every serialised key is documented, so the two cannot drift apart.

/// One configuration key: its name, unit and meaning (with the reference it comes from).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldDoc {
    /// The TOML key.
    pub key: &'static str,
    /// Unit ("" when dimensionless, "-" for a choice among names).
    pub unit: &'static str,
    /// One-line meaning, with its source where it has one.
    pub doc: &'static str,
}

/// A documented configuration section.
pub trait Documented {
    /// The TOML table name, e.g. `"controls"`.
    const SECTION: &'static str;
    /// The documentation of every key.
    const FIELDS: &'static [FieldDoc];
}
