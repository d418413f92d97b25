//! ONNX solvers (tract): the tiny fixtures of tests/fixtures/onnx (made by make_fixtures.py)
//! against the hand-computed affine map, typed errors naming the file for bad models, and the
//! upstream `iknet.onnx` against the same network's `.pth` weights.
use iknet_bench::datasets::generate;
use iknet_bench::error::Error;
use iknet_bench::kinematics::ArmChain;
use iknet_bench::nets::import::onnx::{Batching, OnnxNet};
use iknet_bench::nets::PoseToJoints;
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::registry::resolve;
use std::path::{Path, PathBuf};

fn chain() -> ArmChain {
    ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap()
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/onnx")
        .join(name)
}

/// The fixtures' map: joints_j = Σ_i pose_i · (i+1)(j+1)/100 + j/10, for `n` joints.
fn affine_by_hand_n(p: &[f64; 7], n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| {
            j as f64 / 10.0
                + p.iter()
                    .enumerate()
                    .map(|(i, v)| v * ((i + 1) * (j + 1)) as f64 / 100.0)
                    .sum::<f64>()
        })
        .collect()
}

fn affine_by_hand(p: &[f64; 7]) -> Vec<f64> {
    affine_by_hand_n(p, 4)
}

/// A shipped robot's chain, as `--robot NAME` builds it.
fn shipped_chain(name: &str) -> ArmChain {
    let r = iknet_bench::robot::registry::shipped(name).unwrap();
    let model = iknet_bench::robot::load_urdf(&r.urdf_path()).unwrap();
    let tool = iknet_bench::kinematics::ToolFrame::Link(r.tool_link.into());
    ArmChain::new(
        &model,
        &tool,
        iknet_bench::kinematics::SideJoints { opening: 0.0 },
    )
    .unwrap()
}

fn poses() -> Vec<[f64; 7]> {
    generate(&chain(), 37, 5).iter().map(|r| r.pose).collect()
}

#[test]
fn affine_fixture_matches_the_hand_computed_map_batched_and_pose_by_pose() {
    let poses = poses();
    for (file, batching) in [
        ("affine.onnx", Batching::Symbolic),
        // Exported for one pose ([7] → [4]), but its graph takes a batch: re-typed to [N,7].
        ("affine_single.onnx", Batching::Symbolic),
    ] {
        let net = OnnxNet::load(&fixture(file)).unwrap();
        assert_eq!(net.batching(), batching, "{file}");
        let got = net.predict(&poses).unwrap();
        assert_eq!(got.len(), poses.len());
        for (p, q) in poses.iter().zip(&got) {
            let want = affine_by_hand(p);
            for j in 0..4 {
                assert!((q[j] - want[j]).abs() < 1e-5, "{file}: {q:?} vs {want:?}");
            }
        }
        assert!(net.predict(&[]).unwrap().is_empty());
    }
    // Through the registry, by extension, as every subcommand resolves it.
    let solver = resolve(fixture("affine.onnx").to_str().unwrap(), &chain()).unwrap();
    assert_eq!(solver.name(), "affine");
    // MatMul + Add is an MLP without hidden layers: folded into the native kernels.
    assert!(solver.inference_path().ends_with("from ONNX"));
    assert!(solver.jacobian(&poses[..1]).is_none());
    let sols = solver.solve_raw(&poses[..3]).unwrap();
    assert!((sols[2].joints[3] - affine_by_hand(&poses[2])[3]).abs() < 1e-5);
}

