//! The estimators of the balance ↔ safety study applied to scene rows, one function per design.
//! Each returns an [`Effect`] on a unit-free correlation scale (so designs and outcomes share one
//! forest plot), with its CI, p-value and the smallest |ρ| its n detects at 80% power.
use crate::stats::{self, BootstrapConfig};

/// One scene row of a network, reduced to what the designs need.
#[derive(Debug, Clone)]
pub struct Obs {
    /// Index of the model (solver) and of its architecture.
    pub model: usize,
    pub arch: usize,
    /// The scene (suite and index): the same obstacles for every model.
    pub scene: u64,
    /// straight | detour | narrow (a scene property).
    pub stratum: String,
    pub balance: f64,
    /// ln(1 + ik_error_mm): the accuracy covariate (the raw error is heavy tailed).
    pub log_ik_error: f64,
    pub outcome: f64,
}

/// An estimated association with its uncertainty. `slope` (outcome units per unit of balance)
/// only for the regression designs.
#[derive(Debug, Clone, Default)]
pub struct Effect {
    pub n: usize,
    /// Independent units the CI resamples (scenes, models or architectures).
    pub n_units: usize,
    pub effect: Option<f64>,
    pub ci: Option<[f64; 2]>,
    pub p_value: Option<f64>,
    pub slope: Option<(f64, [f64; 2])>,
    pub min_detectable: Option<f64>,
    pub note: String,
}

impl Effect {
    fn failed(n: usize, units: usize, why: impl std::fmt::Display) -> Self {
        Effect {
            n,
            n_units: units,
            min_detectable: mdr(units),
            note: why.to_string(),
            ..Default::default()
        }
    }
}

/// Smallest |ρ| detectable at α = 0.05 (two-sided) with 80% power from `n` independent units.
pub fn mdr(n: usize) -> Option<f64> {
    stats::min_detectable_rho(n, 0.05, 0.8).ok()
}

fn distinct(v: impl Iterator<Item = u64>) -> usize {
    let mut s: Vec<u64> = v.collect();
    s.sort_unstable();
    s.dedup();
    s.len()
}

/// Marginal Spearman ρ(balance, outcome) with a bootstrap CI and a permutation p-value.
pub fn marginal(x: &[f64], y: &[f64], n_boot: usize, n_perm: usize, seed: u64) -> Effect {
    match stats::correlation_summary(x, y, n_boot, n_perm, seed) {
        Ok(s) => Effect {
            n: x.len(),
            n_units: x.len(),
            effect: Some(s.spearman_rho),
            ci: Some(s.spearman_ci),
            p_value: Some(s.p_perm_spearman),
            slope: None,
            min_detectable: mdr(x.len()),
            note: String::new(),
        },
        Err(e) => Effect::failed(x.len(), x.len(), e),
    }
}

/// Partial Spearman of balance and outcome given the IK error: CI by scene-blocked bootstrap,
/// p-value by permuting the residualised balance ranks within models (Kennedy), so the pooled
/// scope never mixes one model's balance into another's.
pub fn partial(obs: &[Obs], n_boot: usize, n_perm: usize, seed: u64) -> Effect {
    let n = obs.len();
    let units = distinct(obs.iter().map(|o| o.scene));
    let x: Vec<f64> = obs.iter().map(|o| o.balance).collect();
    let y: Vec<f64> = obs.iter().map(|o| o.outcome).collect();
    let z: Vec<f64> = obs.iter().map(|o| o.log_ik_error).collect();
    let est = match stats::partial_spearman(&x, &y, &[&z]) {
        Ok(r) => r,
        Err(e) => return Effect::failed(n, units, e),
    };
    let scenes: Vec<u64> = obs.iter().map(|o| o.scene).collect();
    let cfg = BootstrapConfig {
        n_resamples: n_boot,
        level: 0.95,
        seed,
    };
    let stat = |rows: &[usize], _: &[u64]| {
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let (a, b, c) = (pick(&x), pick(&y), pick(&z));
        stats::partial_spearman(&a, &b, &[&c]).unwrap_or(f64::NAN)
    };
    let ci = stats::cluster_bootstrap_ci(&scenes, stat, &cfg);
    let ranks = |v: &[f64]| stats::rank_average(v).unwrap_or_default();
    let (rx, ry, rz) = (ranks(&x), ranks(&y), ranks(&z));
    let resid = |v: &[f64]| stats::association::partial::residualise(v, &[&rz]).unwrap_or_default();
    let models: Vec<u64> = obs.iter().map(|o| o.model as u64).collect();
    let p =
        stats::within_cluster_permutation_p(&models, &resid(&rx), &resid(&ry), n_perm, seed ^ 7);
    Effect {
        n,
        n_units: units,
        effect: Some(est),
        ci: ci.as_ref().ok().map(|c| [c.lower, c.upper]),
        p_value: p.ok(),
        slope: None,
        min_detectable: mdr(n.saturating_sub(1)),
        note: ci.err().map(|e| e.to_string()).unwrap_or_default(),
    }
}

