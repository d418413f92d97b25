//! Architecture descriptions (paper §3.1, Table 1) and construction of the tch modules.
use crate::error::{bail_as, Result};
pub use crate::nets::architectures::input_encoding::InputEncoding;
use serde::{Deserialize, Serialize};
use tch::{nn, Tensor};

/// Number of pose inputs (x, y, z, qx, qy, qz, qw); the joint outputs are the robot's.
pub const POSE_DIM: i64 = 7;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Architecture {
    /// The paper's baseline (and the upstream IKNet's architecture).
    #[default]
    Original,
    Improved,
    Focused,
    /// Not the paper's: the plain baseline a reviewer asks for (a ReLU MLP, no dropout, trained
    /// on the joint-space MSE), beside the paper's three in the zoo.
    Mlp,
}

impl Architecture {
    pub const ALL: [Architecture; 4] = [
        Architecture::Original,
        Architecture::Improved,
        Architecture::Focused,
        Architecture::Mlp,
    ];

    /// The architecture's name in files and flags (`original`, `improved`, `focused`, `mlp`).
    pub fn as_str(self) -> &'static str {
        match self {
            Architecture::Original => "original",
            Architecture::Improved => "improved",
            Architecture::Focused => "focused",
            Architecture::Mlp => "mlp",
        }
    }

    pub fn parse(name: &str) -> Result<Self> {
        Architecture::ALL
            .into_iter()
            .find(|a| a.as_str() == name)
            .ok_or_else(|| {
                crate::Error::unknown_name(
                    "architecture",
                    name,
                    "original, improved, focused or mlp",
                )
            })
    }
}

/// Widths and dropout of one network.
/// - Original: `hidden` are the fully connected widths ([400, 300, 200, 100, 50]).
/// - Improved: `hidden[0]` is the input block width, then one residual block per entry
///   (block i maps hidden[i-1] → hidden[i]; the first maps hidden[0] → hidden[0]).
/// - Focused: `hidden = [branch, fc1, fc2]`; both branches have width `branch`, concatenated
///   to 2·branch, then fc1 and fc2 (paper eq. 4 leaves fc widths open; we use 128 and 64).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchSpec {
    pub architecture: Architecture,
    pub hidden: Vec<i64>,
    pub dropout: f64,
    /// How the first layer sees the orientation (absent in `model.json` = `quaternion`).
    #[serde(default, skip_serializing_if = "InputEncoding::is_quaternion")]
    pub input: InputEncoding,
}

impl ArchSpec {
    pub fn original() -> Self {
        Self {
            architecture: Architecture::Original,
            hidden: vec![400, 300, 200, 100, 50],
            dropout: 0.1,
            input: InputEncoding::Quaternion,
        }
    }
    pub fn improved() -> Self {
        Self {
            architecture: Architecture::Improved,
            hidden: vec![128, 64],
            dropout: 0.1,
            input: InputEncoding::Quaternion,
        }
    }
    pub fn focused() -> Self {
        Self {
            architecture: Architecture::Focused,
            hidden: vec![64, 128, 64],
            dropout: 0.05,
            input: InputEncoding::Quaternion,
        }
    }

    /// The plain baseline: 256 → 256 → 256, ReLU, no dropout (the MLP a user exported in the
    /// issue that asked for it, trained here by the zoo's data and budget rules).
    pub fn mlp() -> Self {
        Self {
            architecture: Architecture::Mlp,
            hidden: vec![256, 256, 256],
            dropout: 0.0,
            input: InputEncoding::Quaternion,
        }
    }

    /// The same network with another input encoding.
    pub fn with_input(mut self, input: InputEncoding) -> Self {
        self.input = input;
        self
    }
    pub fn of(architecture: Architecture) -> Self {
        match architecture {
            Architecture::Original => Self::original(),
            Architecture::Improved => Self::improved(),
            Architecture::Focused => Self::focused(),
            Architecture::Mlp => Self::mlp(),
        }
    }

