//! What each subcommand does, callable without the CLI (integration tests use both).
pub mod bench;
pub mod dataset;
pub mod eval;
pub mod explain;
pub mod fk_ik;
pub mod robot;
pub mod scene;
pub mod simulate;
pub mod train;
