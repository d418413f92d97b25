//! Improved IKNet (paper eqs. 2–3): input block Linear+BN+ReLU, residual blocks, linear output.
use crate::nets::architectures::arch::{
    batch_norm, kaiming_linear, Dropout, IkModule, InputEncoding,
};
use tch::{nn, Tensor};

#[derive(Debug)]
pub struct ResidualBlock {
    pub(crate) fc1: nn::Linear,
    pub(crate) bn1: nn::BatchNorm,
    pub(crate) fc2: nn::Linear,
    pub(crate) bn2: nn::BatchNorm,
    /// Projection when the block changes width; identity otherwise (eq. 2).
    pub(crate) skip: Option<nn::Linear>,
    dropout: f64,
}

impl ResidualBlock {
    fn new(p: nn::Path, in_dim: i64, out_dim: i64, dropout: f64) -> Self {
        Self {
            fc1: kaiming_linear(&p / "fc1", in_dim, out_dim),
            bn1: batch_norm(&p / "bn1", out_dim),
            fc2: kaiming_linear(&p / "fc2", out_dim, out_dim),
            bn2: batch_norm(&p / "bn2", out_dim),
            skip: (in_dim != out_dim).then(|| kaiming_linear(&p / "skip", in_dim, out_dim)),
            dropout,
        }
    }

    fn forward_with(&self, x: &Tensor, train: bool, drop: &mut Dropout) -> Tensor {
        let z1 = drop(x.apply(&self.fc1).apply_t(&self.bn1, train).relu());
        let z2 = z1.apply(&self.fc2).apply_t(&self.bn2, train);
        let skip = match &self.skip {
            Some(s) => x.apply(s),
            None => x.shallow_clone(),
        };
        (z2 + skip).relu()
    }
}

#[derive(Debug)]
pub struct ImprovedIkNet {
    pub(crate) input: nn::Linear,
    pub(crate) input_bn: nn::BatchNorm,
    pub(crate) blocks: Vec<ResidualBlock>,
    pub(crate) output: nn::Linear,
}

impl ImprovedIkNet {
    /// `joints` outputs.
    pub fn new(
        p: &nn::Path,
        input: InputEncoding,
        hidden: &[i64],
        dropout: f64,
        joints: i64,
    ) -> Self {
        let blocks = (0..hidden.len())
            .map(|i| {
                let in_dim = hidden[i.saturating_sub(1)];
                ResidualBlock::new(p / "blocks" / i, in_dim, hidden[i], dropout)
            })
            .collect();
        Self {
            input: kaiming_linear(p / "input", input.width() as i64, hidden[0]),
            input_bn: batch_norm(p / "input_bn", hidden[0]),
            blocks,
            output: kaiming_linear(
                p / "output",
                *hidden.last().expect("validated non-empty"),
                joints,
            ),
        }
    }
}

impl IkModule for ImprovedIkNet {
    fn dropout(&self) -> f64 {
        self.blocks.first().map_or(0.0, |b| b.dropout)
    }

    fn forward_with(&self, xs: &Tensor, bn_train: bool, drop: &mut Dropout) -> Tensor {
        let mut h = xs
            .apply(&self.input)
            .apply_t(&self.input_bn, bn_train)
            .relu();
        for b in &self.blocks {
            h = b.forward_with(&h, bn_train, drop);
        }
        h.apply(&self.output)
    }
}

crate::nets::architectures::arch::module_t_via_forward_with!(ImprovedIkNet);