    pub fn validate(&self) -> Result<()> {
        if !(0.0..1.0).contains(&self.dropout) {
            bail_as!(Model, "ArchSpec: dropout {} outside [0, 1)", self.dropout);
        }
        if self.hidden.iter().any(|&w| w <= 0 || w > 1 << 16) {
            bail_as!(
                Model,
                "ArchSpec: hidden widths {:?} must be in 1..=65536",
                self.hidden
            );
        }
        let ok = match self.architecture {
            Architecture::Original | Architecture::Improved | Architecture::Mlp => {
                !self.hidden.is_empty()
            }
            Architecture::Focused => self.hidden.len() == 3,
        };
        if !ok {
            bail_as!(
                Model,
                "ArchSpec: {:?} cannot use hidden widths {:?}",
                self.architecture,
                self.hidden
            );
        }
        Ok(())
    }
}

/// What a network does at each dropout site: `t.dropout(p, train)` in training and eval mode,
/// an explicit seeded mask for MC-dropout.
pub type Dropout<'a> = dyn FnMut(Tensor) -> Tensor + 'a;

/// An IKNet module: its forward pass with batch norm's mode and the dropout sites given
/// separately, so that MC-dropout can draw masks while batch norm stays in eval mode.
pub trait IkModule: nn::ModuleT {
    /// The dropout probability at every site (0 for none).
    fn dropout(&self) -> f64;
    /// Forward pass: batch norm in training mode iff `bn_train`; `drop` applied at every
    /// dropout site, in a fixed order.
    fn forward_with(&self, xs: &Tensor, bn_train: bool, drop: &mut Dropout) -> Tensor;
}

/// `ModuleT` from `IkModule::forward_with`: batch norm and dropout both follow `train`.
macro_rules! module_t_via_forward_with {
    ($t:ty) => {
        impl tch::nn::ModuleT for $t {
            fn forward_t(&self, xs: &tch::Tensor, train: bool) -> tch::Tensor {
                let p = crate::nets::architectures::arch::IkModule::dropout(self);
                crate::nets::architectures::arch::IkModule::forward_with(
                    self,
                    xs,
                    train,
                    &mut |t: tch::Tensor| t.dropout(p, train),
                )
            }
        }
    };
}
pub(crate) use module_t_via_forward_with;

/// Kaiming-normal (fan-in, ReLU gain) weights and zero biases, as `nn.init.kaiming_normal_`
/// followed by `zeros_` on the bias in the reference implementation of the variants.
pub fn kaiming_linear(p: nn::Path, in_dim: i64, out_dim: i64) -> nn::Linear {
    nn::linear(
        p,
        in_dim,
        out_dim,
        nn::LinearConfig {
            ws_init: nn::init::DEFAULT_KAIMING_NORMAL,
            bs_init: Some(nn::Init::Const(0.0)),
            bias: true,
        },
    )
}

/// PyTorch's default nn.Linear init: weight and bias uniform in ±1/sqrt(fan_in)
/// (kaiming_uniform with a = √5). tch's own default uses the ReLU gain instead, so it is
/// spelled out here for the Original network.
pub fn torch_default_linear(p: nn::Path, in_dim: i64, out_dim: i64) -> nn::Linear {
    let bound = 1.0 / (in_dim as f64).sqrt();
    nn::linear(
        p,
        in_dim,
        out_dim,
        nn::LinearConfig {
            ws_init: nn::Init::Uniform {
                lo: -bound,
                up: bound,
            },
            bs_init: Some(nn::Init::Uniform {
                lo: -bound,
                up: bound,
            }),
            bias: true,
        },
    )
}

/// BatchNorm1d with PyTorch defaults (eps 1e-5, momentum 0.1, γ = 1, β = 0).
pub fn batch_norm(p: nn::Path, dim: i64) -> nn::BatchNorm {
    nn::batch_norm1d(
        p,
        dim,
        nn::BatchNormConfig {
            eps: 1e-5,
            momentum: 0.1,
            ..Default::default()
        },
    )
}

impl ArchSpec {
    pub fn architecture_name(&self) -> String {
        self.architecture.as_str().to_string()
    }
}
