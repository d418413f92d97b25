//! Checkpoints: `<name>.safetensors` (weights, VarStore names) + `<name>.json` (metadata).
//! Both are written atomically (temp file in the same directory, then rename). Loading
//! validates the metadata, the architecture, every tensor's presence and shape, and finally
//! the weights file's sha256 recorded in the metadata (catches truncation/corruption that
//! still parses).
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::IkNet;
use crate::nets::architectures::normalization::Normalization;
use crate::nets::training::config::Objective;
use crate::nets::training::loss::LossConfig;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `Err` of a checkpoint error as the crate's error.
fn fail<T>(e: CheckpointError) -> crate::Result<T> {
    Err(e.into())
}

pub const FORMAT_VERSION: u32 = 1;

pub use crate::error::CheckpointError;

/// Everything recorded next to the weights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointMeta {
    pub format_version: u32,
    /// Version string of the crate that wrote the checkpoint (passed in by the caller).
    pub crate_version: String,
    pub name: String,
    pub arch: ArchSpec,
    pub normalization: Normalization,
    /// The URDF joints the network answers, in order; absent for the OpenManipulator-X's
    /// `joint1`..`joint4` (every checkpoint from before training on other arms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_names: Option<Vec<String>>,
    /// How the weights came about (the caller's `Provenance` but its crate version).
    #[serde(flatten)]
    pub training: Training,
    /// sha256 of the .safetensors file; filled in by `save_checkpoint`.
    #[serde(default)]
    pub weights_sha256: String,
}

/// The `train` settings that, with the seed, determine a checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecipe {
    /// Generated samples (train + validation + test).
    pub samples: usize,
    pub max_epochs: usize,
    pub batch_size: usize,
    pub lr: f64,
    pub weight_decay: f64,
    pub early_stop_patience: usize,
    pub plateau_patience: usize,
    pub plateau_factor: f64,
    /// libtorch intra-op threads during training (1: the accumulation order, hence the
    /// weights, does not depend on the machine's core count).
    pub intra_op_threads: usize,
}

/// What training produced the weights: recorded in the metadata (fields at its top level).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Training {
    pub seed: Option<u64>,
    /// sha256 of the training data (see `train::Dataset::sha256`).
    pub dataset_sha256: Option<String>,
    pub objective: Option<Objective>,
    pub loss: Option<LossConfig>,
    pub metrics: BTreeMap<String, f64>,
    /// How the weights were trained (absent in imports and in checkpoints older than it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recipe: Option<TrainingRecipe>,
}

/// Training provenance the caller supplies when saving.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    pub crate_version: String,
    pub training: Training,
}

/// The metadata path belonging to a weights path (`x.safetensors` → `x.json`).
pub fn metadata_path(weights: &Path) -> PathBuf {
    weights.with_extension("json")
}

fn sha256_file(path: &Path) -> Result<String, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|e| CheckpointError::Io {
        path: path.into(),
        source: e,
    })?;
    Ok(format!("{:x}", Sha256::digest(&bytes)))
}

/// Writes weights and metadata atomically; `weights` must end in `.safetensors`.
pub fn save_checkpoint(
    net: &IkNet,
    prov: &Provenance,
    weights: &Path,
) -> crate::Result<CheckpointMeta> {
    let other = |m: String| CheckpointError::Other {
        path: weights.into(),
        message: m,
    };
    if weights.extension().and_then(|e| e.to_str()) != Some("safetensors") {
        return fail(other("weights path must end in .safetensors".into()));
    }
    let dir = match weights.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |e: std::io::Error| CheckpointError::Io { path, source: e }
    };
    // The suffix matters: VarStore::save picks the format from the extension.
    let tmp_w = tempfile::Builder::new()
        .suffix(".safetensors")
        .tempfile_in(&dir)
        .map_err(io(&dir))?;
    net.var_store()
        .save(tmp_w.path())
        .map_err(|e| other(format!("saving weights: {e}")))?;
    let meta = CheckpointMeta {
        format_version: FORMAT_VERSION,
        crate_version: prov.crate_version.clone(),
        name: net.name_str().to_string(),
        arch: net.spec().clone(),
        normalization: net.normalization().clone(),
        joint_names: crate::nets::PoseToJoints::joint_names(net).map(|n| n.to_vec()),
        training: prov.training.clone(),
        weights_sha256: sha256_file(tmp_w.path())?,
    };
    let meta_path = metadata_path(weights);
    let mut tmp_m = tempfile::Builder::new()
        .suffix(".json")
        .tempfile_in(&dir)
        .map_err(io(&dir))?;
    let json = serde_json::to_vec_pretty(&meta).map_err(|e| CheckpointError::Json {
        path: meta_path.clone(),
        source: e,
    })?;
    tmp_m.write_all(&json).map_err(io(&meta_path))?;
    tmp_m.as_file().sync_all().map_err(io(&meta_path))?;
    // Metadata first, weights last: the weights file appearing marks a complete checkpoint, so
    // a process killed between the two renames leaves no weights that lack their metadata.
    tmp_m.persist(&meta_path).map_err(|e| CheckpointError::Io {
        path: meta_path.clone(),
        source: e.error,
    })?;
    tmp_w.persist(weights).map_err(|e| CheckpointError::Io {
        path: weights.into(),
        source: e.error,
    })?;
    Ok(meta)
}

