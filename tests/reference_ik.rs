//! The numerical reference IK on every shipped robot: on targets from FK of random joints within
//! the limits it must reach ≤ 1e-6 mm (and 1e-6 mrad) on ≥ 99.9% of them, its answers must be
//! inside the limits, and every branch it returns must be a solution.
use iknet_bench::kinematics::{SerialChain, SideJoints, ToolFrame};
use iknet_bench::robot::{load_urdf, SHIPPED};
use iknet_bench::solvers::numerical::{NumericalConfig, NumericalIk};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn shipped_chain(name: &str) -> SerialChain {
    let r = SHIPPED.iter().find(|r| r.name == name).unwrap();
    let model = load_urdf(&r.urdf_path()).unwrap();
    let tool = ToolFrame::Link(r.tool_link.into());
    SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 }).unwrap()
}

fn targets(chain: &SerialChain, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            chain
                .dofs
                .iter()
                .map(|d| rng.random_range(d.lower..=d.upper))
                .collect()
        })
        .collect()
}

#[test]
fn reference_ik_solves_fk_targets_on_every_robot() {
    const N: usize = 10000;
    for r in &SHIPPED {
        let chain = shipped_chain(r.name);
        let ik = NumericalIk::new(chain.clone(), NumericalConfig::default());
        let t0 = std::time::Instant::now();
        let mut solved = 0;
        let mut starts = 0;
        for q in targets(&chain, N, 7) {
            let target = chain.fk(&q);
            let s = ik.solve(&target, None);
            assert!(
                chain.within_limits(&s.joints, 0.0),
                "{}: outside the limits",
                r.name
            );
            let (dp, dr) = chain.fk(&s.joints).error_to(&target);
            assert_eq!(
                s.converged,
                dp <= 1e-10 && dr <= 1e-10,
                "{}: status vs error",
                r.name
            );
            if dp <= 1e-9 && dr <= 1e-9 {
                solved += 1;
            } else {
                eprintln!(
                    "  {}: unsolved {q:?}: best {dp:.2e} m {dr:.2e} rad from start {}",
                    r.name, s.start
                );
            }
            starts += s.start + 1;
        }
        let rate = solved as f64 / N as f64;
        eprintln!(
            "{}: {} DoF, {solved}/{N} within 1e-6 mm ({:.2}%), {:.2} starts per target, {:.0} µs per target",
            r.name,
            chain.dof(),
            100.0 * rate,
            starts as f64 / N as f64,
            t0.elapsed().as_secs_f64() * 1e6 / N as f64
        );
        assert!(rate >= 0.999, "{}: {rate}", r.name);
    }
}

#[test]
fn ur5_closed_form_returns_every_branch_exactly() {
    use iknet_bench::solvers::ur_analytic::{UrAnalytic, UR5_DH};
    let chain = shipped_chain("ur5");
    let ur = UrAnalytic::new(&chain, UR5_DH).expect("the UR5 chain matches UR's DH");
    let (mut branches, mut worst) = (0, 0.0f64);
    for q in targets(&chain, 2000, 11) {
        let target = chain.fk(&q);
        let found = ur.branches(&target);
        assert!(!found.is_empty(), "no branch for {q:?}");
        for b in &found {
            let (dp, dr) = chain.fk(b).error_to(&target);
            worst = worst.max(dp.max(dr));
            assert!(dp <= 1e-9 && dr <= 1e-9, "branch {b:?}: {dp} m {dr} rad");
            assert!(chain.within_limits(b, 0.0));
        }
        // The configuration the target came from is one of the branches (up to full turns).
        let turns = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| {
                    let d = (x - y).rem_euclid(std::f64::consts::TAU);
                    d.min(std::f64::consts::TAU - d)
                })
                .fold(0.0, f64::max)
        };
        assert!(
            found.iter().any(|b| turns(b, &q) < 1e-6),
            "{q:?} not among {found:?}"
        );
        branches += found.len();
    }
    eprintln!(
        "ur5 closed form: {:.2} branches per target, worst error {worst:.1e}",
        branches as f64 / 2000.0
    );
    // A chain the DH model does not describe is refused (here the Panda's first six joints do not
    // even form a 6-DoF chain, and a UR5 with a longer forearm disagrees with the DH).
    assert!(UrAnalytic::new(&shipped_chain("panda"), UR5_DH).is_none());
    let mut longer = UR5_DH;
    longer.a3 -= 0.01;
    assert!(UrAnalytic::new(&chain, longer).is_none());
}

