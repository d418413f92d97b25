//! Confidence intervals: bootstrap (plain and clustered), Wilson and t intervals.
pub mod bootstrap;
pub mod clustered;
pub mod proportion;
pub mod tinterval;