/// Scene fixed effects: outcome ~ balance + ln(1 + IK error) + one intercept per scene (the
/// stratum is a scene property, so the scene intercepts absorb it), between models on the same
/// scene. Effect = within-scene partial r; CI by scene-blocked bootstrap; within-scene
/// permutation p-value.
pub fn within_scene(obs: &[Obs], n_boot: usize, n_perm: usize, seed: u64) -> Effect {
    let y: Vec<f64> = obs.iter().map(|o| o.outcome).collect();
    let x: Vec<f64> = obs.iter().map(|o| o.balance).collect();
    let z: Vec<f64> = obs.iter().map(|o| o.log_ik_error).collect();
    let scenes: Vec<u64> = obs.iter().map(|o| o.scene).collect();
    fe_effect(&y, &x, &[&z], &scenes, n_boot, n_perm, seed)
}

fn fe_effect(
    y: &[f64],
    x: &[f64],
    covariates: &[&[f64]],
    labels: &[u64],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
) -> Effect {
    let units = distinct(labels.iter().copied());
    let cfg = BootstrapConfig {
        n_resamples: n_boot,
        level: 0.95,
        seed,
    };
    match stats::within_study(y, x, covariates, labels, &cfg, n_perm) {
        Ok(s) => {
            // Within-cluster degrees of freedom: informative rows minus their clusters.
            let df = s.fit.n_informative.saturating_sub(units + covariates.len());
            Effect {
                n: y.len(),
                n_units: units,
                effect: Some(s.fit.partial_r),
                ci: Some([s.partial_r_ci.lower, s.partial_r_ci.upper]),
                p_value: Some(s.p_perm),
                slope: Some((s.fit.slope, [s.slope_ci.lower, s.slope_ci.upper])),
                min_detectable: mdr(df),
                note: String::new(),
            }
        }
        Err(e) => Effect::failed(y.len(), units, e),
    }
}

/// One point per model: (architecture, mean balance, mean outcome, mean ln(1 + IK error)).
pub fn model_means(obs: &[Obs], n_models: usize) -> Vec<(usize, f64, f64, f64)> {
    (0..n_models)
        .filter_map(|m| {
            let rows: Vec<&Obs> = obs.iter().filter(|o| o.model == m).collect();
            let mean =
                |f: fn(&Obs) -> f64| rows.iter().map(|o| f(o)).sum::<f64>() / rows.len() as f64;
            (!rows.is_empty()).then(|| {
                (
                    rows[0].arch,
                    mean(|o| o.balance),
                    mean(|o| o.outcome),
                    mean(|o| o.log_ik_error),
                )
            })
        })
        .collect()
}

/// Between seeds within architectures: the model means with one intercept per architecture
/// (seeds nested in architectures), controlling for the model's mean IK error.
pub fn between_seeds(
    points: &[(usize, f64, f64, f64)],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
) -> Effect {
    let labels: Vec<u64> = points.iter().map(|p| p.0 as u64).collect();
    let x: Vec<f64> = points.iter().map(|p| p.1).collect();
    let y: Vec<f64> = points.iter().map(|p| p.2).collect();
    let z: Vec<f64> = points.iter().map(|p| p.3).collect();
    let mut e = fe_effect(&y, &x, &[&z], &labels, n_boot, n_perm, seed);
    e.n_units = points.len();
    e.min_detectable = mdr(points
        .len()
        .saturating_sub(distinct(labels.iter().copied())));
    e
}

/// Across architectures: Spearman ρ of the architecture means (each the mean of its seeds).
pub fn across_architectures(
    points: &[(usize, f64, f64, f64)],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
) -> Effect {
    let mut archs: Vec<usize> = points.iter().map(|p| p.0).collect();
    archs.sort_unstable();
    archs.dedup();
    let means = |f: fn(&(usize, f64, f64, f64)) -> f64| -> Vec<f64> {
        archs
            .iter()
            .map(|a| {
                let v: Vec<f64> = points.iter().filter(|p| p.0 == *a).map(f).collect();
                v.iter().sum::<f64>() / v.len() as f64
            })
            .collect()
    };
    let (x, y) = (means(|p| p.1), means(|p| p.2));
    let mut e = marginal(&x, &y, n_boot, n_perm, seed);
    e.n_units = archs.len();
    if archs.len() < MIN_UNITS_FOR_CI {
        // Resampling three architectures with replacement mostly redraws ties or one ordering,
        // so the percentile "CI" collapses onto ±1: it would look decisive and mean nothing.
        e.ci = None;
        e.note = format!(
            "{} architectures: too few for a bootstrap CI (needs ≥ {MIN_UNITS_FOR_CI})",
            archs.len()
        );
    }
    e
}

/// Fewest resampling units for which a percentile bootstrap CI of a rank correlation is reported.
pub const MIN_UNITS_FOR_CI: usize = 4;
