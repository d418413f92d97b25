//! Unit tests of the networks (fast: tiny data, few epochs), one file per theme. Tests needing
//! /work/shared skip with a notice.
mod checkpoint;
mod forward_kinematics;
mod gemm_kernels;
mod inference;
mod input_encoding;
mod training;
mod upstream;

use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::IkNet;
use crate::nets::architectures::normalization::Normalization;
use crate::nets::training::config::TrainConfig;
use crate::nets::training::torch_fk::open_manipulator_x;
use crate::nets::training::train::{synthetic_dataset, train, Dataset, TrainOutcome};
use std::path::PathBuf;

/// The shared upstream recording's folder, or None (with a notice) where it is absent; fails
/// the test instead when `CI` is set.
pub(super) fn shared(test: &str) -> Option<PathBuf> {
    crate::util::reference::upstream_for_test(test, "joint_states.csv")
}

/// The torch FK of joint rows: flat positions `[3N]` and quaternions `[4N]`, as f64.
fn torch_fk_poses<J: AsRef<[f64]>>(joints: &[J]) -> (Vec<f64>, Vec<f64>) {
    let flat: Vec<f64> = joints.iter().flat_map(|q| q.as_ref()).copied().collect();
    let (pos, quat) = open_manipulator_x()
        .forward(&tch::Tensor::from_slice(&flat).view([-1, 4]))
        .unwrap();
    let flat_vec = |t: tch::Tensor| Vec::<f64>::try_from(t.contiguous().view([-1])).unwrap();
    (flat_vec(pos), flat_vec(quat))
}

/// The three architectures, each with both input encodings: every inference path must agree
/// on all six.
fn all_architectures() -> Vec<ArchSpec> {
    [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ]
    .into_iter()
    .flat_map(|s| [s.clone(), s.with_input(crate::nets::InputEncoding::Rot6d)])
    .collect()
}

/// Largest absolute element-wise difference of two equally long slices.
fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest absolute difference of two batches of joint vectors.
/// Largest joint difference between two answers of equal shape (configurations or arrays).
fn max_joint_diff<A: AsRef<[f64]>, B: AsRef<[f64]>>(a: &[A], b: &[B]) -> f64 {
    assert_eq!(a.len(), b.len(), "answers of different lengths");
    a.iter()
        .zip(b)
        .map(|(p, q)| max_abs_diff(p.as_ref(), q.as_ref()))
        .fold(0.0, f64::max)
}

/// An untrained network of `spec` with BN running statistics from a few training-mode passes.
pub(super) fn random_net(spec: ArchSpec, seed: i64) -> IkNet {
    let fk = open_manipulator_x();
    let (p, j) = synthetic_dataset(&fk, 256, 1).unwrap();
    let _g = crate::nets::architectures::model::torch_rng_lock();
    tch::manual_seed(seed);
    let mut n =
        IkNet::new_rng_locked(&spec, Normalization::from_data(&p, &j).unwrap(), "t").unwrap();
    // Give BN non-trivial running statistics so folding is actually exercised.
    let x = crate::nets::architectures::input::poses_to_tensor(&p).unwrap();
    for _ in 0..3 {
        let _ = n.forward_train(&x);
    }
    n.finalize().unwrap();
    n
}

/// `epochs` of training on 384 synthetic poses (validated on 128 others).
pub(super) fn tiny_train(
    seed: u64,
    spec: &ArchSpec,
    epochs: usize,
    curve: Option<PathBuf>,
) -> TrainOutcome {
    let fk = open_manipulator_x();
    let (p, j) = synthetic_dataset(&fk, 384, 42).unwrap();
    let (vp, vj) = synthetic_dataset(&fk, 128, 43).unwrap();
    let cfg = TrainConfig {
        max_epochs: epochs,
        seed,
        show_progress: false,
        curve_csv: curve,
        ..Default::default()
    };
    train(
        spec,
        &fk,
        Dataset {
            poses: &p,
            joints: &j,
        },
        Dataset {
            poses: &vp,
            joints: &vj,
        },
        &cfg,
    )
    .unwrap()
}
