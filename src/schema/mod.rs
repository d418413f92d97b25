//! The result files' typed rows: one module per file family, shared by the applications that
//! write them (`bench`, `simulate`, `explain`) and the report that reads them.
pub mod attribution;
pub mod bench_scenes;
pub mod scenes;
