//! Bench configuration: defaults, overridable by `--config bench.toml` and by flags.
use crate::error::{Error, Result};
use crate::nets::Architecture;
use crate::schema::bench_scenes::SolverIdentity;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BenchConfig {
    /// The robot (a shipped name or a URDF path; the global `--robot` overrides it). Absent =
    /// the OpenManipulator-X, so its configuration (and `summary.json`) reads as before robots
    /// were data.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    pub suites: Vec<String>,
    pub scenes: u64,
    pub seed: u64,
    pub threads: Option<usize>,
    /// Solver specs; empty = analytic, dls, upstream (when present) and the zoo. The entry `zoo`
    /// stands for every zoo member.
    pub solvers: Vec<String>,
    pub out: PathBuf,
    pub zoo_dir: PathBuf,
    /// Architectures of the zoo (each × every seed); default all three.
    pub zoo_architectures: Vec<String>,
    pub zoo_seeds: Vec<u64>,
    pub zoo_samples: usize,
    pub zoo_epochs: usize,
    /// The zoo networks' orientation input: `quaternion` (the paper's) or `rot6d` (continuous in
    /// the rotation; see README, IK networks).
    pub zoo_input_encoding: String,
    /// Background rows for the per-scene (local) exact Shapley values.
    pub local_background: usize,
    /// Waypoints (evenly spaced, the target last) averaged for the path balance; 0 = target only.
    pub local_path_points: usize,
    /// Every `local_stride`-th scene (by index) of a network gets a local balance.
    pub local_stride: u64,
    /// The same for the baselines (analytic, DLS; target pose only); 0 = never.
    pub baseline_local_stride: u64,
    pub paper2d_scenarios: Vec<usize>,
    pub upstream: Option<PathBuf>,
    pub bootstrap_resamples: usize,
    pub permutations: usize,
    /// Rows of the seeded synthetic test set of the accuracy stage.
    pub accuracy_test_rows: usize,
    /// Folder holding the real-robot recording (`kinematics_pose.csv`, `joint_states.csv`);
    /// None = the upstream reference folder beside the checkout.
    pub recording_dir: Option<PathBuf>,
    /// Executors every solver of `executor_solvers` runs under (`direct` runs for every solver
    /// and is always included): direct | nullspace | planned | filtered | planned+filtered.
    pub executors: Vec<String>,
    /// Solvers that run the executors other than `direct` (empty = every solver; a user's model
    /// always does). The default trims the grid to analytic, DLS, the upstream IKNet and one seed
    /// of each zoo architecture (the gain per executor for every IKNet architecture) to keep the
    /// bench's time budget.
    pub executor_solvers: Vec<String>,
}

/// Values that override configuration fields (None = keep the configured value): the `bench`
/// flags.
#[derive(Debug, Clone, Default)]
pub struct BenchOverrides {
    /// Comma-separated suites.
    pub suites: Option<String>,
    pub scenes: Option<u64>,
    pub seed: Option<u64>,
    pub threads: Option<usize>,
    /// Comma-separated solver specs.
    pub solvers: Option<String>,
    pub upstream: Option<PathBuf>,
    pub out: Option<PathBuf>,
    /// Comma-separated executors.
    pub executors: Option<String>,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            robot: None,
            suites: vec!["static".into(), "dynamic".into()],
            scenes: 1000,
            seed: 0,
            threads: None,
            solvers: vec![],
            out: PathBuf::from("results"),
            zoo_dir: PathBuf::from("models/zoo"),
            zoo_architectures: Architecture::ALL.map(|a| a.as_str().to_string()).to_vec(),
            zoo_seeds: vec![1, 2, 3],
            // The paper's recipe with the continuous rot6d input: the committed zoo in
            // models/zoo (benchmarks/budget_zoo.toml keeps the old budget recipe).
            zoo_samples: 250_000,
            zoo_epochs: 200,
            zoo_input_encoding: "rot6d".into(),
            local_background: 16,
            local_path_points: 4,
            local_stride: 4,
            baseline_local_stride: 40,
            paper2d_scenarios: vec![10, 1000],
            upstream: None,
            bootstrap_resamples: 2000,
            permutations: 999,
            accuracy_test_rows: 5000,
            recording_dir: None,
            executors: ["direct", "planned", "filtered", "planned+filtered"]
                .map(String::from)
                .to_vec(),
            executor_solvers: [
                "analytic",
                "dls",
                "upstream",
                "improved-s1",
                "focused-s1",
                "original-s1",
                "mlp-s1",
            ]
            .map(String::from)
            .to_vec(),
        }
    }
}

impl BenchConfig {
    pub fn quick() -> Self {
        BenchConfig {
            scenes: 60,
            zoo_seeds: vec![1, 2, 3],
            paper2d_scenarios: vec![10, 100],
            bootstrap_resamples: 500,
            permutations: 199,
            accuracy_test_rows: 1000,
            ..Default::default()
        }
    }

