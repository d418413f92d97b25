//! End-effector poses as (x, y, z, qx, qy, qz, qw), quaternion canonicalised to unit norm and w ≥ 0.
use super::{N_JOINTS, POSE_DIM};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Names of the pose vector's components in [`Pose::to_array`] order: the dataset CSV columns,
/// the networks' input features and the attribution figures' labels all use these.
pub const POSE_FIELDS: [&str; POSE_DIM] = ["x", "y", "z", "qx", "qy", "qz", "qw"];
/// Names of the arm's joints in chain order: the dataset CSV columns and the networks' outputs.
pub const JOINT_FIELDS: [&str; N_JOINTS] = ["joint1", "joint2", "joint3", "joint4"];

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// The 7-vector (x, y, z, qx, qy, qz, qw) with qw ≥ 0.
    pub fn to_array(&self) -> [f64; 7] {
        let q = canonical_quaternion(self.orientation);
        let c = q.coords; // nalgebra stores (i, j, k, w)
        [
            self.position.x,
            self.position.y,
            self.position.z,
            c[0],
            c[1],
            c[2],
            c[3],
        ]
    }

    /// Position error (m) and orientation error (rad, the angle of the relative rotation).
    pub fn error_to(&self, other: &Pose) -> (f64, f64) {
        let dp = (self.position - other.position).norm();
        let dq = self.orientation.angle_to(&other.orientation);
        (dp, dq)
    }
}

/// Flips the quaternion sign so that w ≥ 0 (q and −q are the same rotation).
pub fn canonical_quaternion(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseWarning {
    /// The quaternion's norm differed from 1 by more than `QUAT_NORM_TOLERANCE` and was normalised.
    Renormalised,
}

pub const QUAT_NORM_TOLERANCE: f64 = 1e-6;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanonicalPose {
    pub pose: Pose,
    pub warning: Option<PoseWarning>,
}

impl CanonicalPose {
    /// Validates a raw 7-vector: all finite, quaternion non-degenerate; normalises and flips to w ≥ 0.
    pub fn from_array(v: &[f64; 7]) -> Result<Self, String> {
        if let Some(i) = crate::util::finite::first_non_finite(v) {
            return Err(format!(
                "{} is not a finite number ({})",
                POSE_FIELDS[i], v[i]
            ));
        }
        let q = Quaternion::new(v[6], v[3], v[4], v[5]);
        let norm = q.norm();
        if norm < 1e-9 {
            return Err(format!("quaternion has zero length (norm {norm:e})"));
        }
        let warning =
            ((norm - 1.0).abs() > QUAT_NORM_TOLERANCE).then_some(PoseWarning::Renormalised);
        let orientation = canonical_quaternion(UnitQuaternion::from_quaternion(q));
        Ok(CanonicalPose {
            pose: Pose {
                position: Vector3::new(v[0], v[1], v[2]),
                orientation,
            },
            warning,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonicalises_sign_and_norm() {
        let c = CanonicalPose::from_array(&[0.1, 0.0, 0.2, 0.0, 0.0, 0.0, -2.0]).unwrap();
        assert_eq!(c.warning, Some(PoseWarning::Renormalised));
        assert_eq!(c.pose.to_array(), [0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]);
        let c = CanonicalPose::from_array(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
        assert_eq!(c.warning, None);
    }

    #[test]
    fn rejects_bad_numbers() {
        assert!(
            CanonicalPose::from_array(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
                .unwrap_err()
                .contains("x is not")
        );
        assert!(
            CanonicalPose::from_array(&[0.0, 0.0, 0.0, 0.0, 0.0, f64::INFINITY, 1.0])
                .unwrap_err()
                .contains("qz")
        );
        assert!(CanonicalPose::from_array(&[0.0; 7])
            .unwrap_err()
            .contains("zero length"));
    }
}
