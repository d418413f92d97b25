//! `+refine` solvers against the exact FK: a deliberately wrong seed is polished to the DLS
//! tolerance, an exact seed stays exact, an unreachable target is reported, and the registry
//! resolves the suffix on any spec.
mod common;
use iknet_bench::datasets::generate;
use iknet_bench::kinematics::{ArmChain, Joints, Pose};
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::refine::{Refined, REFINE_ITERATIONS};
use iknet_bench::solvers::registry::resolve;
use iknet_bench::solvers::{AnalyticIk, IkSolution, IkSolver, IkStatus};

fn chain() -> ArmChain {
    ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap()
}

fn position_errors_mm(chain: &ArmChain, poses: &[Pose], sols: &[IkSolution]) -> Vec<f64> {
    poses
        .iter()
        .zip(sols)
        .map(|(p, s)| chain.fk(&s.joints).error_to(p).0 * 1e3)
        .collect()
}

/// Reachable poses away from the joint limits (the offset seed must not be clamped).
fn interior_poses(chain: &ArmChain, n: usize) -> Vec<Pose> {
    generate(chain, 4 * n, 21)
        .into_iter()
        .filter(|r| {
            (0..4).all(|k| r.joints[k] > chain.lower[k] + 0.1 && r.joints[k] < chain.upper[k] - 0.1)
        })
        .take(n)
        .map(|r| chain.fk(&r.joints))
        .collect()
}

#[test]
fn a_seed_tens_of_millimetres_off_is_polished_below_a_micrometre() {
    let chain = chain();
    let poses = interior_poses(&chain, 400);
    assert_eq!(poses.len(), 400);
    let offset = Joints::from_array([0.03, -0.04, 0.05, -0.03]);
    let seed = common::OffsetIk(AnalyticIk::new(chain.clone()).unwrap(), offset);
    let raw = position_errors_mm(&chain, &poses, &seed.solve_batch(&poses).unwrap());
    let raw_median = iknet_bench::stats::descriptive::median(&raw).unwrap();
    assert!(
        raw_median > 5.0,
        "the seed must be far off: {raw_median} mm"
    );

    let refined = Refined::new(Box::new(seed), chain.clone(), REFINE_ITERATIONS);
    let sols = refined.solve_batch(&poses).unwrap();
    let err = position_errors_mm(&chain, &poses, &sols);
    let ok = sols.iter().filter(|s| s.status == IkStatus::Ok).count();
    assert!(ok >= 396, "{ok} of 400 converged");
    for (e, s) in err.iter().zip(&sols) {
        if s.status == IkStatus::Ok {
            // DLS tolerance: 1 µm in position, 1e-4 rad in orientation.
            assert!(*e <= 1e-3 + 1e-12, "{e} mm");
        }
    }
    let runs = refined.solve_detailed(&poses).unwrap();
    assert!(runs.iter().all(|(_, r)| r.iterations <= REFINE_ITERATIONS));
    assert!(
        runs.iter().any(|(_, r)| r.iterations > 1),
        "a real polish takes steps"
    );
    assert_eq!(refined.name(), "offset+refine");
    assert!(refined.inference_path().contains("DLS refinement"));
}

#[test]
fn an_exact_seed_stays_exact_and_an_unreachable_target_is_not_converged() {
    let chain = chain();
    let poses = interior_poses(&chain, 50);
    let refined = resolve("analytic+refine", &chain).unwrap();
    assert_eq!(refined.name(), "analytic+refine");
    let sols = refined.solve_batch(&poses).unwrap();
    assert!(sols.iter().all(|s| s.status == IkStatus::Ok));
    let err = position_errors_mm(&chain, &poses, &sols);
    assert!(err.iter().all(|e| *e < 1e-6), "{err:?}");

    // 2 m away: no joints reach it; the answer is not converged, and no worse than the seed.
    let far = [[2.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]];
    let sol = refined.solve_raw(&far).unwrap()[0];
    assert_ne!(sol.status, IkStatus::Ok);
    let target = iknet_bench::kinematics::CanonicalPose::from_array(&far[0])
        .unwrap()
        .pose;
    let seed = resolve("analytic", &chain)
        .unwrap()
        .solve_raw(&far)
        .unwrap()[0];
    assert!(
        chain.fk(&sol.joints).error_to(&target).0 <= chain.fk(&seed.joints).error_to(&target).0
    );
}