    /// The configuration a command starts from: `--config FILE`, else `--quick`, else the defaults.
    pub fn load(file: Option<&Path>, quick: bool) -> Result<Self> {
        match (file, quick) {
            (Some(path), _) => Self::from_file(path),
            (None, true) => Ok(Self::quick()),
            (None, false) => Ok(Self::default()),
        }
    }

    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        toml::from_str(&text).map_err(|e| Error::Config {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Applies command-line overrides on top of a loaded configuration (flags win).
    pub fn with_overrides(mut self, o: &BenchOverrides) -> Self {
        let list = |s: &str| s.split(',').map(|x| x.trim().to_string()).collect();
        if let Some(s) = &o.suites {
            self.suites = list(s);
        }
        if let Some(s) = &o.solvers {
            self.solvers = list(s);
        }
        if let Some(e) = &o.executors {
            self.executors = list(e);
        }
        self.scenes = o.scenes.unwrap_or(self.scenes);
        self.seed = o.seed.unwrap_or(self.seed);
        self.threads = o.threads.or(self.threads);
        self.upstream = o.upstream.clone().or(self.upstream);
        self.out = o.out.clone().unwrap_or(self.out);
        self
    }

    /// This configuration on a robot whose exact solver is named `exact` (`reference` where the
    /// OMX closed form `analytic` does not apply): the executor list names it instead.
    pub fn with_exact_solver(mut self, exact: &str) -> Self {
        for s in &mut self.executor_solvers {
            if s == "analytic" {
                *s = exact.to_string();
            }
        }
        self
    }

    /// The configured executors, parsed, `direct` first and always present.
    pub fn executor_kinds(&self) -> Result<Vec<crate::sim::Executor>> {
        use crate::sim::Executor;
        let mut kinds = vec![Executor::Direct];
        for name in &self.executors {
            let e = Executor::parse(name)?;
            if !kinds.contains(&e) {
                kinds.push(e);
            }
        }
        Ok(kinds)
    }

    /// Whether the solver of `identity` runs `executor`: every solver runs `direct`; the others
    /// run for `executor_solvers` and for every model the user brought.
    pub fn runs_executor(&self, identity: &SolverIdentity, executor: crate::sim::Executor) -> bool {
        executor == crate::sim::Executor::Direct
            || self.executor_solvers.is_empty()
            || identity.is_users_model()
            || self.executor_solvers.contains(&identity.base_solver)
    }

    /// The local-balance plan of this configuration for a simulator planning `sim_waypoints`.
    pub fn local_plan(&self, sim_waypoints: usize) -> crate::bench::run::local_balance::LocalPlan {
        crate::bench::run::local_balance::LocalPlan {
            background: self.local_background,
            path_points: self.local_path_points,
            sim_waypoints,
            stride: self.local_stride,
            baseline_stride: self.baseline_local_stride,
            seed: self.seed,
        }
    }

    /// A stable hash of the configuration (for summary.json).
    pub fn hash(&self) -> String {
        use sha2::{Digest, Sha256};
        let text = serde_json::to_string(self).unwrap_or_default();
        format!("{:x}", Sha256::digest(text.as_bytes()))[..16].to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped accuracy-benchmark configuration stays loadable as the config evolves.
    #[test]
    fn accuracy_benchmark_config_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/accuracy.toml");
        let cfg = BenchConfig::from_file(&path).unwrap();
        assert_eq!(cfg.zoo_architectures, ["improved"]);
        assert_eq!((cfg.zoo_samples, cfg.zoo_epochs), (250_000, 200));
        assert_eq!(cfg.zoo_seeds, [1, 2, 3]);
    }

    /// The balance-study configuration: 3 architectures × 10 seeds, no upstream.
    #[test]
    fn balance_study_config_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/balance_study.toml");
        let cfg = BenchConfig::from_file(&path).unwrap();
        assert_eq!(cfg.zoo_architectures.len() * cfg.zoo_seeds.len(), 30);
        assert_eq!(cfg.solvers, ["analytic", "dls", "zoo"]);
        assert_eq!((cfg.local_background, cfg.local_stride), (16, 2));
    }

    /// The budget recipe stays available as a config; the default is the committed zoo's recipe.
    #[test]
    fn budget_zoo_config_parses_and_differs_from_the_default_recipe() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/budget_zoo.toml");
        let cfg = BenchConfig::from_file(&path).unwrap();
        assert_eq!((cfg.zoo_samples, cfg.zoo_epochs), (20_000, 30));
        assert_eq!(cfg.zoo_input_encoding, "quaternion");
        assert_ne!(cfg.zoo_dir, BenchConfig::default().zoo_dir);
        let d = BenchConfig::default();
        assert_eq!((d.zoo_samples, d.zoo_epochs), (250_000, 200));
        assert_eq!(d.zoo_input_encoding, "rot6d");
    }

    #[test]
    fn unknown_fields_are_rejected_with_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, "scenes = 3\nzoo_sample = 10\n").unwrap();
        let e = BenchConfig::from_file(&path).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("zoo_sample"), "{e}");
    }
}
