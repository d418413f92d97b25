//! Import of the upstream IKNet weights (`iknet.pth`, a PyTorch state_dict of the Original
//! architecture). The upstream network was trained on raw poses, so it gets identity
//! normalisation.
use crate::error::{bail_as, err_as, Result};
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::model::IkNet;
use crate::nets::architectures::normalization::Normalization;
use std::collections::HashMap;
use std::path::Path;

pub const UPSTREAM_NAME: &str = "iknet-upstream";

/// Loads `iknet.pth` into an Original IKNet (keys `layers.{0,3,…,15}.{weight,bias}`).
/// Every expected tensor must be present with the expected shape, and no extra tensors.
pub fn load_upstream(path: &Path) -> Result<IkNet> {
    let tensors: HashMap<String, tch::Tensor> = crate::nets::import::pth::read_state_dict(path)?
        .into_iter()
        .collect();
    let spec = ArchSpec::original();
    // The upstream IKNet answers the OpenManipulator-X's joints.
    let joints = crate::kinematics::N_JOINTS;
    let mut net = IkNet::new(&spec, Normalization::identity(joints), UPSTREAM_NAME)?;
    let expected = spec.expected_shapes(joints)?;
    for (name, shape) in &expected {
        let t = tensors
            .get(name)
            .ok_or_else(|| err_as!(Import, "{}: missing tensor {name}", path.display()))?;
        if &t.size() != shape {
            bail_as!(
                Import,
                "{}: tensor {name} has shape {:?}, expected {shape:?}",
                path.display(),
                t.size()
            );
        }
    }
    if let Some(extra) = tensors
        .keys()
        .find(|k| !expected.iter().any(|(n, _)| n == *k))
    {
        bail_as!(
            Import,
            "{}: unexpected tensor {extra} (not an Original IKNet state_dict?)",
            path.display()
        );
    }
    {
        let vars = net.var_store_mut().variables();
        tch::no_grad(|| -> Result<()> {
            for (name, mut var) in vars {
                var.f_copy_(&tensors[&name].to_kind(tch::Kind::Float))?;
            }
            Ok(())
        })?;
    }
    net.finalize()?;
    Ok(net)
}
