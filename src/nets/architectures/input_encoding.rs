//! How a network sees the target orientation. Every network takes the 7-field pose
//! (x, y, z, qx, qy, qz, qw); its first layer sees the standardised position and one of:
//! - `quaternion` (the paper's and upstream's input): the standardised quaternion as given
//!   (canonical w ≥ 0 in our datasets). On the unit sphere w ≥ 0 is a hemisphere whose boundary
//!   w = 0 holds q and −q both: poses on either side of it are far apart as inputs although they
//!   are close rotations (the arm's total pitch q2 + q3 + q4 crosses ±π there);
//! - `rot6d`: the first two columns of the rotation matrix (Zhou et al. 2019), a continuous
//!   function of the rotation (q and −q give the same six numbers), unscaled (they lie in
//!   [−1, 1]). The quaternion's training statistics are then unused.
//!
//! The encoding is part of the architecture (`ArchSpec::input`, recorded in `model.json`;
//! absent = `quaternion`, so earlier checkpoints load unchanged).
use serde::{Deserialize, Serialize};
use tch::Tensor;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputEncoding {
    #[default]
    Quaternion,
    Rot6d,
}

impl InputEncoding {
    pub fn is_quaternion(&self) -> bool {
        *self == InputEncoding::Quaternion
    }

    /// Width of the orientation part of the first layer's input.
    pub fn orientation_width(self) -> usize {
        match self {
            InputEncoding::Quaternion => 4,
            InputEncoding::Rot6d => 6,
        }
    }

    /// Width of the first layer's input: 3 position fields and the orientation part.
    pub fn width(self) -> usize {
        3 + self.orientation_width()
    }

    pub fn parse(name: &str) -> crate::error::Result<Self> {
        match name {
            "quaternion" => Ok(InputEncoding::Quaternion),
            "rot6d" => Ok(InputEncoding::Rot6d),
            other => Err(crate::error::Error::unknown_name(
                "input encoding",
                other,
                "quaternion or rot6d",
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            InputEncoding::Quaternion => "quaternion",
            InputEncoding::Rot6d => "rot6d",
        }
    }

    /// Raw poses [N,7] → the first layer's input [N, width]: standardised with `mean`/`std`
    /// ([1,7]) where the encoding standardises. Differentiable (autograd reaches the poses).
    pub fn encode(self, poses: &Tensor, mean: &Tensor, std: &Tensor) -> Tensor {
        let z = (poses - mean) / std;
        match self {
            InputEncoding::Quaternion => z,
            InputEncoding::Rot6d => {
                let q = poses.narrow(1, 3, 4);
                let c = |k: i64| q.narrow(1, k, 1);
                let (x, y, zq, w) = (c(0), c(1), c(2), c(3));
                let kind = poses.kind();
                let s = 2.0
                    / q.square()
                        .sum_dim_intlist([1i64].as_slice(), true, kind)
                        .clamp_min(1e-12);
                let cols = [
                    1.0 - &s * (&y * &y + &zq * &zq),
                    &s * (&x * &y + &w * &zq),
                    &s * (&x * &zq - &w * &y),
                    &s * (&x * &y - &w * &zq),
                    1.0 - &s * (&x * &x + &zq * &zq),
                    &s * (&y * &zq + &w * &x),
                ];
                let mut parts = vec![z.narrow(1, 0, 3)];
                parts.extend(cols);
                Tensor::cat(&parts, 1)
            }
        }
    }

    /// The first layer's input for one pose, *before* standardisation (which the folded path
    /// folds into the first layer's weights with [`Self::standardisation`]): the raw position
    /// and the encoded orientation, in f64.
    pub fn encode_raw(self, pose: &[f64; 7], out: &mut [f64]) {
        out[..3].copy_from_slice(&pose[..3]);
        match self {
            InputEncoding::Quaternion => out[3..7].copy_from_slice(&pose[3..7]),
            InputEncoding::Rot6d => out[3..9].copy_from_slice(&rot6d(&pose[3..7])),
        }
    }

    /// Mean and std of the first layer's input fields as `encode` standardises them: the
    /// pose statistics for the standardised fields, (0, 1) for the unscaled ones.
    pub fn standardisation(self, mean: &[f64; 7], std: &[f64; 7]) -> (Vec<f64>, Vec<f64>) {
        match self {
            InputEncoding::Quaternion => (mean.to_vec(), std.to_vec()),
            InputEncoding::Rot6d => {
                let mut m = mean[..3].to_vec();
                let mut s = std[..3].to_vec();
                m.extend([0.0; 6]);
                s.extend([1.0; 6]);
                (m, s)
            }
        }
    }
}

/// The first two columns (R00, R10, R20, R01, R11, R21) of the rotation of quaternion
/// (x, y, z, w), normalised first; q and −q give the same values.
pub fn rot6d(q: &[f64]) -> [f64; 6] {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    let s = 2.0 / (x * x + y * y + z * z + w * w).max(1e-12);
    [
        1.0 - s * (y * y + z * z),
        s * (x * y + w * z),
        s * (x * z - w * y),
        s * (x * y - w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z + w * x),
    ]
}
