//! Recognises an ONNX graph that is a plain MLP on poses and folds it into the native f32
//! kernels ([`FoldedNet`]), so that it runs as fast as the project's own networks and gives the
//! same bits on every CPU.
//!
//! Accepted: one chain from the pose input [N,7] to the output, each tensor feeding exactly one
//! node, of these nodes (default domain, opset ≥ 7), every operand but the chain's own tensor
//! a float32 constant (initializer or `Constant` node):
//! - `MatMul(x, W)` with W [in,out]; `Gemm(x, B, C)` with transA = 0, any transB, alpha, beta,
//!   C per output (or absent);
//! - `Add`, `Sub`, `Mul` (either operand order) and `Div(x, c)` by a per-feature or scalar
//!   constant (shapes [], [1], [n], [1,1], [1,n]);
//! - `Relu`; `Identity` and `Dropout` (an identity at inference; mask output unused).
//!
//! That covers `torch.onnx.export` of Linear/ReLU stacks with the input standardisation
//! (Sub, Div) and output de-standardisation (Mul, Add) inside the graph, and MatMul + Add
//! exports such as the upstream `iknet.onnx`. Everything between two ReLUs (or an end) is one
//! affine map, composed in f64 and rounded once to f32: the standardisations fold into the
//! first and last layers. Any other operator or topology, a non-constant or non-f32 operand,
//! a shape that is not per-feature, or non-finite weights: not folded (the caller keeps tract),
//! with the reason.
//!
//! One numerical guard: folding z = s·x + c into the first layer computes (W s) x + (W c + b)
//! instead of W z + b, which loses about log2(|s| + |c|) bits for raw pose values of order 1
//! (x, y, z in metres, a unit quaternion). A graph that divides a pose field by a tiny
//! standard deviation (a field that is constant in the training data, its std clamped to
//! 1e-6, say) would lose most of its f32 precision, so an input gain above
//! [`MAX_INPUT_GAIN`] is not folded either.
use crate::nets::inference::fold::{Affine, FoldedNet};
use std::collections::{HashMap, HashSet};
use tract_onnx::pb::{tensor_proto, AttributeProto, GraphProto, ModelProto, NodeProto};

/// Largest |s_i| + |c_i| of the input's per-field affine map z_i = s_i x_i + c_i that is
/// folded into the first layer (at most ~10 bits of f32 precision lost on raw pose values;
/// the usual pose standard deviations, 0.01–1, give gains of 1–200).
pub const MAX_INPUT_GAIN: f64 = 1024.0;

/// Why a graph is not folded (shown by `OnnxNet::fold_refusal`).
type Refusal = String;

/// A float32 constant: dims and row-major values.
struct Const {
    dims: Vec<usize>,
    values: Vec<f64>,
}

fn decode_f32(t: &tract_onnx::pb::TensorProto, what: &str) -> Result<Const, Refusal> {
    if t.data_type != tensor_proto::DataType::Float as i32 {
        return Err(format!(
            "{what} is not float32 (ONNX data type {})",
            t.data_type
        ));
    }
    if t.data_location == Some(tensor_proto::DataLocation::External as i32) || t.segment.is_some() {
        return Err(format!("{what} is stored outside the model or in segments"));
    }
    let dims: Vec<usize> = t
        .dims
        .iter()
        .map(|&d| usize::try_from(d).map_err(|_| format!("{what} has dimension {d}")))
        .collect::<Result<_, _>>()?;
    let count: usize = dims.iter().product();
    let values: Vec<f64> = if !t.raw_data.is_empty() {
        if t.raw_data.len() != 4 * count {
            return Err(format!(
                "{what} holds {} bytes for {count} values",
                t.raw_data.len()
            ));
        }
        t.raw_data
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64)
            .collect()
    } else {
        if t.float_data.len() != count {
            return Err(format!(
                "{what} holds {} values for {count}",
                t.float_data.len()
            ));
        }
        t.float_data.iter().map(|&v| v as f64).collect()
    };
    Ok(Const { dims, values })
}

