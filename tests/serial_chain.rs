//! Any serial chain: parsing (fixed joints folded, mimic joints followed, prismatic joints), FK
//! against an independent walk of the URDF tree, the Jacobian against finite differences, and
//! the shipped robots' FK against the reference URDFs they were written from.
mod common;
use iknet_bench::kinematics::{SerialChain, SideJoints, ToolFrame};
use iknet_bench::robot::urdf_loader::parse_urdf;
use iknet_bench::robot::{load_urdf, JointKind, RobotModel, SHIPPED};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

const HOLD: SideJoints = SideJoints { opening: 0.01 };

/// A 3-DoF chain with a fixed joint between its moving joints, a prismatic joint, a mimic joint
/// on the path (following joint `a` at −0.5·q + 0.1) and a finger hanging off the tool link.
const TOY: &str = r#"<robot name="toy">
  <link name="base"/><link name="l1"/><link name="l1b"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="tip"/>
  <link name="finger"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="bend" type="fixed"><parent link="l1"/><child link="l1b"/><origin xyz="0.05 0 0" rpy="0.3 0 0.2"/></joint>
  <joint name="b" type="revolute"><parent link="l1b"/><child link="l2"/>
    <origin xyz="0 0.02 0.2" rpy="0 1.0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="follow" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="0 0.6 0.8"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="a" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="tool" type="fixed"><parent link="l4"/><child link="tip"/><origin xyz="0 0 0.03" rpy="0.1 0.2 0.3"/></joint>
  <joint name="grip" type="prismatic"><parent link="tip"/><child link="finger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
</robot>"#;

/// FK by walking the URDF tree joint by joint (no folding): the independent computation.
fn walk_fk(model: &RobotModel, link: usize, value: &dyn Fn(&str) -> f64) -> Isometry3<f64> {
    let mut t = Isometry3::identity();
    for j in model.path_to(link) {
        t *= j.origin;
        if j.kind == JointKind::Fixed {
            continue;
        }
        let v = match &j.mimic {
            Some((leader, m, o)) => m * value(leader) + o,
            None => value(&j.name),
        };
        match j.kind {
            JointKind::Prismatic => t *= Translation3::from(j.axis.into_inner() * v),
            _ => t *= UnitQuaternion::from_axis_angle(&j.axis, v),
        }
    }
    t
}

fn random_q(chain: &SerialChain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .dofs
        .iter()
        .map(|d| rng.random_range(d.lower..=d.upper))
        .collect()
}

