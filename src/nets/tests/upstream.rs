//! The upstream IKNet checkpoint: reference errors reproduced, unreadable files rejected.
use super::{shared, torch_fk_poses};
use crate::datasets::recording::read_recording;
use crate::nets::architectures::model::PoseToJoints;
use std::path::Path;

#[test]
fn upstream_reproduces_reference_errors() {
    let Some(dir) = shared("upstream_reproduces_reference_errors") else {
        return;
    };
    let net = crate::nets::import::upstream::load_upstream(&dir.join("iknet.pth")).unwrap();
    let (_, poses) = read_recording(&dir).unwrap();
    let pred = net.predict(&poses).unwrap();
    let (pos, _) = torch_fk_poses(&pred);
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
    let e = crate::nets::import::upstream::load_upstream(Path::new("/nonexistent/iknet.pth"))
        .unwrap_err();
    assert!(format!("{e:#}").contains("/nonexistent/iknet.pth"));
}

#[test]
fn bad_pth_is_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.pth");
    std::fs::write(&p, b"PK\x03\x04garbage").unwrap();
    let e = format!(
        "{:#}",
        crate::nets::import::upstream::load_upstream(&p).unwrap_err()
    );
    assert!(e.contains("bad.pth"), "{e}");
    if let Some(d) = shared("bad_pth_is_error") {
        let bytes = std::fs::read(d.join("iknet.pth")).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() - 100]).unwrap();
        assert!(crate::nets::import::upstream::load_upstream(&p).is_err());
    }
}
