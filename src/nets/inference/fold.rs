//! Eval-mode fast path: every architecture, in eval mode, is a small graph of affine maps,
//! ReLUs and residual adds. Batch norm (running statistics), the input standardisation and
//! the output de-standardisation are folded into the neighbouring linear layers (in f64,
//! then rounded to f32), and the two Focused branches become one block-diagonal 7→2·branch
//! layer. The result runs without libtorch dispatch or allocation, which dominates the cost
//! of a batch-1 call through tch (~1 µs per op), and, with the register-tiled kernels of
//! `gemm`, also beats libtorch's per-op GEMMs on large batches (no per-op tensor creation,
//! bias/residual/ReLU fused into each layer's store, activations kept in L2 by chunking).
use crate::error::{bail_as, err_as, Result};
use crate::kinematics::{Joints, MAX_JOINTS};
use crate::nets::architectures::arch::{ArchSpec, Architecture, InputEncoding};
use crate::nets::architectures::normalization::Normalization;
use crate::nets::inference::gemm::{Packed, Residual};
use std::cell::RefCell;
use std::collections::HashMap;
use tch::{nn, Tensor};

/// y = W x + b in f64, W row-major [out][in]; the form in which folding is done.
#[derive(Clone, Debug)]
pub(crate) struct Affine {
    n_in: usize,
    n_out: usize,
    w: Vec<f64>,
    b: Vec<f64>,
}

impl Affine {
    /// From row-major weights w[o * n_in + i] and bias b[o].
    pub(crate) fn new(n_in: usize, n_out: usize, w: Vec<f64>, b: Vec<f64>) -> Self {
        assert_eq!(
            w.len(),
            n_in * n_out,
            "weights of a {n_in} -> {n_out} layer"
        );
        assert_eq!(b.len(), n_out, "bias of a {n_in} -> {n_out} layer");
        Self { n_in, n_out, w, b }
    }

    /// y = x on n values.
    pub(crate) fn identity(n: usize) -> Self {
        let mut w = vec![0.0; n * n];
        for i in 0..n {
            w[i * n + i] = 1.0;
        }
        Self::new(n, n, w, vec![0.0; n])
    }

    pub(crate) fn n_in(&self) -> usize {
        self.n_in
    }

    pub(crate) fn n_out(&self) -> usize {
        self.n_out
    }

