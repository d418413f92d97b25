//! One optimiser step of [`crate::nets::training::train::train`], shared by the training loop and the
//! training-speed benchmark (`benchmarks/training.rs`), so the benchmark times exactly the step
//! that trains the zoo.
//!
//! With the pose objective the loss and its gradient with respect to the predicted joints come
//! from [`PoseLossGrad`] (f64, outside autograd): one copy of the [B,4] prediction out, one copy
//! of its gradient in, then libtorch back-propagates through the network only.
//!
//! Dropout masks are drawn here from a ChaCha8 stream of the training seed (`train-dropout`)
//! rather than by libtorch's Bernoulli kernel, whose per-element generator cost as much as the
//! network's matrix products at batch 128. Same semantics (keep with probability 1 − p, scale
//! kept values by 1/(1 − p)), a different random stream.
use crate::error::Result;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::IkNet;
use crate::nets::architectures::normalization::Normalization;
use crate::nets::training::config::{Objective, TrainConfig};
use crate::nets::training::loss::joint_mse;
use crate::nets::training::pose_loss_grad::{surrogate, PoseLossGrad};
use crate::nets::training::torch_fk::TorchFk;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use tch::nn::OptimizerConfig;
use tch::{nn, Tensor};

/// Seeded dropout masks for the training-mode forward pass, with reusable buffers.
struct DropoutMasks {
    p: f64,
    rng: ChaCha8Rng,
    bits: Vec<u32>,
    mask: Vec<f32>,
}

impl DropoutMasks {
    /// `t` with each element kept with probability 1 − p (then scaled by 1/(1 − p)), else 0.
    fn apply(&mut self, t: Tensor) -> Tensor {
        if self.p <= 0.0 {
            return t;
        }
        let n = t.numel();
        self.bits.resize(n, 0);
        self.rng.fill(self.bits.as_mut_slice());
        // Drop iff a uniform u32 falls below p·2³²: P(drop) = p to within 2⁻³².
        let threshold = (self.p * 4_294_967_296.0).round().min(u32::MAX as f64) as u32;
        let scale = (1.0 / (1.0 - self.p)) as f32;
        self.mask.clear();
        self.mask.extend(
            self.bits
                .iter()
                .map(|&b| if b >= threshold { scale } else { 0.0 }),
        );
        let size = t.size();
        t * Tensor::from_slice(&self.mask).view(size.as_slice())
    }
}

/// A network, its Adam optimiser and the objective, with reusable per-step buffers.
pub struct Trainer {
    net: IkNet,
    opt: nn::Optimizer,
    objective: Objective,
    loss: PoseLossGrad,
    dropout: DropoutMasks,
    targets: Vec<[f64; 7]>,
    pred: Vec<f32>,
    grad: Vec<f32>,
}

impl Trainer {
    /// A freshly initialised network of `spec` with Adam (lr, L2 weight decay from `cfg`). The
    /// caller holds [`crate::nets::architectures::model::torch_rng_lock`] and has seeded libtorch's RNG.
    pub fn new_rng_locked(
        spec: &ArchSpec,
        norm: Normalization,
        fk: &TorchFk,
        cfg: &TrainConfig,
    ) -> Result<Self> {
        let net = IkNet::new_rng_locked(spec, norm, spec.architecture_name())?;
        let opt = nn::Adam {
            wd: cfg.weight_decay,
            ..Default::default()
        }
        .build(net.var_store(), cfg.lr)?;
        let dropout = DropoutMasks {
            p: net.dropout(),
            rng: crate::util::seed::rng_for(cfg.seed, "train-dropout", 0),
            bits: Vec::new(),
            mask: Vec::new(),
        };
        Ok(Self {
            dropout,
            net,
            opt,
            objective: cfg.objective,
            loss: PoseLossGrad::new(fk, &cfg.loss),
            targets: Vec::new(),
            pred: Vec::new(),
            grad: Vec::new(),
        })
    }

    pub fn net(&self) -> &IkNet {
        &self.net
    }

    pub fn into_net(self) -> IkNet {
        self.net
    }

    pub fn pose_loss(&self) -> &PoseLossGrad {
        &self.loss
    }

    pub fn set_lr(&mut self, lr: f64) {
        self.opt.set_lr(lr);
    }

    /// One Adam step on the samples `batch` (row indices) of the training split: `inputs`
    /// [N,7] f32 and `joints` [N,4] f32 tensors and the f64 `poses` they came from. Returns the
    /// batch loss (training mode: dropout on, batch-norm batch statistics).
    pub fn step(
        &mut self,
        inputs: &Tensor,
        joints: &Tensor,
        poses: &[[f64; 7]],
        batch: &[i64],
    ) -> Result<f64> {
        let bi = Tensor::from_slice(batch);
        let dropout = &mut self.dropout;
        let pred = self
            .net
            .forward_train_with(&inputs.index_select(0, &bi), &mut |t| dropout.apply(t));
        match self.objective {
            Objective::Pose => {
                self.targets.clear();
                self.targets
                    .extend(batch.iter().map(|&i| poses[i as usize]));
                let numel = pred.numel();
                self.pred.resize(numel, 0.0);
                self.grad.resize(numel, 0.0);
                pred.f_copy_data(&mut self.pred, numel)?;
                let terms = self
                    .loss
                    .evaluate(&self.pred, &self.targets, Some(&mut self.grad))?;
                let g = Tensor::from_slice(&self.grad).view(pred.size().as_slice());
                self.opt.backward_step(&surrogate(&pred, &g));
                Ok(terms.total)
            }
            Objective::JointMse => {
                let loss = joint_mse(&pred, &joints.index_select(0, &bi));
                self.opt.backward_step(&loss);
                Ok(loss.double_value(&[]))
            }
        }
    }

    /// (objective loss, joint MSE) of the network in eval mode over a whole split, in chunks.
    pub fn evaluate(
        &self,
        inputs: &Tensor,
        joints: &Tensor,
        poses: &[[f64; 7]],
    ) -> Result<(f64, f64)> {
        tch::no_grad(|| {
            let n = poses.len();
            let (mut loss, mut mse) = (0.0, 0.0);
            let chunk = 4096;
            let mut pred_buf = Vec::new();
            for start in (0..n).step_by(chunk) {
                let len = chunk.min(n - start);
                let p = inputs.narrow(0, start as i64, len as i64);
                let j = joints.narrow(0, start as i64, len as i64);
                let pred = self.net.forward_eval(&p);
                let w = len as f64 / n as f64;
                let chunk_mse = joint_mse(&pred, &j).double_value(&[]);
                loss += w * match self.objective {
                    Objective::Pose => {
                        pred_buf.resize(pred.numel(), 0.0);
                        pred.f_copy_data(&mut pred_buf, pred.numel())?;
                        self.loss
                            .evaluate(&pred_buf, &poses[start..start + len], None)?
                            .total
                    }
                    Objective::JointMse => chunk_mse,
                };
                mse += w * chunk_mse;
            }
            Ok((loss, mse))
        })
    }
}
