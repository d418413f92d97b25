//! `+mc<N>` (MC-dropout) against independent truths: with a vanishing dropout rate every mask
//! keeps every unit, so the mean equals the eval-mode network (batch norm must stay in eval
//! mode for this); with a real rate it differs, is seeded (same seed ⇒ same bytes), and a pose's
//! answer does not depend on the batch it is in.
use iknet_bench::datasets::generate;
use iknet_bench::kinematics::ArmChain;
use iknet_bench::nets::{ArchSpec, Architecture, IkNet, Normalization};
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::mc_dropout::McDropout;
use iknet_bench::solvers::IkSolver;

fn net(arch: Architecture, dropout: f64) -> IkNet {
    let spec = ArchSpec {
        dropout,
        ..ArchSpec::of(arch)
    };
    tch::manual_seed(3);
    let mut n = IkNet::new(&spec, Normalization::identity(4), "net").unwrap();
    n.finalize().unwrap();
    n
}

fn poses() -> Vec<[f64; 7]> {
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    generate(&chain, 20, 4).iter().map(|r| r.pose).collect()
}

fn max_diff(a: &[iknet_bench::kinematics::Joints], b: &[iknet_bench::kinematics::Joints]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..4).map(move |j| (x[j] - y[j]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_vanishing_rate_reproduces_eval_mode_for_every_architecture() {
    let poses = poses();
    for arch in [
        Architecture::Original,
        Architecture::Improved,
        Architecture::Focused,
    ] {
        let n = net(arch, 1e-9);
        let eval = n.predict_tch(&poses).unwrap();
        let mc = n.predict_mc(&poses, 4, 0).unwrap();
        assert!(
            max_diff(&eval, &mc) < 1e-4,
            "{arch:?}: {}",
            max_diff(&eval, &mc)
        );
    }
}

#[test]
fn masks_are_seeded_batch_independent_and_change_the_answer() {
    let poses = poses();
    for arch in [
        Architecture::Original,
        Architecture::Improved,
        Architecture::Focused,
    ] {
        let n = net(arch, 0.3);
        let eval = n.predict_tch(&poses).unwrap();
        let a = n.predict_mc(&poses, 5, 7).unwrap();
        let b = n.predict_mc(&poses, 5, 7).unwrap();
        let other = n.predict_mc(&poses, 5, 8).unwrap();
        assert_eq!(a, b, "{arch:?}: same seed, same bytes");
        assert!(
            max_diff(&a, &other) > 1e-4,
            "{arch:?}: another seed, other masks"
        );
        assert!(
            max_diff(&a, &eval) > 1e-4,
            "{arch:?}: dropout changes the answer"
        );
        let alone = n.predict_mc(&poses[7..8], 5, 7).unwrap();
        assert!(
            max_diff(&alone, &a[7..8]) < 1e-5,
            "{arch:?}: batch independence"
        );
        // One mask (item 0 of the seed's stream) is not the mean of five.
        let one = n.predict_mc(&poses, 1, 7).unwrap();
        assert!(max_diff(&one, &a) > 1e-6);
    }
}

#[test]
fn a_network_without_dropout_is_refused() {
    let n = net(Architecture::Improved, 0.0);
    let e = n.predict_mc(&poses(), 3, 0).err().unwrap().to_string();
    assert!(e.contains("no"), "{e}");
    let solver = McDropout {
        net: net(Architecture::Focused, 0.05),
        masks: 3,
        seed: 0,
        label: "focused".into(),
    };
    assert_eq!(solver.name(), "focused+mc3");
    assert_eq!(solver.solve_raw(&poses()).unwrap().len(), 20);
}
