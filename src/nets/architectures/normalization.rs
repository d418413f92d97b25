//! Input/output standardisation. Inputs are standardised with the training set's per-field
//! mean and std, and the network predicts standardised joints that are mapped back with the
//! training joints' mean and std; this keeps the 7 pose fields (metres vs. unit quaternion
//! components) and the 4 joints (different ranges) on comparable scales. The statistics are
//! stored in checkpoint metadata. The upstream network takes raw poses: `identity()`.
use crate::error::{bail_as, Result};
use serde::{Deserialize, Serialize};

/// A field whose training std is below this is left unscaled (std = 1) instead of blowing up.
pub const MIN_STD: f64 = 1e-8;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalization {
    pub input_mean: [f64; 7],
    pub input_std: [f64; 7],
    pub output_mean: [f64; 4],
    pub output_std: [f64; 4],
}

fn mean_std<const D: usize>(rows: &[[f64; D]]) -> ([f64; D], [f64; D]) {
    let n = rows.len() as f64;
    let mut mean = [0.0; D];
    for r in rows {
        for k in 0..D {
            mean[k] += r[k] / n;
        }
    }
    let mut var = [0.0; D];
    for r in rows {
        for k in 0..D {
            var[k] += (r[k] - mean[k]).powi(2) / n;
        }
    }
    // Population std (like numpy's default); fields that do not vary are left unscaled.
    let std = var.map(|v| if v.sqrt() < MIN_STD { 1.0 } else { v.sqrt() });
    (mean, std)
}

impl Normalization {
    pub fn identity() -> Self {
        Self {
            input_mean: [0.0; 7],
            input_std: [1.0; 7],
            output_mean: [0.0; 4],
            output_std: [1.0; 4],
        }
    }

    /// Statistics of the training set (never of validation/test data).
    pub fn from_data(poses: &[[f64; 7]], joints: &[[f64; 4]]) -> Result<Self> {
        if poses.is_empty() || poses.len() != joints.len() {
            bail_as!(
                Model,
                "Normalization::from_data: need equally many (>0) poses and joints, got {} and {}",
                poses.len(),
                joints.len()
            );
        }
        let (input_mean, input_std) = mean_std(poses);
        let (output_mean, output_std) = mean_std(joints);
        let n = Self {
            input_mean,
            input_std,
            output_mean,
            output_std,
        };
        n.validate()?;
        Ok(n)
    }

    pub fn validate(&self) -> Result<()> {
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