fn frame_gap(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

#[test]
fn toy_chain_folds_fixed_joints_and_follows_mimics() {
    let model = parse_urdf(TOY, Path::new("toy.urdf")).unwrap();
    let chain = SerialChain::from_model(&model, &ToolFrame::Default, HOLD).unwrap();
    assert_eq!(
        chain.tool_link, "tip",
        "the finger (prismatic) is not the default tool"
    );
    let names: Vec<&str> = chain.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "slide"], "the mimic joint is no DoF");
    assert_eq!(chain.joints.len(), 4);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let tip = model.link_index("tip").unwrap();
    let finger = model.link_index("finger").unwrap();
    for _ in 0..1000 {
        let q = random_q(&chain, &mut rng);
        let value = |name: &str| match name {
            "a" => q[0],
            "b" => q[1],
            "slide" => q[2],
            "grip" => 0.01,
            other => panic!("no value for {other}"),
        };
        let (dp, dr) = frame_gap(&chain.tool_frame(&q), &walk_fk(&model, tip, &value));
        assert!(dp < 1e-12 && dr < 1e-12, "tool {dp} m {dr} rad");
        let frames = chain.link_frames(&q);
        let at = chain.links.iter().position(|l| l.link == finger).unwrap();
        let (dp, dr) = frame_gap(&frames[at], &walk_fk(&model, finger, &value));
        assert!(dp < 1e-12 && dr < 1e-12, "finger {dp} m {dr} rad");
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let model = parse_urdf(TOY, Path::new("toy.urdf")).unwrap();
    let chain = SerialChain::from_model(&model, &ToolFrame::Default, HOLD).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let h = 1e-6;
    for _ in 0..200 {
        let q = random_q(&chain, &mut rng);
        let (t0, jac) = chain.tool_and_jacobian(&q);
        for k in 0..chain.dof() {
            let mut qp = q.clone();
            qp[k] += h;
            let mut qm = q.clone();
            qm[k] -= h;
            let (tp, tm) = (chain.tool_frame(&qp), chain.tool_frame(&qm));
            let lin = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let ang = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!(
                    (jac[(r, k)] - lin[r]).abs() < 1e-6,
                    "linear {r},{k} at {q:?}"
                );
                assert!((jac[(r + 3, k)] - ang[r]).abs() < 1e-6, "angular {r},{k}");
            }
        }
        assert!(t0.translation.vector.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn a_mimic_of_a_missing_joint_is_an_error_naming_both() {
    let bad = TOY.replace(r#"<mimic joint="a""#, r#"<mimic joint="nope""#);
    let model = parse_urdf(&bad, Path::new("toy.urdf")).unwrap();
    let e = SerialChain::from_model(&model, &ToolFrame::Default, HOLD)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("follow") && e.contains("nope") && e.contains("toy.urdf"),
        "{e}"
    );
    let e = SerialChain::from_model(&model, &ToolFrame::Link("hand".into()), HOLD)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no link named `hand`"), "{e}");
}

/// The shipped chain, and the same chain from the reference URDF its kinematics were checked
/// against (loaded as a user's URDF would be, meshes and all).
fn shipped_and_reference(
    r: &iknet_bench::robot::ShippedRobot,
) -> Option<(SerialChain, SerialChain)> {
    let reference = common::shared_reference(
        &format!("shipped_fk_matches_reference_{}", r.name),
        r.reference_urdf,
    )?;
    let tool = ToolFrame::Link(r.tool_link.into());
    let ours = SerialChain::from_model(&load_urdf(&r.urdf_path()).unwrap(), &tool, HOLD).unwrap();
    let theirs = SerialChain::from_model(
        &load_urdf(&reference.join(r.reference_urdf)).unwrap(),
        &tool,
        HOLD,
    )
    .unwrap();
    Some((ours, theirs))
}

#[test]
fn shipped_fk_matches_the_reference_urdfs() {
    for r in &SHIPPED {
        let Some((ours, theirs)) = shipped_and_reference(r) else {
            continue;
        };
        let limits = |c: &SerialChain| -> Vec<_> {
            c.dofs
                .iter()
                .map(|d| (d.name.clone(), d.lower, d.upper, d.velocity))
                .collect()
        };
        assert_eq!(
            limits(&ours),
            limits(&theirs),
            "{}: joints, limits, velocity",
            r.name
        );
        // The OpenManipulator-X's effort is the XM430-W350's stall torque (4.1 N·m) where the
        // ROBOTIS URDF writes a placeholder 1.0; the other arms' URDFs state their vendors' values.
        if r.name != "omx" {
            assert_eq!(ours.dofs, theirs.dofs, "{}: effort", r.name);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut worst_p, mut worst_r) = (0.0f64, 0.0f64);
        for _ in 0..10_000 {
            let q = random_q(&ours, &mut rng);
            let (dp, dr) = frame_gap(&ours.tool_frame(&q), &theirs.tool_frame(&q));
            worst_p = worst_p.max(dp);
            worst_r = worst_r.max(dr);
        }
        eprintln!(
            "{}: {} DoF, worst FK gap {worst_p:.2e} m {worst_r:.2e} rad",
            r.name,
            ours.dof()
        );
        assert!(
            worst_p <= 1e-9 && worst_r <= 1e-9,
            "{}: {worst_p} m {worst_r} rad",
            r.name
        );
    }
}

#[test]
fn the_4dof_chain_computes_the_same_bits_as_the_serial_chain() {
    use iknet_bench::kinematics::ArmChain;
    let model = iknet_bench::robot::default_robot().unwrap();
    let arm = ArmChain::from_model(&model, 0.0).unwrap();
    let tool = ToolFrame::Link("end_effector_link".into());
    let serial = SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 }).unwrap();
    assert_eq!(
        SerialChain::default_tool(&model),
        model.link_index("end_effector_link").unwrap()
    );
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..10_000 {
        let q = random_q(&serial, &mut rng);
        let q4 = [q[0], q[1], q[2], q[3]];
        assert_eq!(arm.fk(&q4).to_array(), serial.fk(&q).to_array());
        let (ta, ja) = arm.tool_and_jacobian(&q4);
        let (ts, js) = serial.tool_and_jacobian(&q);
        assert_eq!(ta, ts);
        assert!((ja - js.fixed_view::<6, 4>(0, 0)).abs().max() < 1e-15);
    }
}