#[test]
fn models_for_six_and_seven_joints_answer_the_ur5_and_the_panda() {
    let poses = poses();
    for (file, robot, joints) in [
        ("affine6.onnx", "ur5", 6),
        ("affine7_batch4.onnx", "panda", 7),
    ] {
        let net = OnnxNet::load(&fixture(file)).unwrap();
        assert_eq!(net.outputs(), joints, "{file}");
        // Folded, whatever batch the file was exported for (its rows are independent).
        assert!(net.is_folded(), "{file}: {:?}", net.fold_refusal());
        // Through the registry, checked against the robot's joint count.
        let solver = resolve(fixture(file).to_str().unwrap(), &shipped_chain(robot)).unwrap();
        // 37 poses: more than one fixed batch, the last one padded.
        let sols = solver.solve_raw(&poses).unwrap();
        assert_eq!(sols.len(), poses.len());
        for (p, s) in poses.iter().zip(&sols) {
            let want = affine_by_hand_n(p, joints);
            assert_eq!(s.joints.len(), joints, "{file}");
            for j in 0..joints {
                assert!(
                    (s.joints[j] - want[j]).abs() < 1e-5,
                    "{file}: {s:?} vs {want:?}"
                );
            }
        }
        // The same model on a robot with another joint count is refused, naming both counts.
        let e = resolve(fixture(file).to_str().unwrap(), &chain())
            .err()
            .unwrap();
        let text = e.to_string();
        assert!(matches!(e, Error::ModelFile { .. }), "{e:?}");
        assert!(
            text.contains(&format!(
                "answers {joints} joints per pose; this robot has 4"
            )),
            "{text}"
        );
    }
}

fn load_error(path: &Path) -> String {
    let e = resolve(path.to_str().unwrap(), &chain())
        .err()
        .expect("a bad ONNX model must not load");
    assert!(matches!(e, Error::ModelFile { .. }), "{e:?}");
    let text = e.to_string();
    assert!(text.contains(&path.display().to_string()), "{text}");
    text
}

#[test]
fn bad_onnx_models_give_a_typed_error_naming_the_file() {
    let wrong = load_error(&fixture("wrong_shape.onnx"));
    assert!(
        wrong.contains(
            "answers 3 joints per pose; this robot has 4 (joint1, joint2, joint3, joint4)"
        ),
        "{wrong}"
    );
    let too_many = load_error(&fixture("too_many_joints.onnx"));
    assert!(
        too_many.contains("expected poses [N,7] to joints [N,J] with 1 to 8 joints"),
        "{too_many}"
    );
    let unsupported = load_error(&fixture("unsupported_op.onnx"));
    assert!(unsupported.contains("Frobnicate"), "{unsupported}");
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.onnx");
    std::fs::write(&junk, b"\x00\x01 definitely not a protobuf \xff\xfe\x17").unwrap();
    let text = load_error(&junk);
    assert!(text.contains("not a readable ONNX model"), "{text}");
    let missing = dir.path().join("missing.onnx");
    assert!(resolve(missing.to_str().unwrap(), &chain()).is_err());
}

#[test]
fn upstream_onnx_reproduces_the_pth_network() {
    let Some(dir) = iknet_bench::util::reference::upstream_for_test(
        "upstream_onnx_reproduces_the_pth_network",
        "iknet.onnx",
    ) else {
        return;
    };
    let chain = chain();
    let onnx = resolve(dir.join("iknet.onnx").to_str().unwrap(), &chain).unwrap();
    let pth = resolve(dir.join("iknet.pth").to_str().unwrap(), &chain).unwrap();
    let poses: Vec<[f64; 7]> = generate(&chain, 2000, 11).iter().map(|r| r.pose).collect();
    let (a, b) = (
        onnx.solve_raw(&poses).unwrap(),
        pth.solve_raw(&poses).unwrap(),
    );
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(x, y)| (0..4).map(move |j| (x.joints[j] - y.joints[j]).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst <= 1e-4, "largest joint difference {worst} rad");
    // The nets differ from each other, not only from zero: a real comparison.
    assert!(a[0].joints != a[1].joints);
    // A MatMul + Add + Relu chain exported for one pose: folded. Nothing to fold into its
    // weights, and both runtimes sum each output as an FMA chain in input order, so they agree
    // far inside TOL (to the bit on the AVX-512 machine this was written on).
    assert!(onnx.inference_path().ends_with("from ONNX"));
    let net = OnnxNet::load(&dir.join("iknet.onnx")).unwrap();
    assert!(net.is_folded(), "{:?}", net.fold_refusal());
    let (folded, tract) = (
        rows(&net.predict(&poses).unwrap()),
        rows(&net.predict_tract(&poses).unwrap()),
    );
    let (abs, rel) = worst_diff(&folded, &tract);
    eprintln!("upstream iknet.onnx: folded vs tract {abs:e} rad ({rel:e} relative)");
    assert!(rel <= TOL, "folded vs tract {rel:e}");
}

