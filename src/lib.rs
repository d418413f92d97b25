//! iknet-bench: a physics-simulator-backed benchmark harness for neural inverse kinematics on the
//! ROBOTIS OpenManipulator-X.
//!
//! Libraries, lowest first: `error`, `util`; `robot` (URDF → model), `stats`, `paper2d`;
//! `kinematics` (chain, FK, Jacobian); `datasets`; `nets`; `solvers` (one `IkSolver` trait:
//! analytic, DLS, IKNets, TorchScript, ONNX, upstream); `evaluation`, `sim`, `xai`; `figures`.
//! Applications above them: `schema` (result rows), `explain`, `train`, `bench` (run → analysis →
//! report, from files only). `commands` are thin adapters (arguments → one library call →
//! message); `main.rs` only parses flags. `docs/architecture.md` has the layers;
//! `tests/layering.rs` checks them.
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
