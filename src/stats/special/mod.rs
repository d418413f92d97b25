//! Special functions needed for confidence intervals: log-gamma, the
//! regularized incomplete gamma and beta functions, and the normal and
//! Student-t distributions built on them. Implemented here (rather than
//! pulling in `statrs`) to keep the dependency tree small; each algorithm is
//! documented in its file and checked against scipy values in the tests.

mod beta;
mod gamma;
mod normal;
mod student_t;

pub use beta::regularized_beta;
pub use gamma::{ln_gamma, regularized_gamma_p, regularized_gamma_q};
pub use normal::{normal_cdf, normal_quantile, normal_sf};
pub use student_t::{t_cdf, t_quantile};
