//! The rot6d input encoding against an independent truth (nalgebra's rotation matrix), its
//! invariance under q → −q (the point of it), and its record in `model.json`.
use super::random_net;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::input_encoding::{rot6d, InputEncoding};
use crate::nets::architectures::model::PoseToJoints;
use crate::nets::import::checkpoint::{
    load_checkpoint, metadata_path, save_checkpoint, Provenance,
};
use crate::nets::training::torch_fk::open_manipulator_x;
use crate::nets::training::train::synthetic_dataset;
use nalgebra::{Quaternion, UnitQuaternion};
use rand::{Rng, SeedableRng};

#[test]
fn rot6d_is_the_rotation_matrix_first_two_columns_and_sign_invariant() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..200 {
        let raw: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        // Any scale: the encoding normalises first.
        let scale = rng.random_range(0.2..3.0);
        let q = raw.map(|v| v * scale);
        let r = UnitQuaternion::from_quaternion(Quaternion::new(raw[3], raw[0], raw[1], raw[2]))
            .to_rotation_matrix();
        let m = r.matrix();
        let truth = [
            m[(0, 0)],
            m[(1, 0)],
            m[(2, 0)],
            m[(0, 1)],
            m[(1, 1)],
            m[(2, 1)],
        ];
        let got = rot6d(&q);
        let neg = rot6d(&q.map(|v| -v));
        for k in 0..6 {
            assert!(
                (got[k] - truth[k]).abs() < 1e-12,
                "{q:?}: {got:?} vs {truth:?}"
            );
            assert!(
                (got[k] - neg[k]).abs() < 1e-15,
                "q and -q differ: {got:?} {neg:?}"
            );
        }
    }
}

/// Poses on either side of the quaternion hemisphere's boundary (w = 0, the arm's total pitch
/// at ±π) are far apart as canonical quaternions but close as rot6d inputs.
#[test]
fn rot6d_is_continuous_where_the_canonical_quaternion_jumps() {
    let pitch = |phi: f64| {
        let q = UnitQuaternion::from_euler_angles(0.0, phi, 0.3);
        let c = q.coords; // (x, y, z, w)
        let s = if c.w < 0.0 { -1.0 } else { 1.0 };
        [s * c.x, s * c.y, s * c.z, s * c.w]
    };
    let (a, b) = (
        pitch(std::f64::consts::PI - 1e-3),
        pitch(std::f64::consts::PI + 1e-3),
    );
    let quat_jump = (0..4).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
    let (ra, rb) = (rot6d(&a), rot6d(&b));
    let rot_jump = (0..6).map(|k| (ra[k] - rb[k]).abs()).fold(0.0, f64::max);
    assert!(quat_jump > 1.0, "canonical quaternion jump {quat_jump}");
    assert!(rot_jump < 3e-3, "rot6d jump {rot_jump}");
}

#[test]
fn the_encoding_is_recorded_and_restored_and_absent_for_quaternion() {
    let dir = tempfile::tempdir().unwrap();
    let (p, _) = synthetic_dataset(&open_manipulator_x(), 30, 2).unwrap();
    for input in [InputEncoding::Quaternion, InputEncoding::Rot6d] {
        let net = random_net(ArchSpec::improved().with_input(input), 5);
        let w = dir.path().join(format!("{}.safetensors", input.name()));
        save_checkpoint(&net, &Provenance::default(), &w).unwrap();
        let json = std::fs::read_to_string(metadata_path(&w)).unwrap();
        assert_eq!(
            json.contains("rot6d"),
            input == InputEncoding::Rot6d,
            "{json}"
        );
        let (loaded, meta) = load_checkpoint(&w).unwrap();
        assert_eq!(meta.arch.input, input);
        assert_eq!(loaded.predict(&p).unwrap(), net.predict(&p).unwrap());
    }
    assert!(InputEncoding::parse("euler").is_err());
}
