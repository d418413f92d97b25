//! Attribution cost per method (issue 5 targets: exact Shapley for 20 test points × 50 background
//! rows ≤ 2 s per architecture; local attributions for 5,000 scenes ≤ 60 s).
//! Networks are seeded random initialisations of each architecture: the cost depends on the
//! architecture, not on the trained weights.
use criterion::{criterion_group, criterion_main, Criterion};
use iknet_bench::explain::explain_points;
use iknet_bench::kinematics::ArmChain;
use iknet_bench::nets::ArchSpec;
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::neural::seeded_untrained;
use iknet_bench::solvers::{AnalyticIk, IkSolver};
use iknet_bench::xai::{self, solver_model::SolverModel};

fn net(spec: ArchSpec, name: &str) -> Box<dyn IkSolver> {
    seeded_untrained(&spec, name, 1).unwrap()
}

fn attribution(c: &mut Criterion) {
    iknet_bench::nets::configure_for_rayon_workers().unwrap();
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let (bg, test) = explain_points(&chain, 50, 20, 0);
    let solvers: Vec<Box<dyn IkSolver>> = vec![
        Box::new(AnalyticIk::new(chain.clone()).unwrap()),
        net(ArchSpec::original(), "original"),
        net(ArchSpec::improved(), "improved"),
        net(ArchSpec::focused(), "focused"),
    ];
    let mut g = c.benchmark_group("xai");
    g.sample_size(10);
    for s in &solvers {
        let model = SolverModel {
            solver: s.as_ref(),
            joints: 4,
        };
        g.bench_function(format!("exact_shapley_20x50/{}", s.name()), |b| {
            b.iter(|| xai::exact_shapley_many(&model, &test, &bg).unwrap())
        });
        g.bench_function(format!("exact_shapley_1x50/{}", s.name()), |b| {
            b.iter(|| xai::exact_shapley(&model, &test[..7], &bg).unwrap())
        });
        g.bench_function(format!("kernel_shap_20x50/{}", s.name()), |b| {
            b.iter(|| {
                xai::kernel_shap_many(
                    &model,
                    &test,
                    &bg,
                    &xai::KernelShapConfig {
                        nsamples: 64,
                        seed: 0,
                    },
                )
                .unwrap()
            })
        });
        g.bench_function(format!("permutation_70rows/{}", s.name()), |b| {
            b.iter(|| {
                xai::permutation_importance(
                    &model,
                    &bg,
                    &xai::PermutationConfig {
                        n_repeats: 5,
                        seed: 0,
                    },
                )
                .unwrap()
            })
        });
        g.bench_function(format!("pdp_20grid/{}", s.name()), |b| {
            b.iter(|| xai::partial_dependence(&model, &bg, 20).unwrap())
        });
        // The bench's local balance: exact Shapley at a target pose against 8 background rows.
        let (bg8, xs) = explain_points(&chain, 8, 500, 7);
        g.bench_function(format!("local_balance_500_scenes/{}", s.name()), |b| {
            b.iter(|| xai::exact_shapley_many(&model, &xs, &bg8).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, attribution);
criterion_main!(benches);
