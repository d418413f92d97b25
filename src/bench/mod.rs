//! `bench`: the product as users meet it. Run (zoo → suites × solvers → `scenes.csv`), then report
//! from files only (leaderboard, correlations, paper2d table, HTML report), so a report can be
//! regenerated without re-simulating.
pub mod accuracy;
pub mod balance_designs;
pub mod balance_study;
pub mod config;
pub mod correlate;
pub mod document;
pub mod failure_attribution;
pub mod inference;
pub mod leaderboard;
pub mod local_balance;
pub mod merge;
pub mod paper2d_table;
pub mod pipeline;
pub mod report;
pub mod run;
pub mod scene_rows;
pub mod zoo;
pub mod zoo_manifest;
pub mod zoo_table;

pub use config::{BenchConfig, BenchOverrides};
