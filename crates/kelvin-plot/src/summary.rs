//! What a plot call returns: the files written and the points skipped.

use std::path::{Path, PathBuf};

use crate::axis::Skips;

/// Points of one series that were not drawn (never clamped, never a panic).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedPoints {
    /// Series (or group) label.
    pub series: String,
    /// Points with a NaN/infinite coordinate or weight.
    pub non_finite: usize,
    /// Points with a coordinate <= 0 on a log axis (or log bins).
    pub non_positive_on_log: usize,
    /// Points outside an explicit axis range or bin range.
    pub outside_range: usize,
}

impl SkippedPoints {
    pub(crate) fn new(series: &str, s: Skips) -> Self {
        Self {
            series: series.to_string(),
            non_finite: s.non_finite,
            non_positive_on_log: s.non_positive_on_log,
            outside_range: s.outside_range,
        }
    }

    /// Sum of the three counts.
    pub fn total(&self) -> usize {
        self.non_finite + self.non_positive_on_log + self.outside_range
    }
}

/// Result of a successful plot call.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotSummary {
    /// Files written: `<stem>.svg` then `<stem>.png`.
    pub files: Vec<PathBuf>,
    /// One entry per input series (or comparison group), in input order, zero counts
    /// included.
    pub skipped: Vec<SkippedPoints>,
}

impl PlotSummary {
    /// Total number of skipped points over all series.
    pub fn total_skipped(&self) -> usize {
        self.skipped.iter().map(SkippedPoints::total).sum()
    }

    /// Path of the SVG written.
    pub fn svg(&self) -> Option<&Path> {
        self.files
            .iter()
            .find(|p| p.extension().is_some_and(|e| e == "svg"))
            .map(PathBuf::as_path)
    }

    /// Path of the PNG written.
    pub fn png(&self) -> Option<&Path> {
        self.files
            .iter()
            .find(|p| p.extension().is_some_and(|e| e == "png"))
            .map(PathBuf::as_path)
    }
}
