//! `scenes.csv`: one typed row per (suite, solver, scene) — the simulator's `SceneRow` followed by
//! the scene's local attribution balance. Every report of the bench is a function of this file.
use crate::error::Result;
use crate::nets::Architecture;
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

/// What kind of IK solver a row's solver is.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// The OpenManipulator-X's closed form: the benchmark's reference on that arm.
    #[default]
    Analytic,
    /// Any other arm's exact solver (its closed form, or the numerical multi-start reference):
    /// the benchmark's reference on that arm.
    Reference,
    /// Damped least squares from a seed configuration.
    Numerical,
    /// A learned model (a zoo member, the upstream IKNet or a user's model).
    Network,
}

impl SolverKind {
    /// The kind of the solver the registry resolves `name` to.
    pub fn of(name: &str) -> SolverKind {
        match name {
            "analytic" => SolverKind::Analytic,
            "reference" => SolverKind::Reference,
            "dls" => SolverKind::Numerical,
            _ => SolverKind::Network,
        }
    }

    /// Reference solvers of the balance study (no learned attributions): the exact solver and DLS.
    pub fn is_baseline(self) -> bool {
        self != SolverKind::Network
    }
}

/// Who produced a row: the solver as the registry names it, without the executor suffix of the
/// row's `solver` label, its kind, and for a zoo member its architecture and training seed (empty
/// otherwise). Readers use these columns instead of parsing names.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SolverIdentity {
    /// The registry's name of the solver (`improved-s1`, not `improved-s1+planned`).
    pub base_solver: String,
    /// Reference, numerical or learned.
    pub solver_kind: SolverKind,
    /// A zoo member's architecture (`original`, `improved`, `focused`); empty otherwise.
    pub architecture: Option<Architecture>,
    /// A zoo member's training seed; empty otherwise.
    pub training_seed: Option<u64>,
}

impl SolverIdentity {
    /// The identity of solver `name`; `zoo_member` is its (architecture, seed) when it is one.
    pub fn new(name: &str, zoo_member: Option<(Architecture, u64)>) -> Self {
        SolverIdentity {
            base_solver: name.to_string(),
            solver_kind: SolverKind::of(name),
            architecture: zoo_member.map(|(a, _)| a),
            training_seed: zoo_member.map(|(_, s)| s),
        }
    }

    pub fn is_baseline(&self) -> bool {
        self.solver_kind.is_baseline()
    }

    /// A model the user brought (a file or folder that is neither a zoo member nor the upstream
    /// IKNet): it runs every configured executor, whatever `executor_solvers` lists.
    pub fn is_users_model(&self) -> bool {
        self.solver_kind == SolverKind::Network
            && self.architecture.is_none()
            && self.base_solver != "upstream"
    }

    /// The group a model's seeds share: a zoo member's architecture, else the solver itself.
    pub fn architecture_group(&self) -> &str {
        self.architecture.map_or(&self.base_solver, |a| a.as_str())
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BenchSceneRow {
    pub scene: SceneRow,
    pub local: LocalBalanceColumns,
    pub identity: SolverIdentity,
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

/// The identity of `solver` (a row label), from its first row.
pub fn identity_of<'a>(rows: &'a [BenchSceneRow], solver: &str) -> Option<&'a SolverIdentity> {
    rows.iter()
        .find(|r| r.scene.solver == solver)
        .map(|r| &r.identity)
}

/// `solver` (a row label) is a reference solver of the balance study (analytic or DLS).
pub fn is_baseline(rows: &[BenchSceneRow], solver: &str) -> bool {
    identity_of(rows, solver).is_some_and(SolverIdentity::is_baseline)
}

/// The rows of one solver, in file order.
pub fn of_solver<'a>(rows: &'a [BenchSceneRow], solver: &str) -> Vec<&'a BenchSceneRow> {
    rows.iter().filter(|r| r.scene.solver == solver).collect()
}
