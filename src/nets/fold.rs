//! Eval-mode fast path: every architecture, in eval mode, is a small graph of affine maps,
//! ReLUs and residual adds. Batch norm (running statistics), the input standardisation and
//! the output de-standardisation are folded into the neighbouring linear layers (in f64,
//! then rounded to f32), and the two Focused branches become one block-diagonal 7→2·branch
//! layer. The result runs without libtorch dispatch or allocation, which dominates the cost
//! of a batch-1 call through tch (~1 µs per op).
use crate::nets::arch::{ArchSpec, Architecture};
use crate::nets::normalization::Normalization;
use anyhow::{anyhow, bail, Result};
use std::cell::RefCell;
use std::collections::HashMap;
use tch::{nn, Tensor};

/// Output tile width of the kernel (8 AVX vectors of 8 lanes).
const TILE: usize = 64;
const LANES: usize = 8;

/// y = W x + b in f64, W row-major [out][in]; the form in which folding is done.
#[derive(Clone, Debug)]
struct Affine {
    n_in: usize,
    n_out: usize,
    w: Vec<f64>,
    b: Vec<f64>,
}

impl Affine {
    fn from_vars(vars: &HashMap<String, Tensor>, prefix: &str) -> Result<Self> {
        let w = get(vars, &format!("{prefix}.weight"))?;
        let b = get(vars, &format!("{prefix}.bias"))?;
        let size = w.size();
        if size.len() != 2 {
            bail!("{prefix}.weight: expected 2-D, got {size:?}");
        }
        let (n_out, n_in) = (size[0] as usize, size[1] as usize);
        let w = to_vec(&w)?;
        let b = to_vec(&b)?;
        if b.len() != n_out {
            bail!("{prefix}.bias: expected {n_out} values, got {}", b.len());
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
        .ok_or_else(|| anyhow!("missing variable {name}"))
}

fn to_vec(t: &Tensor) -> Result<Vec<f64>> {
    Ok(Vec::<f64>::try_from(
        t.detach()
            .to_kind(tch::Kind::Double)
            .contiguous()
            .view([-1]),
    )?)
}

/// f32 dense layer packed for the kernel: outputs padded to a multiple of 8 and stored in
/// tiles of 64 outputs, each tile [n_in][tile width] contiguous, so one tile's weights stream
/// linearly while its accumulators stay in registers.
#[derive(Clone, Debug)]
struct Dense {
    n_in: usize,
    n_out: usize,
    out_pad: usize,
    packed: Vec<f32>,
    bias: Vec<f32>,
}

impl Dense {
    fn pack(a: &Affine) -> Self {
        let out_pad = a.n_out.div_ceil(LANES) * LANES;
        let mut packed = vec![0f32; a.n_in * out_pad];
        let mut o0 = 0;
        while o0 < out_pad {
            let tw = TILE.min(out_pad - o0);
            let base = o0 * a.n_in;
            for i in 0..a.n_in {
                for k in 0..tw {
                    let o = o0 + k;
                    if o < a.n_out {
                        packed[base + i * tw + k] = a.w[o * a.n_in + i] as f32;
                    }
                }
            }
            o0 += tw;
        }
        let mut bias = vec![0f32; out_pad];
        for (o, b) in a.b.iter().enumerate() {
            bias[o] = *b as f32;
        }
        Self {
            n_in: a.n_in,
            n_out: a.n_out,
            out_pad,
            packed,
            bias,
        }
    }

    /// y[..out_pad] = W x + b (optionally ReLU); x has n_in values.
    fn apply(&self, x: &[f32], y: &mut [f32], relu: bool) {
        debug_assert!(x.len() >= self.n_in && y.len() >= self.out_pad);
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: features checked above; slice lengths checked by the debug_assert
                // invariant that holds by construction (buffers sized to the widest layer).
                unsafe { self.apply_avx2(&x[..self.n_in], &mut y[..self.out_pad], relu) };
                return;
            }
        }
        self.apply_scalar(&x[..self.n_in], &mut y[..self.out_pad], relu);
    }

