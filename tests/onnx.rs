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
    assert!(solver.inference_path().contains("tract"));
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
}
