//! Shared test helpers.
#![allow(dead_code)]
use std::path::PathBuf;

/// `../shared/reference` beside the checkout, or None with a printed notice (outside users lack it).
pub fn shared_reference(what: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference");
    if p.join(what).exists() {
        Some(p)
    } else {
        eprintln!(
            "NOTICE: skipping: {} not found (the shared reference data is absent)",
            p.join(what).display()
        );
        None
    }
}

pub fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_iknet-bench"))
}

/// A static scene without obstacles whose arm starts (and is held) at `q`; the target is unused.
pub fn obstacle_free_scene(q: [f64; 4]) -> iknet_bench::sim::Scene {
    use nalgebra::{UnitQuaternion, Vector3};
    iknet_bench::sim::Scene {
        suite: iknet_bench::sim::Suite::Static,
        seed: 0,
        index: 0,
        start: q,
        target: iknet_bench::kinematics::Pose {
            position: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        },
        obstacles: vec![],
        certificate: Default::default(),
    }
}
