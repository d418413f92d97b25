//! Synthetic datasets: joints uniform within the limits (ChaCha seeded), FK → pose.
use super::pose_csv::DatasetRow;
use crate::kinematics::ArmChain;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub fn generate(chain: &ArmChain, samples: usize, seed: u64) -> Vec<DatasetRow> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..samples)
        .map(|_| {
            let q = [0, 1, 2, 3].map(|k| rng.random_range(chain.lower[k]..=chain.upper[k]));
            DatasetRow {
                pose: chain.fk(&q).to_array(),
                joints: q,
            }
        })
        .collect()
}
