//! The black-box model contract and adapters.

use crate::error::Result;
use crate::xai::XaiError;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A batched black-box function. rows: row-major, n_rows*n_inputs values. Returns n_rows*n_outputs values, row-major.
pub trait BatchModel: Sync {
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    fn predict(&self, rows: &[f64]) -> crate::Result<Vec<f64>>;
}

/// A reference or a box to a model is that model.
macro_rules! forward_batch_model {
    ($($wrapper:ty),+) => {$(
        impl<M: BatchModel + ?Sized> BatchModel for $wrapper {
            fn n_inputs(&self) -> usize {
                (**self).n_inputs()
            }
            fn n_outputs(&self) -> usize {
                (**self).n_outputs()
            }
            fn predict(&self, rows: &[f64]) -> Result<Vec<f64>> {
                (**self).predict(rows)
            }
        }
    )+};
}
forward_batch_model!(&M, Box<M>);

/// Closure adapter evaluating `f` on one input row at a time (`f(row) -> outputs`).
/// Intended for tests and analytic functions.
pub struct FnModel<F> {
    pub n_inputs: usize,
    pub n_outputs: usize,
    pub f: F,
}

impl<F: Fn(&[f64]) -> Vec<f64> + Sync> FnModel<F> {
    pub fn new(n_inputs: usize, n_outputs: usize, f: F) -> Self {
        Self {
            n_inputs,
            n_outputs,
            f,
        }
    }
}

impl<F: Fn(&[f64]) -> Vec<f64> + Sync> BatchModel for FnModel<F> {
    fn n_inputs(&self) -> usize {
        self.n_inputs
    }
    fn n_outputs(&self) -> usize {
        self.n_outputs
    }
    fn predict(&self, rows: &[f64]) -> Result<Vec<f64>> {
        let n = check_input_batch(self.n_inputs, rows)?;
        let mut out = Vec::with_capacity(n * self.n_outputs);
        for row in rows.chunks_exact(self.n_inputs) {
            let y = (self.f)(row);
            if y.len() != self.n_outputs {
                return Err(XaiError::Length {
                    what: "FnModel output row",
                    expected: self.n_outputs,
                    got: y.len(),
                }
                .into());
            }
            out.extend_from_slice(&y);
        }
        Ok(out)
    }
}

/// Closure adapter for an already-batched function (`f(rows) -> Result<outputs>`).
pub struct BatchFnModel<F> {
    pub n_inputs: usize,
    pub n_outputs: usize,
    pub f: F,
}

impl<F: Fn(&[f64]) -> Result<Vec<f64>> + Sync> BatchModel for BatchFnModel<F> {
    fn n_inputs(&self) -> usize {
        self.n_inputs
    }
    fn n_outputs(&self) -> usize {
        self.n_outputs
    }
    fn predict(&self, rows: &[f64]) -> Result<Vec<f64>> {
        (self.f)(rows)
    }
}

/// Wrapper counting `predict` calls and rows; useful to verify batching and to report
/// evaluation budgets.
pub struct CountingModel<M> {
    pub inner: M,
    calls: AtomicUsize,
    rows: AtomicUsize,
}

impl<M: BatchModel> CountingModel<M> {
    pub fn new(inner: M) -> Self {
        Self {
            inner,
            calls: AtomicUsize::new(0),
            rows: AtomicUsize::new(0),
        }
    }
    /// Number of `predict` calls so far.
    pub fn calls(&self) -> usize {
        self.calls.load(Ordering::SeqCst)
    }
    /// Number of rows evaluated so far.
    pub fn rows(&self) -> usize {
        self.rows.load(Ordering::SeqCst)
    }
}

impl<M: BatchModel> BatchModel for CountingModel<M> {
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner.n_outputs()
    }
    fn predict(&self, rows: &[f64]) -> Result<Vec<f64>> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        self.rows
            .fetch_add(rows.len() / self.inner.n_inputs().max(1), Ordering::SeqCst);
        self.inner.predict(rows)
    }
}

fn check_input_batch(n_inputs: usize, rows: &[f64]) -> Result<usize> {
    if n_inputs == 0 {
        return Err(XaiError::Shape("model has 0 inputs".into()).into());
    }
    if !rows.len().is_multiple_of(n_inputs) {
        return Err(XaiError::Ragged {
            what: "input rows",
            len: rows.len(),
            width: n_inputs,
        }
        .into());
    }
    Ok(rows.len() / n_inputs)
}

/// Calls `model.predict` and validates the answer: the output length must be
/// `n_rows * n_outputs` and every value finite (a NaN from a network is reported, never
/// propagated silently into attributions).
pub(crate) fn predict_checked<M: BatchModel + ?Sized>(model: &M, rows: &[f64]) -> Result<Vec<f64>> {
    let m = model.n_outputs();
    if m == 0 {
        return Err(XaiError::Shape("model has 0 outputs".into()).into());
    }
    let n = check_input_batch(model.n_inputs(), rows)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    let out = model.predict(rows)?;
    if out.len() != n * m {
        return Err(XaiError::Length {
            what: "model output",
            expected: n * m,
            got: out.len(),
        }
        .into());
    }
    if let Some(pos) = out.iter().position(|v| !v.is_finite()) {
        return Err(XaiError::NonFiniteOutput {
            row: pos / m,
            output: pos % m,
        }
        .into());
    }
    Ok(out)
}

/// Validates the model's shape (both dimensions non-zero); returns (d, m).
pub(crate) fn model_dims<M: BatchModel + ?Sized>(model: &M) -> Result<(usize, usize)> {
    let (d, m) = (model.n_inputs(), model.n_outputs());
    if d == 0 || m == 0 {
        return Err(XaiError::Shape(format!(
            "model dimensions must be non-zero (got {d} inputs, {m} outputs)"
        ))
        .into());
    }
    Ok((d, m))
}