    /// Whether every weight and bias is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.w.iter().chain(&self.b).all(|v| v.is_finite())
    }

    /// Composes a following y' = V y + c (V row-major [n_out'][self.n_out]):
    /// y' = (V W) x + (V b + c), each sum over the middle index in increasing order. After
    /// `identity` this is exactly (V, c): every sum has one nonzero term, a product by 1.
    pub(crate) fn then_linear(self, n_out: usize, v: &[f64], c: &[f64]) -> Self {
        let mid = self.n_out;
        assert_eq!(v.len(), n_out * mid);
        assert_eq!(c.len(), n_out);
        let mut w = vec![0.0; n_out * self.n_in];
        let mut b = vec![0.0; n_out];
        for o in 0..n_out {
            let row = &v[o * mid..(o + 1) * mid];
            for i in 0..self.n_in {
                w[o * self.n_in + i] = (0..mid).map(|k| row[k] * self.w[k * self.n_in + i]).sum();
            }
            b[o] = row.iter().zip(&self.b).map(|(r, s)| r * s).sum::<f64>() + c[o];
        }
        Self::new(self.n_in, n_out, w, b)
    }

    /// Composes a following per-output y'_o = scale_o · y_o + shift_o.
    pub(crate) fn then_scale_shift(mut self, scale: &[f64], shift: &[f64]) -> Self {
        assert_eq!(scale.len(), self.n_out);
        assert_eq!(shift.len(), self.n_out);
        for o in 0..self.n_out {
            for i in 0..self.n_in {
                self.w[o * self.n_in + i] *= scale[o];
            }
            self.b[o] = self.b[o] * scale[o] + shift[o];
        }
        self
    }

    fn from_vars(vars: &HashMap<String, Tensor>, prefix: &str) -> Result<Self> {
        let w = get(vars, &format!("{prefix}.weight"))?;
        let b = get(vars, &format!("{prefix}.bias"))?;
        let size = w.size();
        if size.len() != 2 {
            bail_as!(Model, "{prefix}.weight: expected 2-D, got {size:?}");
        }
        let (n_out, n_in) = (size[0] as usize, size[1] as usize);
        let w = to_vec(&w)?;
        let b = to_vec(&b)?;
        if b.len() != n_out {
            bail_as!(
                Model,
                "{prefix}.bias: expected {n_out} values, got {}",
                b.len()
            );
        }
        Ok(Self { n_in, n_out, w, b })
    }

    /// Folds a following eval-mode BatchNorm: y = γ (z − μ) / √(σ² + ε) + β.
    fn then_batch_norm(
        mut self,
        vars: &HashMap<String, Tensor>,
        prefix: &str,
        eps: f64,
    ) -> Result<Self> {
        let g = to_vec(&get(vars, &format!("{prefix}.weight"))?)?;
        let beta = to_vec(&get(vars, &format!("{prefix}.bias"))?)?;
        let mu = to_vec(&get(vars, &format!("{prefix}.running_mean"))?)?;
        let var = to_vec(&get(vars, &format!("{prefix}.running_var"))?)?;
        for o in 0..self.n_out {
            let s = g[o] / (var[o] + eps).sqrt();
            for i in 0..self.n_in {
                self.w[o * self.n_in + i] *= s;
            }
            self.b[o] = s * (self.b[o] - mu[o]) + beta[o];
        }
        Ok(self)
    }

    /// Folds a preceding input standardisation z = (x − mean) / std.
    fn after_standardise(mut self, mean: &[f64], std: &[f64]) -> Self {
        for o in 0..self.n_out {
            let mut shift = 0.0;
            for i in 0..self.n_in {
                let w = self.w[o * self.n_in + i] / std[i];
                self.w[o * self.n_in + i] = w;
                shift += w * mean[i];
            }
            self.b[o] -= shift;
        }
        self
    }

    /// Folds a following de-standardisation y' = y · std + mean.
    fn then_destandardise(mut self, mean: &[f64], std: &[f64]) -> Self {
        for o in 0..self.n_out {
            for i in 0..self.n_in {
                self.w[o * self.n_in + i] *= std[o];
            }
            self.b[o] = self.b[o] * std[o] + mean[o];
        }
        self
    }

    /// Block-diagonal stack of `a` (inputs 0..a.n_in) and `b` (the following inputs).
    fn block_diag(a: &Affine, b: &Affine) -> Self {
        let (n_in, n_out) = (a.n_in + b.n_in, a.n_out + b.n_out);
        let mut w = vec![0.0; n_in * n_out];
        for o in 0..a.n_out {
            w[o * n_in..o * n_in + a.n_in].copy_from_slice(&a.w[o * a.n_in..(o + 1) * a.n_in]);
        }
        for o in 0..b.n_out {
            let r = (a.n_out + o) * n_in + a.n_in;
            w[r..r + b.n_in].copy_from_slice(&b.w[o * b.n_in..(o + 1) * b.n_in]);
        }
        Self {
            n_in,
            n_out,
            w,
            b: [a.b.as_slice(), b.b.as_slice()].concat(),
        }
    }
}

fn get(vars: &HashMap<String, Tensor>, name: &str) -> Result<Tensor> {
    vars.get(name)
        .map(|t| t.shallow_clone())
        .ok_or_else(|| err_as!(Model, "missing variable {name}"))
}

fn to_vec(t: &Tensor) -> Result<Vec<f64>> {
    Ok(Vec::<f64>::try_from(
        t.detach()
            .to_kind(tch::Kind::Double)
            .contiguous()
            .view([-1]),
    )?)
}

/// The kernels' packed layer; built from an `Affine` (rounded to f32).
type Dense = Packed;

