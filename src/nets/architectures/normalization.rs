//! Input/output standardisation. Inputs are standardised with the training set's per-field
//! mean and std, and the network predicts standardised joints that are mapped back with the
//! training joints' mean and std; this keeps the 7 pose fields (metres vs. unit quaternion
//! components) and the joints (different ranges) on comparable scales. The statistics are
//! stored in checkpoint metadata. The upstream network takes raw poses: `identity()`.
use crate::error::{bail_as, Result};
use crate::kinematics::{Joints, MAX_JOINTS};
use serde::{Deserialize, Serialize};

/// A field whose training std is below this is left unscaled (std = 1) instead of blowing up.
pub const MIN_STD: f64 = 1e-8;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalization {
    pub input_mean: [f64; 7],
    pub input_std: [f64; 7],
    /// One entry per joint the network answers.
    pub output_mean: Vec<f64>,
    pub output_std: Vec<f64>,
}

/// Per-column mean and population std of `rows`, each `width` wide.
fn mean_std<'a>(
    rows: impl Iterator<Item = &'a [f64]> + Clone,
    width: usize,
) -> (Vec<f64>, Vec<f64>) {
    let n = rows.clone().count() as f64;
    let mut mean = vec![0.0; width];
    for r in rows.clone() {
        for k in 0..width {
            mean[k] += r[k] / n;
        }
    }
    let mut var = vec![0.0; width];
    for r in rows {
        for k in 0..width {
            var[k] += (r[k] - mean[k]).powi(2) / n;
        }
    }
    // Population std (like numpy's default); fields that do not vary are left unscaled.
    let std = var
        .iter()
        .map(|v| if v.sqrt() < MIN_STD { 1.0 } else { v.sqrt() })
        .collect();
    (mean, std)
}

impl Normalization {
    /// No scaling, for a network answering `joints` joints.
    pub fn identity(joints: usize) -> Self {
        Self {
            input_mean: [0.0; 7],
            input_std: [1.0; 7],
            output_mean: vec![0.0; joints],
            output_std: vec![1.0; joints],
        }
    }

    /// How many joints the network answers.
    pub fn joints(&self) -> usize {
        self.output_mean.len()
    }

    /// Statistics of the training set (never of validation/test data).
    pub fn from_data(poses: &[[f64; 7]], joints: &[Joints]) -> Result<Self> {
        if poses.is_empty() || poses.len() != joints.len() {
            bail_as!(
                Model,
                "Normalization::from_data: need equally many (>0) poses and joints, got {} and {}",
                poses.len(),
                joints.len()
            );
        }
        let width = joints[0].len();
        if joints.iter().any(|q| q.len() != width) {
            bail_as!(
                Model,
                "Normalization::from_data: joint samples of different lengths"
            );
        }
        let (input_mean, input_std) = mean_std(poses.iter().map(|p| &p[..]), 7);
        let (output_mean, output_std) = mean_std(joints.iter().map(|q| &q[..]), width);
        let n = Self {
            input_mean: input_mean.try_into().expect("seven pose fields"),
            input_std: input_std.try_into().expect("seven pose fields"),
            output_mean,
            output_std,
        };
        n.validate()?;
        Ok(n)
    }

    pub fn validate(&self) -> Result<()> {
        let joints = self.output_mean.len();
        if !(1..=MAX_JOINTS).contains(&joints) || self.output_std.len() != joints {
            bail_as!(
                Model,
                "normalization: output_mean has {joints} and output_std {} entries (1 to {MAX_JOINTS} joints, equally many)",
                self.output_std.len()
            );
        }
        let fields: [(&str, &[f64]); 4] = [
            ("input_mean", &self.input_mean),
            ("input_std", &self.input_std),
            ("output_mean", &self.output_mean),
            ("output_std", &self.output_std),
        ];
        for (name, v) in fields {
            for (i, &x) in v.iter().enumerate() {
                if !x.is_finite() {
                    bail_as!(Model, "normalization.{name}[{i}] is not finite ({x})");
                }
                if name.ends_with("std") && x <= 0.0 {
                    bail_as!(Model, "normalization.{name}[{i}] must be > 0, got {x}");
                }
            }
        }
        Ok(())
    }
}
