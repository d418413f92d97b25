//! The torch forward kinematics against the recorded poses, and its input checks.
use super::{shared, torch_fk_poses};
use crate::datasets::recording::read_recording;
use crate::nets::training::torch_fk::open_manipulator_x;
use tch::Tensor;

#[test]
fn fk_matches_recording() {
    let Some(dir) = shared("fk_matches_recording") else {
        return;
    };
    let (joints, poses) = read_recording(&dir).unwrap();
    assert_eq!(joints.len(), 8758);
    let (pos, quat) = torch_fk_poses(&joints);
    let (mut max_p, mut max_q) = (0.0f64, 0.0f64);
    for (i, p) in poses.iter().enumerate() {
        for k in 0..3 {
            max_p = max_p.max((pos[3 * i + k] - p[k]).abs());
        }
        let dot: f64 = (0..4).map(|k| quat[4 * i + k] * p[3 + k]).sum();
        max_q = max_q.max(1.0 - dot.abs());
    }
    println!("FK vs recording: max |Δp| = {max_p:.3e} m, max 1-|<q,q'>| = {max_q:.3e}");
    assert!(max_p <= 1e-6, "max position error {max_p}");
    assert!(max_q <= 1e-9, "orientation mismatch {max_q}");
    // float32 reaches 1e-5 m.
    let flat: Vec<f64> = joints.iter().flatten().copied().collect();
    let (pos32, _) = open_manipulator_x()
        .forward(
            &Tensor::from_slice(&flat)
                .view([-1, 4])
                .to_kind(tch::Kind::Float),
        )
        .unwrap();
    let pos32 = Vec::<f32>::try_from(pos32.contiguous().view([-1])).unwrap();
    let pos32 = &pos32;
    let max32 = poses
        .iter()
        .enumerate()
        .flat_map(|(i, p)| (0..3).map(move |k| (pos32[3 * i + k] as f64 - p[k]).abs()))
        .fold(0.0, f64::max);
    assert!(max32 <= 1e-5, "f32 max position error {max32}");
}

#[test]
fn fk_rejects_bad_shape() {
    let fk = open_manipulator_x();
    assert!(fk
        .forward(&Tensor::zeros([3, 5], (tch::Kind::Float, tch::Device::Cpu)))
        .is_err());
}
