//! Focused IKNet (paper eq. 4): separate position (x,y,z) and orientation (quaternion)
//! branches, concatenated, then two fully connected layers and a linear output.
use crate::nets::architectures::arch::{kaiming_linear, Dropout, IkModule, InputEncoding};
use tch::{nn, Tensor};

#[derive(Debug)]
pub struct FocusedIkNet {
    pub(crate) pos: nn::Linear,
    pub(crate) orient: nn::Linear,
    pub(crate) fc1: nn::Linear,
    pub(crate) fc2: nn::Linear,
    pub(crate) output: nn::Linear,
    dropout: f64,
    /// Width of the orientation part of the input (4 quaternion, 6 rot6d).
    orient_width: i64,
}

impl FocusedIkNet {
    /// `hidden = [branch, fc1, fc2]`; `joints` outputs.
    pub fn new(
        p: &nn::Path,
        input: InputEncoding,
        hidden: &[i64],
        dropout: f64,
        joints: i64,
    ) -> Self {
        let orient_width = input.orientation_width() as i64;
        let (branch, w1, w2) = (hidden[0], hidden[1], hidden[2]);
        Self {
            pos: kaiming_linear(p / "pos", 3, branch),
            orient: kaiming_linear(p / "orient", orient_width, branch),
            fc1: kaiming_linear(p / "fc1", 2 * branch, w1),
            fc2: kaiming_linear(p / "fc2", w1, w2),
            output: kaiming_linear(p / "output", w2, joints),
            dropout,
            orient_width,
        }
    }
}

impl IkModule for FocusedIkNet {
    fn dropout(&self) -> f64 {
        self.dropout
    }

    fn forward_with(&self, xs: &Tensor, _bn_train: bool, drop: &mut Dropout) -> Tensor {
        let hp = drop(xs.narrow(1, 0, 3).apply(&self.pos).relu());
        let ho = drop(
            xs.narrow(1, 3, self.orient_width)
                .apply(&self.orient)
                .relu(),
        );
        let h = Tensor::cat(&[hp, ho], 1);
        let h1 = drop(h.apply(&self.fc1).relu());
        // eq. 4 has no dropout after the second FC layer.
        let h2 = h1.apply(&self.fc2).relu();
        h2.apply(&self.output)
    }
}

crate::nets::architectures::arch::module_t_via_forward_with!(FocusedIkNet);