/// The value of a `Constant` node, if it is a float32 one.
fn constant_node(node: &NodeProto) -> Result<Const, Refusal> {
    let what = format!(
        "Constant {}",
        node.output.first().map_or("", |s| s.as_str())
    );
    match node.attribute.as_slice() {
        [a] if a.name == "value" => match &a.t {
            Some(t) => decode_f32(t, &what),
            None => Err(format!("{what} has no tensor")),
        },
        [a] if a.name == "value_float" => Ok(Const {
            dims: vec![],
            values: vec![a.f as f64],
        }),
        [a] if a.name == "value_floats" => Ok(Const {
            dims: vec![a.floats.len()],
            values: a.floats.iter().map(|&v| v as f64).collect(),
        }),
        _ => Err(format!("{what} is not a float32 tensor")),
    }
}

/// A constant broadcast against [batch, n] along the feature axis only: n values.
fn per_feature(c: &Const, n: usize, what: &str) -> Result<Vec<f64>, Refusal> {
    let ok = match c.dims.as_slice() {
        [] => true,
        [k] => *k == 1 || *k == n,
        [1, k] => *k == 1 || *k == n,
        _ => false,
    };
    if !ok || c.values.is_empty() {
        return Err(format!(
            "{what} has shape {:?}, not per-feature for width {n}",
            c.dims
        ));
    }
    Ok(if c.values.len() == n {
        c.values.clone()
    } else {
        vec![c.values[0]; n]
    })
}

/// What one chain node does to the chain's tensor (width n).
enum Step {
    /// y = W x + b, W row-major [n_out][n].
    Linear {
        n_out: usize,
        w: Vec<f64>,
        b: Vec<f64>,
    },
    /// y_i = s_i x_i + c_i.
    ScaleShift(Vec<f64>, Vec<f64>),
    Relu,
    Pass,
}

/// Attributes of `node` must be among `allowed` (plain values, not references).
fn check_attributes(node: &NodeProto, allowed: &[&str]) -> Result<(), Refusal> {
    for a in &node.attribute {
        if !allowed.contains(&a.name.as_str()) || !a.ref_attr_name.is_empty() {
            return Err(format!(
                "{} has an unsupported attribute `{}`",
                node.op_type, a.name
            ));
        }
    }
    Ok(())
}

fn attribute<'a>(node: &'a NodeProto, name: &str) -> Option<&'a AttributeProto> {
    node.attribute.iter().find(|a| a.name == name)
}

struct Graph<'a> {
    consts: HashMap<&'a str, &'a tract_onnx::pb::TensorProto>,
    constant_nodes: HashMap<&'a str, &'a NodeProto>,
}

