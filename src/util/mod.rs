//! Small shared utilities: atomic output files and seed derivation.
pub mod atomic_file;
pub mod csv_rows;
pub mod pool;
pub mod seed;
