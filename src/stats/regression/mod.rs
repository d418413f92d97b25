//! Regression: least-squares lines, logistic regression, fixed-effects (within) fits.
pub mod fixed_effects;
pub(crate) mod linalg;
pub mod linefit;
pub mod logistic;