/// A float32 ONNX constant as a rows × cols matrix (rank 0 → 1 × 1, rank 1 [n] → 1 × n).
#[derive(Clone)]
struct Mat {
    rows: usize,
    cols: usize,
    v: Vec<f64>,
}

impl Mat {
    fn at(&self, r: usize, c: usize) -> f64 {
        // Broadcasting: a dimension of 1 repeats.
        let r = if self.rows == 1 { 0 } else { r };
        let c = if self.cols == 1 { 0 } else { c };
        self.v[r * self.cols + c]
    }
}

fn decode(t: &tract_onnx::pb::TensorProto) -> Mat {
    assert_eq!(t.data_type, 1, "{}: float32 only", t.name);
    let v: Vec<f64> = if t.raw_data.is_empty() {
        t.float_data.iter().map(|&x| x as f64).collect()
    } else {
        t.raw_data
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()) as f64)
            .collect()
    };
    let (rows, cols) = match t.dims.as_slice() {
        [] => (1, 1),
        [n] => (1, *n as usize),
        [r, c] => (*r as usize, *c as usize),
        d => panic!("{}: rank {} constant", t.name, d.len()),
    };
    assert_eq!(v.len(), rows * cols);
    Mat { rows, cols, v }
}

/// The graph of `file` evaluated in f64, node by node in file order, for the operators the
/// fixtures use (no folding, no f32 rounding past the stored weights): the truth that tract
/// and the folded net are both measured against.
fn reference_f64(file: &Path, poses: &[[f64; 7]]) -> Vec<Vec<f64>> {
    use tract_onnx::prelude::Framework;
    let model = tract_onnx::onnx().proto_model_for_path(file).unwrap();
    let graph = model.graph.unwrap();
    let mut values: std::collections::HashMap<String, Mat> = graph
        .initializer
        .iter()
        .map(|t| (t.name.clone(), decode(t)))
        .collect();
    let pose_values = poses
        .iter()
        .flat_map(|p| p.iter().map(|&v| v as f32 as f64))
        .collect();
    values.insert(
        graph.input[0].name.clone(),
        Mat {
            rows: poses.len(),
            cols: 7,
            v: pose_values,
        },
    );
    let attr = |n: &tract_onnx::pb::NodeProto, name: &str| {
        n.attribute.iter().find(|a| a.name == name).cloned()
    };
    for node in &graph.node {
        let arg = |k: usize| values[&node.input[k]].clone();
        let map2 = |a: &Mat, b: &Mat, f: fn(f64, f64) -> f64| {
            let (rows, cols) = (a.rows.max(b.rows), a.cols.max(b.cols));
            let v = (0..rows * cols)
                .map(|k| f(a.at(k / cols, k % cols), b.at(k / cols, k % cols)))
                .collect();
            Mat { rows, cols, v }
        };
        let map1 = |a: Mat, f: fn(f64) -> f64| Mat {
            v: a.v.iter().map(|&x| f(x)).collect(),
            ..a
        };
        let matmul = |a: &Mat, b: &Mat, trans_b: bool| {
            let (k, m) = if trans_b {
                (b.cols, b.rows)
            } else {
                (b.rows, b.cols)
            };
            assert_eq!(a.cols, k);
            let mut v = vec![0.0; a.rows * m];
            for r in 0..a.rows {
                for o in 0..m {
                    v[r * m + o] = (0..k)
                        .map(|i| a.at(r, i) * if trans_b { b.at(o, i) } else { b.at(i, o) })
                        .sum();
                }
            }
            Mat {
                rows: a.rows,
                cols: m,
                v,
            }
        };
        let out = match node.op_type.as_str() {
            "Constant" => decode(attr(node, "value").unwrap().t.as_ref().unwrap()),
            "Add" => map2(&arg(0), &arg(1), |a, b| a + b),
            "Sub" => map2(&arg(0), &arg(1), |a, b| a - b),
            "Mul" => map2(&arg(0), &arg(1), |a, b| a * b),
            "Div" => map2(&arg(0), &arg(1), |a, b| a / b),
            "Relu" => map1(arg(0), |x| x.max(0.0)),
            "Tanh" => map1(arg(0), f64::tanh),
            "Identity" | "Dropout" => arg(0),
            "MatMul" => matmul(&arg(0), &arg(1), false),
            "Gemm" => {
                let f = |name, default| attr(node, name).map_or(default, |a| a.f as f64);
                let trans_b = attr(node, "transB").is_some_and(|a| a.i != 0);
                assert!(attr(node, "transA").is_none_or(|a| a.i == 0));
                let (alpha, beta) = (f("alpha", 1.0), f("beta", 1.0));
                let ab = matmul(&arg(0), &arg(1), trans_b);
                let c = map1(arg(2), |x| x);
                let v = (0..ab.v.len())
                    .map(|k| alpha * ab.v[k] + beta * c.at(k / ab.cols, k % ab.cols))
                    .collect();
                Mat { v, ..ab }
            }
            op => panic!("reference_f64: operator {op} not implemented"),
        };
        values.insert(node.output[0].clone(), out);
    }
    let y = &values[&graph.output[0].name];
    (0..y.rows)
        .map(|r| (0..y.cols).map(|c| y.at(r, c)).collect())
        .collect()
}

