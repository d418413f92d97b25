//! The unfiltered suites reproduce the scene draws of the generator before feasibility
//! certificates existed: same start, target and obstacles for the same (seed, index). The draws
//! were pinned with that generator (commit 6c64f15, suites `static`/`dynamic`) and must never
//! change. The digests hash the draw as the scene JSON writes it (an explicit format, unlike a
//! type's `Debug` text). They replaced `Debug`-text digests when `Motion` was restructured; the
//! draws did not change (`scene --json` byte-identical before and after for these 12 scenes, and
//! the digests recomputed independently from the earlier build's JSON files).
use iknet_bench::sim::scenes::scene_json::scene_json;
use iknet_bench::sim::{Scene, SimContext, Suite};
use sha2::{Digest, Sha256};

/// SHA-256 (first 8 bytes) of the draw (start joints, target, obstacles) as `scene_json` writes it.
fn draw_digest(s: &Scene) -> String {
    let v = scene_json(s);
    let draw = serde_json::json!([v["start_joints"], v["target"], v["obstacles"]]);
    Sha256::digest(draw.to_string().as_bytes())
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect()
}

const BEFORE_CERTIFICATES: [(Suite, u64, u64, &str); 12] = [
    (Suite::StaticUnfiltered, 0, 0, "6e5da48af3cce08f"),
    (Suite::StaticUnfiltered, 0, 1, "21e11b05ee5b330f"),
    (Suite::StaticUnfiltered, 0, 7, "a36cac4fb6d66064"),
    (Suite::StaticUnfiltered, 5, 3, "fd331a5456e90289"),
    (Suite::StaticUnfiltered, 5, 42, "b7ddef5e01218605"),
    (Suite::StaticUnfiltered, 123, 999, "b7ca2d30f7d8fe8e"),
    (Suite::DynamicUnfiltered, 0, 0, "4ef5264dcf44a9ba"),
    (Suite::DynamicUnfiltered, 0, 1, "35f7881e473fcf3a"),
    (Suite::DynamicUnfiltered, 0, 7, "4bbcdb3e7c0f2dce"),
    (Suite::DynamicUnfiltered, 5, 3, "ab160c70cfdc1252"),
    (Suite::DynamicUnfiltered, 5, 42, "37364f627513d12b"),
    (Suite::DynamicUnfiltered, 123, 999, "86518e621db9b3fd"),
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
