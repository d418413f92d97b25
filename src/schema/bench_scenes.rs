//! `scenes.csv`: one typed row per (suite, solver, scene) — the simulator's `SceneRow` followed by
//! the scene's local attribution balance. Every report of the bench is a function of this file.
use crate::error::Result;
use crate::schema::scenes::SceneRow;
use crate::util::csv_rows;
use crate::xai::PoseBalance;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Local attribution balance of the scene (see `bench::local_balance`): at the target pose, the
/// mean entropy over the evenly spaced waypoints actually sent, and the per-feature shares of
/// Σ_joints |φ| averaged over those waypoints. Empty (NaN) where the scene was not sampled, and
/// the path columns for the baselines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocalBalanceColumns {
    #[serde(with = "csv_rows::finite6")]
    pub local_entropy: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_gini: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_max_share: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_position_share: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_path_entropy: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_x: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_y: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_z: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_qx: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_qy: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_qz: f64,
    #[serde(with = "csv_rows::finite6")]
    pub local_share_qw: f64,
}

impl Default for LocalBalanceColumns {
    fn default() -> Self {
        Self::empty()
    }
}

impl LocalBalanceColumns {
    /// No local balance (the scene was not sampled).
    pub fn empty() -> Self {
        Self::new(&PoseBalance::NAN, None)
    }

    /// The columns of a target-pose balance and, when computed, the path mean.
    pub fn new(target: &PoseBalance, path: Option<&PoseBalance>) -> Self {
        let p = path.copied().unwrap_or(PoseBalance::NAN);
        let [x, y, z, qx, qy, qz, qw] = p.shares;
        LocalBalanceColumns {
            local_entropy: target.entropy,
            local_gini: target.gini,
            local_max_share: target.max_share,
            local_position_share: target.position_share,
            local_path_entropy: p.entropy,
            local_share_x: x,
            local_share_y: y,
            local_share_z: z,
            local_share_qx: qx,
            local_share_qy: qy,
            local_share_qz: qz,
            local_share_qw: qw,
        }
    }

    /// The path-averaged per-feature shares (x, y, z, qx, qy, qz, qw).
    pub fn shares(&self) -> [f64; 7] {
        [
            self.local_share_x,
            self.local_share_y,
            self.local_share_z,
            self.local_share_qx,
            self.local_share_qy,
            self.local_share_qz,
            self.local_share_qw,
        ]
    }
}

/// The reference solvers of the balance study (no learned attributions): analytic and DLS.
pub fn is_baseline(solver: &str) -> bool {
    matches!(solver, "analytic" | "dls")
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BenchSceneRow {
    pub scene: SceneRow,
    pub local: LocalBalanceColumns,
}

crate::flat_csv_row!(BenchSceneRow);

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