fn pack(a: &Affine) -> Dense {
    Packed::new(a.n_in, a.n_out, &a.w, &a.b)
}

#[derive(Clone, Debug)]
struct Block {
    fc1: Dense,
    fc2: Dense,
    skip: Option<Dense>,
}

#[derive(Clone, Debug)]
enum Graph {
    /// Dense layers with ReLU between them (Original, Focused).
    Chain(Vec<Dense>),
    /// Improved: ReLU(input), residual blocks, output.
    Residual {
        input: Dense,
        blocks: Vec<Block>,
        output: Dense,
    },
}

/// Folded eval-mode network; pure Rust, so `Send + Sync`.
#[derive(Clone, Debug)]
pub struct FoldedNet {
    graph: Graph,
    /// The encoding of the first layer's input (computed per pose before the first layer).
    input: InputEncoding,
    /// Row stride of the activation buffers (widest layer, rounded up to 16).
    ld: usize,
}

/// Poses per pass through the whole network: a multiple of the GEMM's 12-pose tile, and
/// small enough that three activation buffers (96 × 400 × 4 B ≈ 150 KB each for the widest
/// net) stay in L2 next to the weights.
const CHUNK: usize = 96;

/// Batches from this size on are split over rayon's threads (4 chunks: below that the
/// hand-off costs about as much as it saves).
const PARALLEL_MIN_POSES: usize = 4 * CHUNK;

thread_local! {
    /// Per-thread scratch (three activation buffers of CHUNK rows), so prediction never
    /// allocates after the first call on a thread.
    static SCRATCH: RefCell<[Vec<f32>; 3]> = const { RefCell::new([Vec::new(), Vec::new(), Vec::new()]) };
}

/// BatchNorm eps used by `arch::batch_norm`.
const BN_EPS: f64 = 1e-5;

impl FoldedNet {
    pub fn from_var_store(
        spec: &ArchSpec,
        norm: &Normalization,
        vs: &nn::VarStore,
    ) -> Result<Self> {
        let vars = vs.variables();
        let (im, is) = spec
            .input
            .standardisation(&norm.input_mean, &norm.input_std);
        let (im, is) = (&im[..], &is[..]);
        let (om, os) = (&norm.output_mean[..], &norm.output_std[..]);
        let graph = match spec.architecture {
            Architecture::Original | Architecture::Mlp => {
                let n = spec.hidden.len() + 1;
                let mut layers = Vec::with_capacity(n);
                for i in 0..n {
                    let mut a = Affine::from_vars(&vars, &format!("layers.{}", 3 * i))?;
                    if i == 0 {
                        a = a.after_standardise(im, is);
                    }
                    if i == n - 1 {
                        a = a.then_destandardise(om, os);
                    }
                    layers.push(pack(&a));
                }
                Graph::Chain(layers)
            }
            Architecture::Focused => {
                let pos = Affine::from_vars(&vars, "pos")?;
                let orient = Affine::from_vars(&vars, "orient")?;
                let first = Affine::block_diag(&pos, &orient).after_standardise(im, is);
                let fc1 = Affine::from_vars(&vars, "fc1")?;
                let fc2 = Affine::from_vars(&vars, "fc2")?;
                let out = Affine::from_vars(&vars, "output")?.then_destandardise(om, os);
                Graph::Chain([first, fc1, fc2, out].iter().map(pack).collect())
            }
            Architecture::Improved => {
                let input = Affine::from_vars(&vars, "input")?
                    .then_batch_norm(&vars, "input_bn", BN_EPS)?
                    .after_standardise(im, is);
                let mut blocks = Vec::new();
                for i in 0..spec.hidden.len() {
                    let p = format!("blocks.{i}");
                    let fc1 = Affine::from_vars(&vars, &format!("{p}.fc1"))?.then_batch_norm(
                        &vars,
                        &format!("{p}.bn1"),
                        BN_EPS,
                    )?;
                    let fc2 = Affine::from_vars(&vars, &format!("{p}.fc2"))?.then_batch_norm(
                        &vars,
                        &format!("{p}.bn2"),
                        BN_EPS,
                    )?;
                    let skip = if vars.contains_key(&format!("{p}.skip.weight")) {
                        Some(pack(&Affine::from_vars(&vars, &format!("{p}.skip"))?))
                    } else {
                        None
                    };
                    blocks.push(Block {
                        fc1: pack(&fc1),
                        fc2: pack(&fc2),
                        skip,
                    });
                }
                let output = Affine::from_vars(&vars, "output")?.then_destandardise(om, os);
                Graph::Residual {
                    input: pack(&input),
                    blocks,
                    output: pack(&output),
                }
            }
        };
        Ok(Self::with_graph(graph, spec.input))
    }

