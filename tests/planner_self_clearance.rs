//! The planner keeps the arm clear of itself along its whole path, not only at the tree's
//! vertices: checked by sampling every segment far finer than the planner's own steps, with the
//! exact pairwise distances, on the Panda (whose shortcuts once cut through its own links).
mod common;
use iknet_bench::kinematics::Joints;
use iknet_bench::sim::distance::distance;
use iknet_bench::sim::executor::planned::snapshot;
use iknet_bench::sim::planner::{plan_path, PlannerConfig};
use iknet_bench::sim::scenes::timed_clearance::ClearanceProbe;
use iknet_bench::sim::Suite;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The pairs against the link rule, and each pair's gap against its exact distance: never
/// above it, equal to it below the threshold; their minimum is the arm's self-clearance.
#[test]
fn shape_gaps_bound_the_self_clearance_and_are_exact_below_their_threshold() {
    for robot in ["panda", "ur5", "so101"] {
        let ctx = common::shipped_context(robot);
        let g = &ctx.geometry;
        let pairs = g.checked_shape_pairs();
        let n = g.shapes.len();
        let expected = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| g.checks(g.shapes[i].chain_link, g.shapes[j].chain_link))
            .count();
        assert_eq!(pairs.len(), expected, "{robot}");
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut exact_cases = 0;
        for _ in 0..300 {
            let q = Joints::from_fn(ctx.chain.dof(), |k| {
                rng.random_range(ctx.chain.lower[k]..=ctx.chain.upper[k])
            });
            let poses = g.shape_poses(&ctx.chain, &q);
            let spheres = g.shape_spheres(&poses);
            let mut min = f64::INFINITY;
            for &(i, j) in &pairs {
                let exact = distance(&poses[i], &g.shapes[i].shape, &poses[j], &g.shapes[j].shape);
                for below in [0.0, 0.02, 0.1] {
                    let gap = g.shape_gap(&poses, &spheres, (i, j), below);
                    assert!(gap <= exact + 1e-12, "{robot} {q:?}: {gap} > {exact}");
                    if exact < below {
                        exact_cases += 1;
                        assert!((gap - exact).abs() < 1e-12, "{robot}: {gap} vs {exact}");
                    }
                }
                min = min.min(g.shape_gap(&poses, &spheres, (i, j), f64::INFINITY));
            }
            assert!((min - g.self_clearance(&poses)).abs() < 1e-12, "{robot}");
        }
        assert!(exact_cases > 20, "{robot}: only {exact_cases} close cases");
    }
}

/// The smallest self-clearance over `path`, each segment sampled every 0.5 mrad of its largest
/// joint change.
fn dense_self_clearance(ctx: &iknet_bench::sim::SimContext, path: &[Joints]) -> f64 {
    let mut min = f64::INFINITY;
    for w in path.windows(2) {
        let steps = (w[0].max_change(&w[1]) / 5e-4).ceil().max(1.0) as usize;
        for s in 0..=steps {
            let u = s as f64 / steps as f64;
            let q = w[0].zip_map(&w[1], |a, b| a + (b - a) * u);
            let poses = ctx.geometry.shape_poses(&ctx.chain, &q);
            min = min.min(ctx.geometry.self_clearance(&poses));
        }
    }
    min
}

/// Static Panda scenes 18–29 of seed 0 (24's shortcut once passed through the hand and link 4):
/// every planned path to the exact solver's goal keeps the links apart at every sample.
#[test]
fn planned_paths_keep_the_panda_clear_of_itself() {
    let ctx = common::shipped_context("panda");
    let planner = PlannerConfig::for_dof(ctx.chain.dof());
    let mut planned = 0;
    for index in 18..30 {
        let scene = ctx.generator.generate(Suite::Static, 0, index).unwrap();
        let goal = ctx.exact.solve_one(&scene.target).joints;
        let snap = snapshot(&scene, &common::observe(&scene), 0.1);
        let probe = ClearanceProbe::new(&ctx.chain, &ctx.geometry, &snap);
        let Some(path) = plan_path(
            &ctx.chain,
            &ctx.geometry,
            &probe,
            &scene.start,
            &goal,
            0.005,
            0.0,
            &planner,
            index,
        ) else {
            continue;
        };
        planned += 1;
        let min = dense_self_clearance(&ctx, &path);
        assert!(
            min > 0.0,
            "scene {index}: the path touches itself ({min} m)"
        );
    }
    assert!(planned >= 10, "only {planned} of 12 scenes planned");
}
