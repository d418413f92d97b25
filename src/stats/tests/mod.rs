//! Unit tests. Expected values were computed with scipy 1.x / numpy in
//! Python (noted per test as "scipy"), or by hand where stated.

mod bootstrap;
mod correlation;
mod descriptive;
mod intervals;
mod logistic;
mod permutation;
mod properties;
mod special;
mod summary;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// |a - b| <= tol, with a readable failure.
#[track_caller]
pub(crate) fn close(a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol,
        "{a} vs {b} (diff {}, tol {tol})",
        (a - b).abs()
    );
}

/// n standard-normal draws (Box–Muller) from a seeded ChaCha8.
pub(crate) fn normals(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1], avoids ln 0
            let u2: f64 = rng.random();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect()
}
