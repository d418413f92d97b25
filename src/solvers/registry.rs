//! Name → solver, shared by every subcommand:
//! - `analytic`, `dls`: the classical solvers;
//! - `upstream` (the original IKNet weights `iknet_upstream/iknet.pth` in the reference folder) or
//!   any `.pth` state_dict of that architecture;
//! - a model folder written by `train` (`…/model.safetensors` + `model.json`), or a `.safetensors` file;
//! - a TorchScript file (`.pt`, `.ts`, `.jit`) mapping [N,7] → [N,4].
use super::neural::NeuralSolver;
use super::{AnalyticIk, DlsConfig, DlsIk, IkSolver};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use std::path::{Path, PathBuf};

pub const MODEL_FILE: &str = "model.safetensors";

/// The upstream IKNet weights in the reference folder (see [`crate::util::reference`]), if present.
pub fn default_upstream_path() -> PathBuf {
    crate::util::reference::upstream_dir().join("iknet.pth")
}

/// Resolves a solver specification. `chain` is the arm the classical solvers work on.
pub fn resolve(spec: &str, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    match spec {
        "analytic" => Ok(Box::new(AnalyticIk::new(chain.clone())?)),
        "dls" => Ok(Box::new(DlsIk::new(chain.clone(), DlsConfig::default()))),
        "upstream" => load_pth(&default_upstream_path(), "upstream"),
        other => resolve_path(Path::new(other)),
    }
}

fn neural_err(path: &Path, e: impl Into<Error>) -> Error {
    e.into().context(path.display().to_string())
}

fn load_pth(path: &Path, label: &str) -> Result<Box<dyn IkSolver>> {
    if !path.exists() {
        return Err(Error::ModelFile {
            path: path.into(),
            message: "upstream IKNet weights not found".into(),
        });
    }
    let net = crate::nets::upstream::load_upstream(path).map_err(|e| neural_err(path, e))?;
    Ok(Box::new(NeuralSolver {
        net: Box::new(net),
        label: label.to_string(),
    }))
}

fn resolve_path(path: &Path) -> Result<Box<dyn IkSolver>> {
    let label = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("model")
        .to_string();
    if path.is_dir() {
        let weights = path.join(MODEL_FILE);
        if !weights.exists() {
            return Err(Error::ModelFile {
                path: path.into(),
                message: format!("not a model folder (no {MODEL_FILE})"),
            });
        }
        let (net, _) = crate::nets::checkpoint::load_checkpoint(&weights)
            .map_err(|e| neural_err(&weights, e))?;
        let label = path
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("model")
            .to_string();
        return Ok(Box::new(NeuralSolver {
            net: Box::new(net),
            label,
        }));
    }
    match path.extension().and_then(|e| e.to_str()) {
        _ if !path.exists() => Err(Error::unknown_name(
            "solver",
            path.display().to_string(),
            "analytic, dls, upstream, a model folder, a .safetensors checkpoint, a .pth state_dict or a TorchScript file; no such file",
        )),
        Some("safetensors") => {
            let (net, _) = crate::nets::checkpoint::load_checkpoint(path).map_err(|e| neural_err(path, e))?;
            Ok(Box::new(NeuralSolver { net: Box::new(net), label }))
        }
        Some("pth") => load_pth(path, &label),
        Some("pt") | Some("ts") | Some("jit") => {
            let net = crate::nets::torchscript::TorchScriptSolver::load(path).map_err(|e| neural_err(path, e))?;
            Ok(Box::new(NeuralSolver { net: Box::new(net), label }))
        }
        _ => Err(Error::ModelFile {
            path: path.into(),
            message: "unrecognised solver file (expected .safetensors, .pth, .pt/.ts)".into(),
        }),
    }
}
