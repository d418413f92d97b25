//! The unfiltered suites reproduce the scene draws of the generator before feasibility
//! certificates existed: same start, target and obstacles for the same (seed, index). The digests
//! below were computed with that generator (commit 6c64f15, suites `static`/`dynamic`) and must
//! never change.
use iknet_bench::sim::{Scene, SimContext, Suite};
use sha2::{Digest, Sha256};

/// SHA-256 (first 8 bytes) of the draw (start, target, obstacles) in round-trip float formatting.
fn draw_digest(s: &Scene) -> String {
    let text = format!("{:?}|{:?}|{:?}", s.start, s.target, s.obstacles);
    Sha256::digest(text.as_bytes())
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect()
}

const BEFORE_CERTIFICATES: [(Suite, u64, u64, &str); 12] = [
    (Suite::StaticUnfiltered, 0, 0, "c8c1ec14de24fce6"),
    (Suite::StaticUnfiltered, 0, 1, "522d0ca3178e9d92"),
    (Suite::StaticUnfiltered, 0, 7, "1fc80ed78c9dbe47"),
    (Suite::StaticUnfiltered, 5, 3, "2e6eb4e0df38459d"),
    (Suite::StaticUnfiltered, 5, 42, "d773646b96f8a7db"),
    (Suite::StaticUnfiltered, 123, 999, "32e514248f3348f3"),
    (Suite::DynamicUnfiltered, 0, 0, "a000cfc201c6458e"),
    (Suite::DynamicUnfiltered, 0, 1, "75a1072628342ed6"),
    (Suite::DynamicUnfiltered, 0, 7, "b758eed567105e5f"),
    (Suite::DynamicUnfiltered, 5, 3, "9b34d44f39e03213"),
    (Suite::DynamicUnfiltered, 5, 42, "b876e2c9f86dbc36"),
    (Suite::DynamicUnfiltered, 123, 999, "3d4df5998e2f034a"),
];

#[test]
fn unfiltered_suites_reproduce_the_original_draws() {
    let ctx = SimContext::load(None).unwrap();
    for (suite, seed, index, digest) in BEFORE_CERTIFICATES {
        let s = ctx.generator.generate(suite, seed, index).unwrap();
        assert_eq!(s.suite, suite);
        assert_eq!(
            draw_digest(&s),
            digest,
            "{} seed {seed} index {index} differs from the original draw",
            suite.name()
        );
        // Unfiltered scenes are certified but never redrawn.
        assert_eq!(s.certificate.redraws, 0);
    }
}

#[test]
fn a_static_draw_whose_straight_path_is_free_is_kept_as_drawn() {
    // A free straight path means every obstacle clears the executor's goal configuration, so the
    // default suite's extra placement check rejects none and the first draw is accepted as is.
    let ctx = SimContext::load(None).unwrap();
    let mut compared = 0;
    for index in 0..20 {
        let unfiltered = ctx
            .generator
            .generate(Suite::StaticUnfiltered, 0, index)
            .unwrap();
        if !unfiltered.certificate.straight_path_free {
            continue;
        }
        let filtered = ctx.generator.generate(Suite::Static, 0, index).unwrap();
        assert_eq!(filtered.certificate.redraws, 0, "index {index}");
        assert_eq!(
            draw_digest(&filtered),
            draw_digest(&unfiltered),
            "index {index}"
        );
        compared += 1;
    }
    assert!(compared >= 3, "only {compared} straight scenes among 20");
}
