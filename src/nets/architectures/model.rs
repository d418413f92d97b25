//! A native IK network: architecture + normalisation + weights, and the common inference
//! interface.
use crate::error::{bail_as, Result};
use crate::kinematics::Joints;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::input::{poses_to_tensor, tensor_to_joints};
use crate::nets::architectures::normalization::Normalization;
use crate::nets::inference::fold::FoldedNet;
use tch::{nn, Kind, Tensor};

/// Common inference interface of every solver (native nets, upstream import, TorchScript).
/// `Sync` so that one solver can be shared by rayon workers.
pub trait PoseToJoints: Send + Sync {
    /// Poses (x, y, z, qx, qy, qz, qw) → joints (rad), [`Self::outputs`] per pose. Non-finite
    /// input is an error.
    fn predict(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>>;
    /// How many joints it answers per pose (checked against the robot's when resolved).
    fn outputs(&self) -> usize;
    /// The URDF joints it answers, when it records them (checked against the robot's).
    fn joint_names(&self) -> Option<&[String]> {
        None
    }
    fn name(&self) -> String;
    /// Which code computes `predict` (reported beside every timing).
    fn inference_path(&self) -> String {
        "libtorch".into()
    }
}

/// Input gradients for attribution methods (integrated gradients).
pub trait PoseJacobian: PoseToJoints {
    /// d joint_j / d input_i for every pose, row-major [N × outputs × 7], in raw
    /// (un-normalised) input and output units.
    fn jacobian(&self, poses: &[[f64; 7]]) -> Result<Vec<f64>>;
}

/// Largest batch that `predict` sends through the folded f32 path: all of them. The
/// register-tiled kernels beat libtorch's GEMMs at every batch size measured (1..1024 poses,
/// one intra-op thread), so a finalized net always uses them; libtorch remains the path
/// for non-finalized nets. Kept as a constant for callers that consulted it.
pub const FAST_PATH_MAX_BATCH: usize = usize::MAX;

pub struct IkNet {
    spec: ArchSpec,
    norm: Normalization,
    name: String,
    /// The URDF joints answered, for a network trained on an arm other than the
    /// OpenManipulator-X (`None`: its `joint1`..`joint4`).
    joint_names: Option<Vec<String>>,
    vs: nn::VarStore,
    module: Box<dyn crate::nets::architectures::arch::IkModule>,
    in_mean: Tensor,
    in_std: Tensor,
    out_mean: Tensor,
    out_std: Tensor,
    /// Eval-mode weights with BN and normalisation folded in; None while weights may change.
    folded: Option<FoldedNet>,
}

// SAFETY: tch::Tensor is Send but not Sync because libtorch tensors are not safe to *mutate*
// concurrently. Every &self method of IkNet only reads the parameters: forward passes run in
// eval mode (batch norm uses, and does not update, its running statistics; dropout is off),
// and autograd in `jacobian` differentiates with respect to a fresh input tensor only, which
// libtorch's autograd engine supports from many threads. All mutation (training, loading)
// goes through &mut self. This mirrors tch's own `unsafe impl Sync for CModule`.
unsafe impl Sync for IkNet {}

impl std::fmt::Debug for IkNet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IkNet")
            .field("name", &self.name)
            .field("spec", &self.spec)
            .finish()
    }
}

fn row(v: &[f64]) -> Tensor {
    Tensor::from_slice(v)
        .to_kind(Kind::Float)
        .view([1, v.len() as i64])
}

/// libtorch's RNG is process-global. Training holds this lock from `manual_seed` to the
/// last epoch (initialisation and dropout draw from it), and every other initialisation
/// takes it briefly, so concurrent loads or trainings in one process cannot perturb a
/// seeded training run.
static TORCH_RNG: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub fn torch_rng_lock() -> std::sync::MutexGuard<'static, ()> {
    TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner())
}

impl IkNet {
    /// Freshly initialised network. Takes [`torch_rng_lock`] while drawing initial weights.
    pub fn new(spec: &ArchSpec, norm: Normalization, name: impl Into<String>) -> Result<Self> {
        let _guard = torch_rng_lock();
        Self::new_rng_locked(spec, norm, name)
    }

