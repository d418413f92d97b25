//! Inference paths: the folded fast path against libtorch at every batch size, parallel
//! batches, input checks and the Jacobian.
use super::{all_architectures, max_joint_diff, random_net};
use crate::kinematics::Joints;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::{IkNet, PoseJacobian, PoseToJoints};
use crate::nets::training::torch_fk::open_manipulator_x;
use crate::nets::training::train::synthetic_dataset;

/// An untrained net (seed `net_seed`) of every architecture and `n` synthetic poses (seed
/// `data_seed`), handed to `check` with the architecture's name for the failure message.
fn for_every_architecture(
    n: usize,
    data_seed: u64,
    net_seed: i64,
    check: impl Fn(&IkNet, &[[f64; 7]], &str),
) {
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, n, data_seed).unwrap();
    for spec in all_architectures() {
        let net = random_net(spec.clone(), net_seed);
        check(
            &net,
            &p,
            &format!("{:?} {}", spec.architecture, spec.input.name()),
        );
    }
}

#[test]
fn folded_path_matches_tch_for_all_architectures() {
    for_every_architecture(40, 7, 3, |net, p, arch| {
        let a = net.predict_folded(p).unwrap();
        let b = net.predict_tch(p).unwrap();
        let md = max_joint_diff(&a, &b);
        assert!(md < 1e-4, "{arch}: folded vs tch max diff {md}");
    });
}

/// Batch-1 (GEMV), register-tile remainders (12/8/4/2/1 poses) and chunk boundaries (96
/// poses) all agree with libtorch and with each other.
#[test]
fn folded_batches_match_tch_at_every_size() {
    for_every_architecture(250, 8, 4, |net, p, arch| {
        let all = net.predict(p).unwrap();
        let tch = net.predict_tch(p).unwrap();
        assert!(max_joint_diff(&all, &tch) < 1e-4, "{arch}: batch vs tch");
        for n in [1, 2, 5, 13, 97] {
            let part = net.predict(&p[..n]).unwrap();
            assert!(
                max_joint_diff(&part, &all[..n]) < 1e-5,
                "{arch}: batch {n} vs batch 250"
            );
        }
        for (i, pose) in p.iter().enumerate().step_by(17) {
            let one = net.predict(std::slice::from_ref(pose)).unwrap();
            assert!(
                max_joint_diff(&one, &all[i..i + 1]) < 1e-5,
                "{arch}: pose {i}"
            );
        }
    });
}

/// Large batches run their chunks on rayon's pool: the joints are bit-identical for 1 and 2
/// threads and equal to predicting the chunks one call at a time.
#[test]
fn parallel_batches_are_bit_identical_to_serial() {
    let net = random_net(ArchSpec::improved(), 5);
    let fk = open_manipulator_x();
    let (poses, _) = synthetic_dataset(&fk, 1000, 77).unwrap();
    let on = |threads: usize| {
        crate::util::pool::pool(Some(threads))
            .unwrap()
            .install(|| net.predict(&poses).unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    let chunked: Vec<Joints> = poses
        .chunks(96)
        .flat_map(|c| net.predict(c).unwrap())
        .collect();
    assert_eq!(two, chunked);
}

#[test]
fn predict_rejects_nan_and_handles_empty() {
    let net = random_net(ArchSpec::focused(), 1);
    let mut p = [[0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]];
    assert!(net.predict(&[]).unwrap().is_empty());
    p[0][4] = f64::NAN;
    let e = net.predict(&p).unwrap_err().to_string();
    assert!(e.contains("pose 0"), "{e}");
    assert!(net.predict_tch(&p).is_err());
    assert!(net.jacobian(&p).is_err());
}

#[test]
fn jacobian_matches_finite_differences() {
    let net = random_net(ArchSpec::improved(), 5);
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 3, 11).unwrap();
    let jac = net.jacobian(&p).unwrap();
    let mut bad = 0;
    assert_eq!(jac.len(), 3 * 4 * 7);
    let h = 1e-4;
    for n in 0..3 {
        for i in 0..7 {
            let (mut a, mut b) = (p[n], p[n]);
            a[i] += h;
            b[i] -= h;
            let ya = net.predict_tch(&[a]).unwrap()[0];
            let yb = net.predict_tch(&[b]).unwrap()[0];
            for j in 0..4 {
                let fd = (ya[j] - yb[j]) / (2.0 * h);
                let g = jac[n * 28 + j * 7 + i];
                if (fd - g).abs() > 2e-2 * (1.0 + g.abs()) {
                    println!("n{n} j{j} i{i}: fd {fd} vs autograd {g}");
                    bad += 1;
                }
            }
        }
    }
    // ReLU kinks inside ±h can break single entries; the bulk must agree.
    assert!(
        bad <= 2,
        "{bad} of 84 Jacobian entries disagree with finite differences"
    );
}
