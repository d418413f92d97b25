//! Conversion of f64 interface data to f32 tensors, with validation that names the bad value.
use crate::error::{bail_as, Result};
use crate::kinematics::{JOINT_FIELDS, POSE_FIELDS};
use tch::Tensor;

/// Poses [N][7] → f32 tensor [N,7]; rejects NaN/∞ naming the row and field.
pub fn poses_to_tensor(poses: &[[f64; 7]]) -> Result<Tensor> {
    let mut flat = Vec::with_capacity(poses.len() * 7);
    for (i, p) in poses.iter().enumerate() {
        for (k, &v) in p.iter().enumerate() {
            if !v.is_finite() {
                bail_as!(
                    Model,
                    "pose {i} field {} is not finite ({v})",
                    POSE_FIELDS[k]
                );
            }
            flat.push(v as f32);
        }
    }
    Ok(Tensor::from_slice(&flat).view([poses.len() as i64, 7]))
}

/// Joints [N][4] → f32 tensor [N,4]; rejects NaN/∞ naming the row and joint.
pub fn joints_to_tensor(joints: &[[f64; 4]]) -> Result<Tensor> {
    let mut flat = Vec::with_capacity(joints.len() * 4);
    for (i, j) in joints.iter().enumerate() {
        for (k, &v) in j.iter().enumerate() {
            if !v.is_finite() {
                bail_as!(
                    Model,
                    "joint sample {i} {} is not finite ({v})",
                    JOINT_FIELDS[k]
                );
            }
            flat.push(v as f32);
        }
    }
    Ok(Tensor::from_slice(&flat).view([joints.len() as i64, 4]))
}

/// f32/f64 tensor [N,4] → Vec<[f64;4]>, checking the shape.
pub fn tensor_to_joints(t: &Tensor) -> Result<Vec<[f64; 4]>> {
    let size = t.size();
    if size.len() != 2 || size[1] != 4 {
        bail_as!(
            Model,
            "expected network output of shape [N, 4], got {size:?}"
        );
    }
    let n = size[0] as usize;
    let flat: Vec<f32> = Vec::<f32>::try_from(t.to_kind(tch::Kind::Float).contiguous().view([-1]))?;
    let mut out = Vec::with_capacity(n);
    for c in flat.chunks_exact(4) {
        out.push([c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64]);
    }
    Ok(out)
}
