//! Shared test helpers.
#![allow(dead_code)]
use std::path::PathBuf;

/// The reference folder when `what` (a path inside it) exists; else a printed notice and None
/// for outside users, and a failure under CI (see `iknet_bench::util::reference`).
pub fn shared_reference(test: &str, what: &str) -> Option<PathBuf> {
    iknet_bench::util::reference::reference_for_test(test, what)
}

pub fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_iknet-bench"))
}

/// Runs the binary with `args`: whether it succeeded, and its stdout followed by its stderr.
pub fn run(args: &[&str]) -> (bool, String) {
    let out = bin().args(args).output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

/// A static scene without obstacles whose arm starts (and is held) at `q`; the target is unused.
pub fn obstacle_free_scene(
    q: impl Into<iknet_bench::kinematics::Joints>,
) -> iknet_bench::sim::Scene {
    use nalgebra::{UnitQuaternion, Vector3};
    iknet_bench::sim::Scene {
        suite: iknet_bench::sim::Suite::Static,
        seed: 0,
        index: 0,
        start: q.into(),
        target: iknet_bench::kinematics::Pose {
            position: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        },
        obstacles: vec![],
        certificate: Default::default(),
    }
}

/// A static, uncertified scene from `start` to the pose FK(`goal`) among `obstacles` (the
/// hand-built scenes of the simulator, certificate and metric tests).
pub fn static_scene(
    chain: &iknet_bench::kinematics::ArmChain,
    start: iknet_bench::kinematics::Joints,
    goal: iknet_bench::kinematics::Joints,
    obstacles: Vec<iknet_bench::sim::Obstacle>,
) -> iknet_bench::sim::Scene {
    iknet_bench::sim::Scene {
        suite: iknet_bench::sim::Suite::Static,
        seed: 0,
        index: 0,
        start,
        target: chain.fk(&goal),
        obstacles,
        certificate: iknet_bench::sim::Certificate::uncertified(),
    }
}

/// The exact analytic solver with a fixed joint offset added to every answer: a solver whose IK
/// error is scripted (the refine and metric tests' inaccurate seed).
pub struct OffsetIk(
    pub iknet_bench::solvers::AnalyticIk,
    pub iknet_bench::kinematics::Joints,
);

impl iknet_bench::solvers::IkSolver for OffsetIk {
    fn name(&self) -> String {
        "offset".into()
    }
    fn solve_batch(
        &self,
        poses: &[iknet_bench::kinematics::Pose],
    ) -> iknet_bench::Result<Vec<iknet_bench::solvers::IkSolution>> {
        Ok(self
            .0
            .solve_batch(poses)?
            .into_iter()
            .map(|s| iknet_bench::solvers::IkSolution {
                joints: s.joints.zip_map(&self.1, |a, b| a + b),
                status: s.status,
            })
            .collect())
    }
}

/// The simulation context of a shipped robot, built as `--robot NAME` builds it.
pub fn shipped_context(name: &str) -> iknet_bench::sim::SimContext {
    let r = iknet_bench::robot::registry::shipped(name).expect("a shipped robot");
    let model = iknet_bench::robot::load_urdf(&r.urdf_path()).unwrap();
    let tool = iknet_bench::kinematics::ToolFrame::Link(r.tool_link.into());
    iknet_bench::sim::SimContext::with_tool(model, &tool, None).unwrap()
}

/// The obstacles of `scene` as sensed at t = 0 (what an executor sees when an episode starts).
pub fn observe(scene: &iknet_bench::sim::Scene) -> iknet_bench::sim::executor::Observation {
    let mut o = iknet_bench::sim::executor::Observation::new(scene);
    o.sense(scene, 0.0, 1.0 / 240.0);
    o
}

/// The first-order twist from `tool` to `target`: position difference, then the rotation
/// vector of target · tool⁻¹ (the geometric Jacobian's rows), for tests' own IK iterations.
pub fn pose_twist_error(
    target: &nalgebra::Isometry3<f64>,
    tool: &nalgebra::Isometry3<f64>,
) -> nalgebra::DVector<f64> {
    let dp = target.translation.vector - tool.translation.vector;
    let dr = (target.rotation * tool.rotation.inverse()).scaled_axis();
    nalgebra::DVector::from_column_slice(&[dp.x, dp.y, dp.z, dr.x, dr.y, dr.z])
}
