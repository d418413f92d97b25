//! Training: deterministic for a seed, different across seeds, loss going down, curve written.
use super::tiny_train;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::IkNet;

fn weights(net: &IkNet) -> Vec<(String, Vec<f32>)> {
    let mut v: Vec<_> = net
        .var_store()
        .variables()
        .into_iter()
        .map(|(k, t)| (k, Vec::<f32>::try_from(t.contiguous().view([-1])).unwrap()))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn training_is_deterministic_and_learns() {
    crate::nets::set_intra_op_threads(1).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let curve = dir.path().join("curve.csv");
    for spec in [ArchSpec::improved(), ArchSpec::focused()] {
        let a = tiny_train(9, &spec, 4, Some(curve.clone()));
        let b = tiny_train(9, &spec, 4, None);
        assert_eq!(
            weights(&a.net),
            weights(&b.net),
            "{:?} not deterministic",
            spec.architecture
        );
        assert_eq!(a.history, b.history);
        let c = tiny_train(10, &spec, 4, None);
        assert_ne!(weights(&a.net), weights(&c.net));
        let h = &a.history;
        assert!(h.last().unwrap().train_loss < h[0].train_loss, "{h:?}");
        let text = std::fs::read_to_string(&curve).unwrap();
        assert!(text.starts_with("epoch,train_loss,val_loss,val_joint_mse,lr"));
        assert_eq!(text.lines().count(), h.len() + 1);
    }
}
