//! TorchScript models with any joint count: a traced affine map pose → 6 joints (as a UR5
//! model would answer) runs through the registry on the UR5, its Jacobian is the map's matrix,
//! and the same file on a robot with another joint count is refused naming both counts.
use iknet_bench::error::Error;
use iknet_bench::kinematics::{ArmChain, SideJoints, ToolFrame};
use iknet_bench::robot::registry::shipped;
use iknet_bench::solvers::registry::resolve;
use std::path::Path;
use tch::{CModule, Kind, Tensor};

const JOINTS: usize = 6;

/// W[i][j] = (i + 1)(j + 1) / 100 − j / 50, b[j] = j / 10: joints = pose · W + b.
fn w(i: usize, j: usize) -> f64 {
    ((i + 1) * (j + 1)) as f64 / 100.0 - j as f64 / 50.0
}

fn chain(robot: &str) -> ArmChain {
    let r = shipped(robot).unwrap();
    let model = iknet_bench::robot::load_urdf(&r.urdf_path()).unwrap();
    let tool = ToolFrame::Link(r.tool_link.into());
    ArmChain::new(&model, &tool, SideJoints { opening: 0.0 }).unwrap()
}

/// Traces the affine map and saves it as TorchScript.
fn save_affine(path: &Path) {
    let weights: Vec<f32> = (0..7)
        .flat_map(|i| (0..JOINTS).map(move |j| w(i, j) as f32))
        .collect();
    let bias: Vec<f32> = (0..JOINTS).map(|j| j as f32 / 10.0).collect();
    let wt = Tensor::from_slice(&weights).view([7, JOINTS as i64]);
    let bt = Tensor::from_slice(&bias);
    let example = Tensor::zeros([1, 7], (Kind::Float, tch::Device::Cpu));
    let module = CModule::create_by_tracing("Affine", "forward", &[example], &mut |x| {
        vec![x[0].matmul(&wt) + &bt]
    })
    .unwrap();
    module.save(path).unwrap();
}

#[test]
fn a_six_joint_torchscript_model_answers_the_ur5_with_its_jacobian() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("affine6.pt");
    save_affine(&path);
    let spec = path.to_str().unwrap();
    let solver = resolve(spec, &chain("ur5")).unwrap();
    let poses = [
        [0.3, -0.1, 0.4, 0.0, 0.0, 0.0, 1.0],
        [-0.2, 0.5, 0.1, 0.5, 0.5, 0.5, 0.5],
    ];
    let sols = solver.solve_raw(&poses).unwrap();
    for (p, s) in poses.iter().zip(&sols) {
        assert_eq!(s.joints.len(), JOINTS);
        for j in 0..JOINTS {
            let want = j as f64 / 10.0 + (0..7).map(|i| p[i] * w(i, j)).sum::<f64>();
            assert!((s.joints[j] - want).abs() < 1e-5, "{s:?}");
        }
    }
    // d joint_j / d pose_i = W[i][j], row-major [pose][joint][input].
    let jac = solver.jacobian(&poses).unwrap().unwrap();
    assert_eq!(jac.len(), poses.len() * JOINTS * 7);
    for (k, v) in jac.iter().enumerate() {
        let (j, i) = ((k / 7) % JOINTS, k % 7);
        assert!((v - w(i, j)).abs() < 1e-6, "d q{j} / d x{i} = {v}");
    }
    for robot in ["omx", "panda"] {
        let e = resolve(spec, &chain(robot)).err().unwrap();
        assert!(matches!(e, Error::ModelFile { .. }), "{e:?}");
        let text = e.to_string();
        let dof = chain(robot).dof();
        assert!(
            text.contains(&format!("answers 6 joints per pose; this robot has {dof}"))
                && text.contains(spec),
            "{text}"
        );
    }
}
