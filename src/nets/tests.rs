//! Unit tests (fast: tiny data, few epochs). Tests needing /work/shared skip with a notice.
use crate::nets::arch::ArchSpec;
use crate::nets::checkpoint::{load_checkpoint, metadata_path, save_checkpoint, Provenance};
use crate::nets::model::{IkNet, PoseJacobian, PoseToJoints};
use crate::nets::normalization::Normalization;
use crate::nets::recording::read_recording;
use crate::nets::torch_fk::open_manipulator_x;
use crate::nets::train::{synthetic_dataset, train, Dataset, TrainConfig};
use std::path::Path;
use tch::Tensor;

fn shared(test: &str) -> Option<std::path::PathBuf> {
    crate::util::reference::reference_for_test(test, "iknet_upstream/joint_states.csv")
        .map(|dir| dir.join("iknet_upstream"))
}

fn random_net(spec: ArchSpec, seed: i64) -> IkNet {
    let fk = open_manipulator_x();
    let (p, j) = synthetic_dataset(&fk, 256, 1).unwrap();
    let _g = crate::nets::model::torch_rng_lock();
    tch::manual_seed(seed);
    let mut n =
        IkNet::new_rng_locked(&spec, Normalization::from_data(&p, &j).unwrap(), "t").unwrap();
    // Give BN non-trivial running statistics so folding is actually exercised.
    let x = crate::nets::input::poses_to_tensor(&p).unwrap();
    for _ in 0..3 {
        let _ = n.forward_train(&x);
    }
    n.finalize().unwrap();
    n
}

#[test]
fn fk_matches_recording() {
    let Some(dir) = shared("fk_matches_recording") else {
        return;
    };
    let (joints, poses) = read_recording(&dir).unwrap();
    assert_eq!(joints.len(), 8758);
    let fk = open_manipulator_x();
    let flat: Vec<f64> = joints.iter().flatten().copied().collect();
    let (pos, quat) = fk
        .forward(&Tensor::from_slice(&flat).view([-1, 4]))
        .unwrap();
    let pos = Vec::<f64>::try_from(pos.contiguous().view([-1])).unwrap();
    let quat = Vec::<f64>::try_from(quat.contiguous().view([-1])).unwrap();
    let (mut max_p, mut max_q) = (0.0f64, 0.0f64);
    for (i, p) in poses.iter().enumerate() {
        for k in 0..3 {
            max_p = max_p.max((pos[3 * i + k] - p[k]).abs());
        }
        let dot: f64 = (0..4).map(|k| quat[4 * i + k] * p[3 + k]).sum();
        max_q = max_q.max(1.0 - dot.abs());
    }
    println!("FK vs recording: max |Δp| = {max_p:.3e} m, max 1-|<q,q'>| = {max_q:.3e}");
    assert!(max_p <= 1e-6, "max position error {max_p}");
    assert!(max_q <= 1e-9, "orientation mismatch {max_q}");
    // float32 reaches 1e-5 m.
    let (pos32, _) = fk
        .forward(
            &Tensor::from_slice(&flat)
                .view([-1, 4])
                .to_kind(tch::Kind::Float),
        )
        .unwrap();
    let pos32 = Vec::<f32>::try_from(pos32.contiguous().view([-1])).unwrap();
    let pos32 = &pos32;
    let max32 = poses
        .iter()
        .enumerate()
        .flat_map(|(i, p)| (0..3).map(move |k| (pos32[3 * i + k] as f64 - p[k]).abs()))
        .fold(0.0, f64::max);
    assert!(max32 <= 1e-5, "f32 max position error {max32}");
}

#[test]
fn fk_rejects_bad_shape() {
    let fk = open_manipulator_x();
    assert!(fk
        .forward(&Tensor::zeros([3, 5], (tch::Kind::Float, tch::Device::Cpu)))
        .is_err());
}

