//! Placeholder crate root; modules are added by their issue.
