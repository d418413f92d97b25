//! `timings.csv`: wall-clock cost per (solver × executor, suite) unit.
use crate::sim::Suite;
use crate::util::csv_rows::fixed;

/// One row of `timings.csv`: wall-clock cost of one (suite, solver) unit (machine dependent, so
/// kept out of `scenes.csv`).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SolverTiming {
    pub solver: String,
    pub suite: Suite,
    pub scenes: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub ik_us_per_pose: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub sim_seconds: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub attribution_seconds: f64,
    /// The code that computed the solutions (`IkSolver::inference_path`).
    pub inference_path: String,
    /// Median wall-clock planning time per planned episode (ms; empty without planning): kept
    /// here, `scenes.csv` leaves its `plan_time_ms` empty.
    #[serde(with = "crate::util::csv_rows::finite3")]
    pub plan_ms_median: f64,
}

crate::flat_csv_row!(SolverTiming);
