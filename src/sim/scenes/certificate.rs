//! A scene's feasibility certificate as data: its goal clearance, reference path and stratum
//! (computed by [`crate::sim::scenes::certify`], before any solver under test runs).

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferencePath {
    /// The executor's own path with an exact IK.
    Straight,
    /// A planned joint-space detour.
    Planned,
    /// No certified path.
    #[default]
    None,
}

impl ReferencePath {
    pub fn as_str(&self) -> &'static str {
        match self {
            ReferencePath::Straight => "straight",
            ReferencePath::Planned => "planned",
            ReferencePath::None => "none",
        }
    }
}

/// Difficulty of a scene, from its certificate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stratum {
    /// The executor's path with an exact IK is free: any accurate IK succeeds.
    Straight,
    /// Only a planned path is free: an obstacle-unaware IK is expected to collide.
    Detour,
    /// The reference path's clearance is below `narrow_below` (wins over the two above).
    Narrow,
    /// No certified goal or path (only in the unfiltered suites).
    #[default]
    Infeasible,
}

impl Stratum {
    pub fn as_str(&self) -> &'static str {
        match self {
            Stratum::Straight => "straight",
            Stratum::Detour => "detour",
            Stratum::Narrow => "narrow",
            Stratum::Infeasible => "infeasible",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// Best goal branch's minimum clearance over its time window (mm); ∞ without obstacles,
    /// −∞ if no branch is within the joint limits. Exact (to the sampling) below 50 mm.
    pub goal_clearance_mm: f64,
    /// The executor's path with an exact IK, and its goal hold, clear by the margins.
    pub straight_path_free: bool,
    pub reference_path: ReferencePath,
    /// Minimum clearance along the reference path (mm); NaN without one.
    pub reference_clearance_mm: f64,
    pub stratum: Stratum,
    /// Infeasible candidates drawn (and rejected) before this scene.
    pub redraws: u32,
    pub feasible: bool,
}

impl Certificate {
    /// A placeholder for hand-built scenes that were never certified.
    pub fn uncertified() -> Self {
        Certificate {
            goal_clearance_mm: f64::NAN,
            straight_path_free: false,
            reference_path: ReferencePath::None,
            reference_clearance_mm: f64::NAN,
            stratum: Stratum::Infeasible,
            redraws: 0,
            feasible: false,
        }
    }
}

impl Default for Certificate {
    fn default() -> Self {
        Certificate::uncertified()
    }
}
