//! Synthetic datasets: joints uniform within the limits (ChaCha seeded), FK → pose.
use super::pose_csv::DatasetRow;
use crate::kinematics::{ArmChain, Joints};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `samples` joint vectors, each joint uniform on [lower, upper] (inclusive), drawn joint1..4 in
/// turn from one ChaCha8 stream seeded with `seed`. Every synthetic dataset is drawn here, so
/// the same seed gives the same joints whichever FK then computes the poses.
pub fn sample_joints(lower: &Joints, upper: &Joints, samples: usize, seed: u64) -> Vec<Joints> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..samples)
        .map(|_| [0, 1, 2, 3].map(|k| rng.random_range(lower[k]..=upper[k])))
        .collect()
}

/// Joints from [`sample_joints`] within the chain's limits, poses from the chain's f64 FK.
pub fn generate(chain: &ArmChain, samples: usize, seed: u64) -> Vec<DatasetRow> {
    sample_joints(&chain.lower, &chain.upper, samples, seed)
        .into_iter()
        .map(|q| DatasetRow {
            pose: chain.fk(&q).to_array(),
            joints: q,
        })
        .collect()
}
