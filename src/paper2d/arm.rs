//! Planar forward kinematics of the paper's 4-link arm (Algorithm 6, eqs. 10–11).
//!
//! Choice, following Algorithm 6 literally: every one of the four network
//! outputs θ1..θ4 is a *planar* joint angle, accumulated in order —
//! link k points along θ1 + … + θk. θ1 is therefore NOT treated as a base
//! yaw (as it is on the real OpenManipulator-X); the algorithm simply
//! enumerates `joint_angles` and adds each to `cumulative_angle` before
//! placing link i. Angles are in radians (the algorithm feeds them straight
//! to cos/sin).

/// Link lengths l1..l4 used by the paper (§3.3.1).
pub const LINK_LENGTHS: [f64; 4] = [2.0, 1.8, 1.5, 1.0];

/// Joint positions p0..p4 in the plane: p0 = (0, 0) and
/// p_k = p_{k-1} + l_k (cos Σ_{i<=k} θ_i, sin Σ_{i<=k} θ_i) (eq. 10).
/// p4 is the end effector.
pub fn forward_kinematics(theta: &[f64; 4]) -> [[f64; 2]; 5] {
    let mut p = [[0.0; 2]; 5];
    let mut cum = 0.0;
    for k in 0..4 {
        cum += theta[k];
        p[k + 1] = [
            p[k][0] + LINK_LENGTHS[k] * cum.cos(),
            p[k][1] + LINK_LENGTHS[k] * cum.sin(),
        ];
    }
    p
}

/// End effector p4 of [`forward_kinematics`].
pub fn end_effector(theta: &[f64; 4]) -> [f64; 2] {
    forward_kinematics(theta)[4]
}

/// The paper's `add_z` variant (eq. 11, Algorithm 6 line 9): x, y as in
/// [`forward_kinematics`] plus z_k = z_{k-1} + l_k · 0.1 · k / n, a purely
/// cosmetic height used for the 3-D figures. It does not depend on θ
/// (the end-effector z is always 0.1·(2·1 + 1.8·2 + 1.5·3 + 1·4)/4 = 0.3525),
/// and is not used by the evaluation.
pub fn forward_kinematics_3d(theta: &[f64; 4]) -> [[f64; 3]; 5] {
    let p2 = forward_kinematics(theta);
    let mut p = [[0.0; 3]; 5];
    for k in 1..5 {
        let z = p[k - 1][2] + LINK_LENGTHS[k - 1] * 0.1 * k as f64 / 4.0;
        p[k] = [p2[k][0], p2[k][1], z];
    }
    p
}
