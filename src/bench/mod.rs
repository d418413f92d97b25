//! `bench`: the product as users meet it. Run (zoo → suites × solvers → `scenes.csv`), then report
//! from files only (leaderboard, correlations, paper2d table, HTML report), so a report can be
//! regenerated without re-simulating.
pub mod analysis;
pub mod report;
pub mod run;
pub mod zoo;

pub use run::config::{BenchConfig, BenchOverrides};
