//! Original IKNet (paper eq. 1): Linear → ReLU → Dropout per hidden layer, then a linear output.
//! Variables are named like the upstream `nn.Sequential` (`layers.{3i}.weight`), so the
//! upstream state_dict loads directly.
use crate::nets::architectures::arch::{Dropout, IkModule, InputEncoding};
use tch::{nn, Tensor};

#[derive(Debug)]
pub struct OriginalIkNet {
    pub(crate) layers: Vec<nn::Linear>,
    dropout: f64,
}

impl OriginalIkNet {
    /// `joints` outputs.
    pub fn new(
        p: &nn::Path,
        input: InputEncoding,
        hidden: &[i64],
        dropout: f64,
        joints: i64,
    ) -> Self {
        let seq = p / "layers";
        let mut dims = vec![input.width() as i64];
        dims.extend_from_slice(hidden);
        dims.push(joints);
        let layers = dims
            .windows(2)
            .enumerate()
            // Each hidden Linear is followed by ReLU and Dropout in the Sequential: index 3i.
            .map(|(i, w)| {
                crate::nets::architectures::arch::torch_default_linear(&seq / (3 * i), w[0], w[1])
            })
            .collect();
        Self { layers, dropout }
    }
}

impl IkModule for OriginalIkNet {
    fn dropout(&self) -> f64 {
        self.dropout
    }

    fn forward_with(&self, xs: &Tensor, _bn_train: bool, drop: &mut Dropout) -> Tensor {
        let last = self.layers.len() - 1;
        let mut h = xs.shallow_clone();
        for (i, l) in self.layers.iter().enumerate() {
            h = h.apply(l);
            if i < last {
                h = drop(h.relu());
            }
        }
        h
    }
}

crate::nets::architectures::arch::module_t_via_forward_with!(OriginalIkNet);
