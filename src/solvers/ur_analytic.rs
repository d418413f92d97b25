//! The closed-form IK of Universal Robots arms (Hawkins, "Analytic inverse kinematics for the
//! Universal Robots UR-5/UR-10 arms", 2013): up to eight branches — shoulder left/right, wrist
//! up/down, elbow up/down. It works in UR's DH frames; [`UrAnalytic::new`] finds the fixed
//! transforms between those and the chain's base and tool frames, and refuses a chain that the
//! DH model does not reproduce (to 1e-9) at a set of test configurations.
use super::numerical::wrap_angle;
use crate::kinematics::{Pose, SerialChain};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Standard DH parameters: `T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrDh {
    pub d1: f64,
    pub a2: f64,
    pub a3: f64,
    pub d4: f64,
    pub d5: f64,
    pub d6: f64,
}

/// Universal Robots' published DH for the UR5 (m).
pub const UR5_DH: UrDh = UrDh {
    d1: 0.089159,
    a2: -0.425,
    a3: -0.39225,
    d4: 0.10915,
    d5: 0.09465,
    d6: 0.0823,
};

const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];

impl UrDh {
    fn d(&self) -> [f64; 6] {
        [self.d1, 0.0, 0.0, self.d4, self.d5, self.d6]
    }

    fn a(&self) -> [f64; 6] {
        [0.0, self.a2, self.a3, 0.0, 0.0, 0.0]
    }

    /// Frame i−1 → frame i.
    fn link(&self, i: usize, theta: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_euler_angles(0.0, 0.0, theta),
        ) * Translation3::new(self.a()[i], 0.0, self.d()[i])
            * UnitQuaternion::from_euler_angles(ALPHA[i], 0.0, 0.0)
    }

    /// DH base → flange.
    pub fn fk(&self, q: &[f64; 6]) -> Isometry3<f64> {
        (0..6).fold(Isometry3::identity(), |t, i| t * self.link(i, q[i]))
    }

    /// Every solution of DH base → flange = `t`, each angle in (−π, π].
    pub fn solve(&self, t: &Isometry3<f64>) -> Vec<[f64; 6]> {
        let rot = t.rotation.to_rotation_matrix();
        let z6 = rot.matrix().column(2).into_owned();
        let p6 = t.translation.vector;
        let p5 = p6 - self.d6 * z6;
        let r = p5.xy().norm();
        if r < self.d4.abs() {
            return vec![];
        }
        let psi = p5.y.atan2(p5.x);
        let phi = (self.d4 / r).acos();
        let mut out = Vec::with_capacity(8);
        for theta1 in [psi + phi + FRAC_PI_2, psi - phi + FRAC_PI_2] {
            let (s1, c1) = theta1.sin_cos();
            let c5 = ((p6.x * s1 - p6.y * c1 - self.d4) / self.d6).clamp(-1.0, 1.0);
            for theta5 in [c5.acos(), -c5.acos()] {
                let theta6 = self.wrist_roll(t, theta1, theta5);
                for (theta2, theta3, theta4) in self.planar(t, theta1, theta5, theta6) {
                    out.push([theta1, theta2, theta3, theta4, theta5, theta6].map(wrap_angle));
                }
            }
        }
        out
    }

    /// θ6 from the direction of joints 2–4's common axis seen from the flange (0 at the wrist
    /// singularity sin θ5 = 0, where only θ4 + θ6 matters).
    fn wrist_roll(&self, t: &Isometry3<f64>, theta1: f64, theta5: f64) -> f64 {
        if theta5.sin().abs() < 1e-12 {
            return 0.0;
        }
        // The axis of joints 2–4 is frame 1's z; in frame 4 it is a constant direction.
        let axis_world = self.link(0, theta1).rotation * Vector3::z();
        let axis_in_4 = (self.link(1, 0.0) * self.link(2, 0.0) * self.link(3, 0.0))
            .rotation
            .inverse()
            * Vector3::z();
        // Frame 5's view of it, before θ6 turns about frame 5's z...
        let before = self.link(4, theta5).rotation.inverse() * axis_in_4;
        // ... and frame 6's (the flange's) view, read off the target, undone through α6 = 0.
        let seen = t.rotation.inverse() * axis_world;
        let after = UnitQuaternion::from_euler_angles(ALPHA[5], 0.0, 0.0) * seen;
        before.y.atan2(before.x) - after.y.atan2(after.x)
    }

    /// θ2, θ3, θ4 (both elbows) once θ1, θ5, θ6 are known: a planar 2-link problem in frame 1.
    fn planar(
        &self,
        t: &Isometry3<f64>,
        theta1: f64,
        theta5: f64,
        theta6: f64,
    ) -> Vec<(f64, f64, f64)> {
        let t14 = self.link(0, theta1).inverse()
            * t
            * self.link(5, theta6).inverse()
            * self.link(4, theta5).inverse();
        // Frame 3's origin: frame 4's, less d4 along frame 1's z (joints 2–4's common axis).
        let p = t14.translation.vector - Vector3::new(0.0, 0.0, self.d4);
        let (a2, a3) = (self.a2, self.a3);
        let c3 = (p.x * p.x + p.y * p.y - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
        if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c3) {
            return vec![];
        }
        let rot = t14.rotation.to_rotation_matrix();
        let sum = rot.matrix()[(1, 0)].atan2(rot.matrix()[(0, 0)]);
        let acos = c3.clamp(-1.0, 1.0).acos();
        [acos, -acos]
            .into_iter()
            .map(|theta3| {
                let theta2 = p.y.atan2(p.x) - (a3 * theta3.sin()).atan2(a2 + a3 * theta3.cos());
                (theta2, theta3, sum - theta2 - theta3)
            })
            .collect()
    }
}

/// The UR closed form on a chain: chain pose = `base · DH FK(q) · flange`.
#[derive(Debug, Clone)]
pub struct UrAnalytic {
    dh: UrDh,
    base: Isometry3<f64>,
    flange: Isometry3<f64>,
    chain: SerialChain,
}

impl UrAnalytic {
    /// `None` unless `chain` is a 6-DoF revolute chain that `dh`, with ROS-Industrial's base
    /// frame (turned π about z from UR's) and a constant flange transform, reproduces to 1e-9 m
    /// and rad at every test configuration.
    pub fn new(chain: &SerialChain, dh: UrDh) -> Option<Self> {
        if chain.dof() != 6 || chain.joints.len() != 6 {
            return None;
        }
        let base = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_euler_angles(0.0, 0.0, PI),
        );
        let zero = [0.0; 6];
        let flange = (base * dh.fk(&zero)).inverse() * chain.tool_frame(&zero);
        let solver = UrAnalytic {
            dh,
            base,
            flange,
            chain: chain.clone(),
        };
        let probes = [
            [0.3, -1.1, 1.4, -0.7, 1.2, 0.4],
            [-2.0, -0.4, -1.9, 2.5, -0.6, -3.0],
            [1.0, 2.0, 0.5, 1.5, 2.5, -1.0],
        ];
        let agrees = probes.iter().all(|q| {
            let (dp, dr) = solver.fk(q).error_to(&chain.fk(q));
            dp <= 1e-9 && dr <= 1e-9
        });
        agrees.then_some(solver)
    }

    pub fn fk(&self, q: &[f64; 6]) -> Pose {
        let t = self.base * self.dh.fk(q) * self.flange;
        Pose {
            position: t.translation.vector,
            orientation: crate::kinematics::canonical_quaternion(t.rotation),
        }
    }

    /// Every branch for `target` that lies within the chain's joint limits (each angle also
    /// tried a full turn either way, as UR joints span ±2π), in branch order.
    pub fn branches(&self, target: &Pose) -> Vec<Vec<f64>> {
        let t = Isometry3::from_parts(Translation3::from(target.position), target.orientation);
        let dh_target = self.base.inverse() * t * self.flange.inverse();
        self.dh
            .solve(&dh_target)
            .into_iter()
            .filter_map(|q| self.turned_into_limits(&q))
            .collect()
    }

    /// `q` with each angle moved by whole turns into its joint's limits (nearest to 0), if it fits.
    fn turned_into_limits(&self, q: &[f64; 6]) -> Option<Vec<f64>> {
        q.iter()
            .zip(&self.chain.dofs)
            .map(|(&v, d)| {
                [v, v - 2.0 * PI, v + 2.0 * PI]
                    .into_iter()
                    .filter(|c| *c >= d.lower && *c <= d.upper)
                    .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            })
            .collect()
    }
}
