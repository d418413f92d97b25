//! Special functions behind the confidence intervals and p-values: the
//! standard normal and Student-t distributions, log-gamma and the regularized
//! incomplete beta function, evaluated by `statrs`.
//!
//! Two statrs calls are deliberately avoided because they are measurably less
//! accurate than what the reports relied on (checked against mpmath):
//! * `statrs::function::erf::erfc` (and so `Normal::cdf`) is off by up to
//!   ~1e-10 relative, while the regularized upper incomplete gamma gives
//!   erfc(z) = Q(½, z²) to ~1e-15 — so the normal CDF goes through Q;
//! * `StudentsT::inverse_cdf` inverts the incomplete beta by AS 109 and
//!   degrades as the degrees of freedom grow (3e-7 relative at df = 3·10⁴,
//!   7 % at df = 10⁷), so the t quantile is a safeguarded Newton iteration on
//!   the statrs upper tail instead.

use statrs::distribution::{Continuous, ContinuousCDF, Normal, StudentsT};
use statrs::function::beta::checked_beta_reg;
use statrs::function::gamma::{gamma_lr, gamma_ur};

use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Natural log of Γ(x) for x > 0 (statrs' Lanczos approximation).
pub use statrs::function::gamma::ln_gamma;

/// Regularized incomplete beta I_x(a, b) for finite a, b > 0 and 0 <= x <= 1;
/// NaN outside that domain.
///
/// `y` must equal 1 - x. statrs forms 1 - x itself, so it is handed whichever
/// of x and y is smaller (using I_x(a, b) = 1 - I_y(b, a)): callers that know
/// 1 - x in closed form (the t tail, where 1 - x = t²/(ν + t²)) then avoid the
/// cancellation of forming 1 - x near x = 1.
pub fn regularized_beta(a: f64, b: f64, x: f64, y: f64) -> f64 {
    if !(a.is_finite() && b.is_finite()) {
        return f64::NAN;
    }
    let value = if x <= y {
        checked_beta_reg(a, b, x)
    } else {
        checked_beta_reg(b, a, y).map(|upper| 1.0 - upper)
    };
    value.unwrap_or(f64::NAN)
}

/// erfc(z) = Q(½, z²) for z >= 0 and 1 + P(½, z²) below. statrs rejects the
/// end points x = 0 and x = ∞ of the incomplete gamma, so they are spelled out.
fn erfc(z: f64) -> f64 {
    let z2 = z * z;
    if z2 == 0.0 {
        1.0
    } else if z2.is_infinite() {
        if z > 0.0 {
            0.0
        } else {
            2.0
        }
    } else if z > 0.0 {
        gamma_ur(0.5, z2)
    } else {
        1.0 + gamma_lr(0.5, z2)
    }
}

/// Standard normal CDF Φ(x) = ½ erfc(-x/√2). Accurate to ~1e-15 relative,
/// including the far lower tail. NaN in, NaN out.
pub fn normal_cdf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Standard normal survival function 1 - Φ(x), computed without cancellation.
pub fn normal_sf(x: f64) -> f64 {
    normal_cdf(-x)
}

/// Standard normal quantile Φ⁻¹(p) for p in (0, 1).
pub fn normal_quantile(p: f64) -> Result<f64> {
    if !(p > 0.0 && p < 1.0) {
        return err(StatsError::InvalidArgument(format!(
            "normal quantile needs p in (0, 1), got {p}"
        )));
    }
    Ok(Normal::standard().inverse_cdf(p))
}

/// Beyond this many degrees of freedom the t and normal quantiles agree to
/// better than 1e-12; the incomplete beta is no help there (its log-gamma
/// prefactor has cancelled to a few digits, and statrs stops its continued
/// fraction after 140 terms).
const NORMAL_LIMIT_DF: f64 = 1e12;

/// The standard t distribution, or the error the reports expect for a bad df.
fn student_t(df: f64) -> Result<StudentsT> {
    let invalid = || {
        StatsError::InvalidArgument(format!(
            "degrees of freedom must be finite and > 0, got {df}"
        ))
    };
    if !df.is_finite() {
        return Err(invalid().into());
    }
    StudentsT::new(0.0, 1.0, df).map_err(|_| invalid().into())
}

/// Upper tail P(T > t) for t >= 0: ½ I_{ν/(ν+t²)}(ν/2, ½).
fn upper_tail(t: f64, df: f64) -> f64 {
    let t2 = t * t;
    let denom = df + t2;
    0.5 * regularized_beta(0.5 * df, 0.5, df / denom, t2 / denom)
}

/// CDF of Student's t with `df` degrees of freedom, P(T <= t).
pub fn t_cdf(t: f64, df: f64) -> Result<f64> {
    student_t(df)?;
    if t.is_nan() {
        return err(StatsError::NonFinite { index: 0 });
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
    let dist = student_t(df)?;
    if !(p > 0.0 && p < 1.0) {
        return err(StatsError::InvalidArgument(format!(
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
            return err(StatsError::NotConverged { iterations: grow });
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
        let mut next = t + f / dist.pdf(t);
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
        err(StatsError::NotConverged { iterations: 200 })
    }
}
