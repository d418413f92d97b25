//! ONNX models as IK networks, run by tract (pure Rust, no libtorch). Any model with one f32
//! input and one output mapping poses [N,7] → joints [N,J] (1 ≤ J ≤ [`MAX_JOINTS`]; the solver
//! registry checks J against the robot) is accepted; a model exported for a single pose
//! ([7] → [J], as the upstream `iknet.onnx`) or for a fixed batch ([B,7] → [B,J]) is first
//! re-typed with a symbolic batch, and run pose by pose (or B at a time) only when its graph
//! cannot take one. Every failure — unreadable bytes, an unsupported operator, other
//! shapes — is an [`Error::ModelFile`] naming the file.
//!
//! A graph that is a plain MLP (MatMul/Gemm + bias, ReLU, per-feature standardisations; see
//! [`onnx_fold`](crate::nets::import::onnx_fold)) is folded into the native f32 kernels and
//! runs there, with the same bits on every CPU and several times tract's throughput; its
//! inference path says "from ONNX". Every other graph runs on tract, and
//! [`OnnxNet::fold_refusal`] says why it was not folded.
use crate::error::{Error, Result};
use crate::kinematics::{Joints, MAX_JOINTS};
use crate::nets::architectures::model::PoseToJoints;
use crate::nets::import::onnx_fold;
use crate::nets::inference::fold::FoldedNet;
use std::path::{Path, PathBuf};
use tract_onnx::prelude::*;
use tract_onnx::tract_hir::internal::DimLike;

type Plan = TypedSimplePlan<TypedModel>;

/// How poses are fed to the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Batching {
    /// Input [N,7] with a symbolic N: one run per call.
    Symbolic,
    /// Input [7]: one run per pose.
    Single,
    /// Input [B,7] with a fixed B: runs of B poses, the last one padded.
    Fixed(usize),
}

pub struct OnnxNet {
    plan: Plan,
    batching: Batching,
    /// Joints per pose.
    outputs: usize,
    name: String,
    path: PathBuf,
    /// The graph folded into the native kernels, when it is a plain MLP; `predict` uses it.
    folded: Option<FoldedNet>,
    /// Why `folded` is `None`.
    refusal: Option<String>,
}

/// Largest |folded − tract| accepted on the load-time probe poses, relative to 1 + |tract|:
/// a safety net against a graph the recogniser misread (the tests bound the real difference,
/// f32 rounding, far tighter).
const PROBE_AGREEMENT: f64 = 1e-3;

/// Poses checked at load: the probe of every model, then a few spread over a typical arm's
/// workspace (the fold check compares them between tract and the folded net).
const PROBES: [[f64; 7]; 4] = [
    [0.2, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0],
    [0.15, 0.1, 0.2, 0.0, 0.3826834, 0.0, 0.9238795],
    [-0.1, 0.25, 0.05, 0.1, 0.2, -0.3, 0.9273618],
    [0.3, -0.2, 0.35, -0.5, 0.5, 0.5, 0.5],
];

