//! The simulator's edge: nalgebra f64 (kinematics, statistics) ↔ rapier's glam f32 types.
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};

pub fn vec_to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

pub fn vec_from_rapier(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

pub fn iso_to_rapier(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let rot = Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize();
    Pose::from_parts(vec_to_rapier(&iso.translation.vector), rot)
}

pub fn iso_from_rapier(p: &Pose) -> Isometry3<f64> {
    let r = p.rotation;
    let q = UnitQuaternion::from_quaternion(Quaternion::new(
        r.w as f64, r.x as f64, r.y as f64, r.z as f64,
    ));
    Isometry3::from_parts(Translation3::from(vec_from_rapier(p.translation)), q)
}
