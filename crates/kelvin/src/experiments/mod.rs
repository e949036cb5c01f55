//! The paper's results as commands: each runs its planets, compares with the published values
//! and writes a CSV, a summary and a figure.

pub mod fit;
pub mod table4;
pub mod tables;
