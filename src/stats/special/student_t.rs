//! Student's t distribution: CDF and quantile for real df > 0.

use super::beta::regularized_beta;
use super::gamma::ln_gamma;
use super::normal::normal_quantile;
use crate::stats::{Result, StatsError};

/// Beyond this many degrees of freedom the t and normal quantiles agree to
/// better than 1e-12, and the incomplete-beta fraction would get slow.
const NORMAL_LIMIT_DF: f64 = 1e12;

fn check_df(df: f64) -> Result<()> {
    if df.is_finite() && df > 0.0 {
        Ok(())
    } else {
        Err(StatsError::InvalidArgument(format!(
            "degrees of freedom must be finite and > 0, got {df}"
        )))
    }
}

/// Upper tail P(T > t) for t >= 0: ½ I_{ν/(ν+t²)}(ν/2, ½).
fn upper_tail(t: f64, df: f64) -> f64 {
    let t2 = t * t;
    let denom = df + t2;
    0.5 * regularized_beta(0.5 * df, 0.5, df / denom, t2 / denom)
}

/// Density of the t distribution.
fn pdf(t: f64, df: f64) -> f64 {
    let ln = ln_gamma(0.5 * (df + 1.0))
        - ln_gamma(0.5 * df)
        - 0.5 * (df * std::f64::consts::PI).ln()
        - 0.5 * (df + 1.0) * (t * t / df).ln_1p();
    ln.exp()
}

/// CDF of Student's t with `df` degrees of freedom, P(T <= t).
pub fn t_cdf(t: f64, df: f64) -> Result<f64> {
    check_df(df)?;
    if t.is_nan() {
        return Err(StatsError::NonFinite { index: 0 });
    }
    if t.is_infinite() {
        return Ok(if t > 0.0 { 1.0 } else { 0.0 });
    }
    let tail = upper_tail(t.abs(), df);
    Ok(if t >= 0.0 { 1.0 - tail } else { tail })
}

/// Quantile of Student's t: the t with P(T <= t) = p, for p in (0, 1), df > 0.
///
/// Closed forms for df = 1 (Cauchy) and df = 2; otherwise Newton's method on
/// the upper tail probability (which keeps relative precision far in the
/// tail), started from the normal quantile and safeguarded by bisection on a
/// bracket, iterated to ~1e-15 relative change.
pub fn t_quantile(p: f64, df: f64) -> Result<f64> {
    check_df(df)?;
    if !(p > 0.0 && p < 1.0) {
        return Err(StatsError::InvalidArgument(format!(
            "t quantile needs p in (0, 1), got {p}"
        )));
    }
    if p == 0.5 {
        return Ok(0.0);
    }
    // Solve for the upper-tail probability alpha < ½ and restore the sign.
    let (alpha, sign) = if p > 0.5 { (1.0 - p, 1.0) } else { (p, -1.0) };
    if df > NORMAL_LIMIT_DF {
        return Ok(-sign * normal_quantile(alpha)?);
    }
    if df == 1.0 {
        return Ok(sign * (std::f64::consts::PI * (0.5 - alpha)).tan());
    }
    if df == 2.0 {
        // Upper tail ½(1 - t/√(2+t²)) = α  ⇒  t = (1-2α)·√(2 / (4α(1-α))).
        return Ok(sign * (1.0 - 2.0 * alpha) * (2.0 / (4.0 * alpha * (1.0 - alpha))).sqrt());
    }
    let mut t = (-normal_quantile(alpha)?).max(1e-8);
    // Bracket [lo, hi] with tail(lo) >= alpha >= tail(hi); the t quantile is
    // larger than the normal one, so grow hi from the normal start.
    let mut lo = 0.0;
    let mut hi = t;
    let mut grow = 0;
    while upper_tail(hi, df) > alpha {
        lo = hi;
        hi *= 2.0;
        grow += 1;
        if grow > 2000 || !hi.is_finite() {
            return Err(StatsError::NotConverged { iterations: grow });
        }
    }
    t = t.clamp(lo, hi);
    for _ in 0..200 {
        let f = upper_tail(t, df) - alpha;
        if f > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        // d(tail)/dt = -pdf(t).
        let mut next = t + f / pdf(t, df);
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - t).abs() <= 1e-15 * next.abs();
        t = next;
        if done || hi - lo <= 1e-15 * hi {
            break;
        }
    }
    if t.is_finite() {
        Ok(sign * t)
    } else {
        Err(StatsError::NotConverged { iterations: 200 })
    }
}
