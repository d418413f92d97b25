//! Association: correlations (plain, partial, point-biserial), ranks, the one-call summary, power.
pub mod binary;
pub mod correlation;
pub mod partial;
pub mod power;
pub mod ranks;
pub mod summary;
