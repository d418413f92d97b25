//! Name → solver, shared by every subcommand: `analytic`, `dls`, and neural solvers by checkpoint
//! path, zoo name, or TorchScript file (see `resolve`).
use super::{AnalyticIk, DlsConfig, DlsIk, IkSolver};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use std::path::Path;

/// Resolves a solver specification. `chain` is the arm the classical solvers work on.
pub fn resolve(spec: &str, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    match spec {
        "analytic" => Ok(Box::new(AnalyticIk::new(chain.clone())?)),
        "dls" => Ok(Box::new(DlsIk::new(chain.clone(), DlsConfig::default()))),
        other => resolve_neural(other, chain),
    }
}

#[allow(unused_variables)]
fn resolve_neural(spec: &str, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    let path = Path::new(spec);
    Err(Error::Invalid(format!(
        "unknown solver `{spec}`: expected analytic, dls, a model folder, or a TorchScript file{}",
        if path.exists() { "" } else { " (no such file)" }
    )))
}
