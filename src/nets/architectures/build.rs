//! Building a network from its [`ArchSpec`]: the one place that knows every architecture's
//! module (so the architectures can depend on `arch` without `arch` depending on them).
use crate::error::Result;
use crate::nets::architectures::arch::{ArchSpec, Architecture, IkModule};
use tch::nn;

impl ArchSpec {
    /// Builds the module answering `joints` joints with its variables under `p` (initialised
    /// per Table 1).
    pub fn build(&self, p: &nn::Path, joints: usize) -> Result<Box<dyn IkModule>> {
        self.validate()?;
        if !(1..=crate::kinematics::MAX_JOINTS).contains(&joints) {
            crate::error::bail_as!(
                Model,
                "ArchSpec: {joints} joint outputs (1 to {} supported)",
                crate::kinematics::MAX_JOINTS
            );
        }
        let joints = joints as i64;
        Ok(match self.architecture {
            // The plain MLP is the Original's layer stack with other widths and no dropout.
            Architecture::Original | Architecture::Mlp => {
                Box::new(crate::nets::architectures::original::OriginalIkNet::new(
                    p,
                    self.input,
                    &self.hidden,
                    self.dropout,
                    joints,
                ))
            }
            Architecture::Improved => {
                Box::new(crate::nets::architectures::improved::ImprovedIkNet::new(
                    p,
                    self.input,
                    &self.hidden,
                    self.dropout,
                    joints,
                ))
            }
            Architecture::Focused => {
                Box::new(crate::nets::architectures::focused::FocusedIkNet::new(
                    p,
                    self.input,
                    &self.hidden,
                    self.dropout,
                    joints,
                ))
            }
        })
    }

    /// Every variable name with its shape, as `build` creates them for `joints` outputs; used
    /// to validate checkpoints before loading.
    pub fn expected_shapes(&self, joints: usize) -> Result<Vec<(String, Vec<i64>)>> {
        // Building draws initial weights from libtorch's global RNG; hold the lock so a
        // concurrent seeded training run is not perturbed.
        let _guard = crate::nets::architectures::model::torch_rng_lock();
        let vs = nn::VarStore::new(tch::Device::Cpu);
        let _m = self.build(&vs.root(), joints)?;
        let mut v: Vec<(String, Vec<i64>)> = vs
            .variables()
            .into_iter()
            .map(|(k, t)| (k, t.size()))
            .collect();
        v.sort();
        Ok(v)
    }
}
