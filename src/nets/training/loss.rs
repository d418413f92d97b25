//! Training losses: the pose loss of paper eq. 5 (through differentiable FK) and a plain
//! joint-space MSE.
//!
//! Choices:
//! - E_pos: mean over the batch of the Euclidean distance ‖FK(θ̂).p − p‖ (metres), as the
//!   text under eq. 5 says ("Euclidean distance"), not its squared form.
//! - E_orient: mean of 2·acos(|⟨q̂, q⟩|) (radians). |⟨·,·⟩| makes q and −q equal; the dot is
//!   clamped to [0, 1 − ORIENT_CLAMP_EPS] because acos' derivative is infinite at 1 and the
//!   f32 dot of two unit quaternions can exceed 1 by rounding (NaN). Beyond the clamp the
//!   gradient is zero, i.e. errors below 2·acos(1 − 1e-6) ≈ 2.8 mrad are not pushed further
//!   by this term. Targets are normalised to unit length first.
//! - Joint limits: Σ_i [max(0, θ_i − upper_i)² + max(0, lower_i − θ_i)²], mean over the
//!   batch. This generalises the paper's max(0, |θ_i| − θ_i,max)² to asymmetric limits (the
//!   two coincide when lower = −upper).
use crate::error::{bail_as, Result};
use crate::nets::training::torch_fk::TorchFk;
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor};

pub const ORIENT_CLAMP_EPS: f64 = 1e-6;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LossConfig {
    pub w_pos: f64,
    pub w_orient: f64,
    pub w_limit: f64,
    /// How training evaluated this loss and its gradient, recorded in `model.json`. Absent in
    /// checkpoints trained before it was recorded: those used tch autograd in f32
    /// ([`pose_loss`]) and libtorch's dropout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gradient: Option<LossGradient>,
}

/// The training step's loss numerics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossGradient {
    /// Value and analytic gradient in f64 outside autograd (`nets::pose_loss_grad`), with
    /// dropout masks from the seed's `train-dropout` ChaCha8 stream (`nets::train_step`).
    AnalyticF64,
}

impl Default for LossConfig {
    /// Paper §3.1.4: 1.0 / 0.5 / 0.2.
    fn default() -> Self {
        Self {
            w_pos: 1.0,
            w_orient: 0.5,
            w_limit: 0.2,
            gradient: Some(LossGradient::AnalyticF64),
        }
    }
}

/// Scalar loss tensors (0-dim) of one batch.
pub struct PoseLoss {
    pub total: Tensor,
    pub e_pos: Tensor,
    pub e_orient: Tensor,
    pub e_limit: Tensor,
}

/// Eq. 5 for predicted joints [N,4] against target poses [N,7] (x,y,z,qx,qy,qz,qw).
pub fn pose_loss(
    fk: &TorchFk,
    cfg: &LossConfig,
    pred_joints: &Tensor,
    target_poses: &Tensor,
) -> Result<PoseLoss> {
    let n = pred_joints.size()[0];
    if target_poses.size() != [n, 7] {
        bail_as!(
            Model,
            "pose_loss: target poses {:?} do not match predictions {:?}",
            target_poses.size(),
            pred_joints.size()
        );
    }
    let kind = pred_joints.kind();
    let (pos, quat) = fk.forward(pred_joints)?;
    let target_pos = target_poses.narrow(1, 0, 3);
    let target_q = target_poses.narrow(1, 3, 4);
    let target_q = &target_q
        / target_q
            .norm_scalaropt_dim(2.0, [1i64].as_slice(), true)
            .clamp_min(1e-12);
    let e_pos = (pos - target_pos)
        .square()
        .sum_dim_intlist([1i64].as_slice(), false, kind)
        .sqrt()
        .mean(kind);
    let dot = (quat * target_q)
        .sum_dim_intlist([1i64].as_slice(), false, kind)
        .abs()
        .clamp(0.0, 1.0 - ORIENT_CLAMP_EPS);
    let e_orient = (dot.acos() * 2.0).mean(kind);
    let e_limit = joint_limit_penalty(fk, pred_joints);
    let total = &e_pos * cfg.w_pos + &e_orient * cfg.w_orient + &e_limit * cfg.w_limit;
    Ok(PoseLoss {
        total,
        e_pos,
        e_orient,
        e_limit,
    })
}

/// Σ_i max(0, θ_i − upper_i)² + max(0, lower_i − θ_i)², mean over the batch.
pub fn joint_limit_penalty(fk: &TorchFk, joints: &Tensor) -> Tensor {
    let kind = joints.kind();
    let (lo, hi) = fk.limits(kind);
    let over = (joints - hi.view([1, -1])).relu().square();
    let under = (lo.view([1, -1]) - joints).relu().square();
    (over + under)
        .sum_dim_intlist([1i64].as_slice(), false, kind)
        .mean(kind)
}

/// Mean squared joint error over batch and joints (rad²).
pub fn joint_mse(pred: &Tensor, target: &Tensor) -> Tensor {
    (pred - target).square().mean(Kind::Float)
}
