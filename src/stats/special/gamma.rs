//! Log-gamma and the regularized incomplete gamma functions.

/// Relative tolerance for the series / continued fractions.
const EPS: f64 = 1e-16;
/// Guard against division by zero in the modified Lentz algorithm.
const FPMIN: f64 = 1e-300;
const MAX_ITER: usize = 10_000;

/// Lanczos coefficients for g = 7, n = 9 (the widely published set, e.g.
/// Wikipedia "Lanczos approximation"); relative error about 1e-15.
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// Natural log of |Γ(x)| via the Lanczos approximation (g = 7, n = 9), with
/// the reflection formula for x < 0.5. Returns NaN for non-finite x and +∞ at
/// the poles (x = 0, -1, -2, ...).
pub fn ln_gamma(x: f64) -> f64 {
    if !x.is_finite() {
        return f64::NAN;
    }
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1-x) = π / sin(πx).
        let s = (std::f64::consts::PI * x).sin();
        if s == 0.0 {
            return f64::INFINITY;
        }
        return (std::f64::consts::PI / s.abs()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    let t = x + LANCZOS_G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized lower incomplete gamma P(a, x) = γ(a, x) / Γ(a), for a > 0,
/// x >= 0. Series for x < a + 1, continued fraction otherwise (Numerical
/// Recipes §6.2). NaN outside the domain.
pub fn regularized_gamma_p(a: f64, x: f64) -> f64 {
    if !domain_ok(a, x) {
        return f64::NAN;
    }
    if x == 0.0 {
        return 0.0;
    }
    if x.is_infinite() {
        return 1.0;
    }
    if x < a + 1.0 {
        gamma_series(a, x)
    } else {
        1.0 - gamma_cf(a, x)
    }
}

/// Regularized upper incomplete gamma Q(a, x) = 1 - P(a, x), computed directly
/// in the upper tail so small values keep their relative precision.
pub fn regularized_gamma_q(a: f64, x: f64) -> f64 {
    if !domain_ok(a, x) {
        return f64::NAN;
    }
    if x == 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    if x < a + 1.0 {
        1.0 - gamma_series(a, x)
    } else {
        gamma_cf(a, x)
    }
}

/// a > 0 finite, x >= 0 (not NaN; +∞ allowed).
fn domain_ok(a: f64, x: f64) -> bool {
    a.is_finite() && a > 0.0 && !x.is_nan() && x >= 0.0
}

/// exp(-x + a ln x - ln Γ(a)), the common prefactor. ln Γ(1/2) = ln √π is
/// special-cased because the normal CDF uses a = 1/2 and the exact constant
/// is cheaper and more accurate than Lanczos.
fn prefactor(a: f64, x: f64) -> f64 {
    let lg = if a == 0.5 {
        0.5 * std::f64::consts::PI.ln()
    } else {
        ln_gamma(a)
    };
    (-x + a * x.ln() - lg).exp()
}

fn gamma_series(a: f64, x: f64) -> f64 {
    let mut ap = a;
    let mut del = 1.0 / a;
    let mut sum = del;
    for _ in 0..MAX_ITER {
        ap += 1.0;
        del *= x / ap;
        sum += del;
        if del.abs() < sum.abs() * EPS {
            return sum * prefactor(a, x);
        }
    }
    f64::NAN
}

/// Continued fraction for Q(a, x) by the modified Lentz method.
fn gamma_cf(a: f64, x: f64) -> f64 {
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / FPMIN;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..=MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = b + an / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            return prefactor(a, x) * h;
        }
    }
    f64::NAN
}
