//! The seeded generator of the inference: the workspace's SplitMix64
//! ([`kelvin::rng::SplitMix64`]), seeded as `seed ^ 0x853c_49e6_748f_ea9b`.

pub use kelvin::rng::SplitMix64;

/// The inference's generator for a seed.
pub fn seeded(seed: u64) -> SplitMix64 {
    SplitMix64::new(seed ^ 0x853c_49e6_748f_ea9b)
}
