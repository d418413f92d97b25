//! The pose loss of [`crate::nets::training::loss::pose_loss`] (paper eq. 5) and its exact gradient with
//! respect to the predicted joints, computed in plain f64 over the batch instead of through
//! ~150 small autograd ops on [N,1] slices.
//!
//! Why: at batch 128 the differentiable FK's tensors are tiny and each op costs its dispatch,
//! not its arithmetic; the training step was dominated by them. Here the chain is evaluated
//! once per sample (the same quaternion product chain as [`TorchFk`]), the gradient comes from
//! the geometric Jacobian: for revolute joint k with world axis ω_k through o_k,
//! ∂p/∂θ_k = ω_k × (p − o_k) and ∂q/∂θ_k = ½ (ω_k, 0) ⊗ q (a rotation about a world axis
//! pre-multiplies the orientation). The training step then back-propagates this gradient into
//! the network with one op ([`surrogate`]).
//!
//! Same definitions as `loss.rs` (position: mean Euclidean distance; orientation: mean
//! 2·acos(|⟨q̂, q⟩|) clamped to [0, 1 − ORIENT_CLAMP_EPS]; joint limits: mean squared
//! excess), but evaluated in f64 rather than f32, so values agree with the autograd version
//! to f32 rounding (~1e-6 relative), not bit for bit.
use crate::error::{bail_as, Result};
#[cfg(test)]
use crate::kinematics::Joints;
use crate::nets::training::loss::{LossConfig, ORIENT_CLAMP_EPS};
use crate::nets::training::torch_fk::{rpy_to_quat, TorchFk};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use tch::Tensor;

/// One joint of the chain in f64: constant origin offset and rotation, unit axis, limits.
#[derive(Clone, Debug)]
struct Joint {
    offset: Vector3<f64>,
    rotation: Option<UnitQuaternion<f64>>,
    axis: Vector3<f64>,
    lower: f64,
    upper: f64,
}

/// Batch loss terms (each already the mean over the batch).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LossTerms {
    pub total: f64,
    pub e_pos: f64,
    pub e_orient: f64,
    pub e_limit: f64,
}

/// Pose loss with analytic gradient, built from the same chain as a [`TorchFk`].
#[derive(Clone, Debug)]
pub struct PoseLossGrad {
    joints: Vec<Joint>,
    tool_offset: Vector3<f64>,
    tool_rotation: Option<UnitQuaternion<f64>>,
    cfg: LossConfig,
}

fn unit_quat(rpy: [f64; 3]) -> Option<UnitQuaternion<f64>> {
    // TorchFk skips all-zero rpy; skipping it here too keeps the two chains identical.
    rpy.iter().any(|&a| a != 0.0).then(|| {
        let [x, y, z, w] = rpy_to_quat(rpy);
        UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
    })
}