    /// As `new`, for callers that already hold [`torch_rng_lock`] (and seeded the RNG).
    pub fn new_rng_locked(
        spec: &ArchSpec,
        norm: Normalization,
        name: impl Into<String>,
    ) -> Result<Self> {
        norm.validate()?;
        let vs = nn::VarStore::new(tch::Device::Cpu);
        let module = spec.build(&vs.root(), norm.joints())?;
        Ok(Self {
            spec: spec.clone(),
            in_mean: row(&norm.input_mean),
            in_std: row(&norm.input_std),
            out_mean: row(&norm.output_mean),
            out_std: row(&norm.output_std),
            norm,
            name: name.into(),
            joint_names: None,
            vs,
            module,
            folded: None,
        })
    }

    pub fn spec(&self) -> &ArchSpec {
        &self.spec
    }
    pub fn normalization(&self) -> &Normalization {
        &self.norm
    }
    pub fn name_str(&self) -> &str {
        &self.name
    }
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }
    /// Records the URDF joints the network answers (`None` for the OpenManipulator-X's).
    pub fn set_joint_names(&mut self, names: Option<Vec<String>>) {
        self.joint_names = names;
    }
    pub fn var_store(&self) -> &nn::VarStore {
        &self.vs
    }
    /// Mutable weights; drops the folded inference copy until `finalize` is called again.
    pub fn var_store_mut(&mut self) -> &mut nn::VarStore {
        self.folded = None;
        &mut self.vs
    }

    /// Raw f32 poses [N,7] → f32 joints [N,J] in training mode (dropout on, batch-norm batch
    /// statistics, running statistics updated). &mut because it updates BN state.
    pub fn forward_train(&mut self, poses: &Tensor) -> Tensor {
        self.folded = None;
        self.forward_impl(poses, true)
    }

    /// As `forward_train`, with `drop` applied at every dropout site instead of libtorch's
    /// dropout (the trainer draws its own seeded masks, see `train_step`).
    pub fn forward_train_with(
        &mut self,
        poses: &Tensor,
        drop: &mut crate::nets::architectures::arch::Dropout,
    ) -> Tensor {
        self.folded = None;
        let z = self.encode(poses);
        self.module.forward_with(&z, true, drop) * &self.out_std + &self.out_mean
    }

    /// The dropout probability at every site of the architecture (0 for none).
    pub fn dropout(&self) -> f64 {
        self.module.dropout()
    }

    /// Raw f32 poses [N,7] → f32 joints [N,J] in eval mode, autograd-capable.
    pub fn forward_eval(&self, poses: &Tensor) -> Tensor {
        self.forward_impl(poses, false)
    }

    /// Raw poses [N,7] → the first layer's input (see `nets::input_encoding`).
    fn encode(&self, poses: &Tensor) -> Tensor {
        self.spec.input.encode(poses, &self.in_mean, &self.in_std)
    }

    fn forward_impl(&self, poses: &Tensor, train: bool) -> Tensor {
        let z = self.encode(poses);
        self.module.forward_t(&z, train) * &self.out_std + &self.out_mean
    }

    /// Freezes the weights (no parameter gradients) and builds the folded fast path. Call
    /// after training or loading; `predict` falls back to libtorch until then.
    pub fn finalize(&mut self) -> Result<()> {
        self.vs.freeze();
        self.folded = Some(FoldedNet::from_var_store(&self.spec, &self.norm, &self.vs)?);
        Ok(())
    }

    /// Prediction through libtorch only (no folded fast path), for large batches and checks.
    pub fn predict_tch(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        let x = poses_to_tensor(poses)?;
        let y = tch::no_grad(|| self.forward_eval(&x));
        tensor_to_joints(&y)
    }

    /// MC-dropout through libtorch: the mean of `masks` forward passes, each with its own
    /// seeded dropout masks (stream `mc-dropout` of `seed`, pass k = item k) and batch norm in
    /// eval mode. One mask per pass and site is shared by every pose of the batch, so a pose's
    /// answer does not depend on the batch it arrives in. Error for a network without dropout.
    pub fn predict_mc(&self, poses: &[[f64; 7]], masks: usize, seed: u64) -> Result<Vec<Joints>> {
        use rand::Rng;
        let p = self.module.dropout();
        if p <= 0.0 {
            bail_as!(
                Model,
                "{}: MC-dropout needs a network with dropout; this one has none",
                self.name
            );
        }
        if masks == 0 {
            bail_as!(Model, "{}: MC-dropout needs at least one mask", self.name);
        }
        if poses.is_empty() {
            return Ok(Vec::new());
        }
        let keep = 1.0 - p;
        let z = self.encode(&poses_to_tensor(poses)?);
        let sum = tch::no_grad(|| {
            let mut sum: Option<Tensor> = None;
            for k in 0..masks {
                let mut rng = crate::util::seed::rng_for(seed, "mc-dropout", k as u64);
                let mut mask_site = |t: Tensor| {
                    let width = t.size()[1];
                    let mask: Vec<f32> = (0..width)
                        .map(|_| {
                            if rng.random::<f64>() < keep {
                                (1.0 / keep) as f32
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    t * Tensor::from_slice(&mask).view([1, width])
                };
                let y = self.module.forward_with(&z, false, &mut mask_site);
                sum = Some(match sum {
                    None => y,
                    Some(s) => s + y,
                });
            }
            sum.expect("at least one mask")
        });
        let y = sum / masks as f64 * &self.out_std + &self.out_mean;
        tensor_to_joints(&y)
    }

    /// Prediction through the folded f32 path only; error if `finalize` was not called.
    pub fn predict_folded(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        let Some(f) = &self.folded else {
            bail_as!(Model, "{}: predict_folded before finalize()", self.name)
        };
        for (i, p) in poses.iter().enumerate() {
            if let Some(k) = p.iter().position(|v| !v.is_finite()) {
                bail_as!(Model, "pose {i} field {k} is not finite ({})", p[k]);
            }
        }
        let mut out = Vec::with_capacity(poses.len());
        f.predict_joints_into(poses, &mut out);
        Ok(out)
    }
}

impl PoseToJoints for IkNet {
    fn predict(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        if self.folded.is_some() {
            self.predict_folded(poses)
        } else {
            self.predict_tch(poses)
        }
    }
    /// The joints of the robot it was trained for (its normalisation's width).
    fn outputs(&self) -> usize {
        self.norm.joints()
    }
    fn joint_names(&self) -> Option<&[String]> {
        self.joint_names.as_deref()
    }
    fn name(&self) -> String {
        self.name.clone()
    }
    fn inference_path(&self) -> String {
        if self.folded.is_some() {
            format!(
                "folded f32 ({})",
                crate::nets::inference::gemm::kernel_name()
            )
        } else {
            "libtorch eval mode".into()
        }
    }
}

impl PoseJacobian for IkNet {
    fn jacobian(&self, poses: &[[f64; 7]]) -> Result<Vec<f64>> {
        jacobian_of(poses, |x| Ok(self.forward_eval(x)))
    }
}

/// Jacobian [N×J×7] of a per-sample function f: [N,7] → [N,J] by one backward pass per
/// output joint (samples are independent in eval mode, so summing over the batch is exact).
pub fn jacobian_of(poses: &[[f64; 7]], f: impl Fn(&Tensor) -> Result<Tensor>) -> Result<Vec<f64>> {
    let n = poses.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let x = poses_to_tensor(poses)?.set_requires_grad(true);
    let y = f(&x)?;
    let size = y.size();
    if size.len() != 2 || size[0] != n as i64 || size[1] < 1 {
        bail_as!(
            Model,
            "jacobian: expected output [{n}, joints], got {:?}",
            size
        );
    }
    let outputs = size[1];
    let mut rows: Vec<Tensor> = Vec::with_capacity(outputs as usize);
    for j in 0..outputs {
        let s = y.select(1, j).sum(Kind::Float);
        let g = Tensor::f_run_backward(&[s], &[&x], j + 1 < outputs, false)?;
        rows.push(g.into_iter().next().expect("one input, one gradient"));
    }
    // [outputs, N, 7] → [N, outputs, 7]
    let jac = Tensor::stack(&rows, 0)
        .permute([1, 0, 2])
        .contiguous()
        .to_kind(Kind::Double);
    Ok(Vec::<f64>::try_from(jac.view([-1]))?)
}
