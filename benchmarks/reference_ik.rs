//! The reference IK of every shipped robot: per target, the robot's reference (`solve`, the
//! closed form where there is one) and the numerical reference alone, cycling through 256 FK
//! targets of random joints within the limits. Before timing, it prints each solver's success
//! rate (≤ 1e-6 mm and 1e-6 mrad) on 10,000 such targets (100 in the `cargo test` smoke run), so
//! the latency is read beside it.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use iknet_bench::datasets::generate::sample_chain_joints;
use iknet_bench::kinematics::{Pose, SerialChain, SideJoints, ToolFrame};
use iknet_bench::robot::{load_urdf, SHIPPED};
use iknet_bench::solvers::numerical::{NumericalConfig, NumericalIk};
use iknet_bench::solvers::reference::ReferenceIk;

fn targets(chain: &SerialChain, n: usize) -> Vec<Pose> {
    sample_chain_joints(&chain.lower(), &chain.upper(), n, 9)
        .iter()
        .map(|q| chain.fk(q))
        .collect()
}

/// 10,000 targets under `cargo bench`; 100 when `cargo test` runs the bench once as a smoke
/// test (cargo passes `--bench` only to the former).
fn success_targets() -> usize {
    if std::env::args().any(|a| a == "--bench") {
        10_000
    } else {
        100
    }
}

fn success(chain: &SerialChain, solve: &dyn Fn(&Pose) -> Vec<f64>) -> f64 {
    let poses = targets(chain, success_targets());
    let ok = poses
        .iter()
        .filter(|p| {
            let (dp, dr) = chain.fk(&solve(p)).error_to(p);
            dp <= 1e-9 && dr <= 1e-9
        })
        .count();
    ok as f64 / poses.len() as f64
}

fn reference_ik(c: &mut Criterion) {
    let mut g = c.benchmark_group("reference_ik");
    for r in &SHIPPED {
        let model = load_urdf(&r.urdf_path()).unwrap();
        let tool = ToolFrame::Link(r.tool_link.into());
        let chain = SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 }).unwrap();
        let reference = ReferenceIk::new(&model, chain.clone(), NumericalConfig::default());
        let numerical = NumericalIk::new(chain.clone(), NumericalConfig::default());
        let by_reference = |p: &Pose| reference.solve(p, None).joints;
        let by_numerical = |p: &Pose| numerical.solve(p, None).joints;
        eprintln!(
            "{}: {} DoF, reference = {}: success {:.2}% ; numerical reference: success {:.2}% ({} FK targets)",
            r.name,
            chain.dof(),
            reference.method(),
            100.0 * success(&chain, &by_reference),
            100.0 * success(&chain, &by_numerical),
            success_targets(),
        );
        let poses = targets(&chain, 256);
        let mut i = 0;
        g.bench_function(format!("{}/reference", r.name), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(reference.solve(&poses[i], None))
            })
        });
        g.bench_function(format!("{}/numerical", r.name), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(numerical.solve(&poses[i], None))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, reference_ik);
criterion_main!(benches);
