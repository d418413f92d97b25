//! Checkpoint round-trips: safetensors + JSON metadata (and every corruption caught), and the
//! TorchScript export.
use super::{all_architectures, max_abs_diff, max_joint_diff, random_net, tiny_train};
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::{PoseJacobian, PoseToJoints};
use crate::nets::import::checkpoint::{
    load_checkpoint, metadata_path, save_checkpoint, Provenance, Training,
};
use crate::nets::training::torch_fk::open_manipulator_x;
use crate::nets::training::train::synthetic_dataset;
use std::path::Path;
use tch::Tensor;

#[test]
fn checkpoint_roundtrip_and_corruption() {
    let out = tiny_train(1, &ArchSpec::focused(), 2, None);
    let dir = tempfile::tempdir().unwrap();
    let w = dir.path().join("focused.safetensors");
    let prov = Provenance {
        crate_version: "nets-test 0.1.0".into(),
        training: Training {
            seed: Some(1),
            dataset_sha256: Some(out.dataset_sha256.clone()),
            metrics: [("best_val_loss".to_string(), out.best_val_loss)]
                .into_iter()
                .collect(),
            ..Default::default()
        },
    };
    save_checkpoint(&out.net, &prov, &w).unwrap();
    let (net, meta) = load_checkpoint(&w).unwrap();
    assert_eq!(
        meta.training.dataset_sha256.as_deref(),
        Some(out.dataset_sha256.as_str())
    );
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 20, 3).unwrap();
    assert_eq!(net.predict(&p).unwrap(), out.net.predict(&p).unwrap());

    let good_w = std::fs::read(&w).unwrap();
    let good_m = std::fs::read_to_string(metadata_path(&w)).unwrap();
    let err = |w: &Path| format!("{}", load_checkpoint(w).unwrap_err());

    // Truncated weights.
    std::fs::write(&w, &good_w[..good_w.len() / 2]).unwrap();
    let e = err(&w);
    assert!(e.contains("focused.safetensors"), "{e}");
    // Garbage JSON.
    std::fs::write(&w, &good_w).unwrap();
    std::fs::write(metadata_path(&w), "{not json").unwrap();
    let e = err(&w);
    assert!(e.contains("focused.json") && e.contains("JSON"), "{e}");
    // Unknown architecture.
    std::fs::write(
        metadata_path(&w),
        good_m.replace("\"focused\"", "\"fancy\""),
    )
    .unwrap();
    let e = err(&w);
    assert!(e.contains("fancy") || e.contains("unknown variant"), "{e}");
    std::fs::write(metadata_path(&w), &good_m).unwrap();
    // Wrong shape / missing key: rewrite the weights with an altered tensor set.
    let mut tensors = Tensor::read_safetensors(&w).unwrap();
    let i = tensors.iter().position(|(k, _)| k == "fc1.weight").unwrap();
    tensors[i].1 = Tensor::zeros([3, 3], (tch::Kind::Float, tch::Device::Cpu));
    Tensor::write_safetensors(&tensors, &w).unwrap();
    let e = err(&w);
    assert!(e.contains("fc1.weight") && e.contains("shape"), "{e}");
    let _ = tensors.remove(i);
    Tensor::write_safetensors(&tensors, &w).unwrap();
    let e = err(&w);
    assert!(e.contains("fc1.weight") && e.contains("missing"), "{e}");
    // Same structure, modified values: caught by the sha256.
    std::fs::write(&w, &good_w).unwrap();
    let mut t = Tensor::read_safetensors(&w).unwrap();
    t[0].1 = &t[0].1 + 1.0;
    Tensor::write_safetensors(&t, &w).unwrap();
    let e = err(&w);
    assert!(e.contains("sha256"), "{e}");
    // Missing files.
    let e = err(&dir.path().join("absent.safetensors"));
    assert!(e.contains("absent.json"), "{e}");
}

#[test]
fn torchscript_trace_matches_native() {
    let dir = tempfile::tempdir().unwrap();
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 50, 5).unwrap();
    for spec in all_architectures() {
        let net = random_net(spec.clone(), 2);
        let path = dir.path().join(format!(
            "{}-{}.pt",
            spec.architecture_name(),
            spec.input.name()
        ));
        crate::nets::import::torchscript::export_torchscript(&net, &path).unwrap();
        let ts = crate::nets::import::torchscript::TorchScriptSolver::load(&path).unwrap();
        let a = ts.predict(&p).unwrap();
        let b = net.predict_tch(&p).unwrap();
        let md = max_joint_diff(&a, &b);
        assert!(
            md <= 1e-6,
            "{:?}: torchscript vs native {md}",
            spec.architecture
        );
        let ja = ts.jacobian(&p[..2]).unwrap();
        let jb = net.jacobian(&p[..2]).unwrap();
        let md = max_abs_diff(&ja, &jb);
        assert!(md <= 1e-5, "jacobian diff {md}");
    }
    assert!(
        crate::nets::import::torchscript::TorchScriptSolver::load(&dir.path().join("none.pt"))
            .is_err()
    );
    std::fs::write(dir.path().join("junk.pt"), b"junk").unwrap();
    assert!(
        crate::nets::import::torchscript::TorchScriptSolver::load(&dir.path().join("junk.pt"))
            .is_err()
    );
}