#[test]
fn upstream_reproduces_reference_errors() {
    let Some(dir) = shared("upstream_reproduces_reference_errors") else {
        return;
    };
    let net = crate::nets::upstream::load_upstream(&dir.join("iknet.pth")).unwrap();
    let (_, poses) = read_recording(&dir).unwrap();
    let pred = net.predict(&poses).unwrap();
    let fk = open_manipulator_x();
    let flat: Vec<f64> = pred.iter().flatten().copied().collect();
    let (pos, _) = fk
        .forward(&Tensor::from_slice(&flat).view([-1, 4]))
        .unwrap();
    let pos = Vec::<f64>::try_from(pos.contiguous().view([-1])).unwrap();
    let mut err: Vec<f64> = poses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            ((0..3).map(|k| (pos[3 * i + k] - p[k]).powi(2)).sum::<f64>()).sqrt() * 1000.0
        })
        .collect();
    err.sort_by(f64::total_cmp);
    let mean = err.iter().sum::<f64>() / err.len() as f64;
    let q = |f: f64| {
        // Linear interpolation between closest ranks (numpy's default percentile).
        let h = f * (err.len() - 1) as f64;
        let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
        err[lo] + (h - lo as f64) * (err[hi] - err[lo])
    };
    let (median, p95) = (q(0.5), q(0.95));
    println!("upstream on recording: mean {mean:.2} mm, median {median:.2} mm, p95 {p95:.2} mm over {} rows", err.len());
    assert_eq!(err.len(), 8758);
    assert!((mean - 37.7).abs() <= 0.1, "mean {mean}");
    assert!((median - 29.0).abs() <= 0.1, "median {median}");
    // The reference p95 is quoted to 3 significant figures ("103 mm").
    assert!((p95 - 103.0).abs() <= 0.5, "p95 {p95}");
    // Folded fast path agrees with libtorch.
    let a = net.predict_folded(&poses[..64]).unwrap();
    let b = net.predict_tch(&poses[..64]).unwrap();
    for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
        assert!((x - y).abs() < 1e-4, "{x} vs {y}");
    }
}

#[test]
fn upstream_missing_file_is_error() {
    let e = crate::nets::upstream::load_upstream(Path::new("/nonexistent/iknet.pth")).unwrap_err();
    assert!(format!("{e:#}").contains("/nonexistent/iknet.pth"));
}

#[test]
fn folded_path_matches_tch_for_all_architectures() {
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 40, 7).unwrap();
    for spec in [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ] {
        let net = random_net(spec.clone(), 3);
        let a = net.predict_folded(&p).unwrap();
        let b = net.predict_tch(&p).unwrap();
        let md = a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            md < 1e-4,
            "{:?}: folded vs tch max diff {md}",
            spec.architecture
        );
    }
}

/// Batch-1 (GEMV), register-tile remainders (12/8/4/2/1 poses) and chunk boundaries (96
/// poses) all agree with libtorch and with each other.
#[test]
fn folded_batches_match_tch_at_every_size() {
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 250, 8).unwrap();
    for spec in [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ] {
        let net = random_net(spec.clone(), 4);
        let all = net.predict(&p).unwrap();
        let tch = net.predict_tch(&p).unwrap();
        let md = |a: &[[f64; 4]], b: &[[f64; 4]]| {
            a.iter()
                .flatten()
                .zip(b.iter().flatten())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            md(&all, &tch) < 1e-4,
            "{:?}: batch vs tch",
            spec.architecture
        );
        for n in [1, 2, 5, 13, 97] {
            let part = net.predict(&p[..n]).unwrap();
            assert!(
                md(&part, &all[..n]) < 1e-5,
                "{:?}: batch {n} vs batch 250",
                spec.architecture
            );
        }
        for (i, pose) in p.iter().enumerate().step_by(17) {
            let one = net.predict(std::slice::from_ref(pose)).unwrap();
            assert!(
                md(&one, &all[i..i + 1]) < 1e-5,
                "{:?}: pose {i}",
                spec.architecture
            );
        }
    }
}

