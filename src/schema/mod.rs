//! The result files' typed rows: one module per file family, shared by the applications that
//! write them (`bench`, `simulate`, `explain`) and the report that reads them.
pub mod accuracy;
pub mod attribution;
pub mod bench_scenes;
pub mod correlation;
pub mod estimate_columns;
pub mod failure_attribution;
pub mod leaderboard;
pub mod paper2d;
pub mod scenes;
pub mod timings;
pub mod zoo;