fn model_error(path: &Path, message: impl Into<String>) -> Error {
    Error::ModelFile {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Dimensions of a typed fact, `None` where one is symbolic.
fn concrete_dims(fact: &TypedFact) -> Vec<Option<usize>> {
    fact.shape.iter().map(|d| d.to_usize().ok()).collect()
}

fn shape_text(fact: &TypedFact) -> String {
    format!(
        "{:?}",
        fact.shape.iter().map(|d| d.to_string()).collect::<Vec<_>>()
    )
}

/// A joint count the harness can hold.
fn joint_count(d: Option<usize>) -> Option<usize> {
    d.filter(|j| (1..=MAX_JOINTS).contains(j))
}

/// The model typed with input f32 [N,7] for a symbolic N, and its joint count J, if its graph
/// then maps to [N,J].
fn with_symbolic_batch(model: &InferenceModel) -> Option<(TypedModel, usize)> {
    let n = model.sym("N");
    let fact = f32::fact([n.to_dim(), 7.to_dim()]);
    let typed = model
        .clone()
        .with_input_fact(0, fact.into())
        .and_then(|m| m.into_optimized())
        .ok()?;
    let out = typed.output_fact(0).ok()?;
    let dims: Vec<TDim> = out.shape.iter().cloned().collect();
    match dims.as_slice() {
        [batch, j] if *batch == n.to_dim() => {
            let j = joint_count(j.to_usize().ok())?;
            Some((typed, j))
        }
        _ => None,
    }
}

impl OnnxNet {
    /// Loads, types and optimises the model, then checks it with a probe pose.
    pub fn load(path: &Path) -> Result<Self> {
        if !path.is_file() {
            return Err(model_error(path, "no such ONNX file"));
        }
        // Parsed once: tract's model and the recogniser of plain MLPs both read the proto.
        let onnx = tract_onnx::onnx();
        let unreadable =
            |e: TractError| model_error(path, format!("not a readable ONNX model: {e:#}"));
        let proto = onnx.proto_model_for_path(path).map_err(unreadable)?;
        let model = onnx.model_for_proto_model(&proto).map_err(unreadable)?;
        let (n_in, n_out) = (model.inputs.len(), model.outputs.len());
        if n_in != 1 || n_out != 1 {
            return Err(model_error(
                path,
                format!("has {n_in} inputs and {n_out} outputs; expected one pose input and one joint output"),
            ));
        }
        let (plan_model, batching, outputs) = match with_symbolic_batch(&model) {
            Some((typed, j)) => (typed, Batching::Symbolic, j),
            None => {
                let typed = model.into_optimized().map_err(|e| {
                    model_error(
                        path,
                        format!(
                            "cannot be typed or optimised (unsupported operator or shape?): {e:#}"
                        ),
                    )
                })?;
                let fact = |f: TractResult<&TypedFact>| {
                    f.cloned().map_err(|e| model_error(path, format!("{e:#}")))
                };
                let (i, o) = (fact(typed.input_fact(0))?, fact(typed.output_fact(0))?);
                let shapes = (concrete_dims(&i), concrete_dims(&o));
                let (batching, j) = match (shapes.0.as_slice(), shapes.1.as_slice()) {
                    ([Some(7)], [j]) if joint_count(*j).is_some() => (Batching::Single, *j),
                    ([Some(b), Some(7)], [Some(b2), j])
                        if b == b2 && *b > 0 && joint_count(*j).is_some() =>
                    {
                        (Batching::Fixed(*b), *j)
                    }
                    _ => {
                        return Err(model_error(
                            path,
                            format!(
                                "maps {} to {}; expected poses [N,7] to joints [N,J] with 1 to {MAX_JOINTS} joints",
                                shape_text(&i),
                                shape_text(&o)
                            ),
                        ))
                    }
                };
                if i.datum_type != f32::datum_type() {
                    return Err(model_error(
                        path,
                        format!("input is {:?}; expected f32", i.datum_type),
                    ));
                }
                (typed, batching, j.expect("checked by joint_count"))
            }
        };
        let plan = plan_model
            .into_runnable()
            .map_err(|e| model_error(path, format!("cannot be planned: {e:#}")))?;
        let mut net = Self {
            plan,
            batching,
            outputs,
            folded: None,
            refusal: None,
            name: format!(
                "onnx:{}",
                path.file_stem()
                    .map(|s| s.to_string_lossy())
                    .unwrap_or_default()
            ),
            path: path.to_path_buf(),
        };
        let probe = net.predict_tract(&PROBES[..1])?;
        if probe[0].iter().any(|v| !v.is_finite()) {
            return Err(model_error(
                path,
                "gives non-finite joints for a probe pose",
            ));
        }
        match net.fold(&proto) {
            Ok(folded) => net.folded = Some(folded),
            Err(why) => net.refusal = Some(why),
        }
        Ok(net)
    }

    /// The graph folded into the native kernels, or why not.
    fn fold(&self, proto: &tract_onnx::pb::ModelProto) -> std::result::Result<FoldedNet, String> {
        if self.batching == Batching::Single {
            return Err("the graph takes one pose at a time".into());
        }
        let folded = onnx_fold::fold(proto)?;
        if folded.n_outputs() != self.outputs {
            return Err(format!(
                "the folded net answers {} values, tract {}",
                folded.n_outputs(),
                self.outputs
            ));
        }
        let mut mine = Vec::with_capacity(PROBES.len());
        folded.predict_joints_into(&PROBES, &mut mine);
        let theirs = self.predict_tract(&PROBES).map_err(|e| e.to_string())?;
        for (a, b) in mine.iter().zip(&theirs) {
            for (x, y) in a.iter().zip(b.iter()) {
                let close = (x - y).abs() <= PROBE_AGREEMENT * (1.0 + y.abs());
                if !close {
                    return Err(format!(
                        "the folded net disagrees with tract on a probe pose ({x} vs {y})"
                    ));
                }
            }
        }
        Ok(folded)
    }

    /// Whether `predict` runs the graph folded into the native kernels (else tract).
    pub fn is_folded(&self) -> bool {
        self.folded.is_some()
    }

    /// Why the graph is not folded (`None` when it is).
    pub fn fold_refusal(&self) -> Option<&str> {
        self.refusal.as_deref()
    }

    /// The same model with `predict` on tract (for comparisons and benchmarks).
    pub fn without_folding(mut self) -> Self {
        if self.folded.take().is_some() {
            self.refusal = Some("folding turned off".into());
        }
        self
    }

    pub fn batching(&self) -> Batching {
        self.batching
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// One run of the plan on `rows` poses, input shaped `shape`; returns rows × J values.
    fn run(&self, flat: Vec<f32>, shape: &[usize], rows: usize) -> Result<Vec<f32>> {
        let input = Tensor::from_shape(shape, &flat)
            .map_err(|e| model_error(&self.path, format!("input tensor: {e:#}")))?;
        let out = self
            .plan
            .run(tvec!(input.into()))
            .map_err(|e| model_error(&self.path, format!("inference failed: {e:#}")))?;
        let view = out[0]
            .to_array_view::<f32>()
            .map_err(|e| model_error(&self.path, format!("output is not f32: {e:#}")))?;
        let values: Vec<f32> = view.iter().copied().collect();
        if values.len() != rows * self.outputs {
            return Err(model_error(
                &self.path,
                format!(
                    "gave {} values for {rows} poses; expected {}",
                    values.len(),
                    rows * self.outputs
                ),
            ));
        }
        Ok(values)
    }
}

impl OnnxNet {
    /// Non-finite input is an error naming the pose and field.
    fn check_finite(&self, poses: &[[f64; 7]]) -> Result<()> {
        for (i, p) in poses.iter().enumerate() {
            if let Some(k) = p.iter().position(|v| !v.is_finite()) {
                return Err(model_error(
                    &self.path,
                    format!("pose {i} field {k} is not finite ({})", p[k]),
                ));
            }
        }
        Ok(())
    }

    /// Prediction by tract, whether or not the graph is folded.
    pub fn predict_tract(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        self.check_finite(poses)?;
        let flat = |ps: &[[f64; 7]]| -> Vec<f32> {
            ps.iter()
                .flat_map(|p| p.iter().map(|&v| v as f32))
                .collect()
        };
        let values = match self.batching {
            _ if poses.is_empty() => Vec::new(),
            Batching::Symbolic => self.run(flat(poses), &[poses.len(), 7], poses.len())?,
            Batching::Single => {
                let mut v = Vec::with_capacity(poses.len() * self.outputs);
                for p in poses {
                    v.extend(self.run(flat(std::slice::from_ref(p)), &[7], 1)?);
                }
                v
            }
            Batching::Fixed(b) => {
                let mut v = Vec::with_capacity(poses.len() * self.outputs);
                for chunk in poses.chunks(b) {
                    let mut padded = chunk.to_vec();
                    padded.resize(b, *chunk.last().expect("chunks are non-empty"));
                    let out = self.run(flat(&padded), &[b, 7], b)?;
                    v.extend_from_slice(&out[..chunk.len() * self.outputs]);
                }
                v
            }
        };
        Ok(values
            .chunks_exact(self.outputs)
            .map(|c| Joints::from_fn(c.len(), |k| c[k] as f64))
            .collect())
    }
}

impl PoseToJoints for OnnxNet {
    fn predict(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        let Some(folded) = &self.folded else {
            return self.predict_tract(poses);
        };
        self.check_finite(poses)?;
        let mut out = Vec::with_capacity(poses.len());
        folded.predict_joints_into(poses, &mut out);
        Ok(out)
    }

    fn outputs(&self) -> usize {
        self.outputs
    }

    fn name(&self) -> String {
        self.name.clone()
    }

    fn inference_path(&self) -> String {
        if self.folded.is_some() {
            return format!(
                "folded f32 ({}) from ONNX",
                crate::nets::inference::gemm::kernel_name()
            );
        }
        let how = match self.batching {
            Batching::Symbolic => "batched".to_string(),
            Batching::Single => "pose by pose".to_string(),
            Batching::Fixed(b) => format!("{b} poses per run"),
        };
        format!("tract ONNX f32 ({how})")
    }
}
