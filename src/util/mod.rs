//! Small shared utilities: atomic output files, finiteness checks, seed derivation and the
//! location of the shared reference data.
pub mod atomic_file;
mod csv_header;
pub mod csv_rows;
pub mod finite;
pub mod messages;
pub mod pool;
pub mod reference;
pub mod seed;
