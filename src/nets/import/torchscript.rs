//! TorchScript solvers: a `tch::CModule` mapping f32 poses [N,7] → joints [N,J], plus export
//! of a native network to TorchScript by tracing (no Python needed).
use crate::error::{bail_as, Context, Result};
use crate::kinematics::{Joints, MAX_JOINTS};
use crate::nets::architectures::input::{poses_to_tensor, tensor_to_joints};
use crate::nets::architectures::model::{jacobian_of, IkNet, PoseJacobian, PoseToJoints};
use std::path::{Path, PathBuf};
use tch::{CModule, Tensor};

pub struct TorchScriptSolver {
    module: CModule,
    /// Joints per pose, as the probe found.
    outputs: usize,
    name: String,
    path: PathBuf,
}

impl TorchScriptSolver {
    /// Loads a TorchScript file and checks, with one probe pose, that it maps [1,7] → [1,J]
    /// for 1 ≤ J ≤ [`MAX_JOINTS`].
    pub fn load(path: &Path) -> Result<Self> {
        if !path.is_file() {
            bail_as!(Import, "TorchScript file {} does not exist", path.display());
        }
        let mut module = CModule::load(path)
            .with_context(|| format!("loading TorchScript {}", path.display()))?;
        module.set_eval();
        let name = format!(
            "torchscript:{}",
            path.file_stem()
                .map(|s| s.to_string_lossy())
                .unwrap_or_default()
        );
        let mut solver = Self {
            module,
            outputs: 0,
            name,
            path: path.to_path_buf(),
        };
        let probe = Tensor::zeros([1, 7], (tch::Kind::Float, tch::Device::Cpu));
        let out = solver
            .forward(&probe)
            .with_context(|| format!("probing {}", path.display()))?;
        match out.size()[..] {
            [1, j] if (1..=MAX_JOINTS as i64).contains(&j) => solver.outputs = j as usize,
            _ => bail_as!(
                Import,
                "{}: maps [1,7] to {:?}, expected [1,J] with 1 to {MAX_JOINTS} joints",
                path.display(),
                out.size()
            ),
        }
        Ok(solver)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let y = self
            .module
            .forward_ts(&[x])
            .with_context(|| format!("running {}", self.path.display()))?;
        Ok(y.to_kind(tch::Kind::Float))
    }
}

impl PoseToJoints for TorchScriptSolver {
    fn predict(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        let x = poses_to_tensor(poses)?;
        let y = tch::no_grad(|| self.forward(&x))?;
        if y.size() != [poses.len() as i64, self.outputs as i64] {
            bail_as!(
                Import,
                "{}: output shape {:?} for {} poses",
                self.path.display(),
                y.size(),
                poses.len()
            );
        }
        tensor_to_joints(&y)
    }
    fn outputs(&self) -> usize {
        self.outputs
    }
    fn inference_path(&self) -> String {
        "TorchScript (libtorch)".into()
    }
    fn name(&self) -> String {
        self.name.clone()
    }
}

impl PoseJacobian for TorchScriptSolver {
    fn jacobian(&self, poses: &[[f64; 7]]) -> Result<Vec<f64>> {
        jacobian_of(poses, |x| self.forward(x))
    }
}

/// Traces `net` in eval mode (normalisation included, so the file takes raw poses) and saves
/// it atomically to `path`.
pub fn export_torchscript(net: &IkNet, path: &Path) -> Result<()> {
    let example = Tensor::zeros([1, 7], (tch::Kind::Float, tch::Device::Cpu));
    let module = tch::no_grad(|| {
        CModule::create_by_tracing("IkNet", "forward", &[example], &mut |inputs| {
            vec![net.forward_eval(&inputs[0])]
        })
    })
    .context("tracing network")?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = tempfile::Builder::new()
        .suffix(".pt")
        .tempfile_in(dir)
        .with_context(|| format!("temp file in {}", dir.display()))?;
    module
        .save(tmp.path())
        .with_context(|| format!("saving TorchScript {}", path.display()))?;
    tmp.persist(path)
        .map_err(|e| e.error)
        .with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}