/// Reads and validates the metadata only.
pub fn load_metadata(weights: &Path) -> crate::Result<CheckpointMeta> {
    let path = metadata_path(weights);
    let text = std::fs::read_to_string(&path).map_err(|e| CheckpointError::Io {
        path: path.clone(),
        source: e,
    })?;
    let meta: CheckpointMeta = serde_json::from_str(&text).map_err(|e| CheckpointError::Json {
        path: path.clone(),
        source: e,
    })?;
    let field = |f: &str, m: String| CheckpointError::Field {
        path: path.clone(),
        field: f.into(),
        message: m,
    };
    if meta.format_version != FORMAT_VERSION {
        return fail(field(
            "format_version",
            format!(
                "{} is not supported (expected {FORMAT_VERSION})",
                meta.format_version
            ),
        ));
    }
    meta.arch
        .validate()
        .map_err(|e| field("arch", e.to_string()))?;
    meta.normalization
        .validate()
        .map_err(|e| field("normalization", e.to_string()))?;
    Ok(meta)
}

/// Loads a checkpoint into a finalized network.
pub fn load_checkpoint(weights: &Path) -> crate::Result<(IkNet, CheckpointMeta)> {
    let meta = load_metadata(weights)?;
    let wpath = weights.to_path_buf();
    if !weights.exists() {
        return fail(CheckpointError::Io {
            path: wpath,
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        });
    }
    let tensors: HashMap<String, tch::Tensor> = tch::Tensor::read_safetensors(weights)
        .map_err(|e| CheckpointError::Weights {
            path: wpath.clone(),
            message: e.to_string(),
        })?
        .into_iter()
        .collect();
    let expected = meta
        .arch
        .expected_shapes(meta.normalization.joints())
        .map_err(|e| CheckpointError::Other {
            path: wpath.clone(),
            message: e.to_string(),
        })?;
    for (name, shape) in &expected {
        let t = tensors
            .get(name)
            .ok_or_else(|| CheckpointError::MissingTensor {
                path: wpath.clone(),
                tensor: name.clone(),
            })?;
        if &t.size() != shape {
            return fail(CheckpointError::Shape {
                path: wpath.clone(),
                tensor: name.clone(),
                found: t.size(),
                expected: shape.clone(),
            });
        }
    }
    if let Some(extra) = tensors
        .keys()
        .find(|k| !expected.iter().any(|(n, _)| n == *k))
    {
        return fail(CheckpointError::ExtraTensor {
            path: wpath.clone(),
            tensor: extra.clone(),
            arch: meta.arch.architecture_name(),
        });
    }
    let found = sha256_file(weights)?;
    if found != meta.weights_sha256 {
        return fail(CheckpointError::Hash {
            path: wpath.clone(),
            found,
            expected: meta.weights_sha256.clone(),
        });
    }
    let mut net =
        IkNet::new(&meta.arch, meta.normalization.clone(), meta.name.clone()).map_err(|e| {
            CheckpointError::Other {
                path: wpath.clone(),
                message: e.to_string(),
            }
        })?;
    net.set_joint_names(meta.joint_names.clone());
    let other = |m: String| CheckpointError::Other {
        path: wpath.clone(),
        message: m,
    };
    {
        let vars = net.var_store_mut().variables();
        tch::no_grad(|| -> crate::Result<()> {
            for (name, mut var) in vars {
                let src = tensors[&name].to_kind(tch::Kind::Float);
                // Non-finite weights would make every prediction NaN; reject them here.
                if !bool::try_from(src.isfinite().all()).map_err(|e| other(e.to_string()))? {
                    return fail(other(format!("tensor {name} contains non-finite values")));
                }
                var.f_copy_(&src)
                    .map_err(|e| other(format!("tensor {name}: {e}")))?;
            }
            Ok(())
        })?;
    }
    net.finalize().map_err(|e| other(e.to_string()))?;
    Ok((net, meta))
}
