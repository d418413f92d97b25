//! The paper's published per-model obstacle-avoidance numbers.

use serde::Serialize;

/// One row of the paper's summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PublishedResult {
    pub model: &'static str,
    /// "Obstacle Clearance" (minimum clearance, paper units).
    pub clearance: f64,
    /// "Target Error" (end-effector to target distance, paper units).
    pub target_error: f64,
    /// "Collisions" column.
    pub collision: bool,
}

/// Source: Fig. 16 "XAI Summary" (the "XAI Analysis Summary" table in §5.1
/// "Summary"), columns Obstacle Clearance / Target Error / Collisions:
/// FocusedIKNet 1.5604 / 3.7536 / No, ImprovedIKNet 0.5402 / 2.8651 / No,
/// Original IKNet 0.9932 / 3.2966 / No; repeated in the §5.1 prose.
/// The three clearances and the Improved target error 2.8651 also appear in
/// §4.4.3 "Scenario 3" (Fig. 14), which attributes them to that single
/// step-by-step scenario (one obstacle between robot and target) — so
/// despite §5.1 calling 2.8651 the "lowest average target error", these are
/// most likely single-scenario values, not means over the ten scenarios.
pub const PUBLISHED: [PublishedResult; 3] = [
    PublishedResult {
        model: "FocusedIKNet",
        clearance: 1.5604,
        target_error: 3.7536,
        collision: false,
    },
    PublishedResult {
        model: "ImprovedIKNet",
        clearance: 0.5402,
        target_error: 2.8651,
        collision: false,
    },
    PublishedResult {
        model: "OriginalIKNet",
        clearance: 0.9932,
        target_error: 3.2966,
        collision: false,
    },
];
