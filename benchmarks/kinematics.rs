//! FK batch throughput and analytic IK throughput on one core.
//! Targets (issue 2): FK ≥ 5 M poses/s, analytic IK ≥ 2 M solves/s.
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use iknet_bench::datasets::generate;
use iknet_bench::kinematics::{ArmChain, Joints, Pose};
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::AnalyticIk;

fn kinematics(c: &mut Criterion) {
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let rows = generate(&chain, 10_000, 1);
    let qs: Vec<Joints> = rows.iter().map(|r| r.joints).collect();
    let poses: Vec<Pose> = qs.iter().map(|q| chain.fk(q)).collect();
    let qs32: Vec<f32> = qs
        .iter()
        .flat_map(|q| q.iter().map(|&v| v as f32))
        .collect();
    let ik = AnalyticIk::new(chain.clone()).unwrap();

    let mut g = c.benchmark_group("kinematics");
    g.throughput(Throughput::Elements(qs.len() as u64));
    let mut out = Vec::with_capacity(qs.len());
    g.bench_function("fk_batch_f64_10k", |b| {
        b.iter(|| chain.fk_batch(black_box(&qs), &mut out))
    });
    let mut out32 = Vec::with_capacity(qs.len());
    g.bench_function("fk_batch_f32_10k", |b| {
        b.iter(|| chain.fk_batch_f32(black_box(&qs32), &mut out32))
    });
    g.bench_function("analytic_ik_10k", |b| {
        b.iter(|| {
            poses
                .iter()
                .map(|p| ik.solve_one(black_box(p)).joints[1])
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
