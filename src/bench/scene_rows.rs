//! `scenes.csv`: one typed row per (suite, solver, scene) — the simulator's `SceneRow` followed by
//! the scene's local attribution balance. Every report of the bench is a function of this file.
use crate::error::Result;
use crate::sim::report::SceneRow;
use crate::util::csv_rows::{self, header_of, CsvRow};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Local attribution balance of the scene's target pose (see `bench::local_balance`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LocalBalanceColumns {
    #[serde(with = "csv_rows::finite6")]
    pub local_entropy: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_gini: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_max_share: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_position_share: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchSceneRow {
    pub scene: SceneRow,
    pub local: LocalBalanceColumns,
}

impl CsvRow for BenchSceneRow {
    fn columns() -> Vec<String> {
        let mut c = header_of::<SceneRow>();
        c.extend(header_of::<LocalBalanceColumns>());
        c
    }
}

pub fn read(path: &Path) -> Result<Vec<BenchSceneRow>> {
    csv_rows::read_rows(path)
}

pub fn write(path: &Path, rows: &[BenchSceneRow]) -> Result<()> {
    csv_rows::write_rows(path, rows)
}

/// The distinct values of one column, in order of first appearance.
pub fn first_appearance(rows: &[BenchSceneRow], column: fn(&BenchSceneRow) -> &str) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    for r in rows {
        if !seen.iter().any(|s| s == column(r)) {
            seen.push(column(r).to_string());
        }
    }
    seen
}

/// Solvers in order of first appearance.
pub fn solvers(rows: &[BenchSceneRow]) -> Vec<String> {
    first_appearance(rows, |r| &r.scene.solver)
}

/// The rows of one solver, in file order.
pub fn of_solver<'a>(rows: &'a [BenchSceneRow], solver: &str) -> Vec<&'a BenchSceneRow> {
    rows.iter().filter(|r| r.scene.solver == solver).collect()
}