    /// A plain MLP on raw poses: `layers[0]` takes the 7 pose values (x, y, z, qx, qy, qz,
    /// qw), a ReLU follows every layer but the last, and the last answers 1 to
    /// [`MAX_JOINTS`] joints (the ONNX import folds its recognised graphs into this).
    pub(crate) fn from_affine_chain(layers: &[Affine]) -> Result<Self> {
        let (Some(first), Some(last)) = (layers.first(), layers.last()) else {
            bail_as!(Model, "an MLP needs at least one layer");
        };
        if first.n_in != 7 {
            bail_as!(
                Model,
                "the first layer takes {} inputs, not a pose's 7",
                first.n_in
            );
        }
        if !(1..=MAX_JOINTS).contains(&last.n_out) {
            bail_as!(
                Model,
                "the last layer answers {} values; expected 1 to {MAX_JOINTS} joints",
                last.n_out
            );
        }
        for (k, pair) in layers.windows(2).enumerate() {
            if pair[0].n_out != pair[1].n_in {
                bail_as!(
                    Model,
                    "layer {k} answers {} values but layer {} takes {}",
                    pair[0].n_out,
                    k + 1,
                    pair[1].n_in
                );
            }
        }
        let graph = Graph::Chain(layers.iter().map(pack).collect());
        Ok(Self::with_graph(graph, InputEncoding::Quaternion))
    }

    fn with_graph(graph: Graph, input: InputEncoding) -> Self {
        let widths: Vec<usize> = match &graph {
            Graph::Chain(l) => l.iter().map(|d| d.out_pad.max(d.n_in)).collect(),
            Graph::Residual {
                input,
                blocks,
                output,
            } => std::iter::once(input.out_pad.max(input.n_in))
                .chain(blocks.iter().map(|b| b.fc1.out_pad.max(b.fc1.n_in)))
                .chain(std::iter::once(output.out_pad))
                .collect(),
        };
        // One row stride for every buffer; a multiple of 16 keeps rows 64-byte aligned
        // relative to each other.
        let ld = widths.into_iter().max().unwrap_or(16).div_ceil(16) * 16;
        Self { graph, input, ld }
    }

    /// Poses (already checked finite) → [`Self::n_outputs`] joints each, appended to `out`
    /// (see [`Self::predict_rows_into`]).
    pub fn predict_joints_into(&self, poses: &[[f64; 7]], out: &mut Vec<Joints>) {
        let n = self.n_outputs();
        self.predict_rows_into(poses, out, |r| Joints::from_fn(n, |k| r[k] as f64));
    }

    /// Poses (already checked finite) → `row(output row)` appended to `out`, CHUNK poses at a
    /// time; the row slice holds the last layer's padded outputs (at least 16 values). Large
    /// batches spread their chunks over rayon's pool; the chunk boundaries, hence every
    /// result bit, are the same as in the serial loop, whatever the thread count.
    fn predict_rows_into<T: Send>(
        &self,
        poses: &[[f64; 7]],
        out: &mut Vec<T>,
        row: impl Fn(&[f32]) -> T + Sync,
    ) {
        use rayon::prelude::*;
        if poses.len() >= PARALLEL_MIN_POSES && rayon::current_num_threads() > 1 {
            let parts: Vec<Vec<T>> = poses
                .par_chunks(CHUNK)
                .map(|chunk| {
                    let mut part = Vec::with_capacity(chunk.len());
                    self.predict_serial(chunk, &mut part, &row);
                    part
                })
                .collect();
            out.extend(parts.into_iter().flatten());
        } else {
            self.predict_serial(poses, out, &row);
        }
    }