/// `n` poses spread beyond any one arm's workspace: positions in a 0.8 m box, uniformly
/// random unit quaternions (qw ≥ 0).
fn random_poses(n: usize, seed: u64) -> Vec<[f64; 7]> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut q: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-9);
            let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
            q.iter_mut().for_each(|v| *v *= sign / norm);
            [
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.1..0.7),
                q[0],
                q[1],
                q[2],
                q[3],
            ]
        })
        .collect()
}

/// Largest |a − b| and the largest |a − b| / (1 + |b|) over every joint of every pose.
fn worst_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let mut abs = 0.0f64;
    let mut rel = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.len(), y.len());
        for (u, v) in x.iter().zip(y) {
            abs = abs.max((u - v).abs());
            rel = rel.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    (abs, rel)
}

fn rows(joints: &[iknet_bench::kinematics::Joints]) -> Vec<Vec<f64>> {
    joints.iter().map(|q| q.iter().copied().collect()).collect()
}

/// 1,000 reachable poses of `chain` and 1,000 random ones.
fn test_poses(chain: &ArmChain) -> Vec<[f64; 7]> {
    let mut poses: Vec<[f64; 7]> = generate(chain, 1000, 3).iter().map(|r| r.pose).collect();
    poses.extend(random_poses(1000, 4));
    poses
}

/// Agreement in f32 arithmetic: |a − b| ≤ TOL · (1 + |b|). Both runtimes round every sum to
/// f32 (unit roundoff 6e-8) in their own order, and folding the standardisations rounds the
/// weights once more; on these 7 → 32 → 32 → J nets each stays within 4e-7 (1 + |y|) of the
/// graph evaluated in f64 (measured: tract 2.2e-7, folded 2.3e-7 relative; folded vs tract at
/// most 3.3e-7), so 1e-6 leaves a margin of 3 while catching any misread weight, bias or
/// standardisation (each of which moves outputs by 1e-3 or more).
const TOL: f64 = 1e-6;

