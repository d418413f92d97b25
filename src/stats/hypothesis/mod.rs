//! Hypothesis tests: paired (McNemar, Holm), permutation, two-sample rank tests, multiplicity.
pub mod multiplicity;
pub mod paired;
pub mod permutation;
pub mod two_sample;
