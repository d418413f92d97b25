//! Inference latency (batch 1) and throughput (batch 1024) of `predict()` for the three IKNet
//! architectures with seeded random weights and, when present, the upstream IKNet (trained).
//! Batch 1 cycles through 1,024 different poses: the batch-1 kernel skips the weight rows of
//! zero ReLU activations, so its cost depends on the input (and on how sparse the trained
//! net's activations are; `benchmarks/solvers.rs` measures the trained zoo). One intra-op
//! libtorch thread, as in the harness.
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use iknet_bench::nets::architectures::arch::ArchSpec;
use iknet_bench::nets::architectures::model::{IkNet, PoseToJoints};
use iknet_bench::nets::architectures::normalization::Normalization;
use iknet_bench::nets::training::torch_fk::open_manipulator_x;
use iknet_bench::nets::training::train::synthetic_dataset;
use iknet_bench::util::reference::upstream_dir;

fn nets_under_test(poses: &[[f64; 7]], joints: &[[f64; 4]]) -> Vec<(String, IkNet)> {
    let mut out = Vec::new();
    for (seed, spec) in [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ]
    .into_iter()
    .enumerate()
    {
        let name = spec.architecture_name();
        let norm = Normalization::from_data(poses, joints).expect("normalisation");
        let _guard = iknet_bench::nets::architectures::model::torch_rng_lock();
        tch::manual_seed(seed as i64);
        let mut net = IkNet::new_rng_locked(&spec, norm, name.clone()).expect("net");
        drop(_guard);
        net.finalize().expect("finalize");
        out.push((name, net));
    }
    let pth = upstream_dir().join("iknet.pth");
    if pth.is_file() {
        match iknet_bench::nets::import::upstream::load_upstream(&pth) {
            Ok(net) => out.push(("upstream".to_string(), net)),
            Err(e) => eprintln!("skipping upstream net: {e:#}"),
        }
    } else {
        eprintln!(
            "NOTICE: {} absent; upstream net not benchmarked",
            pth.display()
        );
    }
    out
}

fn inference(c: &mut Criterion) {
    iknet_bench::nets::configure_for_rayon_workers().expect("thread setup");
    let fk = open_manipulator_x();
    let (poses, joints) = synthetic_dataset(&fk, 1024, 11).expect("dataset");
    let nets = nets_under_test(&poses, &joints);
    for batch in [1usize, 1024] {
        let mut g = c.benchmark_group(format!("nets_predict_batch{batch}"));
        g.throughput(Throughput::Elements(batch as u64));
        for (name, net) in &nets {
            g.bench_with_input(BenchmarkId::from_parameter(name), &batch, |b, &n| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + n) % poses.len();
                    let batch = &poses[i.min(poses.len() - n)..][..n];
                    black_box(net.predict(black_box(batch)).expect("predict"))
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, inference);
criterion_main!(benches);
