//! Truth test: FK of the real robot's recorded joints reproduces the recorded poses (which the
//! ROBOTIS controller computed from the same joints) — proves the parsed URDF is the real arm.
mod common;
use iknet_bench::datasets::ros2;
use iknet_bench::kinematics::{ArmChain, CanonicalPose};
use iknet_bench::robot::default_robot;

#[test]
fn fk_reproduces_real_recording() {
    let Some(reference) = common::shared_reference(
        "fk_reproduces_real_recording",
        "iknet_upstream/joint_states.csv",
    ) else {
        return;
    };
    let dir = reference.join("iknet_upstream");
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let (rows, report) = ros2::import(
        &dir.join("kinematics_pose.csv"),
        &dir.join("joint_states.csv"),
        &chain.joint_names,
        5_000_000,
    )
    .unwrap();
    assert_eq!(rows.len(), 8758, "dropped: {:?}", report.dropped);
    let (mut max_p, mut max_o) = (0.0f64, 0.0f64);
    for r in &rows {
        let recorded = CanonicalPose::from_array(&r.pose).unwrap().pose;
        let (dp, dq) = chain.fk(&r.joints).error_to(&recorded);
        max_p = max_p.max(dp);
        max_o = max_o.max(dq);
    }
    eprintln!("recording: {} rows, max position error {max_p:.3e} m, max orientation error {max_o:.3e} rad", rows.len());
    assert!(max_p <= 1e-6, "max position error {max_p}");
    assert!(max_o <= 1e-6, "max orientation error {max_o}");
}

#[test]
fn reference_stl_urdf_has_the_same_kinematics() {
    let Some(reference) = common::shared_reference(
        "reference_stl_urdf_has_the_same_kinematics",
        "open_manipulator_x/open_manipulator_x.urdf",
    ) else {
        return;
    };
    let ours = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let model = iknet_bench::robot::load_urdf(
        &reference.join("open_manipulator_x/open_manipulator_x.urdf"),
    )
    .unwrap();
    let theirs = ArmChain::from_model(&model, 0.0).unwrap();
    assert_eq!(ours.lower, theirs.lower);
    assert_eq!(ours.upper, theirs.upper);
    for q in [[0.0; 4], [0.3, -0.5, 0.7, 1.1], [-2.0, 1.0, -0.5, -1.5]] {
        let (dp, dq) = ours.fk(&q).error_to(&theirs.fk(&q));
        assert!(dp < 1e-15 && dq < 1e-12);
    }
}
