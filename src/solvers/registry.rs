//! Name → solver, shared by every subcommand:
//! - `analytic`, `dls`: the classical solvers;
//! - `upstream` (the original IKNet weights `iknet_upstream/iknet.pth` in the reference folder) or
//!   any `.pth` state_dict of that architecture;
//! - a model folder written by `train` (`…/model.safetensors` + `model.json`), or a `.safetensors` file;
//! - a TorchScript file (`.pt`, `.ts`, `.jit`) or an ONNX model (`.onnx`) mapping [N,7] → [N,J],
//!   J the robot's joint count;
//! - a native network followed by `+mc<N>`: MC-dropout, the mean of N seeded dropout masks;
//! - any of these followed by `+refine`: its joints seed a few DLS steps on the exact FK.
use super::mc_dropout::{McDropout, MC_DROPOUT_SEED};
use super::neural::NeuralSolver;
use super::refine::{Refined, REFINE_ITERATIONS};
use super::{AnalyticIk, DlsConfig, DlsIk, ExactIk, IkSolver};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::nets::{IkNet, PoseToJoints};
use std::path::{Path, PathBuf};

pub const MODEL_FILE: &str = "model.safetensors";

const SPECS: &str = "analytic, dls, upstream, a model folder, a .safetensors checkpoint, a .pth state_dict, a TorchScript or ONNX file, optionally followed by +mc<N> and/or +refine";

/// The upstream IKNet weights in the reference folder (see [`crate::util::reference`]), if present.
pub fn default_upstream_path() -> PathBuf {
    crate::util::reference::upstream_dir().join("iknet.pth")
}

/// Resolves a solver specification on a robot whose exact solver is `exact`: `reference` names
/// it (the OpenManipulator-X's closed form keeps the name `analytic`), `+refine` polishes on its
/// chain, and every other spec resolves as [`resolve`] does.
pub fn resolve_on(spec: &str, exact: &ExactIk) -> Result<Box<dyn IkSolver>> {
    if let Some(seed) = spec.strip_suffix("+refine") {
        let seed = resolve_on(seed, exact)?;
        return Ok(Box::new(Refined::new(
            seed,
            exact.chain().clone(),
            REFINE_ITERATIONS,
        )));
    }
    match (spec, exact) {
        ("reference", _) => Ok(Box::new(exact.clone())),
        ("analytic", ExactIk::Reference { .. }) => Err(Error::Invalid(format!(
            "`analytic` is the OpenManipulator-X's closed form; this robot's exact solver is `reference` ({})",
            exact.inference_path()
        ))),
        _ => resolve(spec, exact.chain()),
    }
}

/// Resolves a solver specification. `chain` is the arm the classical solvers work on.
pub fn resolve(spec: &str, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    if let Some(seed) = spec.strip_suffix("+refine") {
        let seed = resolve(seed, chain)?;
        return Ok(Box::new(Refined::new(
            seed,
            chain.clone(),
            REFINE_ITERATIONS,
        )));
    }
    if let Some((net, masks)) = spec.rsplit_once("+mc") {
        let masks: usize = masks
            .parse()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| Error::unknown_name("solver", spec, "+mc<N> with N ≥ 1 masks"))?;
        let (net, label) = load_native(net)?.ok_or_else(|| Error::ModelFile {
            path: net.into(),
            message:
                "MC-dropout needs a native network (upstream, a model folder, .safetensors or .pth)"
                    .into(),
        })?;
        check_outputs(&net, chain, Path::new(spec))?;
        if net.spec().dropout <= 0.0 {
            return Err(Error::ModelFile {
                path: PathBuf::from(spec),
                message: format!("{} has no dropout, so +mc has nothing to sample", label),
            });
        }
        return Ok(Box::new(McDropout {
            net,
            masks,
            seed: MC_DROPOUT_SEED,
            label,
        }));
    }
    match spec {
        // On the 4-DoF arm the robot's reference solver is its closed form (any other arm's
        // reference is `solvers::reference`, through `ik --solver reference`).
        "analytic" | "reference" => Ok(Box::new(AnalyticIk::new(chain.clone())?)),
        "dls" => Ok(Box::new(DlsIk::new(chain.clone(), DlsConfig::default()))),
        other => {
            if let Some((net, label)) = load_native(other)? {
                check_outputs(&net, chain, Path::new(other))?;
                return Ok(Box::new(NeuralSolver::new(net, label)));
            }
            resolve_file(Path::new(other), chain)
        }
    }
}

