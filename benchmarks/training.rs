//! Training speed: one optimiser step (forward, FK pose loss and its gradient, backward, Adam)
//! of each IKNet architecture at batch 128 with one intra-op libtorch thread, exactly the step
//! `train` runs (`nets::training::train_step::Trainer::step`). `scripts/anchor-training.sh` runs this
//! beside the same step in PyTorch eager and prints both. The second group times the step as it
//! was before, with the loss through tch autograd (`nets::training::loss::pose_loss`), for comparison.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use iknet_bench::nets::architectures::arch::ArchSpec;
use iknet_bench::nets::architectures::input::{joints_to_tensor, poses_to_tensor};
use iknet_bench::nets::architectures::model::IkNet;
use iknet_bench::nets::architectures::normalization::Normalization;
use iknet_bench::nets::training::config::TrainConfig;
use iknet_bench::nets::training::loss::pose_loss;
use iknet_bench::nets::training::torch_fk::open_manipulator_x;
use iknet_bench::nets::training::train::synthetic_dataset;
use iknet_bench::nets::training::train_step::Trainer;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use tch::nn::OptimizerConfig;
use tch::Tensor;

const BATCH: usize = 128;

/// The three architectures, each with `make` called under libtorch's RNG lock after seeding it.
fn seeded_per_architecture<T>(mut make: impl FnMut(&ArchSpec) -> T) -> Vec<(String, T)> {
    [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ]
    .iter()
    .map(|spec| {
        let _guard = iknet_bench::nets::architectures::model::torch_rng_lock();
        tch::manual_seed(1);
        (spec.architecture_name(), make(spec))
    })
    .collect()
}

fn training_step(c: &mut Criterion) {
    iknet_bench::nets::set_intra_op_threads(1).expect("one intra-op thread");
    let fk = open_manipulator_x();
    let (poses, joints) = synthetic_dataset(&fk, 20_000, 1).expect("dataset");
    let (inputs, joint_t) = (
        poses_to_tensor(&poses).expect("poses"),
        joints_to_tensor(&joints).expect("joints"),
    );
    let mut order: Vec<i64> = (0..poses.len() as i64).collect();
    order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(1));
    let cfg = TrainConfig::default();
    let mut g = c.benchmark_group("training_step_batch128");
    let norm = Normalization::from_data(&poses, &joints).expect("normalisation");
    let trainers = seeded_per_architecture(|spec| {
        Trainer::new_rng_locked(spec, norm.clone(), &fk, &cfg).expect("trainer")
    });
    for (name, mut trainer) in trainers {
        g.bench_function(BenchmarkId::from_parameter(&name), |b| {
            let mut batches = order.chunks_exact(BATCH).cycle();
            b.iter(|| {
                let batch = batches.next().expect("cycle");
                trainer
                    .step(&inputs, &joint_t, &poses, batch)
                    .expect("training step")
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("training_step_autograd_loss_batch128");
    let nets = seeded_per_architecture(|spec| {
        IkNet::new_rng_locked(spec, norm.clone(), "autograd").expect("net")
    });
    for (name, mut net) in nets {
        let mut opt = tch::nn::Adam {
            wd: cfg.weight_decay,
            ..Default::default()
        }
        .build(net.var_store(), cfg.lr)
        .expect("adam");
        g.bench_function(BenchmarkId::from_parameter(&name), |b| {
            let mut batches = order.chunks_exact(BATCH).cycle();
            b.iter(|| {
                let bi = Tensor::from_slice(batches.next().expect("cycle"));
                let p = inputs.index_select(0, &bi);
                let pred = net.forward_train(&p);
                let loss = pose_loss(&fk, &cfg.loss, &pred, &p).expect("loss").total;
                opt.backward_step(&loss);
                loss.double_value(&[])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, training_step);
criterion_main!(benches);
