//! Synthetic datasets: joints uniform within the limits (ChaCha seeded), FK → pose.
use super::pose_csv::DatasetRow;
use crate::kinematics::{ArmChain, Joints, Pose, SerialChain};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `samples` joint vectors, each joint uniform on [lower, upper] (inclusive), drawn joint by joint in
/// turn from one ChaCha8 stream seeded with `seed`. Every synthetic dataset is drawn here, so
/// the same seed gives the same joints whichever FK then computes the poses.
pub fn sample_joints(lower: &Joints, upper: &Joints, samples: usize, seed: u64) -> Vec<Joints> {
    sample_chain_joints(lower, upper, samples, seed)
        .into_iter()
        .map(|q| Joints::from_slice(&q))
        .collect()
}

/// [`sample_joints`] for any number of joints (the same stream: a 4-DoF draw is identical).
pub fn sample_chain_joints(
    lower: &[f64],
    upper: &[f64],
    samples: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..samples)
        .map(|_| {
            lower
                .iter()
                .zip(upper)
                .map(|(&l, &u)| rng.random_range(l..=u))
                .collect()
        })
        .collect()
}

/// Joints from [`sample_chain_joints`] within the chain's limits, poses from its FK.
pub fn generate_chain(chain: &SerialChain, samples: usize, seed: u64) -> Vec<(Pose, Vec<f64>)> {
    sample_chain_joints(&chain.lower(), &chain.upper(), samples, seed)
        .into_iter()
        .map(|q| (chain.fk(&q), q))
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
