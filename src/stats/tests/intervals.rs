use super::close;
use crate::stats::{fit_line, fit_line_with_band, mean_ci_t, wilson_ci, wilson_ci_z, StatsError};

#[test]
fn wilson_three_of_ten() {
    // scipy binomtest(3, 10).proportion_ci(method="wilson"):
    // (0.10779126740630102, 0.6032218525388546).
    let w = wilson_ci(3, 10).unwrap();
    close(w.lower, 0.107_791_267_406_301, 1e-12);
    close(w.upper, 0.603_221_852_538_854_6, 1e-12);
    close(w.proportion, 0.3, 0.0);
}

#[test]
fn wilson_edges_and_z() {
    // Formula evaluated in numpy: 0/10 → (0, 0.2775327998628892).
    let w = wilson_ci(0, 10).unwrap();
    close(w.lower, 0.0, 1e-15);
    close(w.upper, 0.277_532_799_862_889_2, 1e-12);
    let w = wilson_ci(10, 10).unwrap();
    close(w.lower, 0.722_467_200_137_110_7, 1e-12);
    assert!(w.upper <= 1.0);
    // By hand with z = 1, k = 5, n = 10: centre 0.5, half = (1/1.1)·sqrt(0.025 + 0.0025) = 0.150755.
    let w = wilson_ci_z(5, 10, 1.0).unwrap();
    close(w.upper - 0.5, (0.0275f64).sqrt() / 1.1, 1e-14);
    assert!(matches!(
        wilson_ci(1, 0),
        Err(crate::Error::Stats(StatsError::Empty))
    ));
    assert!(wilson_ci(11, 10).is_err());
    assert!(wilson_ci_z(1, 10, -1.0).is_err());
}

#[test]
fn mean_t_interval() {
    // numpy/scipy: mean ± t.ppf(.975, 6)·s/√7 for A = (1.1976372042723378, 4.345219938584805).
    let a = [1.2, 3.4, 2.2, 5.1, 4.4, 0.3, 2.8];
    let ci = mean_ci_t(&a, 0.95).unwrap();
    close(ci.lower, 1.197_637_204_272_337_8, 1e-10);
    close(ci.upper, 4.345_219_938_584_805, 1e-10);
    assert!(mean_ci_t(&[1.0], 0.95).is_err());
    let c = mean_ci_t(&[2.0, 2.0, 2.0], 0.95).unwrap();
    assert_eq!(c.half_width, 0.0);
}

#[test]
fn line_fit_and_band() {
    // scipy linregress: slope 1.99, intercept 0.05; band = ŷ ± t.ppf(.975,3)·s·sqrt(1/5 + (x0-3)²/10).
    let x = [1.0, 2.0, 3.0, 4.0, 5.0];
    let y = [2.1, 3.9, 6.2, 7.8, 10.1];
    let f = fit_line_with_band(&x, &y, &[0.0, 3.0, 6.0], 0.95).unwrap();
    close(f.fit.slope, 1.99, 1e-12);
    close(f.fit.intercept, 0.05, 1e-12);
    let expect = [
        (-0.580_360_061_130_104, 0.680_360_061_130_105_4),
        (5.751_213_566_810_191, 6.288_786_433_189_81),
        (11.359_639_938_869_895, 12.620_360_061_130_105),
    ];
    for (p, (lo, hi)) in f.band.iter().zip(expect) {
        close(p.lower, lo, 1e-9);
        close(p.upper, hi, 1e-9);
    }
    // The band is narrowest at x̄ = 3.
    assert!(f.band[1].upper - f.band[1].lower < f.band[0].upper - f.band[0].lower);
    assert!(matches!(
        fit_line(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
    assert!(fit_line(&[1.0, 2.0], &[1.0, 2.0]).is_err());
}