#[test]
fn registry_suffixes_compose_and_reject_bad_specs() {
    let chain = chain();
    let dls = resolve("dls+refine", &chain).unwrap();
    assert_eq!(dls.name(), "dls+refine");
    let e = resolve("analytic+mc5", &chain).err().unwrap().to_string();
    assert!(e.contains("MC-dropout needs a native network"), "{e}");
    let e = resolve("upstream+mcX", &chain).err().unwrap().to_string();
    assert!(e.contains("+mc<N>"), "{e}");
    let e = resolve("upstream+mc0", &chain).err().unwrap().to_string();
    assert!(e.contains("+mc<N>"), "{e}");
    assert!(resolve("no/such/model+refine", &chain).is_err());
}

#[test]
fn upstream_refine_reaches_micrometres_on_the_recording() {
    let Some(dir) = iknet_bench::util::reference::upstream_for_test(
        "upstream_refine_reaches_micrometres_on_the_recording",
        "kinematics_pose.csv",
    ) else {
        return;
    };
    let chain = chain();
    let (rows, _) = iknet_bench::datasets::ros2::import(
        &dir.join("kinematics_pose.csv"),
        &dir.join("joint_states.csv"),
        &chain.joint_names,
        5_000_000,
    )
    .unwrap();
    let inside = iknet_bench::datasets::rows_within_limits(&rows, &chain);
    let poses: Vec<[f64; 7]> = inside.iter().step_by(8).map(|r| r.pose).collect();
    let raw = resolve("upstream", &chain).unwrap();
    let refined = resolve("upstream+refine", &chain).unwrap();
    let errs = |s: &dyn IkSolver| -> Vec<f64> {
        let sols = s.solve_raw(&poses).unwrap();
        poses
            .iter()
            .zip(&sols)
            .map(|(p, q)| {
                let target = iknet_bench::kinematics::CanonicalPose::from_array(p)
                    .unwrap()
                    .pose;
                chain.fk(&q.joints).error_to(&target).0 * 1e3
            })
            .collect()
    };
    let median = |v: Vec<f64>| iknet_bench::stats::descriptive::median(&v).unwrap();
    let (raw_mm, refined_mm) = (median(errs(raw.as_ref())), median(errs(refined.as_ref())));
    assert!(raw_mm > 5.0, "upstream raw median {raw_mm} mm");
    assert!(refined_mm < 0.01, "upstream+refine median {refined_mm} mm");
}

/// Large batches are polished on rayon's pool: the answers are the same bits with 1 and 2
/// threads, and the same as polishing the poses one call at a time.
#[test]
fn parallel_polish_is_bit_identical_to_serial() {
    let chain = chain();
    let poses = interior_poses(&chain, 300);
    let offset = Joints::from_array([0.03, -0.04, 0.05, -0.03]);
    let refined = Refined::new(
        Box::new(common::OffsetIk(
            AnalyticIk::new(chain.clone()).unwrap(),
            offset,
        )),
        chain.clone(),
        REFINE_ITERATIONS,
    );
    let with = |threads: usize| {
        iknet_bench::util::pool::pool(Some(threads))
            .unwrap()
            .install(|| refined.solve_batch(&poses).unwrap())
    };
    let bits = |s: &[IkSolution]| -> Vec<u64> {
        s.iter()
            .flat_map(|x| x.joints.iter().map(|v| v.to_bits()))
            .collect()
    };
    let one = with(1);
    assert_eq!(bits(&one), bits(&with(2)));
    let single: Vec<IkSolution> = poses
        .iter()
        .flat_map(|p| refined.solve_batch(std::slice::from_ref(p)).unwrap())
        .collect();
    assert_eq!(bits(&one), bits(&single));
}
