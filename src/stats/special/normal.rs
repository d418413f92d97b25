//! Standard normal distribution: CDF, survival function and quantile.

use super::gamma::{regularized_gamma_p, regularized_gamma_q};
use crate::stats::{Result, StatsError};

/// erfc(z) via the incomplete gamma function: erfc(z) = Q(1/2, z²) for z >= 0.
fn erfc(z: f64) -> f64 {
    if z >= 0.0 {
        regularized_gamma_q(0.5, z * z)
    } else {
        1.0 + regularized_gamma_p(0.5, z * z)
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

// Coefficients of P. J. Acklam's rational approximation to the normal
// quantile (relative error < 1.15e-9), "An algorithm for computing the
// inverse normal cumulative distribution function" (2003).
const A: [f64; 6] = [
    -3.969_683_028_665_376e1,
    2.209_460_984_245_205e2,
    -2.759_285_104_469_687e2,
    1.383_577_518_672_69e2,
    -3.066_479_806_614_716e1,
    2.506_628_277_459_239,
];
const B: [f64; 5] = [
    -5.447_609_879_822_406e1,
    1.615_858_368_580_409e2,
    -1.556_989_798_598_866e2,
    6.680_131_188_771_972e1,
    -1.328_068_155_288_572e1,
];
const C: [f64; 6] = [
    -7.784_894_002_430_293e-3,
    -3.223_964_580_411_365e-1,
    -2.400_758_277_161_838,
    -2.549_732_539_343_734,
    4.374_664_141_464_968,
    2.938_163_982_698_783,
];
const D: [f64; 4] = [
    7.784_695_709_041_462e-3,
    3.224_671_290_700_398e-1,
    2.445_134_137_142_996,
    3.754_408_661_907_416,
];
const P_LOW: f64 = 0.02425;

/// Acklam's approximation for p in (0, 0.5].
fn acklam_lower(p: f64) -> f64 {
    if p < P_LOW {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Standard normal quantile Φ⁻¹(p) for p in (0, 1).
///
/// Acklam's rational approximation followed by one Halley step against the
/// accurate CDF, which brings the result to full double precision. The lower
/// tail is always solved (p > ½ uses the exact symmetry Φ⁻¹(p) = -Φ⁻¹(1-p);
/// 1 - p is exact for p >= ½) so that upper-tail quantiles keep precision.
pub fn normal_quantile(p: f64) -> Result<f64> {
    if !(p > 0.0 && p < 1.0) {
        return Err(StatsError::InvalidArgument(format!(
            "normal quantile needs p in (0, 1), got {p}"
        )));
    }
    if p == 0.5 {
        return Ok(0.0);
    }
    let (alpha, sign) = if p < 0.5 { (p, 1.0) } else { (1.0 - p, -1.0) };
    let mut x = acklam_lower(alpha);
    // Halley refinement (Acklam's suggested step).
    let e = normal_cdf(x) - alpha;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x -= u / (1.0 + 0.5 * x * u);
    Ok(sign * x)
}
