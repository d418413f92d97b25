//! Small shared helpers: validation and deterministic seed derivation.

use crate::error::Result;
use crate::util::finite::first_non_finite;
use crate::xai::XaiError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Seed for item `index` of a computation seeded with `seed`: independent per-item seeds, so
/// parallel results never depend on scheduling.
pub(crate) fn derive_seed(seed: u64, index: u64) -> u64 {
    crate::util::seed::derive(seed, crate::util::seed::Stream::Item(index))
}

pub(crate) fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Checks that `data` is a non-empty, finite matrix with rows of `width`; returns n_rows.
pub(crate) fn check_rows(what: &'static str, data: &[f64], width: usize) -> Result<usize> {
    if width == 0 {
        return Err(XaiError::Shape(format!("{what}: row width is 0")).into());
    }
    if data.is_empty() {
        return Err(XaiError::Empty(what).into());
    }
    if !data.len().is_multiple_of(width) {
        return Err(XaiError::Ragged {
            what,
            len: data.len(),
            width,
        }
        .into());
    }
    check_finite(what, data)?;
    Ok(data.len() / width)
}

pub(crate) fn check_len(what: &'static str, data: &[f64], expected: usize) -> Result<()> {
    if data.len() != expected {
        return Err(XaiError::Length {
            what,
            expected,
            got: data.len(),
        }
        .into());
    }
    check_finite(what, data)
}

pub(crate) fn check_finite(what: &'static str, data: &[f64]) -> Result<()> {
    if let Some(index) = first_non_finite(data) {
        return Err(XaiError::NonFinite { what, index }.into());
    }
    Ok(())
}

/// Per-column (min, max) of a row-major matrix.
pub(crate) fn column_range(data: &[f64], width: usize, col: usize) -> (f64, f64) {
    data.chunks_exact(width)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r[col]), hi.max(r[col]))
        })
}

#[cfg(test)]
/// Column means of a row-major `[n × width]` matrix (sequential sum: deterministic).
pub(crate) fn column_means(data: &[f64], width: usize) -> Vec<f64> {
    let mut acc = vec![0.0; width];
    let mut n = 0usize;
    for r in data.chunks_exact(width) {
        for (a, v) in acc.iter_mut().zip(r) {
            *a += v;
        }
        n += 1;
    }
    acc.iter_mut().for_each(|a| *a /= n.max(1) as f64);
    acc
}
