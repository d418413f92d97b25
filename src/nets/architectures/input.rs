//! Conversion of f64 interface data to f32 tensors, with validation that names the bad value.
use crate::error::{bail_as, Result};
use crate::kinematics::{Joints, JOINT_FIELDS, MAX_JOINTS, POSE_FIELDS};
use tch::Tensor;

/// Poses [N][7] → f32 tensor [N,7]; rejects NaN/∞ naming the row and field.
pub fn poses_to_tensor(poses: &[[f64; 7]]) -> Result<Tensor> {
    rows_to_tensor(poses, |i, k| format!("pose {i} field {}", POSE_FIELDS[k]))
}

/// Joint samples → f32 tensor [N, J]; rejects NaN/∞ naming the row and joint, and samples of
/// different lengths.
pub fn joints_to_tensor(joints: &[Joints]) -> Result<Tensor> {
    let width = joints.first().map_or(0, |q| q.len());
    let mut flat = Vec::with_capacity(joints.len() * width);
    for (i, q) in joints.iter().enumerate() {
        if q.len() != width {
            bail_as!(
                Model,
                "joint sample {i} has {} joints, the first {width}",
                q.len()
            );
        }
        for (k, &v) in q.iter().enumerate() {
            if !v.is_finite() {
                bail_as!(
                    Model,
                    "joint sample {i} {} is not finite ({v})",
                    JOINT_FIELDS
                        .get(k)
                        .map_or(format!("joint{}", k + 1), |f| f.to_string())
                );
            }
            flat.push(v as f32);
        }
    }
    Ok(Tensor::from_slice(&flat).view([joints.len() as i64, width as i64]))
}

/// Rows [N][W] → f32 tensor [N,W]; the first non-finite value is reported as
/// "`name(row, column)` is not finite (value)".
fn rows_to_tensor<const W: usize>(
    rows: &[[f64; W]],
    name: impl Fn(usize, usize) -> String,
) -> Result<Tensor> {
    let mut flat = Vec::with_capacity(rows.len() * W);
    for (i, row) in rows.iter().enumerate() {
        for (k, &v) in row.iter().enumerate() {
            if !v.is_finite() {
                bail_as!(Model, "{} is not finite ({v})", name(i, k));
            }
            flat.push(v as f32);
        }
    }
    Ok(Tensor::from_slice(&flat).view([rows.len() as i64, W as i64]))
}

/// f32/f64 tensor [N,J] → one configuration of J joints per row, 1 ≤ J ≤ [`MAX_JOINTS`].
pub fn tensor_to_joints(t: &Tensor) -> Result<Vec<Joints>> {
    let size = t.size();
    if size.len() != 2 || !(1..=MAX_JOINTS as i64).contains(&size[1]) {
        bail_as!(
            Model,
            "expected network output of shape [N, joints] with 1 to {MAX_JOINTS} joints, got {size:?}"
        );
    }
    let flat: Vec<f32> = Vec::<f32>::try_from(t.to_kind(tch::Kind::Float).contiguous().view([-1]))?;
    Ok(flat
        .chunks_exact(size[1] as usize)
        .map(|c| Joints::from_fn(c.len(), |k| c[k] as f64))
        .collect())
}
