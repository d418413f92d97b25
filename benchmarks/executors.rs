//! The executors' costs on the default static suite, single thread: one RRT-Connect plan from
//! the start to the analytic goal (snapshot, plan, shortcut, timing and the path check), one
//! safety-filter step, one null-space refinement of the goal (±20° pitch tolerance). Each bench
//! cycles over the first 60 scenes of `static` seed 0, every stratum as the suite draws them; the
//! planner's per-scene times (median of 5 plans each) are printed first, by stratum.
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use iknet_bench::kinematics::Joints;
use iknet_bench::sim::executor::filter::SafetyFilter;
use iknet_bench::sim::executor::nullspace::{refine_goal, NullspaceConfig};
use iknet_bench::sim::executor::planned::PlannedSource;
use iknet_bench::sim::executor::Observation;
use iknet_bench::sim::{Scene, SimContext, Suite};
use iknet_bench::solvers::{AnalyticIk, IkSolver};
use std::sync::Arc;
use std::time::Instant;

fn setup() -> (SimContext, Vec<(Scene, Joints, Observation)>) {
    let ctx = SimContext::load(None).expect("default robot");
    let ik = AnalyticIk::new(ctx.chain.clone()).expect("analytic");
    let scenes = (0..60)
        .map(|i| {
            let s = ctx.generator.generate(Suite::Static, 0, i).expect("scene");
            let goal = ik.solve_batch(&[s.target]).expect("ik")[0].joints;
            let mut o = Observation::new(&s);
            o.sense(&s, 0.0, ctx.config.dt);
            (s, goal, o)
        })
        .collect();
    (ctx, scenes)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Per-scene plan times (ms, median of 5 plans each) by stratum, on stderr.
fn plan_time_distribution(ctx: &SimContext, scenes: &[(Scene, Joints, Observation)]) {
    let geometry = Arc::new(ctx.geometry.clone());
    let cfg = &ctx.config.executor;
    let mut by_stratum: Vec<(String, Vec<f64>)> = Vec::new();
    for (s, goal, o) in scenes {
        let mut times: Vec<f64> = (0..5)
            .map(|_| {
                let t = Instant::now();
                let servo = &ctx.config.servo;
                let mut p = PlannedSource::new(cfg, &ctx.chain, geometry.clone(), s, *goal, servo);
                p.initial_plan(o);
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        let stratum = s.certificate.stratum.as_str().to_string();
        let m = median(&mut times);
        match by_stratum.iter_mut().find(|(k, _)| *k == stratum) {
            Some((_, v)) => v.push(m),
            None => by_stratum.push((stratum, vec![m])),
        }
    }
    let mut all: Vec<f64> = by_stratum.iter().flat_map(|(_, v)| v.clone()).collect();
    by_stratum.push(("all".into(), std::mem::take(&mut all)));
    for (stratum, mut v) in by_stratum {
        let n = v.len();
        let m = median(&mut v);
        let (p90, max) = (v[(n * 9 / 10).min(n - 1)], v[n - 1]);
        eprintln!(
            "plan time {stratum}: {n} scenes, median {m:.2} ms, p90 {p90:.2} ms, max {max:.2} ms"
        );
    }
}

fn executors(c: &mut Criterion) {
    let (ctx, scenes) = setup();
    plan_time_distribution(&ctx, &scenes);
    let geometry = Arc::new(ctx.geometry.clone());
    let cfg = &ctx.config.executor;
    let mut i = 0;
    c.bench_function("rrt_connect_static_plan", |b| {
        b.iter(|| {
            let (s, goal, o) = &scenes[i % scenes.len()];
            i += 1;
            let servo = &ctx.config.servo;
            let mut p = PlannedSource::new(cfg, &ctx.chain, geometry.clone(), s, *goal, servo);
            p.initial_plan(o)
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
