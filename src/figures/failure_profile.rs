//! Mean attribution profile of bad versus good scenes (collided vs collision-free, or failed vs
//! succeeded): one panel per network and contrast, the mean share of each input feature's
//! attribution in the two groups side by side.
use super::common::{category_label, grid_shape, svg_document, tick, TAB_BLUE, TAB_RED};
use crate::error::Result;
use crate::xai::{XaiError, FEATURE_NAMES};
use plotters::prelude::*;

/// One network's mean shares per feature (x, y, z, qx, qy, qz, qw) and its group sizes.
#[derive(Debug, Clone)]
pub struct Profile {
    pub solver: String,
    /// `collision` (collided vs collision-free) | `failure` (failed vs succeeded).
    pub contrast: String,
    pub failed: [f64; 7],
    pub succeeded: [f64; 7],
    pub n_failed: usize,
    pub n_succeeded: usize,
}

pub fn failure_profile_svg(profiles: &[Profile]) -> Result<String> {
    if profiles.is_empty() {
        return Err(XaiError::Empty("failure profiles").into());
    }
    let (rows, cols) = grid_shape(profiles.len(), 4);
    let top = profiles
        .iter()
        .flat_map(|p| p.failed.iter().chain(&p.succeeded))
        .filter(|v| v.is_finite())
        .fold(0.05_f64, |m, v| m.max(*v))
        * 1.15;
    let features: Vec<String> = FEATURE_NAMES.iter().map(|f| f.to_string()).collect();
    Ok(svg_document(
        (300 * cols as u32, 60 + 250 * rows as u32),
        |root| {
            let root = root.titled(
            "Mean attribution share per feature: collided / failed (red) vs collision-free / succeeded (blue) scenes",
            ("sans-serif", 18),
        )?;
            let panels = root.split_evenly((rows, cols));
            for (p, area) in profiles.iter().zip(panels.iter()) {
                let mut chart = ChartBuilder::on(area)
                    .caption(
                        format!(
                            "{} {} (bad {}, good {})",
                            p.solver, p.contrast, p.n_failed, p.n_succeeded
                        ),
                        ("sans-serif", 13),
                    )
                    .margin(8)
                    .x_label_area_size(24)
                    .y_label_area_size(40)
                    .build_cartesian_2d(-0.5..6.5, 0.0..top)?;
                chart
                    .configure_mesh()
                    .disable_x_mesh()
                    .label_style(("sans-serif", 11))
                    .x_labels(7)
                    .x_label_formatter(&|v| category_label(&features, *v))
                    .y_label_formatter(&|v| tick(*v, 2))
                    .draw()?;
                for (i, (f, s)) in p.failed.iter().zip(&p.succeeded).enumerate() {
                    let x = i as f64;
                    if f.is_finite() {
                        chart.draw_series([Rectangle::new(
                            [(x - 0.38, 0.0), (x, *f)],
                            TAB_RED.filled(),
                        )])?;
                    }
                    if s.is_finite() {
                        chart.draw_series([Rectangle::new(
                            [(x, 0.0), (x + 0.38, *s)],
                            TAB_BLUE.filled(),
                        )])?;
                    }
                }
            }
            Ok(())
        },
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_panel_per_network() {
        let p = Profile {
            solver: "net-s1".into(),
            contrast: "collision".into(),
            failed: [0.3, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1],
            succeeded: [0.1, 0.2, 0.3, 0.1, 0.1, 0.1, f64::NAN],
            n_failed: 3,
            n_succeeded: 9,
        };
        let svg = failure_profile_svg(&[
            p.clone(),
            Profile {
                solver: "net-s2".into(),
                ..p
            },
        ])
        .unwrap();
        assert!(
            svg.contains("net-s1 collision (bad 3, good 9)") && svg.contains("net-s2"),
            "{svg}"
        );
        assert!(failure_profile_svg(&[]).is_err());
    }
}
