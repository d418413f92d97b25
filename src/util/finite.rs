//! The one finiteness check behind every module's input validation; each module wraps the
//! index it returns in its own error type.

/// Index of the first NaN or ±∞ in `values`, if any.
pub fn first_non_finite(values: &[f64]) -> Option<usize> {
    values.iter().position(|v| !v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_bad_value() {
        assert_eq!(first_non_finite(&[]), None);
        assert_eq!(first_non_finite(&[0.0, -1.5, 1e300]), None);
        assert_eq!(first_non_finite(&[0.0, f64::NAN, f64::INFINITY]), Some(1));
        assert_eq!(first_non_finite(&[f64::NEG_INFINITY]), Some(0));
    }
}