    fn apply_scalar(&self, x: &[f32], y: &mut [f32], relu: bool) {
        let mut o0 = 0;
        while o0 < self.out_pad {
            let tw = TILE.min(self.out_pad - o0);
            let tile = &self.packed[o0 * self.n_in..(o0 + tw) * self.n_in];
            let acc = &mut y[o0..o0 + tw];
            acc.copy_from_slice(&self.bias[o0..o0 + tw]);
            for (i, &xi) in x.iter().enumerate() {
                for (a, w) in acc.iter_mut().zip(&tile[i * tw..(i + 1) * tw]) {
                    *a += w * xi;
                }
            }
            if relu {
                acc.iter_mut().for_each(|a| *a = a.max(0.0));
            }
            o0 += tw;
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn apply_avx2(&self, x: &[f32], y: &mut [f32], relu: bool) {
        use std::arch::x86_64::*;
        let n_in = x.len();
        let zero = _mm256_setzero_ps();
        let mut o0 = 0;
        while o0 < self.out_pad {
            let tw = TILE.min(self.out_pad - o0);
            let tile = self.packed.as_ptr().add(o0 * n_in);
            let bias = self.bias.as_ptr().add(o0);
            let out = y.as_mut_ptr().add(o0);
            if tw == TILE {
                let mut acc = [zero; TILE / LANES];
                for (k, a) in acc.iter_mut().enumerate() {
                    *a = _mm256_loadu_ps(bias.add(k * LANES));
                }
                for (i, &xi) in x.iter().enumerate() {
                    let xb = _mm256_set1_ps(xi);
                    let row = tile.add(i * TILE);
                    for (k, a) in acc.iter_mut().enumerate() {
                        *a = _mm256_fmadd_ps(_mm256_loadu_ps(row.add(k * LANES)), xb, *a);
                    }
                }
                for (k, a) in acc.iter().enumerate() {
                    let v = if relu { _mm256_max_ps(*a, zero) } else { *a };
                    _mm256_storeu_ps(out.add(k * LANES), v);
                }
            } else {
                // Remainder tile (< 64 outputs): one vector of 8 outputs at a time.
                for k in 0..tw / LANES {
                    let mut a = _mm256_loadu_ps(bias.add(k * LANES));
                    for (i, &xi) in x.iter().enumerate() {
                        let w = _mm256_loadu_ps(tile.add(i * tw + k * LANES));
                        a = _mm256_fmadd_ps(w, _mm256_set1_ps(xi), a);
                    }
                    let v = if relu { _mm256_max_ps(a, zero) } else { a };
                    _mm256_storeu_ps(out.add(k * LANES), v);
                }
            }
            o0 += tw;
        }
    }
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
    max_width: usize,
}

thread_local! {
    /// Per-thread scratch (three activation buffers), so predict_one never allocates after
    /// the first call on a thread.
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
        let (im, is) = (&norm.input_mean[..], &norm.input_std[..]);
        let (om, os) = (&norm.output_mean[..], &norm.output_std[..]);
        let graph = match spec.architecture {
            Architecture::Original => {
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
                    layers.push(Dense::pack(&a));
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
                Graph::Chain([first, fc1, fc2, out].iter().map(Dense::pack).collect())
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
                        Some(Dense::pack(&Affine::from_vars(
                            &vars,
                            &format!("{p}.skip"),
                        )?))
                    } else {
                        None
                    };
                    blocks.push(Block {
                        fc1: Dense::pack(&fc1),
                        fc2: Dense::pack(&fc2),
                        skip,
                    });
                }
                let output = Affine::from_vars(&vars, "output")?.then_destandardise(om, os);
                Graph::Residual {
                    input: Dense::pack(&input),
                    blocks,
                    output: Dense::pack(&output),
                }
            }
        };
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
        Ok(Self {
            graph,
            max_width: widths.into_iter().max().unwrap_or(8),
        })
    }

    /// One pose (already checked finite) → joints.
    pub fn predict_one(&self, pose: &[f64; 7]) -> [f64; 4] {
        SCRATCH.with(|s| {
            let mut s = s.borrow_mut();
            for b in s.iter_mut() {
                if b.len() < self.max_width {
                    b.resize(self.max_width, 0.0);
                }
            }
            let [a, b, c] = &mut *s;
            for (k, v) in pose.iter().enumerate() {
                a[k] = *v as f32;
            }
            let out: &[f32] = match &self.graph {
                Graph::Chain(layers) => {
                    let last = layers.len() - 1;
                    let (mut x, mut y) = (a, b);
                    for (i, l) in layers.iter().enumerate() {
                        l.apply(x, y, i < last);
                        std::mem::swap(&mut x, &mut y);
                    }
                    x
                }
                Graph::Residual {
                    input,
                    blocks,
                    output,
                } => {
                    input.apply(a, b, true); // h in b
                    for blk in blocks {
                        blk.fc1.apply(b, c, true); // z1 in c
                        blk.fc2.apply(c, a, false); // z2 in a
                        let n = blk.fc2.out_pad;
                        match &blk.skip {
                            Some(sk) => {
                                sk.apply(b, c, false); // projected skip in c
                                for k in 0..n {
                                    b[k] = (a[k] + c[k]).max(0.0);
                                }
                            }
                            None => {
                                for k in 0..n {
                                    b[k] = (a[k] + b[k]).max(0.0);
                                }
                            }
                        }
                    }
                    output.apply(b, a, false);
                    a
                }
            };
            [out[0] as f64, out[1] as f64, out[2] as f64, out[3] as f64]
        })
    }

    /// Output count sanity (the last layer must produce 4 joints).
    pub fn n_outputs(&self) -> usize {
        match &self.graph {
            Graph::Chain(l) => l.last().map_or(0, |d| d.n_out),
            Graph::Residual { output, .. } => output.n_out,
        }
    }
}