impl PoseLossGrad {
    pub fn new(fk: &TorchFk, cfg: &LossConfig) -> Self {
        let joints = fk
            .joints()
            .iter()
            .map(|j| Joint {
                offset: Vector3::from(j.origin_xyz),
                rotation: unit_quat(j.origin_rpy),
                axis: Vector3::from(j.axis),
                lower: j.lower,
                upper: j.upper,
            })
            .collect();
        let (tool_xyz, tool_rpy) = fk.tool();
        Self {
            joints,
            tool_offset: Vector3::from(tool_xyz),
            tool_rotation: unit_quat(tool_rpy),
            cfg: cfg.clone(),
        }
    }

    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Loss of `pred` (row-major [N, dof]) against target poses (x, y, z, qx, qy, qz, qw);
    /// when `grad` is given (length N·dof) it receives ∂total/∂pred.
    pub fn evaluate(
        &self,
        pred: &[f32],
        targets: &[[f64; 7]],
        mut grad: Option<&mut [f32]>,
    ) -> Result<LossTerms> {
        let dof = self.dof();
        let n = targets.len();
        if n == 0 || pred.len() != n * dof {
            bail_as!(
                Model,
                "pose loss: {} predicted values for {n} target poses of a {dof}-joint chain",
                pred.len()
            );
        }
        if let Some(g) = &grad {
            if g.len() != pred.len() {
                bail_as!(
                    Model,
                    "pose loss: gradient buffer of {} for {} predictions",
                    g.len(),
                    pred.len()
                );
            }
        }
        let inv_n = 1.0 / n as f64;
        let mut sums = LossTerms::default();
        let mut origins = vec![Vector3::zeros(); dof];
        let mut axes = vec![Vector3::zeros(); dof];
        let mut limit_grad = vec![0.0; dof];
        for (i, target) in targets.iter().enumerate() {
            let theta = &pred[i * dof..(i + 1) * dof];
            // Forward: position accumulates rotated offsets, orientation the quaternion product.
            let mut p = Vector3::zeros();
            let mut q = UnitQuaternion::identity();
            for (k, j) in self.joints.iter().enumerate() {
                p += q * j.offset;
                if let Some(r) = j.rotation {
                    q *= r;
                }
                origins[k] = p;
                axes[k] = q * j.axis;
                q *= UnitQuaternion::from_scaled_axis(j.axis * theta[k] as f64);
            }
            p += q * self.tool_offset;
            if let Some(r) = self.tool_rotation {
                q *= r;
            }

            let d = p - Vector3::new(target[0], target[1], target[2]);
            let dist = d.norm();
            let tq = Quaternion::new(target[6], target[3], target[4], target[5]);
            let tq = tq / tq.norm().max(1e-12);
            let dot = q.coords.dot(&tq.coords);
            let c = dot.abs().clamp(0.0, 1.0 - ORIENT_CLAMP_EPS);
            sums.e_pos += dist;
            sums.e_orient += 2.0 * c.acos();
            for (k, j) in self.joints.iter().enumerate() {
                let t = theta[k] as f64;
                let over = (t - j.upper).max(0.0);
                let under = (j.lower - t).max(0.0);
                sums.e_limit += over * over + under * under;
                limit_grad[k] = 2.0 * (over - under);
            }
            let Some(g) = grad.as_deref_mut() else {
                continue;
            };
            // ∂/∂p of w_pos·dist/N and ∂/∂q of w_orient·2acos(|dot|)/N (zero beyond the clamp,
            // as autograd's clamp gives; the distance's gradient at 0 is taken as 0).
            let g_pos = if dist > 0.0 {
                d * (self.cfg.w_pos * inv_n / dist)
            } else {
                Vector3::zeros()
            };
            let a = dot.abs();
            let g_q = if a <= 1.0 - ORIENT_CLAMP_EPS && dot != 0.0 {
                tq.coords * (-2.0 / (1.0 - a * a).sqrt() * dot.signum() * self.cfg.w_orient * inv_n)
            } else {
                nalgebra::Vector4::zeros()
            };
            for k in 0..dof {
                let w = axes[k];
                let dp = w.cross(&(p - origins[k]));
                // ½ (ω, 0) ⊗ q = ½ (q_w ω + ω × q_v, −ω·q_v), stored (i, j, k, w) like nalgebra.
                let qv = q.imag();
                let dq_v = (w * q.w + w.cross(&qv)) * 0.5;
                let dq_w = -0.5 * w.dot(&qv);
                let dq = nalgebra::Vector4::new(dq_v.x, dq_v.y, dq_v.z, dq_w);
                let total =
                    g_pos.dot(&dp) + g_q.dot(&dq) + self.cfg.w_limit * inv_n * limit_grad[k];
                g[i * dof + k] = total as f32;
            }
        }
        let e_pos = sums.e_pos * inv_n;
        let e_orient = sums.e_orient * inv_n;
        let e_limit = sums.e_limit * inv_n;
        Ok(LossTerms {
            total: self.cfg.w_pos * e_pos
                + self.cfg.w_orient * e_orient
                + self.cfg.w_limit * e_limit,
            e_pos,
            e_orient,
            e_limit,
        })
    }
}

