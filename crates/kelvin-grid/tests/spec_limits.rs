//! Regression: a grid file whose axes would need gigabytes before its run count is checked
//! (found by fuzzing: eight `linspace` axes of 10⁷ points) is refused with a typed error
//! before any axis value is made.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use kelvin_grid::{GridError, GridSpec, MAX_RUNS};

#[test]
fn axes_longer_than_a_grid_may_be_are_refused_before_they_are_expanded() {
    let mut text = String::from("[base]\n");
    for k in 0..8 {
        text.push_str(&format!(
            "[[axis]]\nkey = \"planet.x{k}\"\nlinspace = [0.0, 1.0, 10000000]\n"
        ));
    }
    text.push_str("[sample]\nages_gyr = [1.0]\ncolumns = [\"radius_rearth\"]\n");
    let e = GridSpec::from_toml_str(&text, "eight_axes.toml").unwrap_err();
    assert!(matches!(e, GridError::BadRange { .. }), "{e}");
    assert!(e.to_string().contains(&MAX_RUNS.to_string()), "{e}");
}
