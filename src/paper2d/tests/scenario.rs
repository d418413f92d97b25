use crate::paper2d::{generate_scenario, generate_scenarios, scenario_seed, ScenarioConfig};

#[test]
fn constraints_hold_for_many_seeds() {
    let cfg = ScenarioConfig::default();
    let mut counts = [0usize; 6];
    for seed in 0..1000u64 {
        let s = generate_scenario(seed, seed % 7, &cfg).unwrap();
        let n = s.obstacles.len();
        assert!((2..=5).contains(&n));
        counts[n] += 1;
        for o in &s.obstacles {
            let d = o.center[0].hypot(o.center[1]);
            assert!((1.5..=4.0).contains(&d), "obstacle distance {d}");
            assert!((0.3..0.8).contains(&o.radius));
            assert!((0.5..2.0).contains(&o.height));
            let dt = (s.target[0] - o.center[0]).hypot(s.target[1] - o.center[1]);
            assert!(dt >= o.radius + 0.3, "target too close: {dt}");
        }
        let td = s.target[0].hypot(s.target[1]);
        assert!((3.0..=5.0).contains(&td), "target distance {td}");
    }
    // Every count 2..=5 actually occurs.
    assert!(counts[2..].iter().all(|&c| c > 100), "{counts:?}");
}

#[test]
fn deterministic_and_index_sensitive() {
    let cfg = ScenarioConfig::default();
    let a = generate_scenario(123, 4, &cfg).unwrap();
    let b = generate_scenario(123, 4, &cfg).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.target[0].to_bits(), b.target[0].to_bits());
    assert_ne!(a, generate_scenario(123, 5, &cfg).unwrap());
    assert_ne!(
        a.obstacles,
        generate_scenario(124, 4, &cfg).unwrap().obstacles
    );
    // Batch generation equals one-by-one generation.
    let all = generate_scenarios(123, 10, &cfg).unwrap();
    assert_eq!(all[4], a);
    assert_eq!(scenario_seed(123, 0), 123);
}

#[test]
fn bad_config_errors() {
    let cfg = ScenarioConfig {
        radius_min: 0.9,
        radius_max: 0.8,
        ..ScenarioConfig::default()
    };
    assert!(generate_scenario(0, 0, &cfg).is_err());
}