impl Graph<'_> {
    fn constant(&self, name: &str, what: &str) -> Result<Const, Refusal> {
        if let Some(t) = self.consts.get(name) {
            return decode_f32(t, &format!("{what} `{name}`"));
        }
        if let Some(node) = self.constant_nodes.get(name) {
            return constant_node(node);
        }
        Err(format!("{what} `{name}` is not a constant"))
    }

    /// The step of `node`, whose input `x` is the chain's tensor of width n.
    fn step(&self, node: &NodeProto, x: &str, n: usize) -> Result<Step, Refusal> {
        let op = node.op_type.as_str();
        let inputs: Vec<&str> = node.input.iter().map(|s| s.as_str()).collect();
        // The other operand of a binary node, and whether the chain's tensor comes first.
        let other = |what: &str| -> Result<(Const, bool), Refusal> {
            match inputs.as_slice() {
                [a, b] if *a == x => Ok((self.constant(b, what)?, true)),
                [a, b] if *b == x => Ok((self.constant(a, what)?, false)),
                _ => Err(format!("{op} does not take two inputs")),
            }
        };
        match op {
            "MatMul" => {
                check_attributes(node, &[])?;
                let (w, first) = other("MatMul weight")?;
                if !first {
                    return Err("MatMul multiplies the chain from the left".into());
                }
                let [k, m] = w.dims[..] else {
                    return Err(format!("MatMul weight has shape {:?}, not 2-D", w.dims));
                };
                if k != n {
                    return Err(format!(
                        "MatMul weight {:?} does not take width {n}",
                        w.dims
                    ));
                }
                let mut t = vec![0.0; m * n];
                for i in 0..n {
                    for o in 0..m {
                        t[o * n + i] = w.values[i * m + o];
                    }
                }
                Ok(Step::Linear {
                    n_out: m,
                    w: t,
                    b: vec![0.0; m],
                })
            }
            "Gemm" => {
                check_attributes(node, &["alpha", "beta", "transA", "transB"])?;
                let alpha = attribute(node, "alpha").map_or(1.0, |a| a.f as f64);
                let beta = attribute(node, "beta").map_or(1.0, |a| a.f as f64);
                let trans_a = attribute(node, "transA").map_or(0, |a| a.i);
                let trans_b = attribute(node, "transB").map_or(0, |a| a.i);
                if trans_a != 0 {
                    return Err("Gemm transposes the chain (transA)".into());
                }
                let (a, b, c) = match inputs.as_slice() {
                    [a, b] => (*a, *b, None),
                    [a, b, ""] => (*a, *b, None),
                    [a, b, c] => (*a, *b, Some(*c)),
                    _ => return Err("Gemm does not take 2 or 3 inputs".into()),
                };
                if a != x || b == x || c == Some(x) {
                    return Err("Gemm does not multiply the chain by a constant".into());
                }
                let w = self.constant(b, "Gemm weight")?;
                let (k, m, row_of) = match (w.dims.as_slice(), trans_b) {
                    (&[k, m], 0) => (k, m, false),
                    (&[m, k], _) => (k, m, true),
                    _ => return Err(format!("Gemm weight has shape {:?}, not 2-D", w.dims)),
                };
                if k != n {
                    return Err(format!("Gemm weight {:?} does not take width {n}", w.dims));
                }
                let mut t = vec![0.0; m * n];
                for o in 0..m {
                    for i in 0..n {
                        let v = if row_of {
                            w.values[o * n + i]
                        } else {
                            w.values[i * m + o]
                        };
                        t[o * n + i] = alpha * v;
                    }
                }
                let b = match c {
                    Some(c) => per_feature(&self.constant(c, "Gemm bias")?, m, "Gemm bias")?
                        .into_iter()
                        .map(|v| beta * v)
                        .collect(),
                    None => vec![0.0; m],
                };
                Ok(Step::Linear { n_out: m, w: t, b })
            }
            "Add" | "Sub" | "Mul" | "Div" => {
                check_attributes(node, &[])?;
                let (c, first) = other(&format!("{op} operand"))?;
                let v = per_feature(&c, n, &format!("{op} operand"))?;
                let (ones, zeros) = (vec![1.0; n], vec![0.0; n]);
                Ok(match (op, first) {
                    ("Add", _) => Step::ScaleShift(ones, v),
                    ("Sub", true) => Step::ScaleShift(ones, v.iter().map(|c| -c).collect()),
                    ("Sub", false) => Step::ScaleShift(vec![-1.0; n], v),
                    ("Mul", _) => Step::ScaleShift(v, zeros),
                    ("Div", true) => {
                        if v.contains(&0.0) {
                            return Err("Div divides by zero".into());
                        }
                        Step::ScaleShift(v.iter().map(|d| 1.0 / d).collect(), zeros)
                    }
                    _ => return Err("Div divides a constant by the chain".into()),
                })
            }
            "Relu" | "Identity" => {
                check_attributes(node, &[])?;
                if inputs.len() != 1 {
                    return Err(format!("{op} takes {} inputs", inputs.len()));
                }
                Ok(if op == "Relu" { Step::Relu } else { Step::Pass })
            }
            "Dropout" => {
                check_attributes(node, &["ratio", "seed", "is_test"])?;
                if attribute(node, "is_test").is_some_and(|a| a.i == 0) {
                    return Err("Dropout is in training mode (is_test = 0)".into());
                }
                // Opset 12+: (data, ratio, training_mode); only an absent training_mode is
                // certainly off.
                if inputs.len() > 2 || inputs.iter().skip(1).any(|s| *s == x) {
                    return Err("Dropout has a training_mode input".into());
                }
                Ok(Step::Pass)
            }
            _ => Err(format!("operator {op} is not part of a plain MLP")),
        }
    }
}

/// Refuses an input map z = s x + c whose folding loses too much precision (module docs).
fn check_input_gain(s: &[f64], c: &[f64]) -> Result<(), Refusal> {
    let gain = s
        .iter()
        .zip(c)
        .map(|(s, c)| s.abs() + c.abs())
        .fold(0.0, f64::max);
    if gain > MAX_INPUT_GAIN {
        return Err(format!(
            "the input standardisation has gain {gain:.3e} (> {MAX_INPUT_GAIN}): folding it \
             would lose f32 precision"
        ));
    }
    Ok(())
}