/// A scalar whose gradient with respect to `pred` is exactly `grad` (⟨pred, grad⟩ summed):
/// back-propagating it pushes an externally computed loss gradient into the network.
pub fn surrogate(pred: &Tensor, grad: &Tensor) -> Tensor {
    (pred * grad).sum(pred.kind())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::datasets::generate::sample_joints;
    use crate::nets::training::loss::pose_loss;
    use crate::nets::training::torch_fk::open_manipulator_x;
    use tch::Kind;

    /// f32-representable joints: `spread` widens the limits so some rows violate them.
    fn joints(fk: &TorchFk, n: usize, seed: u64, spread: f64) -> Vec<f32> {
        let lo: Vec<f64> = fk.joints().iter().map(|j| j.lower - spread).collect();
        let hi: Vec<f64> = fk.joints().iter().map(|j| j.upper + spread).collect();
        let q = sample_joints(&Joints::from_slice(&lo), &Joints::from_slice(&hi), n, seed);
        q.iter().flat_map(|q| q.iter()).map(|&v| v as f32).collect()
    }

    /// The old path as truth: tch autograd through `TorchFk` and `loss::pose_loss`, in f64.
    fn autograd_truth(
        fk: &TorchFk,
        cfg: &LossConfig,
        pred: &[f32],
        targets: &[[f64; 7]],
    ) -> (f64, Vec<f64>) {
        let p64: Vec<f64> = pred.iter().map(|&v| v as f64).collect();
        let x = Tensor::from_slice(&p64)
            .view([-1, fk.dof() as i64])
            .set_requires_grad(true);
        let flat: Vec<f64> = targets.iter().flatten().copied().collect();
        let t = Tensor::from_slice(&flat).view([-1, 7]);
        let loss = pose_loss(fk, cfg, &x, &t).unwrap().total;
        loss.backward();
        let g = Vec::<f64>::try_from(x.grad().to_kind(Kind::Double).view([-1])).unwrap();
        (loss.double_value(&[]), g)
    }

    /// The 5-, 6- and 7-joint arms: value and gradient against autograd as on the
    /// OpenManipulator-X, with some predictions beyond the joint limits.
    #[test]
    fn value_and_gradient_equal_the_autograd_loss_on_every_shipped_arm() {
        for name in ["so101", "ur5", "panda"] {
            let (_, fk) = crate::nets::training::torch_fk::shipped(name);
            let cfg = LossConfig::default();
            let plg = PoseLossGrad::new(&fk, &cfg);
            let dof = fk.dof();
            let pred = joints(&fk, 64, 5, 0.3);
            let truth: Vec<Joints> = joints(&fk, 64, 105, 0.0)
                .chunks_exact(dof)
                .map(|c| Joints::from_fn(dof, |k| c[k] as f64))
                .collect();
            let targets = fk.poses_f64(&truth).unwrap();
            let mut grad = vec![0.0f32; pred.len()];
            let got = plg.evaluate(&pred, &targets, Some(&mut grad)).unwrap();
            let (want, want_grad) = autograd_truth(&fk, &cfg, &pred, &targets);
            assert!(got.e_limit > 0.0, "{name}: no limit violation exercised");
            assert!(
                (got.total - want).abs() / want.abs() < 1e-9,
                "{name}: loss {} vs {want}",
                got.total
            );
            let scale = want_grad.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            for (k, (g, w)) in grad.iter().zip(&want_grad).enumerate() {
                let d = (*g as f64 - w).abs();
                assert!(d <= 1e-5 * scale, "{name}: grad[{k}] {g} vs autograd {w}");
            }
        }
    }

    #[test]
    fn value_and_gradient_equal_the_autograd_loss() {
        let fk = open_manipulator_x();
        // Weights other than the paper's, so a swapped term would show.
        let cfg = LossConfig {
            w_pos: 1.3,
            w_orient: 0.7,
            w_limit: 0.4,
            ..LossConfig::default()
        };
        let plg = PoseLossGrad::new(&fk, &cfg);
        for (seed, spread) in [(1, 0.0), (2, 0.3), (3, 1.0)] {
            let pred = joints(&fk, 128, seed, spread);
            let truth_joints: Vec<Joints> = joints(&fk, 128, seed + 100, 0.0)
                .chunks_exact(4)
                .map(|c| Joints::from_fn(4, |k| c[k] as f64))
                .collect();
            let mut targets = fk.poses_f64(&truth_joints).unwrap();
            // Some targets with a non-unit quaternion (the loss normalises them) and a
            // flipped sign (q and −q are the same orientation).
            targets[0][3..].iter_mut().for_each(|v| *v *= 1.7);
            targets[1][3..].iter_mut().for_each(|v| *v = -*v);
            let mut grad = vec![0.0f32; pred.len()];
            let got = plg.evaluate(&pred, &targets, Some(&mut grad)).unwrap();
            let (want, want_grad) = autograd_truth(&fk, &cfg, &pred, &targets);
            assert!(
                got.e_limit > 0.0 || spread == 0.0,
                "seed {seed}: no limit violation exercised"
            );
            let rel = (got.total - want).abs() / want.abs();
            assert!(
                rel < 1e-9,
                "seed {seed}: loss {} vs autograd {want}",
                got.total
            );
            let scale = want_grad.iter().fold(0.0f64, |m, g| m.max(g.abs()));
            for (k, (g, w)) in grad.iter().zip(&want_grad).enumerate() {
                let d = (*g as f64 - w).abs();
                assert!(
                    d <= 1e-5 * scale,
                    "seed {seed}: grad[{k}] {g} vs autograd {w} (scale {scale})"
                );
            }
            // Without a gradient buffer the value is the same.
            assert_eq!(plg.evaluate(&pred, &targets, None).unwrap(), got);
        }
    }

    /// With the target orientation reached exactly, the orientation term sits beyond its clamp
    /// (gradient 0, as autograd's clamp gives); positions 1 cm off keep the position gradient
    /// well defined. The gradient matches autograd there too.
    #[test]
    fn gradient_beyond_the_orientation_clamp_matches_autograd() {
        let fk = open_manipulator_x();
        let cfg = LossConfig::default();
        let plg = PoseLossGrad::new(&fk, &cfg);
        let pred = joints(&fk, 16, 7, 0.0);
        let q: Vec<Joints> = pred
            .chunks_exact(4)
            .map(|c| Joints::from_fn(4, |k| c[k] as f64))
            .collect();
        let mut targets = fk.poses_f64(&q).unwrap();
        targets.iter_mut().for_each(|t| t[0] += 0.01);
        let mut grad = vec![0.0f32; pred.len()];
        let got = plg.evaluate(&pred, &targets, Some(&mut grad)).unwrap();
        assert!(
            (got.e_pos - 0.01).abs() < 1e-12 && got.e_limit == 0.0,
            "{got:?}"
        );
        let clamped = 2.0 * (1.0 - ORIENT_CLAMP_EPS).acos();
        assert!((got.e_orient - clamped).abs() < 1e-12, "{got:?}");
        let (want, want_grad) = autograd_truth(&fk, &cfg, &pred, &targets);
        assert!((got.total - want).abs() < 1e-9, "{} vs {want}", got.total);
        for (g, w) in grad.iter().zip(&want_grad) {
            assert!((*g as f64 - w).abs() < 1e-7, "{g} vs {w}");
        }
    }

    #[test]
    fn mismatched_shapes_are_errors() {
        let plg = PoseLossGrad::new(&open_manipulator_x(), &LossConfig::default());
        let targets = [[0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]; 2];
        assert!(plg.evaluate(&[0.0; 7], &targets, None).is_err());
        assert!(plg.evaluate(&[], &[], None).is_err());
        let mut short = [0.0f32; 4];
        assert!(plg.evaluate(&[0.0; 8], &targets, Some(&mut short)).is_err());
    }
}
