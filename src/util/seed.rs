//! Seed derivation: every random stream in the project is a ChaCha generator seeded from a
//! master seed and a [`Stream`], so any item can be regenerated alone and results do not depend
//! on thread scheduling. All derivations share the one SplitMix64 below.
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// SplitMix64's increment, 2^64/φ: consecutive states land far apart.
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// How a seed is derived from the master seed. The project has four derivations; each caller
/// keeps its own so that every result file keeps its numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream<'a> {
    /// Item `index` of the stream named `label` (datasets, scenes, training data): the name is
    /// part of the seed, so two streams never share numbers.
    Named { label: &'a str, index: u64 },
    /// Item `index` of an unnamed per-item stream (KernelSHAP's per-point seeds).
    Item(u64),
    /// The `n`-th output of a SplitMix64 generator started at the master seed (the correlation
    /// summary's bootstrap and permutation sub-streams).
    Output(u64),
    /// The master seed xor `index`·γ, unmixed: `ChaCha8Rng::seed_from_u64` expands it further
    /// (paper2d's scenarios, as that module documents).
    GoldenOffset(u64),
}

/// The `n`-th output of a SplitMix64 generator whose state starts at `state`: a bijective mix
/// with good avalanche, used to decorrelate nearby seeds.
fn splitmix64(state: u64, n: u64) -> u64 {
    let mut z = state.wrapping_add(n.wrapping_mul(GOLDEN_GAMMA));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The SplitMix64 finaliser of `z` (its first output from state `z`).
pub fn mix64(z: u64) -> u64 {
    splitmix64(z, 1)
}

/// A stable 64-bit hash of a label (FNV-1a), so stream names are part of the seed.
pub fn label_hash(label: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in label.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    h
}

/// The seed of `stream` under `master`.
pub fn derive(master: u64, stream: Stream) -> u64 {
    match stream {
        Stream::Named { label, index } => {
            mix64(mix64(master ^ label_hash(label)) ^ mix64(index.wrapping_add(1)))
        }
        Stream::Item(index) => mix64(master ^ mix64(index.wrapping_mul(0xD1B5_4A32_D192_ED03))),
        Stream::Output(n) => splitmix64(master, n),
        Stream::GoldenOffset(index) => master ^ index.wrapping_mul(GOLDEN_GAMMA),
    }
}

/// The seed of item `index` of stream `label` under `master`.
pub fn derive_seed(master: u64, label: &str, index: u64) -> u64 {
    derive(master, Stream::Named { label, index })
}

pub fn rng_for(master: u64, label: &str, index: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive_seed(master, label, index))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: u64 = rng_for(7, "static", 3).random();
        let b: u64 = rng_for(7, "static", 3).random();
        let c: u64 = rng_for(7, "dynamic", 3).random();
        let d: u64 = rng_for(7, "static", 4).random();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
    }

    /// Each derivation gives the numbers the project's result files were made with (values of
    /// the four separate implementations this module replaced).
    #[test]
    fn derivations_keep_their_historical_values() {
        let named = |label, index| derive(7, Stream::Named { label, index });
        assert_eq!(named("static", 3), 0xcd32_e76c_d924_e01c);
        assert_eq!(derive_seed(1, "train-dataset", 0), 0x4300_0a3b_d5f3_18db);
        assert_eq!(derive(42, Stream::Item(0)), 0x4d9b_3f1e_c9cf_6b1b);
        assert_eq!(derive(42, Stream::Item(5)), 0x66bb_7df7_c247_3708);
        assert_eq!(derive(2024, Stream::Output(1)), 0x9f6d_8fec_f88e_ecd5);
        assert_eq!(derive(2024, Stream::Output(3)), 0x4c6f_7cbf_58db_a57f);
        assert_eq!(derive(123, Stream::GoldenOffset(0)), 123);
        assert_eq!(derive(123, Stream::GoldenOffset(7)), 0x5384_5412_7b09_64e8);
    }
}
