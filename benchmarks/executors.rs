//! The executors' costs on the default static suite, single thread: one RRT-Connect plan from
//! the start to the analytic goal (snapshot, plan, shortcut, timing and the path check), one
//! safety-filter step, one null-space refinement of the goal (±20° pitch tolerance).
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use iknet_bench::sim::executor::filter::SafetyFilter;
use iknet_bench::sim::executor::nullspace::{refine_goal, NullspaceConfig};
use iknet_bench::sim::executor::planned::PlannedSource;
use iknet_bench::sim::executor::Observation;
use iknet_bench::sim::{Scene, SimContext, Suite};
use iknet_bench::solvers::{AnalyticIk, IkSolver};
use std::sync::Arc;

fn setup() -> (SimContext, Vec<(Scene, [f64; 4], Observation)>) {
    let ctx = SimContext::load(None).expect("default robot");
    let ik = AnalyticIk::new(ctx.chain.clone()).expect("analytic");
    let scenes = (0..40)
        .map(|i| {
            let s = ctx.generator.generate(Suite::Static, 1, i).expect("scene");
            let goal = ik.solve_batch(&[s.target]).expect("ik")[0].joints;
            let mut o = Observation::new(&s);
            o.sense(&s, 0.0, ctx.config.dt);
            (s, goal, o)
        })
        .collect();
    (ctx, scenes)
}

fn executors(c: &mut Criterion) {
    let (ctx, scenes) = setup();
    let geometry = Arc::new(ctx.geometry.clone());
    let cfg = &ctx.config.executor;
    let mut i = 0;
    c.bench_function("rrt_connect_static_plan", |b| {
        b.iter(|| {
            let (s, goal, o) = &scenes[i % scenes.len()];
            i += 1;
            let mut p = PlannedSource::new(cfg, &ctx.chain, geometry.clone(), s, *goal);
            p.initial_plan(o, &ctx.config.servo)
        })
    });
    let mut i = 0;
    c.bench_function("safety_filter_step", |b| {
        b.iter_batched(
            || {
                i += 1;
                let (s, goal, o) = &scenes[i % scenes.len()];
                let f = SafetyFilter::new(&ctx.chain, geometry.clone(), s.start, &cfg.filter);
                (f, *goal, o)
            },
            |(mut f, goal, o)| f.filter(o, &goal, ctx.config.dt, ctx.config.servo.max_velocity),
            BatchSize::SmallInput,
        )
    });
    let ns = NullspaceConfig::tolerance_task();
    let mut i = 0;
    c.bench_function("nullspace_refinement", |b| {
        b.iter(|| {
            let (_, goal, o) = &scenes[i % scenes.len()];
            i += 1;
            refine_goal(&ctx.chain, &ctx.geometry, o, goal, &ns)
        })
    });
}

criterion_group!(benches, executors);
criterion_main!(benches);
