//! A scene as explicit JSON, so it can be rebuilt in another simulator: the start joints, the
//! target pose, every obstacle's shape, size and motion parameters, and the certificate.
//! Units: metres, radians, seconds; quaternions are [x, y, z, w]; capsules run along world z and
//! boxes are axis-aligned; obstacle motion is a pure function of time (see `motion.rs`).
use crate::sim::scenes::certificate::Certificate;
use crate::sim::scenes::motion::Motion;
use crate::sim::scenes::scene::{Obstacle, ObstacleShape, Scene};
use nalgebra::Vector3;
use serde_json::{json, Value};

fn vec3(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// Non-finite numbers (an obstacle-free scene's ∞ clearance) have no JSON form: strings.
fn number(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        json!(x.to_string())
    }
}

fn shape(s: &ObstacleShape) -> Value {
    match *s {
        ObstacleShape::Sphere { radius } => json!({"kind": "sphere", "radius": radius}),
        ObstacleShape::Box { half_extents } => json!({"kind": "box", "half_extents": half_extents}),
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => json!({"kind": "capsule", "axis": "z", "half_height": half_height, "radius": radius}),
    }
}

fn motion(m: &Motion) -> Value {
    let params = match m {
        Motion::Static => json!({}),
        Motion::Approach(g) | Motion::ClosePassage(g) => json!({
            "to": vec3(&g.to), "start": g.start, "duration": g.duration,
            "law": "base + (to - base) * smoothstep((t - start) / duration), smoothstep(u) = u²(3 - 2u) on [0, 1]"
        }),
        Motion::Appear { at } => json!({"at": at, "law": "absent for t < at, then at base"}),
        Motion::Perturb {
            amplitude,
            frequency,
            phase,
        } => json!({
            "amplitude": amplitude, "frequency": frequency, "phase": phase,
            "law": "base[i] + amplitude * sin(2π frequency[i] t + phase[i])"
        }),
        Motion::LinearPatrol { to, period, phase } => json!({
            "to": vec3(to), "period": period, "phase": phase,
            "law": "u = frac(t / period + phase); base + (to - base) * smoothstep(1 - |2u - 1|)"
        }),
        Motion::CircularPatrol {
            radius,
            period,
            phase,
        } => json!({
            "radius": radius, "period": period, "phase": phase,
            "law": "a = 2π (t / period + phase); base + radius * (cos a, sin a, 0)"
        }),
    };
    let mut v = json!({"kind": m.name()});
    if let (Some(o), Some(p)) = (v.as_object_mut(), params.as_object()) {
        o.extend(p.clone());
    }
    v
}

fn obstacle(o: &Obstacle) -> Value {
    json!({"shape": shape(&o.shape), "base": vec3(&o.base), "motion": motion(&o.motion)})
}

pub fn certificate_json(c: &Certificate) -> Value {
    json!({
        "goal_clearance_mm": number(c.goal_clearance_mm),
        "straight_path_free": c.straight_path_free,
        "reference_path": c.reference_path.as_str(),
        "reference_clearance_mm": number(c.reference_clearance_mm),
        "stratum": c.stratum.as_str(),
        "redraws": c.redraws,
        "feasible": c.feasible,
    })
}

pub fn scene_json(s: &Scene) -> Value {
    let q = s.target.orientation.coords;
    json!({
        "suite": s.suite.name(),
        "seed": s.seed,
        "index": s.index,
        "units": "m, rad, s; quaternion [x, y, z, w]",
        "start_joints": s.start,
        "target": {"position": vec3(&s.target.position), "orientation": [q.x, q.y, q.z, q.w]},
        "obstacles": s.obstacles.iter().map(obstacle).collect::<Vec<_>>(),
        "certificate": certificate_json(&s.certificate),
    })
}