#[test]
fn plain_mlp_fixtures_fold_into_the_native_kernels_and_match_tract() {
    for (file, chain, joints) in [
        // As torch.onnx.export writes examples/export_onnx.py's model: Sub, Div, Gemm, Relu, ...
        ("mlp_std.onnx", chain(), 4),
        // MatMul + Add layers, Constant-node statistics, a Dropout, 6 joints.
        ("mlp6_matmul.onnx", shipped_chain("ur5"), 6),
    ] {
        let path = fixture(file);
        let net = OnnxNet::load(&path).unwrap();
        assert!(net.is_folded(), "{file}: {:?}", net.fold_refusal());
        assert_eq!(net.fold_refusal(), None);
        assert_eq!(net.outputs(), joints);
        let kernel = iknet_bench::nets::inference::gemm::kernel_name();
        assert_eq!(
            net.inference_path(),
            format!("folded f32 ({kernel}) from ONNX")
        );
        let poses = test_poses(&chain);
        let folded = rows(&net.predict(&poses).unwrap());
        let tract = rows(&net.predict_tract(&poses).unwrap());
        let truth = reference_f64(&path, &poses);
        assert!(folded.iter().all(|q| q.len() == joints));
        let (_, vs_tract) = worst_diff(&folded, &tract);
        let (_, folded_err) = worst_diff(&folded, &truth);
        let (_, tract_err) = worst_diff(&tract, &truth);
        assert!(vs_tract <= TOL, "{file}: folded vs tract {vs_tract:e}");
        assert!(folded_err <= TOL, "{file}: folded vs f64 {folded_err:e}");
        // Folding costs no accuracy: against the exact evaluation, the folded net is as close
        // as tract (within f32 noise).
        assert!(
            folded_err <= 2.0 * tract_err + 6e-8,
            "{file}: folded {folded_err:e} vs tract {tract_err:e} from the f64 truth"
        );
        // The nets compute something: outputs vary from pose to pose.
        assert!(folded[0] != folded[1]);
        // Any batch split gives the same bits (single poses, GEMM tile and chunk remainders).
        for n in [1, 13, 97] {
            assert_eq!(
                rows(&net.predict(&poses[..n]).unwrap()),
                folded[..n],
                "{file}"
            );
        }
        let one = net.predict(&poses[1234..1235]).unwrap();
        assert_eq!(rows(&one)[0], folded[1234]);
        // Non-finite poses are still refused.
        let mut bad = poses[0];
        bad[2] = f64::NAN;
        assert!(net.predict(&[bad]).is_err());
        // Through the registry, as the bench resolves it (and records the inference path).
        let solver = resolve(path.to_str().unwrap(), &chain).unwrap();
        assert!(solver.inference_path().ends_with("from ONNX"));
        let sols = solver.solve_raw(&poses[..50]).unwrap();
        for (s, q) in sols.iter().zip(&folded) {
            assert_eq!(s.joints.iter().copied().collect::<Vec<_>>(), *q);
        }
        // Folding turned off: tract again, same answers as `predict_tract`.
        let tract_net = OnnxNet::load(&path).unwrap().without_folding();
        assert!(!tract_net.is_folded());
        assert!(tract_net.inference_path().starts_with("tract"));
        assert_eq!(rows(&tract_net.predict(&poses).unwrap()), tract);
    }
}

#[test]
fn graphs_that_are_not_plain_relu_mlps_stay_on_tract() {
    let path = fixture("mlp_tanh.onnx");
    let net = OnnxNet::load(&path).unwrap();
    assert!(!net.is_folded());
    let why = net.fold_refusal().unwrap();
    assert!(why.contains("Tanh"), "{why}");
    assert_eq!(net.inference_path(), "tract ONNX f32 (batched)");
    let poses = test_poses(&chain());
    let got = rows(&net.predict(&poses).unwrap());
    assert_eq!(got, rows(&net.predict_tract(&poses).unwrap()));
    let (_, err) = worst_diff(&got, &reference_f64(&path, &poses));
    assert!(err <= TOL, "tract vs f64 {err:e}");
    let solver = resolve(path.to_str().unwrap(), &chain()).unwrap();
    assert!(solver.inference_path().starts_with("tract"));
}