/// The SIMD kernels (whichever this CPU runs) match the portable kernel for every residual
/// mode, odd widths (16-wide tail panels) and batch sizes.
#[test]
fn gemm_kernels_match_portable_reference() {
    use crate::nets::gemm::{Packed, Residual};
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5
    };
    for (ni, no) in [
        (7, 400),
        (400, 300),
        (128, 64),
        (50, 4),
        (100, 50),
        (64, 128),
    ] {
        let w: Vec<f64> = (0..ni * no).map(|_| rnd()).collect();
        let b: Vec<f64> = (0..no).map(|_| rnd()).collect();
        let l = Packed::new(ni, no, &w, &b);
        let ld = 416;
        // Densities below 3/4 send batch 1 through the zero-skipping kernel; 0.0 leaves no
        // nonzero input at all.
        for (n, density) in [1, 2, 3, 12, 25]
            .into_iter()
            .flat_map(|n| [(n, 1.0), (n, 0.5), (n, 0.1), (n, 0.0)])
        {
            let x: Vec<f32> = (0..n * ld)
                .map(|_| {
                    let v = rnd() as f32;
                    if rnd() + 0.5 < density {
                        v
                    } else {
                        0.0
                    }
                })
                .collect();
            let r: Vec<f32> = (0..n * ld).map(|_| rnd() as f32).collect();
            for mode in 0..3 {
                let relu = mode != 1;
                let res = (mode > 0).then_some((r.as_slice(), ld));
                let mut want = r.clone();
                l.apply_forced(false, &x, ld, n, &mut want, ld, res, relu);
                let mut avx2 = r.clone();
                l.apply_forced(true, &x, ld, n, &mut avx2, ld, res, relu);
                let mut got = r.clone();
                let mode_res = match mode {
                    0 => Residual::None,
                    1 => Residual::Other(&r, ld),
                    _ => Residual::InPlace,
                };
                l.apply(&x, ld, n, &mut got, ld, mode_res, relu);
                for p in 0..n {
                    for o in 0..l.out_pad {
                        let a = want[p * ld + o];
                        for (what, b) in [("dispatch", got[p * ld + o]), ("avx2", avx2[p * ld + o])]
                        {
                            assert!(
                                (a - b).abs() <= 1e-4 * (1.0 + a.abs()),
                                "{what} {ni}x{no} n={n} density={density} mode={mode} pose {p} out {o}: {a} vs {b}"
                            );
                        }
                        if o >= no && mode == 0 {
                            assert_eq!(got[p * ld + o], 0.0, "padded output must be 0");
                        }
                    }
                }
            }
        }
    }
}

