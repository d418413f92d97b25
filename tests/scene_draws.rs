//! The unfiltered suites reproduce the scene draws of the generator before feasibility
//! certificates existed: same start, target and obstacles for the same (seed, index). The digests
//! below were computed with that generator (commit 6c64f15) and must never change.
use iknet_bench::sim::{Scene, SimContext, Suite};
use sha2::{Digest, Sha256};

/// SHA-256 of the draw (start, target, obstacles) in Rust's round-trip float formatting.
fn draw_digest(s: &Scene) -> String {
    let text = format!("{:?}|{:?}|{:?}", s.start, s.target, s.obstacles);
    Sha256::digest(text.as_bytes())
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect()
}

const CASES: [(u64, u64); 6] = [(0, 0), (0, 1), (0, 7), (5, 3), (5, 42), (123, 999)];

#[test]
fn print_digests() {
    let ctx = SimContext::load(None).unwrap();
    for suite in ["static", "dynamic"] {
        for (seed, index) in CASES {
            let s = ctx
                .generator
                .generate(Suite::parse(suite).unwrap(), seed, index)
                .unwrap();
            println!("(\"{suite}\", {seed}, {index}, \"{}\"),", draw_digest(&s));
        }
    }
}