/// A network must answer as many joints as the robot has, and the robot's joints when it
/// records which it answers.
fn check_outputs(net: &dyn PoseToJoints, chain: &ArmChain, path: &Path) -> Result<()> {
    if net.outputs() != chain.dof() {
        return Err(Error::ModelFile {
            path: path.into(),
            message: format!(
                "answers {} joints per pose; this robot has {} ({})",
                net.outputs(),
                chain.dof(),
                chain.joint_names.join(", ")
            ),
        });
    }
    if let Some(names) = net.joint_names().filter(|n| **n != chain.joint_names[..]) {
        return Err(Error::ModelFile {
            path: path.into(),
            message: format!(
                "was trained for the joints {}; this robot has {}",
                names.join(", "),
                chain.joint_names.join(", ")
            ),
        });
    }
    Ok(())
}

fn neural_err(path: &Path, e: impl Into<Error>) -> Error {
    e.into().context(path.display().to_string())
}

fn load_pth(path: &Path) -> Result<IkNet> {
    if !path.exists() {
        return Err(Error::ModelFile {
            path: path.into(),
            message: "upstream IKNet weights not found".into(),
        });
    }
    crate::nets::import::upstream::load_upstream(path).map_err(|e| neural_err(path, e))
}

fn load_safetensors(weights: &Path) -> Result<IkNet> {
    let (net, _) = crate::nets::import::checkpoint::load_checkpoint(weights)
        .map_err(|e| neural_err(weights, e))?;
    Ok(net)
}

/// The dropout rate of the native network `spec` names (`None` when it names none, or a file
/// that cannot be loaded: resolving it reports that).
pub fn native_dropout(spec: &str) -> Option<f64> {
    load_native(spec)
        .ok()
        .flatten()
        .map(|(net, _)| net.spec().dropout)
}

/// A native network (upstream, `.pth`, model folder, `.safetensors`) with its label; `None`
/// for a spec that names none of these (TorchScript, ONNX, a missing file).
fn load_native(spec: &str) -> Result<Option<(IkNet, String)>> {
    if spec == "upstream" {
        return Ok(Some((
            load_pth(&default_upstream_path())?,
            "upstream".into(),
        )));
    }
    let path = Path::new(spec);
    let name =
        |s: Option<&std::ffi::OsStr>| s.and_then(|s| s.to_str()).unwrap_or("model").to_string();
    if path.is_dir() {
        let weights = path.join(MODEL_FILE);
        if !weights.exists() {
            return Err(Error::ModelFile {
                path: path.into(),
                message: format!("not a model folder (no {MODEL_FILE})"),
            });
        }
        return Ok(Some((load_safetensors(&weights)?, name(path.file_name()))));
    }
    if !path.exists() {
        return Ok(None);
    }
    let label = name(path.file_stem());
    Ok(match path.extension().and_then(|e| e.to_str()) {
        Some("safetensors") => Some((load_safetensors(path)?, label)),
        Some("pth") => Some((load_pth(path)?, label)),
        _ => None,
    })
}

/// The file formats without a native network: TorchScript and ONNX.
fn resolve_file(path: &Path, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    let label = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("model")
        .to_string();
    match path.extension().and_then(|e| e.to_str()) {
        _ if !path.exists() => Err(Error::unknown_name(
            "solver",
            path.display().to_string(),
            format!("{SPECS}; no such file"),
        )),
        Some("pt") | Some("ts") | Some("jit") => {
            let net = crate::nets::import::torchscript::TorchScriptSolver::load(path)
                .map_err(|e| neural_err(path, e))?;
            check_outputs(&net, chain, path)?;
            Ok(Box::new(NeuralSolver::new(net, label)))
        }
        Some("onnx") => {
            let net = crate::nets::import::onnx::OnnxNet::load(path)?;
            check_outputs(&net, chain, path)?;
            Ok(Box::new(NeuralSolver::forward_only(net, label)))
        }
        _ => Err(Error::ModelFile {
            path: path.into(),
            message: "unrecognised solver file (expected .safetensors, .pth, .pt/.ts/.jit, .onnx)"
                .into(),
        }),
    }
}
