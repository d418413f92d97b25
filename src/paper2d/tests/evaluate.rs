use std::f64::consts::FRAC_PI_2;

use super::close;
use crate::paper2d::{evaluate, EvalConfig, Obstacle, Scenario, PUBLISHED};

fn scenarios() -> Vec<Scenario> {
    vec![
        Scenario {
            seed: 0,
            index: 0,
            obstacles: vec![
                Obstacle {
                    center: [4.5, 1.2],
                    radius: 0.5,
                    height: 1.0,
                },
                Obstacle {
                    center: [1.0, -3.0],
                    radius: 1.0,
                    height: 1.0,
                },
            ],
            target: [5.0, 1.0],
        },
        Scenario {
            seed: 0,
            index: 1,
            obstacles: vec![Obstacle {
                center: [0.5, 3.0],
                radius: 0.6,
                height: 1.0,
            }],
            target: [0.0, 6.3],
        },
    ]
}

#[test]
fn known_configurations_give_hand_values() {
    // Solver: straight along +x for the first target, along +y for the second.
    let solver = |inputs: &[[f64; 7]]| -> crate::Result<Vec<[f64; 4]>> {
        // Inputs are [x, y, z = 0, identity quaternion (0,0,0,1)].
        assert_eq!(inputs[0], [5.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(inputs[1], [0.0, 6.3, 0.0, 0.0, 0.0, 0.0, 1.0]);
        Ok(vec![[0.0; 4], [FRAC_PI_2, 0.0, 0.0, 0.0]])
    };
    let e = evaluate(&solver, &scenarios(), &EvalConfig::default()).unwrap();
    // Scenario 0, arm along x to (6.3, 0): obstacle 0 at (4.5,1.2) is 1.2
    // above segment 2 ((3.8,0)–(5.3,0)) → 0.7; obstacle 1 is 3 below
    // segment 0 → 2.0. Target error √(1.3² + 1²) = √2.69.
    let s0 = &e.scenarios[0];
    close(s0.min_clearance, 0.7, 1e-12);
    assert_eq!(s0.critical_segment, Some(2));
    assert_eq!(s0.critical_obstacle, Some(0));
    assert!(!s0.collision);
    close(s0.target_error, 2.69f64.sqrt(), 1e-12);
    // Scenario 1, arm along y: the obstacle centre is 0.5 from the line x = 0
    // at y = 3 (inside segment 1, y ∈ [2, 3.8]) → 0.5 - 0.6 = -0.1, collision.
    let s1 = &e.scenarios[1];
    close(s1.min_clearance, -0.1, 1e-12);
    assert_eq!(s1.critical_segment, Some(1));
    assert!(s1.collision);
    close(s1.target_error, 0.0, 1e-12);
    // Aggregate.
    let a = e.aggregate;
    assert_eq!(a.n, 2);
    close(a.mean_clearance, 0.3, 1e-12);
    close(a.mean_target_error, 2.69f64.sqrt() / 2.0, 1e-12);
    assert_eq!(a.collision_count, 1);
    close(a.collision_rate, 0.5, 0.0);
    close(a.worst_clearance, -0.1, 1e-12);
    assert_eq!(a.critical_segment_counts, [0, 1, 1, 0]);
}

#[test]
fn solver_failures_are_errors() {
    let sc = scenarios();
    let short = |_: &[[f64; 7]]| -> crate::Result<Vec<[f64; 4]>> { Ok(vec![[0.0; 4]]) };
    assert!(evaluate(&short, &sc, &EvalConfig::default()).is_err());
    let nan = |i: &[[f64; 7]]| -> crate::Result<Vec<[f64; 4]>> { Ok(vec![[f64::NAN; 4]; i.len()]) };
    assert!(evaluate(&nan, &sc, &EvalConfig::default()).is_err());
    let fail = |_: &[[f64; 7]]| -> crate::Result<Vec<[f64; 4]>> {
        Err(crate::Error::Invalid("model missing".into()))
    };
    assert!(evaluate(&fail, &sc, &EvalConfig::default()).is_err());
    assert!(evaluate(&short, &[], &EvalConfig::default()).is_err());
}

#[test]
fn z_input_is_configurable() {
    let solver = |i: &[[f64; 7]]| -> crate::Result<Vec<[f64; 4]>> {
        assert!(i.iter().all(|r| r[2] == 0.25));
        Ok(vec![[0.0; 4]; i.len()])
    };
    evaluate(&solver, &scenarios(), &EvalConfig { z_input: 0.25 }).unwrap();
}

#[test]
fn published_table() {
    // Fig. 16 / §5.1 of the paper.
    let get = |m: &str| PUBLISHED.iter().find(|p| p.model == m).unwrap();
    assert_eq!(
        (
            get("FocusedIKNet").clearance,
            get("FocusedIKNet").target_error
        ),
        (1.5604, 3.7536)
    );
    assert_eq!(
        (
            get("ImprovedIKNet").clearance,
            get("ImprovedIKNet").target_error
        ),
        (0.5402, 2.8651)
    );
    assert_eq!(
        (
            get("OriginalIKNet").clearance,
            get("OriginalIKNet").target_error
        ),
        (0.9932, 3.2966)
    );
    assert!(PUBLISHED.iter().all(|p| !p.collision));
}
