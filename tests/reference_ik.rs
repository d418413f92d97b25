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
