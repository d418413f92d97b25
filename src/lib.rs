//! iknet-bench: a physics-simulator-backed benchmark harness for neural inverse kinematics on the
//! ROBOTIS OpenManipulator-X.
//!
//! Data flow (one module per stage):
//! `robot` (URDF → model) → `kinematics` (chain, FK, Jacobian) → `datasets` → `solvers` (one
//! `IkSolver` trait: analytic, DLS, IKNets, TorchScript, upstream) → `sim` → `xai` → `stats` →
//! `bench` (pipeline → result files → report). `commands` are thin adapters (arguments → one library
//! call → message); `main.rs` only parses flags.
pub mod bench;
pub mod commands;
pub mod datasets;
pub mod error;
pub mod evaluation;
pub mod explain;
pub mod figures;
pub mod kinematics;
pub mod nets;
pub mod paper2d;
pub mod robot;
pub mod schema;
pub mod sim;
pub mod solvers;
pub mod stats;
pub mod train;
pub mod util;
pub mod xai;

pub use error::{Error, Result};
