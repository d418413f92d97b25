//! Inference latency (batch 1) and throughput (batch 1024) of `predict()` for the three IKNet
//! architectures with seeded random weights and, when present, the upstream IKNet (trained).
//! Batch 1 cycles through 1,024 different poses: the batch-1 kernel skips the weight rows of
//! zero ReLU activations, so its cost depends on the input (and on how sparse the trained
//! net's activations are; `benchmarks/solvers.rs` measures the trained zoo). One intra-op
//! libtorch thread, as in the harness.
//!
//! `onnx_predict_batch{1,1024}`: ONNX files through tract and through the native kernels they
//! fold into (`nets::import::onnx_fold`): the plain-MLP fixture `tests/fixtures/onnx/mlp_std.onnx`
//! (7 → 32 → 32 → 4, as torch.onnx.export writes it), the upstream `iknet.onnx` when present,
//! and any files listed in `IKNET_BENCH_ONNX` (comma-separated paths, e.g. your own export).
use criterion::measurement::WallTime;
use criterion::{
    black_box, criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
use iknet_bench::kinematics::Joints;
use iknet_bench::nets::architectures::arch::ArchSpec;
use iknet_bench::nets::architectures::model::{IkNet, PoseToJoints};
use iknet_bench::nets::architectures::normalization::Normalization;
use iknet_bench::nets::import::onnx::OnnxNet;
use iknet_bench::nets::training::torch_fk::open_manipulator_x;
use iknet_bench::nets::training::train::synthetic_dataset;
use iknet_bench::util::reference::upstream_dir;

fn nets_under_test(poses: &[[f64; 7]], joints: &[Joints]) -> Vec<(String, IkNet)> {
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

/// `net.predict` on `batch` consecutive poses, walking through `poses` batch by batch.
fn bench_predict(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: BenchmarkId,
    batch: usize,
    net: &dyn PoseToJoints,
    poses: &[[f64; 7]],
) {
    g.bench_with_input(id, &batch, |b, &n| {
        let mut i = 0;
        b.iter(|| {
            i = (i + n) % poses.len();
            let batch = &poses[i.min(poses.len() - n)..][..n];
            black_box(net.predict(black_box(batch)).expect("predict"))
        })
    });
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
            bench_predict(
                &mut g,
                BenchmarkId::from_parameter(name),
                batch,
                net,
                &poses,
            );
        }
        g.finish();
    }
}

/// (label, tract-only net, folded net) for every ONNX file under test that folds.
fn onnx_under_test() -> Vec<(String, OnnxNet, OnnxNet)> {
    let mut files =
        vec![std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/onnx/mlp_std.onnx")];
    let upstream = upstream_dir().join("iknet.onnx");
    if upstream.is_file() {
        files.push(upstream);
    } else {
        eprintln!(
            "NOTICE: {} absent; upstream ONNX not benchmarked",
            upstream.display()
        );
    }
    if let Ok(list) = std::env::var("IKNET_BENCH_ONNX") {
        files.extend(list.split(',').filter(|s| !s.is_empty()).map(Into::into));
    }
    let mut out = Vec::new();
    for file in files {
        let label = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let folded = OnnxNet::load(&file).expect("ONNX model");
        if !folded.is_folded() {
            eprintln!(
                "NOTICE: {} is not folded ({}); tract only",
                file.display(),
                folded.fold_refusal().unwrap_or("?")
            );
        }
        let tract = OnnxNet::load(&file).expect("ONNX model").without_folding();
        out.push((label, tract, folded));
    }
    out
}

fn onnx_inference(c: &mut Criterion) {
    iknet_bench::nets::configure_for_rayon_workers().expect("thread setup");
    let fk = open_manipulator_x();
    let (poses, _) = synthetic_dataset(&fk, 1024, 11).expect("dataset");
    let nets = onnx_under_test();
    for batch in [1usize, 1024] {
        let mut g = c.benchmark_group(format!("onnx_predict_batch{batch}"));
        g.throughput(Throughput::Elements(batch as u64));
        for (label, tract, folded) in &nets {
            let mut runs = vec![("tract", tract)];
            if folded.is_folded() {
                runs.push(("folded", folded));
            }
            for (path, net) in runs {
                let id = BenchmarkId::new(label.as_str(), path);
                bench_predict(&mut g, id, batch, net, &poses);
            }
        }
        g.finish();
    }
}

criterion_group!(benches, inference, onnx_inference);
criterion_main!(benches);
