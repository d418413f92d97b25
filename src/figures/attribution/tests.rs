//! Every attribution figure (and the scatter fit drawn beside them) renders an SVG naming its
//! axes; bad input is an error.
use super::*;
use crate::figures::scatter_fit::{scatter_fit_svg, Band, ScatterFit};
use crate::xai::importance::ImportanceMatrix;
use crate::xai::interaction::{pair_interaction, InteractionConfig};
use crate::xai::model::FnModel;
use crate::xai::pdp::partial_dependence;
use crate::xai::permutation::{permutation_importance, PermutationConfig};
use crate::xai::shapley_exact::tests::{nonlinear, random_matrix};

fn assert_svg(svg: &str, must: &[&str]) {
    assert!(
        svg.starts_with("<svg") || svg.contains("<svg"),
        "not an SVG"
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("<text"), "no text elements");
    for m in must {
        assert!(svg.contains(m), "missing {m:?}");
    }
}

fn dump(name: &str, svg: &str) {
    if let Ok(dir) = std::env::var("XAI_FIG_DIR") {
        std::fs::write(format!("{dir}/{name}.svg"), svg).unwrap();
    }
}

#[test]
fn all_figures_render() {
    let labels = FigureLabels::default();
    let model = FnModel::new(7, 4, nonlinear);
    let x = random_matrix(81, 40, 7, -1.0, 1.0);
    let imp = ImportanceMatrix::new(
        4,
        7,
        (0..28)
            .map(|k| (k % 7) as f64 * 0.1 + (k / 7) as f64 * 0.05)
            .collect(),
    )
    .unwrap();

    let s = shap_bar_svg(&imp, &labels, "Mean |SHAP|").unwrap();
    assert_svg(&s, &["joint1", "joint4", "qw", "Mean |SHAP|"]);
    dump("shap_bar", &s);

    let s = importance_heatmap_svg(&imp, &labels, "Normalised importance").unwrap();
    assert_svg(&s, &["joint3", "qx", "0.60"]);
    dump("heatmap", &s);

    let pd = partial_dependence(&model, &x, 20).unwrap();
    let s = pdp_lines_svg(&pd, &labels, "Partial dependence").unwrap();
    assert_svg(&s, &["joint2", "qz", "<polyline"]);
    dump("pdp", &s);

    let pi = permutation_importance(&model, &x, &PermutationConfig::default()).unwrap();
    let s = permutation_bars_svg(&pi, &labels, "Permutation importance").unwrap();
    assert_svg(&s, &["joint1", "x"]);
    dump("perm", &s);

    let p = &pair_interaction(&model, &x, 0, 1, &InteractionConfig::default()).unwrap()[0];
    let s = interaction_heatmap_svg(p, &labels, "x × y").unwrap();
    assert_svg(&s, &["H²", "joint1"]);
    dump("interaction", &s);

    let pts: Vec<(f64, f64)> = (0..30)
        .map(|k| {
            (
                k as f64 * 0.01,
                0.5 + 0.3 * k as f64 * 0.01 + ((k * 7 % 5) as f64 - 2.0) * 0.01,
            )
        })
        .collect();
    let bx: Vec<f64> = (0..10).map(|k| k as f64 * 0.0322).collect();
    let band = Band {
        lower: bx.iter().map(|x| 0.48 + 0.3 * x).collect(),
        upper: bx.iter().map(|x| 0.52 + 0.3 * x).collect(),
        x: bx,
    };
    let sf = ScatterFit {
        points: &pts,
        intercept: 0.5,
        slope: 0.3,
        band: Some(&band),
        title: "Balance vs clearance",
        x_label: "clearance [m]",
        y_label: "entropy",
    };
    let s = scatter_fit_svg(&sf).unwrap();
    assert_svg(&s, &["clearance [m]", "<polygon", "<circle"]);
    dump("scatter", &s);
}

#[test]
fn figure_errors() {
    let labels = FigureLabels::default();
    let bad = ImportanceMatrix {
        n_outputs: 1,
        n_features: 2,
        values: vec![f64::NAN, 1.0],
    };
    assert!(shap_bar_svg(&bad, &labels, "t").is_err());
    assert!(importance_heatmap_svg(&bad, &labels, "t").is_err());
    let sf = ScatterFit {
        points: &[],
        intercept: 0.0,
        slope: 0.0,
        band: None,
        title: "",
        x_label: "",
        y_label: "",
    };
    assert!(scatter_fit_svg(&sf).is_err());
    let band = Band {
        x: vec![0.0, 1.0],
        lower: vec![0.0],
        upper: vec![1.0, 2.0],
    };
    let sf = ScatterFit {
        points: &[(0.0, 1.0)],
        band: Some(&band),
        ..sf
    };
    assert!(scatter_fit_svg(&sf).is_err());
    assert_eq!(FigureLabels::default().feature(9), "f9");
}
