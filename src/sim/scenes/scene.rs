//! Scene descriptions as plain data: the start configuration, the target pose and the obstacles.
//! Nothing here touches the physics engine; `arm.rs` turns a scene into a rapier world.
use crate::error::{Error, Result};
use crate::kinematics::{Joints, Pose};
use crate::sim::scenes::certificate::Certificate;
use crate::sim::scenes::motion::Motion;
use nalgebra::Vector3;

/// The scene families of the benchmark. `Static` and `Dynamic` hold certified-feasible scenes
/// only; the `*Unfiltered` suites are the original draws, every scene certified but none rejected.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Suite {
    /// Every obstacle stays put; feasible scenes only.
    #[default]
    Static,
    /// Obstacles approach, close passages, appear, jitter or patrol, avoidably; feasible only.
    Dynamic,
    /// The original static draws, feasible or not.
    StaticUnfiltered,
    /// The original dynamic draws (unavoidable patterns included), feasible or not.
    DynamicUnfiltered,
}

impl Suite {
    pub const ALL: [Suite; 4] = [
        Suite::Static,
        Suite::Dynamic,
        Suite::StaticUnfiltered,
        Suite::DynamicUnfiltered,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Suite::Static => "static",
            Suite::Dynamic => "dynamic",
            Suite::StaticUnfiltered => "static-unfiltered",
            Suite::DynamicUnfiltered => "dynamic-unfiltered",
        }
    }

    /// Label of the random stream: a filtered suite draws from its unfiltered twin's stream, so a
    /// scene accepted without redraw is the same draw in both (static) and the unfiltered suites
    /// reproduce the draws made before certificates existed.
    pub fn stream_label(&self) -> &'static str {
        if self.is_dynamic() {
            "dynamic"
        } else {
            "static"
        }
    }

    pub fn is_dynamic(&self) -> bool {
        matches!(self, Suite::Dynamic | Suite::DynamicUnfiltered)
    }

    /// Whether infeasible candidates are redrawn (and dynamic patterns made avoidable).
    pub fn feasible_only(&self) -> bool {
        matches!(self, Suite::Static | Suite::Dynamic)
    }

    pub fn parse(s: &str) -> Result<Self> {
        Suite::ALL
            .into_iter()
            .find(|suite| suite.name() == s)
            .ok_or_else(|| {
                Error::unknown_name(
                    "suite",
                    s,
                    "static, dynamic, static-unfiltered or dynamic-unfiltered",
                )
            })
    }
}

/// Obstacle geometry (m). Capsules are along the world z axis; boxes are axis-aligned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObstacleShape {
    Sphere { radius: f64 },
    Box { half_extents: [f64; 3] },
    Capsule { half_height: f64, radius: f64 },
}

impl ObstacleShape {
    /// Radius of the smallest sphere about the centre that encloses the shape.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            ObstacleShape::Sphere { radius } => radius,
            ObstacleShape::Box { half_extents: h } => {
                (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt()
            }
            ObstacleShape::Capsule {
                half_height,
                radius,
            } => half_height + radius,
        }
    }

    /// Exact distance from a point to the shape's surface, negative inside (used for the target
    /// clearance check during generation, where the point is the target).
    pub fn signed_distance(&self, centre: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
        let d = p - centre;
        match *self {
            ObstacleShape::Sphere { radius } => d.norm() - radius,
            ObstacleShape::Capsule {
                half_height,
                radius,
            } => {
                let z = d.z.clamp(-half_height, half_height);
                (d - Vector3::new(0.0, 0.0, z)).norm() - radius
            }
            ObstacleShape::Box { half_extents: h } => {
                let q = Vector3::new(d.x.abs() - h[0], d.y.abs() - h[1], d.z.abs() - h[2]);
                let outside = Vector3::new(q.x.max(0.0), q.y.max(0.0), q.z.max(0.0)).norm();
                outside + q.x.max(q.y).max(q.z).min(0.0)
            }
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            ObstacleShape::Sphere { .. } => "sphere",
            ObstacleShape::Box { .. } => "box",
            ObstacleShape::Capsule { .. } => "capsule",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub shape: ObstacleShape,
    /// Reference position (m); `motion` displaces it over time.
    pub base: Vector3<f64>,
    pub motion: Motion,
}

impl Obstacle {
    /// Centre at time `t`, or `None` while the obstacle is absent (not yet appeared).
    pub fn position(&self, t: f64) -> Option<Vector3<f64>> {
        self.motion.position(&self.base, t)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub suite: Suite,
    pub seed: u64,
    pub index: u64,
    pub start: Joints,
    pub target: Pose,
    pub obstacles: Vec<Obstacle>,
    /// Feasibility evidence computed by the generator, independently of any solver under test.
    pub certificate: Certificate,
}
