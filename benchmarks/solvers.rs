//! IK inference per solver through the harness's `IkSolver` trait, at batch 1 and batch 1,024
//! (issue 3 targets: batch-1 ≤ 8.4 µs per architecture; batch-1024 ≥ 1 M poses/s for Improved and
//! Focused). Batch 1 cycles through 1,024 different poses, because the batch-1 kernel skips the
//! weight rows of zero ReLU activations and its cost therefore depends on the input. The nets
//! are the trained zoo members `models/zoo/<arch>-s1` when present (run `bench` once to train
//! them), else seeded random initialisations (with a notice); the upstream IKNet is included
//! when `../shared/reference/iknet_upstream/iknet.pth` exists. Each network also runs as
//! `<net>+refine` (its answers polished by ≤ 10 DLS steps on the exact FK; issue 14 target: at
//! batch 1,024 at most 2× the raw net's time). The polish's cost depends on the seed's accuracy:
//! with untrained nets every pose takes all ten steps, so measure it with a trained zoo.
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use iknet_bench::datasets::generate;
use iknet_bench::kinematics::{ArmChain, Pose};
use iknet_bench::nets::ArchSpec;
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::neural::seeded_untrained;
use iknet_bench::solvers::refine::{Refined, REFINE_ITERATIONS};
use iknet_bench::solvers::registry::{default_upstream_path, resolve};
use iknet_bench::solvers::IkSolver;
use iknet_bench::train::arch_spec;

fn net(spec: ArchSpec, name: &str, chain: &ArmChain) -> Box<dyn IkSolver> {
    let zoo = std::path::Path::new("models/zoo").join(format!("{name}-s1"));
    if zoo.is_dir() {
        return resolve(zoo.to_str().unwrap(), chain).unwrap();
    }
    eprintln!(
        "NOTICE: {} absent; benchmarking a seeded untrained {name}",
        zoo.display()
    );
    seeded_untrained(&spec, name, 1).unwrap()
}

fn solvers(c: &mut Criterion) {
    iknet_bench::nets::configure_for_rayon_workers().unwrap();
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let poses: Vec<Pose> = generate(&chain, 1024, 3)
        .iter()
        .map(|r| chain.fk(&r.joints))
        .collect();
    let mut all: Vec<Box<dyn IkSolver>> = vec![
        resolve("analytic", &chain).unwrap(),
        resolve("dls", &chain).unwrap(),
        net(ArchSpec::original(), "original", &chain),
        net(ArchSpec::improved(), "improved", &chain),
        net(ArchSpec::focused(), "focused", &chain),
    ];
    if default_upstream_path().exists() {
        all.push(resolve("upstream", &chain).unwrap());
    }
    for name in ["original", "improved", "focused"] {
        let seed = net(arch_spec(name).unwrap(), name, &chain);
        all.push(Box::new(Refined::new(
            seed,
            chain.clone(),
            REFINE_ITERATIONS,
        )));
    }
    let mut g = c.benchmark_group("ik_inference");
    for s in &all {
        // Which code is timed (folded f32 kernels, libtorch, f64 Rust) goes beside the numbers.
        eprintln!(
            "ik_inference/{}: inference path = {}",
            s.name(),
            s.inference_path()
        );
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("batch1/{}", s.name()), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % poses.len();
                s.solve_batch(black_box(&poses[i..i + 1])).unwrap()
            })
        });
        g.throughput(Throughput::Elements(1024));
        g.sample_size(if s.name() == "dls" { 10 } else { 30 });
        g.bench_function(format!("batch1024/{}", s.name()), |b| {
            b.iter(|| s.solve_batch(black_box(&poses)).unwrap())
        });
        g.sample_size(100);
    }
    g.finish();
}

criterion_group!(benches, solvers);
criterion_main!(benches);