/// Folds `model` if it is a plain MLP from poses [N,7] (N symbolic or fixed) to joints; else
/// the reason it is not.
pub fn fold(model: &ModelProto) -> Result<FoldedNet, Refusal> {
    let opset = model
        .opset_import
        .iter()
        .find(|o| o.domain.is_empty() || o.domain == "ai.onnx")
        .map_or(0, |o| o.version);
    if opset < 7 {
        return Err(format!("operator set {opset} predates broadcasting (7)"));
    }
    let graph: &GraphProto = model.graph.as_ref().ok_or("the model has no graph")?;
    let consts: HashMap<&str, _> = graph
        .initializer
        .iter()
        .map(|t| (t.name.as_str(), t))
        .collect();
    let mut constant_nodes = HashMap::new();
    let mut chain_nodes = Vec::new();
    for node in &graph.node {
        if !(node.domain.is_empty() || node.domain == "ai.onnx") {
            return Err(format!(
                "operator {} of domain {} is not part of a plain MLP",
                node.op_type, node.domain
            ));
        }
        if node.op_type == "Constant" {
            for o in &node.output {
                constant_nodes.insert(o.as_str(), node);
            }
        } else {
            chain_nodes.push(node);
        }
    }
    let g = Graph {
        consts,
        constant_nodes,
    };
    let sources: Vec<&str> = graph
        .input
        .iter()
        .map(|i| i.name.as_str())
        .filter(|n| !g.consts.contains_key(n))
        .collect();
    let ([input], [output]) = (sources.as_slice(), graph.output.as_slice()) else {
        return Err("the graph does not have one input and one output".into());
    };
    let output = output.name.as_str();
    // Every use of every tensor by a chain node (a node using one twice counts twice).
    let mut uses: HashMap<&str, Vec<usize>> = HashMap::new();
    for (k, node) in chain_nodes.iter().enumerate() {
        for i in node.input.iter().filter(|s| !s.is_empty()) {
            uses.entry(i.as_str()).or_default().push(k);
        }
    }
    let mut x: &str = input;
    let mut width = 7;
    let mut visited = HashSet::new();
    let mut layers: Vec<Affine> = Vec::new();
    // The affine map since the last ReLU; `fresh` while it is still the identity.
    let mut current = Affine::identity(width);
    let mut fresh = true;
    // Until the first linear step or ReLU, the map is per field: s x + c (for the gain guard).
    let mut input_phase = true;
    let (mut s_in, mut c_in) = (vec![1.0; width], vec![0.0; width]);
    loop {
        let users = uses.get(x).map_or(&[][..], |u| u.as_slice());
        if x == output {
            if !users.is_empty() {
                return Err(format!("the output `{x}` also feeds other nodes"));
            }
            break;
        }
        let k = match users {
            [] => return Err(format!("`{x}` does not lead to the output")),
            [k] => *k,
            _ => {
                return Err(format!(
                    "`{x}` feeds {} inputs: not a single chain",
                    users.len()
                ))
            }
        };
        if !visited.insert(k) {
            return Err("the graph has a cycle".into());
        }
        let node = chain_nodes[k];
        let outputs: Vec<&str> = node.output.iter().map(|s| s.as_str()).collect();
        let next = match (node.op_type.as_str(), outputs.as_slice()) {
            (_, [y]) => *y,
            ("Dropout", [y, mask])
                if mask.is_empty() || (!uses.contains_key(mask) && *mask != output) =>
            {
                *y
            }
            _ => return Err(format!("{} has {} outputs", node.op_type, outputs.len())),
        };
        match g.step(node, x, width)? {
            Step::Linear { n_out, w, b } => {
                if input_phase {
                    check_input_gain(&s_in, &c_in)?;
                    input_phase = false;
                }
                current = current.then_linear(n_out, &w, &b);
                width = n_out;
                fresh = false;
            }
            Step::ScaleShift(s, c) => {
                if input_phase {
                    for i in 0..width {
                        s_in[i] *= s[i];
                        c_in[i] = c_in[i] * s[i] + c[i];
                    }
                }
                current = current.then_scale_shift(&s, &c);
                fresh = false;
            }
            Step::Relu => {
                // ReLU(ReLU(z)) = ReLU(z): a second one adds nothing.
                if !fresh || layers.is_empty() {
                    layers.push(std::mem::replace(&mut current, Affine::identity(width)));
                    fresh = true;
                }
                if input_phase {
                    check_input_gain(&s_in, &c_in)?;
                    input_phase = false;
                }
            }
            Step::Pass => {}
        }
        x = next;
    }
    if visited.len() != chain_nodes.len() {
        return Err(format!(
            "{} nodes are not on the chain from the input to the output",
            chain_nodes.len() - visited.len()
        ));
    }
    if input_phase {
        check_input_gain(&s_in, &c_in)?;
    }
    layers.push(current);
    if let Some(k) = layers.iter().position(|l| !l.is_finite()) {
        return Err(format!("layer {k} has non-finite weights"));
    }
    debug_assert!(layers.iter().all(|l| l.n_in() > 0 && l.n_out() > 0));
    FoldedNet::from_affine_chain(&layers).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    //! The recogniser on hand-built graphs: what folds (and computes what the graph says, by
    //! hand in f64), and what is refused, with its reason.
    use super::*;
    use crate::kinematics::Joints;
    use tract_onnx::pb::{
        attribute_proto::AttributeType, type_proto, OperatorSetIdProto, TensorProto, ValueInfoProto,
    };

    fn tensor(name: &str, dims: &[i64], values: &[f32]) -> TensorProto {
        TensorProto {
            name: name.into(),
            dims: dims.to_vec(),
            data_type: tensor_proto::DataType::Float as i32,
            float_data: values.to_vec(),
            ..Default::default()
        }
    }

    fn node(op: &str, inputs: &[&str], outputs: &[&str]) -> NodeProto {
        NodeProto {
            op_type: op.into(),
            input: inputs.iter().map(|s| s.to_string()).collect(),
            output: outputs.iter().map(|s| s.to_string()).collect(),
            ..Default::default()
        }
    }

    fn float_attr(name: &str, f: f32) -> AttributeProto {
        AttributeProto {
            name: name.into(),
            r#type: AttributeType::Float as i32,
            f,
            ..Default::default()
        }
    }

    fn int_attr(name: &str, i: i64) -> AttributeProto {
        AttributeProto {
            name: name.into(),
            r#type: AttributeType::Int as i32,
            i,
            ..Default::default()
        }
    }

    fn value(name: &str) -> ValueInfoProto {
        ValueInfoProto {
            name: name.into(),
            r#type: Some(tract_onnx::pb::TypeProto {
                value: Some(type_proto::Value::TensorType(type_proto::Tensor {
                    elem_type: tensor_proto::DataType::Float as i32,
                    shape: None,
                })),
                ..Default::default()
            }),
            ..Default::default()
        }
    }

    fn model(nodes: Vec<NodeProto>, inits: Vec<TensorProto>, output: &str) -> ModelProto {
        ModelProto {
            ir_version: 8,
            opset_import: vec![OperatorSetIdProto {
                domain: String::new(),
                version: 13,
            }],
            graph: Some(GraphProto {
                node: nodes,
                initializer: inits,
                input: vec![value("pose")],
                output: vec![value(output)],
                ..Default::default()
            }),
            ..Default::default()
        }
    }

    /// Deterministic weights in ±0.5.
    fn weights(n: usize, seed: usize) -> Vec<f32> {
        (0..n)
            .map(|k| (((k * 37 + seed * 101) % 97) as f32 / 97.0) - 0.5)
            .collect()
    }

    const POSES: [[f64; 7]; 3] = [
        [0.2, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0],
        [0.1, -0.2, 0.3, 0.5, -0.5, 0.5, 0.5],
        [-0.3, 0.25, 0.05, 0.1, 0.2, -0.3, 0.927],
    ];

    fn folded_rows(net: &FoldedNet) -> Vec<Joints> {
        let mut out = Vec::new();
        net.predict_joints_into(&POSES, &mut out);
        out
    }

    /// Sub(mean), Div(std), Gemm(transB=1, alpha, beta) → 5, Relu, Relu, MatMul → 3, Add,
    /// Mul(y_std), Add(y_mean): the hand computation in f64 must match to f32 rounding.
    fn torch_like(alpha: f32, beta: f32) -> ModelProto {
        let mut gemm = node("Gemm", &["z", "W1", "b1"], &["h"]);
        gemm.attribute = vec![
            float_attr("alpha", alpha),
            float_attr("beta", beta),
            int_attr("transB", 1),
        ];
        model(
            vec![
                node("Sub", &["pose", "mean"], &["c"]),
                node("Div", &["c", "std"], &["z"]),
                gemm,
                node("Relu", &["h"], &["r"]),
                node("Relu", &["r"], &["r2"]),
                node("MatMul", &["r2", "W2"], &["m"]),
                node("Add", &["m", "b2"], &["o"]),
                node("Mul", &["o", "ys"], &["s"]),
                node("Add", &["ym", "s"], &["joints"]),
            ],
            vec![
                tensor("mean", &[7], &[0.1, 0.0, 0.2, 0.0, 0.3, 0.0, 0.8]),
                tensor("std", &[1, 7], &[0.1, 0.2, 0.1, 0.3, 0.25, 0.3, 0.15]),
                tensor("W1", &[5, 7], &weights(35, 1)),
                tensor("b1", &[5], &weights(5, 2)),
                tensor("W2", &[5, 3], &weights(15, 3)),
                tensor("b2", &[3], &weights(3, 4)),
                tensor("ys", &[3], &[1.5, 0.5, 2.0]),
                tensor("ym", &[], &[0.25]),
            ],
            "joints",
        )
    }

    fn torch_like_by_hand(p: &[f64; 7], alpha: f64, beta: f64) -> Vec<f64> {
        let g = |name: &str| -> Vec<f64> {
            let m = torch_like(1.0, 1.0);
            let t = m
                .graph
                .unwrap()
                .initializer
                .into_iter()
                .find(|t| t.name == name)
                .unwrap();
            t.float_data.iter().map(|&v| v as f64).collect()
        };
        let (mean, std, w1, b1, w2, b2, ys) = (
            g("mean"),
            g("std"),
            g("W1"),
            g("b1"),
            g("W2"),
            g("b2"),
            g("ys"),
        );
        let z: Vec<f64> = (0..7)
            .map(|i| ((p[i] as f32 as f64) - mean[i]) / std[i])
            .collect();
        let h: Vec<f64> = (0..5)
            .map(|o| {
                let s: f64 = (0..7).map(|i| z[i] * w1[o * 7 + i]).sum();
                (alpha * s + beta * b1[o]).max(0.0)
            })
            .collect();
        (0..3)
            .map(|o| {
                let s: f64 = (0..5).map(|i| h[i] * w2[i * 3 + o]).sum::<f64>() + b2[o];
                s * ys[o] + 0.25
            })
            .collect()
    }

    #[test]
    fn a_torch_like_chain_folds_and_computes_the_graph() {
        for (alpha, beta) in [(1.0, 1.0), (0.5, -2.0)] {
            let net = fold(&torch_like(alpha, beta)).unwrap();
            assert_eq!(net.n_outputs(), 3);
            for (p, q) in POSES.iter().zip(folded_rows(&net)) {
                let want = torch_like_by_hand(p, alpha as f64, beta as f64);
                assert_eq!(q.len(), 3);
                for (a, b) in q.iter().zip(&want) {
                    assert!((a - b).abs() <= 1e-5 * (1.0 + b.abs()), "{a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn identity_dropout_constants_and_a_final_relu_fold() {
        let mut constant = node("Constant", &[], &["k"]);
        constant.attribute = vec![AttributeProto {
            name: "value".into(),
            r#type: AttributeType::Tensor as i32,
            t: Some(tensor("kv", &[1, 2], &[2.0, -1.0])),
            ..Default::default()
        }];
        let m = model(
            vec![
                node("Identity", &["pose"], &["a"]),
                node("MatMul", &["a", "W"], &["b"]),
                node("Dropout", &["b"], &["c"]),
                constant,
                node("Mul", &["k", "c"], &["d"]),
                node("Relu", &["d"], &["joints"]),
            ],
            vec![tensor("W", &[7, 2], &weights(14, 5))],
            "joints",
        );
        let net = fold(&m).unwrap();
        let w = weights(14, 5);
        for (p, q) in POSES.iter().zip(folded_rows(&net)) {
            for (o, k) in [2.0, -1.0].into_iter().enumerate() {
                let s: f64 = (0..7).map(|i| p[i] * w[i * 2 + o] as f64).sum();
                let want = (k * s).max(0.0);
                assert!((q[o] - want).abs() <= 1e-6, "{} vs {want}", q[o]);
            }
        }
    }

    fn refusal(m: &ModelProto) -> String {
        match fold(m) {
            Ok(_) => panic!("folded a graph that is not a plain MLP"),
            Err(why) => why,
        }
    }

    /// The torch-like graph with node `k` replaced.
    fn with_node(k: usize, n: NodeProto) -> ModelProto {
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().node[k] = n;
        m
    }

    #[test]
    fn other_operators_attributes_and_operands_are_refused() {
        assert!(refusal(&with_node(3, node("Sigmoid", &["h"], &["r"]))).contains("Sigmoid"));
        let mut custom = node("Relu", &["h"], &["r"]);
        custom.domain = "com.example".into();
        assert!(refusal(&with_node(3, custom)).contains("com.example"));
        let mut gemm = node("Gemm", &["z", "W1", "b1"], &["h"]);
        gemm.attribute = vec![int_attr("transA", 1)];
        assert!(refusal(&with_node(2, gemm)).contains("transA"));
        let mut relu = node("Relu", &["h"], &["r"]);
        relu.attribute = vec![float_attr("alpha", 0.1)];
        assert!(refusal(&with_node(3, relu)).contains("attribute `alpha`"));
        // A Dropout whose training_mode is an input may be on.
        let dropout = node("Dropout", &["r", "", "train"], &["r2"]);
        assert!(refusal(&with_node(4, dropout)).contains("training_mode"));
        // Dividing a constant by the chain is not affine.
        assert!(refusal(&with_node(1, node("Div", &["std", "c"], &["z"]))).contains("Div"));
        // A weight computed from the chain (here the chain itself) is not a constant.
        let m = with_node(5, node("MatMul", &["r2", "r2"], &["m"]));
        assert!(refusal(&m).contains("feeds 2 inputs"), "{}", refusal(&m));
        let m = with_node(5, node("MatMul", &["r2", "nowhere"], &["m"]));
        assert!(refusal(&m).contains("not a constant"));
        // A per-pose (not per-feature) constant.
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().initializer[1] = tensor("std", &[2, 7], &[0.5; 14]);
        assert!(refusal(&m).contains("not per-feature"));
        // Weights of the wrong width, or not float32.
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().initializer[2] = tensor("W1", &[5, 6], &[0.5; 30]);
        assert!(refusal(&m).contains("does not take width 7"));
        let mut m = torch_like(1.0, 1.0);
        let w = &mut m.graph.as_mut().unwrap().initializer[2];
        w.data_type = tensor_proto::DataType::Double as i32;
        w.double_data = vec![0.5; 35];
        w.float_data.clear();
        assert!(refusal(&m).contains("not float32"));
        // Non-finite weights.
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().initializer[3] = tensor("b1", &[5], &[f32::NAN; 5]);
        assert!(refusal(&m).contains("non-finite"));
    }

    #[test]
    fn graphs_that_are_not_one_chain_are_refused() {
        // A residual: the first layer's output feeds the ReLU and an Add.
        let m = with_node(4, node("Add", &["r", "h"], &["r2"]));
        assert!(
            refusal(&m).contains("`h` feeds 2 inputs"),
            "{}",
            refusal(&m)
        );
        // A node off the chain (its output unused).
        let mut m = torch_like(1.0, 1.0);
        m.graph
            .as_mut()
            .unwrap()
            .node
            .push(node("Relu", &["mean"], &["unused"]));
        assert!(refusal(&m).contains("not on the chain"), "{}", refusal(&m));
        // The output also feeds another node.
        let mut m = torch_like(1.0, 1.0);
        m.graph
            .as_mut()
            .unwrap()
            .node
            .push(node("Relu", &["joints"], &["again"]));
        assert!(refusal(&m).contains("also feeds"));
        // An opset without broadcasting.
        let mut m = torch_like(1.0, 1.0);
        m.opset_import[0].version = 6;
        assert!(refusal(&m).contains("operator set 6"));
    }

    #[test]
    fn an_ill_conditioned_input_standardisation_is_not_folded() {
        // A field that was constant in the training data: its std clamped to 1e-6.
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().initializer[1] =
            tensor("std", &[7], &[0.1, 0.2, 0.1, 0.3, 0.25, 0.3, 1e-6]);
        assert!(refusal(&m).contains("gain"), "{}", refusal(&m));
        // Common scales fold: std 0.01 with mean 0.8 is a gain of 180.
        let mut m = torch_like(1.0, 1.0);
        m.graph.as_mut().unwrap().initializer[1] =
            tensor("std", &[7], &[0.01, 0.2, 0.1, 0.3, 0.25, 0.3, 0.01]);
        assert!(fold(&m).is_ok());
    }
}
