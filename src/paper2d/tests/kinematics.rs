use std::f64::consts::FRAC_PI_2;

use super::close;
use crate::paper2d::{end_effector, forward_kinematics, forward_kinematics_3d};

#[test]
fn all_zero_is_straight_along_x() {
    // Links 2.0, 1.8, 1.5, 1.0 laid end to end: x = 2, 3.8, 5.3, 6.3.
    let p = forward_kinematics(&[0.0; 4]);
    let expect = [[0.0, 0.0], [2.0, 0.0], [3.8, 0.0], [5.3, 0.0], [6.3, 0.0]];
    for (a, b) in p.iter().zip(expect) {
        close(a[0], b[0], 1e-12);
        close(a[1], b[1], 0.0);
    }
}

#[test]
fn right_angles_accumulate() {
    // θ = (0, π/2, 0, -π/2): link 1 along +x to (2,0); links 2 and 3 at
    // cumulative π/2 straight up to (2,1.8), (2,3.3); link 4 back at
    // cumulative 0 to (3,3.3). (By hand.)
    let p = forward_kinematics(&[0.0, FRAC_PI_2, 0.0, -FRAC_PI_2]);
    let expect = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.8], [2.0, 3.3], [3.0, 3.3]];
    for (a, b) in p.iter().zip(expect) {
        close(a[0], b[0], 1e-12);
        close(a[1], b[1], 1e-12);
    }
    // θ1 is a planar angle (Algorithm 6), so θ1 = π/2 swings the whole arm to +y.
    let ee = end_effector(&[FRAC_PI_2, 0.0, 0.0, 0.0]);
    close(ee[0], 0.0, 1e-12);
    close(ee[1], 6.3, 1e-12);
}

#[test]
fn three_d_variant_adds_fixed_heights() {
    // z_k = Σ_{i<=k} l_i·0.1·i/4: 0.05, 0.14, 0.2525, 0.3525 (by hand).
    let p = forward_kinematics_3d(&[0.3, -0.2, 0.1, 0.4]);
    for (k, z) in [0.0, 0.05, 0.14, 0.2525, 0.3525].iter().enumerate() {
        close(p[k][2], *z, 1e-12);
    }
}