    fn predict_serial<T>(&self, poses: &[[f64; 7]], out: &mut Vec<T>, row: impl Fn(&[f32]) -> T) {
        let ld = self.ld;
        SCRATCH.with(|s| {
            let mut s = s.borrow_mut();
            for b in s.iter_mut() {
                if b.len() < CHUNK * ld {
                    b.resize(CHUNK * ld, 0.0);
                }
            }
            for chunk in poses.chunks(CHUNK) {
                let n = chunk.len();
                let mut encoded = [0.0f64; 9];
                let width = self.input.width();
                for (p, pose) in chunk.iter().enumerate() {
                    self.input.encode_raw(pose, &mut encoded);
                    for (k, v) in encoded[..width].iter().enumerate() {
                        s[0][p * ld + k] = *v as f32;
                    }
                }
                let res = self.run(&mut s, n);
                let y = &s[res];
                out.extend((0..n).map(|p| row(&y[p * ld..(p + 1) * ld])));
            }
        })
    }

    /// Runs n ≤ CHUNK poses whose inputs are in buffer 0; returns the output buffer's index.
    fn run(&self, bufs: &mut [Vec<f32>; 3], n: usize) -> usize {
        let ld = self.ld;
        // y = layer(x [+ r]) between distinct buffers (indices known distinct by construction).
        let step =
            |bufs: &mut [Vec<f32>; 3], l: &Dense, x: usize, y: usize, r: Option<usize>, relu| {
                match r {
                    Some(r) if r == y => {
                        let [xb, yb] = bufs.get_disjoint_mut([x, y]).expect("distinct buffers");
                        l.apply(xb, ld, n, yb, ld, Residual::InPlace, relu);
                    }
                    Some(r) => {
                        let [xb, rb, yb] =
                            bufs.get_disjoint_mut([x, r, y]).expect("distinct buffers");
                        l.apply(xb, ld, n, yb, ld, Residual::Other(rb, ld), relu);
                    }
                    None => {
                        let [xb, yb] = bufs.get_disjoint_mut([x, y]).expect("distinct buffers");
                        l.apply(xb, ld, n, yb, ld, Residual::None, relu);
                    }
                }
            };
        match &self.graph {
            Graph::Chain(layers) => {
                let last = layers.len() - 1;
                let (mut x, mut y) = (0, 1);
                for (i, l) in layers.iter().enumerate() {
                    step(bufs, l, x, y, None, i < last);
                    std::mem::swap(&mut x, &mut y);
                }
                x
            }
            Graph::Residual {
                input,
                blocks,
                output,
            } => {
                step(bufs, input, 0, 1, None, true);
                let mut h = 1;
                for blk in blocks {
                    let (t1, t2) = ((h + 1) % 3, (h + 2) % 3);
                    match &blk.skip {
                        Some(sk) => {
                            // Projected skip first, then the block adds into it in place.
                            step(bufs, sk, h, t2, None, false);
                            step(bufs, &blk.fc1, h, t1, None, true);
                            step(bufs, &blk.fc2, t1, t2, Some(t2), true);
                            h = t2;
                        }
                        None => {
                            step(bufs, &blk.fc1, h, t1, None, true);
                            step(bufs, &blk.fc2, t1, t2, Some(h), true);
                            h = t2;
                        }
                    }
                }
                let y = (h + 1) % 3;
                step(bufs, output, h, y, None, false);
                y
            }
        }
    }

    /// Values answered per pose (the robot's joints).
    pub fn n_outputs(&self) -> usize {
        match &self.graph {
            Graph::Chain(l) => l.last().map_or(0, |d| d.n_out),
            Graph::Residual { output, .. } => output.n_out,
        }
    }
}