/// Batch 1 with mostly zero inputs (the zero-skipping path) keeps the dense semantics for NaN
/// inputs and non-finite weights (0·inf = NaN), and wide layers (> 1024 inputs) stay dense.
#[test]
fn batch1_zero_skipping_keeps_dense_semantics_at_the_edges() {
    use crate::nets::gemm::{Packed, Residual};
    let same =
        |a: f32, b: f32| (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-4 * (1.0 + a.abs());
    let run = |l: &Packed, x: &[f32]| {
        let ld = x.len().max(l.out_pad);
        let mut x = x.to_vec();
        x.resize(ld, 0.0);
        let (mut want, mut got) = (vec![0f32; ld], vec![0f32; ld]);
        // No ReLU here: max(NaN, 0) is 0 in both kernels, which would hide a dropped NaN.
        l.apply_forced(false, &x, ld, 1, &mut want, ld, None, false);
        l.apply(&x, ld, 1, &mut got, ld, Residual::None, false);
        (want, got)
    };
    let (ni, no) = (40, 40);
    let w: Vec<f64> = (0..ni * no)
        .map(|k| ((k * 37 % 101) as f64 - 50.0) / 50.0)
        .collect();
    let b = vec![0.1; no];
    let mut x = vec![0f32; ni];
    x[3] = 0.5;
    x[17] = f32::NAN;
    let l = Packed::new(ni, no, &w, &b);
    let (want, got) = run(&l, &x);
    assert!(
        want[..no].iter().all(|v| v.is_nan()),
        "NaN input reaches every output"
    );
    assert!(want.iter().zip(&got).all(|(a, b)| same(*a, *b)));
    // An infinite weight on a zero input: the dense math gives NaN for its output.
    let mut w_inf = w.clone();
    w_inf[5 * ni + 9] = f64::INFINITY;
    x[17] = 0.0;
    let l = Packed::new(ni, no, &w_inf, &b);
    let (want, got) = run(&l, &x);
    assert!(want[5].is_nan());
    assert!(
        want.iter().zip(&got).all(|(a, b)| same(*a, *b)),
        "{:?} vs {:?}",
        &want[..8],
        &got[..8]
    );
    // Subnormal weights are flushed to zero at packing (they cost a microcode assist per
    // FMA): the result equals that of exact zeros, bit for bit.
    // All weights subnormal and no bias: unflushed, the sums would be subnormal but nonzero.
    let w_sub = vec![1e-40; ni * no];
    let w_zero = vec![0.0; ni * no];
    let x: Vec<f32> = (0..ni).map(|i| 1.0 + (i as f32 * 0.37).cos()).collect();
    let zero_bias = vec![0.0; no];
    let (_, got_sub) = run(&Packed::new(ni, no, &w_sub, &zero_bias), &x);
    let (_, got_zero) = run(&Packed::new(ni, no, &w_zero, &zero_bias), &x);
    assert_eq!(got_sub, got_zero);
    // Wider than the index buffer: dense path, same numbers.
    let (ni, no) = (1100, 16);
    let w: Vec<f64> = (0..ni * no)
        .map(|k| ((k * 13 % 97) as f64 - 48.0) / 480.0)
        .collect();
    let l = Packed::new(ni, no, &w, &vec![0.0; no]);
    let x: Vec<f32> = (0..ni)
        .map(|i| if i % 3 == 0 { (i as f32).sin() } else { 0.0 })
        .collect();
    let (want, got) = run(&l, &x);
    assert!(want.iter().zip(&got).all(|(a, b)| same(*a, *b)));
}

#[test]
fn predict_rejects_nan_and_handles_empty() {
    let net = random_net(ArchSpec::focused(), 1);
    let mut p = [[0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]];
    assert!(net.predict(&[]).unwrap().is_empty());
    p[0][4] = f64::NAN;
    let e = net.predict(&p).unwrap_err().to_string();
    assert!(e.contains("pose 0"), "{e}");
    assert!(net.predict_tch(&p).is_err());
    assert!(net.jacobian(&p).is_err());
}

#[test]
fn jacobian_matches_finite_differences() {
    let net = random_net(ArchSpec::improved(), 5);
    let fk = open_manipulator_x();
    let (p, _) = synthetic_dataset(&fk, 3, 11).unwrap();
    let jac = net.jacobian(&p).unwrap();
    let mut bad = 0;
    assert_eq!(jac.len(), 3 * 4 * 7);
    let h = 1e-4;
    for n in 0..3 {
        for i in 0..7 {
            let (mut a, mut b) = (p[n], p[n]);
            a[i] += h;
            b[i] -= h;
            let ya = net.predict_tch(&[a]).unwrap()[0];
            let yb = net.predict_tch(&[b]).unwrap()[0];
            for j in 0..4 {
                let fd = (ya[j] - yb[j]) / (2.0 * h);
                let g = jac[n * 28 + j * 7 + i];
                if (fd - g).abs() > 2e-2 * (1.0 + g.abs()) {
                    println!("n{n} j{j} i{i}: fd {fd} vs autograd {g}");
                    bad += 1;
                }
            }
        }
    }
    // ReLU kinks inside ±h can break single entries; the bulk must agree.
    assert!(
        bad <= 2,
        "{bad} of 84 Jacobian entries disagree with finite differences"
    );
}

fn tiny_train(
    seed: u64,
    spec: &ArchSpec,
    epochs: usize,
    curve: Option<std::path::PathBuf>,
) -> crate::nets::train::TrainOutcome {
    let fk = open_manipulator_x();
    let (p, j) = synthetic_dataset(&fk, 384, 42).unwrap();
    let (vp, vj) = synthetic_dataset(&fk, 128, 43).unwrap();
    let cfg = TrainConfig {
        max_epochs: epochs,
        seed,
        show_progress: false,
        curve_csv: curve,
        ..Default::default()
    };
    train(
        spec,
        &fk,
        Dataset {
            poses: &p,
            joints: &j,
        },
        Dataset {
            poses: &vp,
            joints: &vj,
        },
        &cfg,
    )
    .unwrap()
}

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

#[test]
fn checkpoint_roundtrip_and_corruption() {
    let out = tiny_train(1, &ArchSpec::focused(), 2, None);
    let dir = tempfile::tempdir().unwrap();
    let w = dir.path().join("focused.safetensors");
    let prov = Provenance {
        crate_version: "nets-test 0.1.0".into(),
        seed: Some(1),
        dataset_sha256: Some(out.dataset_sha256.clone()),
        metrics: [("best_val_loss".to_string(), out.best_val_loss)]
            .into_iter()
            .collect(),
        ..Default::default()
    };
    save_checkpoint(&out.net, &prov, &w).unwrap();
    let (net, meta) = load_checkpoint(&w).unwrap();
    assert_eq!(
        meta.dataset_sha256.as_deref(),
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
    for spec in [
        ArchSpec::original(),
        ArchSpec::improved(),
        ArchSpec::focused(),
    ] {
        let net = random_net(spec.clone(), 2);
        let path = dir.path().join(format!("{}.pt", spec.architecture_name()));
        crate::nets::torchscript::export_torchscript(&net, &path).unwrap();
        let ts = crate::nets::torchscript::TorchScriptSolver::load(&path).unwrap();
        let a = ts.predict(&p).unwrap();
        let b = net.predict_tch(&p).unwrap();
        let md = a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            md <= 1e-6,
            "{:?}: torchscript vs native {md}",
            spec.architecture
        );
        let ja = ts.jacobian(&p[..2]).unwrap();
        let jb = net.jacobian(&p[..2]).unwrap();
        let md = ja
            .iter()
            .zip(&jb)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(md <= 1e-5, "jacobian diff {md}");
    }
    assert!(
        crate::nets::torchscript::TorchScriptSolver::load(&dir.path().join("none.pt")).is_err()
    );
    std::fs::write(dir.path().join("junk.pt"), b"junk").unwrap();
    assert!(
        crate::nets::torchscript::TorchScriptSolver::load(&dir.path().join("junk.pt")).is_err()
    );
}

#[test]
fn bad_pth_is_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.pth");
    std::fs::write(&p, b"PK\x03\x04garbage").unwrap();
    let e = format!(
        "{:#}",
        crate::nets::upstream::load_upstream(&p).unwrap_err()
    );
    assert!(e.contains("bad.pth"), "{e}");
    if let Some(d) = shared("bad_pth_is_error") {
        let bytes = std::fs::read(d.join("iknet.pth")).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() - 100]).unwrap();
        assert!(crate::nets::upstream::load_upstream(&p).is_err());
    }
}

/// Large batches run their chunks on rayon's pool: the joints are bit-identical for 1 and 2
/// threads and equal to predicting the chunks one call at a time.
#[test]
fn parallel_batches_are_bit_identical_to_serial() {
    let net = random_net(ArchSpec::improved(), 5);
    let fk = open_manipulator_x();
    let (poses, _) = synthetic_dataset(&fk, 1000, 77).unwrap();
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| net.predict(&poses).unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one, two);
    let chunked: Vec<[f64; 4]> = poses
        .chunks(96)
        .flat_map(|c| net.predict(c).unwrap())
        .collect();
    assert_eq!(two, chunked);
}
