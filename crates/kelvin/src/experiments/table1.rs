//! CR16 Table 1: radii of gas giants with 50/50 ice–rock cores.
//!
//! (Being written: this module is a placeholder until its experiment lands.)
