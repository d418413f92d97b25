//! `train --robot R` on the 5-, 6- and 7-joint arms: a model folder that answers R's joints,
//! byte-reproducible for a seed, evaluated on R's data, refused by an arm with other joints.
mod common;
use common::run;

fn train(robot: &str, out: &std::path::Path) -> (bool, String) {
    run(&[
        "--robot",
        robot,
        "train",
        "--arch",
        "improved",
        "--seed",
        "3",
        "--samples",
        "400",
        "--epochs",
        "2",
        "--input-encoding",
        "rot6d",
        "--no-progress",
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn every_shipped_arm_trains_a_model_of_its_own_joints() {
    let dir = tempfile::tempdir().unwrap();
    for (robot, joints) in [("so101", 5), ("ur5", 6), ("panda", 7)] {
        let a = dir.path().join(format!("{robot}-a"));
        let (ok, text) = train(robot, &a);
        assert!(ok, "{robot}: {text}");
        // The report's joint MAE row has one value per joint.
        let mae = text
            .lines()
            .find(|l| l.contains("joint MAE"))
            .expect("a joint MAE line");
        assert_eq!(
            mae.split(':').nth(1).unwrap().split_whitespace().count(),
            joints,
            "{robot}: {mae}"
        );
        let b = dir.path().join(format!("{robot}-b"));
        assert!(train(robot, &b).0);
        for f in ["model.safetensors", "model.json", "training_curve.csv"] {
            assert_eq!(
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(b.join(f)).unwrap(),
                "{robot}: {f} differs between two runs of one seed"
            );
        }
        let data = dir.path().join(format!("{robot}.csv"));
        let (ok, text) = run(&[
            "--robot",
            robot,
            "dataset",
            "generate",
            "--samples",
            "50",
            "--seed",
            "9",
            "--out",
            data.to_str().unwrap(),
        ]);
        assert!(ok, "{text}");
        let (ok, text) = run(&[
            "--robot",
            robot,
            "eval",
            "--solver",
            a.to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
        ]);
        assert!(ok && text.contains("on 50 rows"), "{robot}: {text}");
    }
    // The model records the joints it answers; one recorded for other joints is refused.
    let so101 = dir.path().join("so101-a");
    let meta = std::fs::read_to_string(so101.join("model.json")).unwrap();
    assert!(
        meta.contains("\"joint_names\"") && meta.contains("\"shoulder_pan\""),
        "{meta}"
    );
    let renamed = dir.path().join("so101-renamed");
    std::fs::create_dir(&renamed).unwrap();
    std::fs::copy(
        so101.join("model.safetensors"),
        renamed.join("model.safetensors"),
    )
    .unwrap();
    std::fs::write(
        renamed.join("model.json"),
        meta.replace("\"shoulder_pan\"", "\"pan\""),
    )
    .unwrap();
    let (ok, text) = run(&[
        "--robot",
        "so101",
        "eval",
        "--solver",
        renamed.to_str().unwrap(),
        "--data",
        dir.path().join("so101.csv").to_str().unwrap(),
    ]);
    assert!(
        !ok && text.contains("was trained for the joints pan,"),
        "{text}"
    );
    // An SO-101 model on the UR5: refused, naming both counts.
    let data = dir.path().join("ur5.csv");
    let (ok, text) = run(&[
        "--robot",
        "ur5",
        "eval",
        "--solver",
        so101.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
    ]);
    assert!(
        !ok && text.contains("answers 5 joints") && text.contains("has 6"),
        "{text}"
    );
}