#[test]
fn the_reference_is_the_closed_form_where_there_is_one() {
    use iknet_bench::solvers::reference::ReferenceIk;
    let expected = [
        ("omx", "closed form (OpenManipulator-X"),
        ("so101", "closed form (yaw + planar"),
        ("ur5", "closed form (UR DH"),
        ("panda", "numerical"),
    ];
    for (name, method) in expected {
        let r = SHIPPED.iter().find(|r| r.name == name).unwrap();
        let model = load_urdf(&r.urdf_path()).unwrap();
        let chain = shipped_chain(name);
        let reference = ReferenceIk::new(&model, chain.clone(), NumericalConfig::default());
        assert!(
            reference.method().starts_with(method),
            "{name}: {}",
            reference.method()
        );
        for q in targets(&chain, 200, 5) {
            let target = chain.fk(&q);
            let a = reference.solve(&target, Some(&q));
            let (dp, dr) = chain.fk(&a.joints).error_to(&target);
            assert!(
                a.solved && dp <= 1e-9 && dr <= 1e-9,
                "{name}: {dp} m {dr} rad"
            );
            assert!(!reference.branches(&target).is_empty());
        }
    }
}

#[test]
fn so101_closed_form_seeds_land_next_to_the_solutions() {
    use iknet_bench::solvers::yaw_planar_roll::YawPlanarRoll;
    let chain = shipped_chain("so101");
    let closed = YawPlanarRoll::new(&chain).expect("the SO-101 is yaw + planar 3-link + roll");
    let numerical = NumericalIk::new(chain.clone(), NumericalConfig::default());
    let (mut seed_gap, mut branches, mut own) = (0.0f64, 0, 0);
    for q in targets(&chain, 2000, 13) {
        let target = chain.fk(&q);
        let best = closed
            .seeds(&target)
            .iter()
            .map(|s| chain.fk(s).error_to(&target).0)
            .fold(f64::INFINITY, f64::min);
        seed_gap = seed_gap.max(best);
        let found = closed.branches(&target, &numerical);
        for b in &found {
            let (dp, dr) = chain.fk(b).error_to(&target);
            assert!(dp <= 1e-9 && dr <= 1e-9 && chain.within_limits(b, 0.0));
        }
        if found.iter().any(|b| numerical.joint_distance(b, &q) < 1e-6) {
            own += 1;
        }
        branches += found.len();
    }
    eprintln!(
        "so101 closed form: seeds within {seed_gap:.1e} m before polishing; {:.2} branches per target; own configuration found in {own}/2000",
        branches as f64 / 2000.0
    );
    // The closed form takes the pitch axes as parallel; the URDF's are parallel to 4e-6 rad
    // (π/2 written as 1.5708), which near a straight elbow moves a seed by up to ~0.5 mm.
    assert!(seed_gap < 1e-3, "{seed_gap}");
    assert!(own >= 1998, "{own}");
    // Not the structure: the UR5 (6 DoF) and a chain whose pitch axes are not parallel.
    assert!(YawPlanarRoll::new(&shipped_chain("ur5")).is_none());
}

#[test]
fn the_spec_reference_names_the_omx_closed_form_in_every_command() {
    use iknet_bench::kinematics::ArmChain;
    use iknet_bench::solvers::registry::resolve;
    let chain = ArmChain::from_model(&iknet_bench::robot::default_robot().unwrap(), 0.0).unwrap();
    let by_name = resolve("reference", &chain).unwrap();
    let analytic = resolve("analytic", &chain).unwrap();
    assert_eq!(by_name.name(), analytic.name());
    let poses: Vec<_> = iknet_bench::datasets::generate(&chain, 50, 1)
        .iter()
        .map(|r| chain.fk(&r.joints))
        .collect();
    let (a, b) = (
        by_name.solve_all(&poses).unwrap(),
        analytic.solve_all(&poses).unwrap(),
    );
    assert!(a.iter().zip(&b).all(|(x, y)| x.joints == y.joints));
}
