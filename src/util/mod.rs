//! Small shared utilities: atomic output files, finiteness checks and seed derivation.
pub mod atomic_file;
pub mod finite;
pub mod seed;
