//! Regularized incomplete beta function.

use super::gamma::ln_gamma;

const EPS: f64 = 1e-16;
const FPMIN: f64 = 1e-300;
/// The continued fraction needs O(sqrt(max(a, b))) terms; this covers
/// Student-t degrees of freedom well beyond 10^6.
const MAX_ITER: usize = 50_000;

/// Regularized incomplete beta I_x(a, b) for a, b > 0 and 0 <= x <= 1.
///
/// `y` must equal 1 - x; passing it separately lets callers that know 1 - x
/// in closed form (e.g. the t CDF, where 1 - x = t²/(ν + t²)) avoid the
/// cancellation of forming 1 - x near x = 1. Uses the continued fraction of
/// Numerical Recipes §6.4 (modified Lentz) on whichever of I_x(a,b) or
/// 1 - I_y(b,a) converges fast. Returns NaN outside the domain or if the
/// fraction fails to converge.
pub fn regularized_beta(a: f64, b: f64, x: f64, y: f64) -> f64 {
    if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite() && (0.0..=1.0).contains(&x)) {
        return f64::NAN;
    }
    if x == 0.0 {
        return 0.0;
    }
    if y == 0.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * y.ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, y) / b
    }
}

fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < FPMIN {
        d = FPMIN;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        // Even step of the continued fraction.
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = 1.0 + aa / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        h *= d * c;
        // Odd step.
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = 1.0 + aa / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            return h;
        }
    }
    f64::NAN
}