/// Gravity torques against an independent computation: minus the finite-difference gradient of
/// the potential energy Σ m g z of the link masses, on every shipped arm.
#[test]
fn gravity_torques_are_minus_the_potential_energy_gradient() {
    use iknet_bench::kinematics::{ArmChain, Joints};
    use rand::Rng;
    for robot in iknet_bench::robot::SHIPPED.iter() {
        let model = iknet_bench::robot::load_urdf(&robot.urdf_path()).unwrap();
        let tool = ToolFrame::Link(robot.tool_link.into());
        let chain = ArmChain::new(&model, &tool, SideJoints { opening: 0.01 }).unwrap();
        let energy = |q: &Joints| -> f64 {
            let (frames, _) = chain.frames(q);
            chain
                .masses
                .iter()
                .map(|m| {
                    9.81 * m.mass * (frames[m.attached_after] * nalgebra::Point3::from(m.com)).z
                })
                .sum()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let h = 1e-6;
        for _ in 0..50 {
            let q = Joints::from_fn(chain.dof(), |k| {
                rng.random_range(chain.lower[k]..=chain.upper[k])
            });
            let tau = chain.gravity_torques(&q);
            for k in 0..chain.dof() {
                let (mut qp, mut qm) = (q, q);
                qp[k] += h;
                qm[k] -= h;
                let fd = -(energy(&qp) - energy(&qm)) / (2.0 * h);
                assert!(
                    (tau[k] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{}: joint {k}: {} vs {fd}",
                    robot.name,
                    tau[k]
                );
            }
        }
    }
}

/// The diagonal of the joint-space mass matrix against the kinetic energy of finite-differenced
/// link motions (each link's centre-of-mass velocity and angular velocity under a unit speed of
/// one joint), on every shipped arm.
#[test]
fn axis_inertias_are_twice_the_kinetic_energy_of_a_unit_joint_speed() {
    use iknet_bench::kinematics::{ArmChain, Joints};
    use nalgebra::Point3;
    for robot in SHIPPED.iter() {
        let model = load_urdf(&robot.urdf_path()).unwrap();
        let chain = ArmChain::new(&model, &ToolFrame::Link(robot.tool_link.into()), HOLD).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let h = 1e-6;
        for _ in 0..50 {
            let q = Joints::from_fn(chain.dof(), |k| {
                rng.random_range(chain.lower[k]..=chain.upper[k])
            });
            let m = chain.axis_inertias(&q);
            for k in 0..chain.dof() {
                let (mut qp, mut qm) = (q, q);
                qp[k] += h;
                qm[k] -= h;
                let (fp, _) = chain.frames(&qp);
                let (fm, _) = chain.frames(&qm);
                let energy: f64 = chain
                    .masses
                    .iter()
                    .map(|b| {
                        let (p, n) = (&fp[b.attached_after], &fm[b.attached_after]);
                        let v = (p * Point3::from(b.com) - n * Point3::from(b.com)) / (2.0 * h);
                        let w = (p.rotation * n.rotation.inverse()).scaled_axis() / (2.0 * h);
                        let world = p.rotation.to_rotation_matrix();
                        let inertia = world.matrix() * b.inertia * world.matrix().transpose();
                        0.5 * b.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w))
                    })
                    .sum();
                let fd = 2.0 * energy;
                assert!(
                    (m[k] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{}: joint {k}: {} vs {fd}",
                    robot.name,
                    m[k]
                );
            }
        }
    }
}

/// A link's inertia is turned into its joint's frame: a body whose inertial frame is turned by
/// π/2 about z carries its URDF iyy about the joint's x axis, plus m·d² of its offset (by hand).
#[test]
fn axis_inertia_of_a_turned_inertial_frame_by_hand() {
    use iknet_bench::kinematics::{ArmChain, Joints};
    let urdf = r#"<robot name="turned">
      <link name="base"/>
      <link name="arm">
        <inertial><origin xyz="0 0.2 0.1" rpy="0 0 1.5707963267948966"/><mass value="2"/>
          <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.05"/></inertial>
      </link>
      <link name="tip"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="t" type="fixed"><parent link="arm"/><child link="tip"/>
        <origin xyz="0 0.3 0"/></joint>
    </robot>"#;
    let model = parse_urdf(urdf, Path::new("turned.urdf")).unwrap();
    let chain = ArmChain::new(&model, &ToolFrame::Link("tip".into()), HOLD).unwrap();
    let expected = 0.03 + 2.0 * (0.2f64.powi(2) + 0.1f64.powi(2));
    for q in [-0.7, 0.0, 0.4] {
        let m = chain.axis_inertias(&Joints::from([q]));
        assert!((m[0] - expected).abs() < 1e-12, "{} vs {expected}", m[0]);
    }
}
