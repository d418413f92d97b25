//! Attribution figures of `explain` and the bench's XAI stage: SHAP and permutation-importance
//! bars, importance and interaction heatmaps, partial-dependence curves. Every function returns
//! the SVG document as a `String`, leaving file writing (atomic renames etc.) to the caller.
//! Text is emitted as SVG `<text>` elements, so no fonts are needed at render time; plotters only
//! estimates text extents for layout.
mod bars;
mod heatmaps;
mod pdp;
#[cfg(test)]
mod tests;

pub use bars::{permutation_bars_svg, shap_bar_svg};
pub use heatmaps::{importance_heatmap_svg, interaction_heatmap_svg};
pub use pdp::pdp_lines_svg;

use crate::xai::{FEATURE_NAMES, OUTPUT_NAMES};

/// Names used on axes and legends. Missing names fall back to `f{i}` / `out{j}`.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureLabels {
    pub features: Vec<String>,
    pub outputs: Vec<String>,
}

impl Default for FigureLabels {
    /// `["x","y","z","qx","qy","qz","qw"]` and `["joint1".."joint4"]`.
    fn default() -> Self {
        Self {
            features: FEATURE_NAMES.iter().map(|s| s.to_string()).collect(),
            outputs: OUTPUT_NAMES.iter().map(|s| s.to_string()).collect(),
        }
    }
}

impl FigureLabels {
    /// The 7 pose features and the chain's joint names (`joint1`..`joint4` on the OMX).
    pub fn for_joints(joints: &[String]) -> Self {
        Self {
            outputs: joints.to_vec(),
            ..Self::default()
        }
    }

    pub fn feature(&self, i: usize) -> String {
        self.features
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("f{i}"))
    }
    pub fn output(&self, j: usize) -> String {
        self.outputs
            .get(j)
            .cloned()
            .unwrap_or_else(|| format!("out{j}"))
    }
}
