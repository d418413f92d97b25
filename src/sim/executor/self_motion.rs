//! The self-motion of a redundant arm: 7 joints holding a 6-D tool pose leave a 1-D family of
//! configurations through every regular goal (the Panda's "elbow" swinging about the
//! shoulder–wrist line). The `nullspace` executor moves a solver's goal along it to the clearest
//! member, the full pose fixed.
//!
//! The family is parametrised by one joint, the *driver*: the joint the null space moves most at
//! the goal (the largest component of the Jacobian's null vector), so that fixing it determines
//! the other six locally. A member at driver offset s is found by continuation: the driver walks
//! from the goal's value to it in steps of at most `CONTINUATION_STEP`, and after each step
//! Newton's method on the other six joints restores the pose. Being a pure function of s, the
//! family is deterministic and stays on the goal's branch.
use crate::kinematics::{ArmChain, Joints};
use nalgebra::{DMatrix, Isometry3, Matrix6, Vector6};

/// Largest driver change between two pose corrections (rad).
const CONTINUATION_STEP: f64 = 0.05;
/// Newton corrections per continuation step.
const NEWTON_ITERATIONS: usize = 20;
/// The pose every member holds: position (m) and orientation (rad) errors below this.
pub const POSE_TOLERANCE: f64 = 1e-9;
/// A null vector component below this (relative to its largest) cannot drive the family; a
/// Jacobian whose 6×6 minors are all below `SINGULAR` has no 1-D self-motion here.
const SINGULAR: f64 = 1e-12;

/// The configurations that hold the tool pose of a 7-joint arm's `goal`, by driver offset.
pub struct SelfMotion<'a> {
    chain: &'a ArmChain,
    goal: Joints,
    tool: Isometry3<f64>,
    driver: usize,
}

impl<'a> SelfMotion<'a> {
    /// The family through `goal`; `None` unless the chain has 7 joints and the goal is regular
    /// (its Jacobian has rank 6).
    pub fn through(chain: &'a ArmChain, goal: &Joints) -> Option<Self> {
        if chain.dof() != 7 {
            return None;
        }
        let (tool, jacobian) = chain.tool_and_jacobian(goal);
        let null = null_vector(&DMatrix::from_iterator(6, 7, jacobian.iter().copied()))?;
        let driver = (0..7).max_by(|&a, &b| null[a].abs().total_cmp(&null[b].abs()))?;
        Some(SelfMotion {
            chain,
            goal: *goal,
            tool,
            driver,
        })
    }

    /// The joint that parametrises the family.
    pub fn driver(&self) -> usize {
        self.driver
    }

    /// The member whose driver is `offset` (rad) from the goal's, if continuation reaches it and
    /// it lies within the joint limits.
    pub fn at(&self, offset: f64) -> Option<Joints> {
        let steps = (offset.abs() / CONTINUATION_STEP).ceil().max(1.0) as usize;
        let mut q = self.goal;
        for i in 1..=steps {
            q[self.driver] = self.goal[self.driver] + offset * i as f64 / steps as f64;
            self.hold_pose(&mut q)?;
        }
        self.chain.within_limits(&q, 0.0).then_some(q)
    }

    /// Newton's method on every joint but the driver until `q` holds the goal's tool pose.
    fn hold_pose(&self, q: &mut Joints) -> Option<()> {
        for _ in 0..NEWTON_ITERATIONS {
            let (tool, jacobian) = self.chain.tool_and_jacobian(q);
            let error = pose_error(&self.tool, &tool);
            if within_tolerance(&error) {
                return Some(());
            }
            let mut square = Matrix6::zeros();
            for (c, k) in (0..7).filter(|&k| k != self.driver).enumerate() {
                square.set_column(c, &jacobian.column(k));
            }
            let step = square.lu().solve(&error)?;
            for (c, k) in (0..7).filter(|&k| k != self.driver).enumerate() {
                q[k] += step[c];
            }
        }
        within_tolerance(&pose_error(&self.tool, &self.chain.tool_and_jacobian(q).0)).then_some(())
    }
}

/// The twist that takes `tool` to `target` to first order: position difference, then the
/// rotation vector of target · tool⁻¹ (world axes, as the geometric Jacobian's rows).
fn pose_error(target: &Isometry3<f64>, tool: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - tool.translation.vector;
    let dr = (target.rotation * tool.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn within_tolerance(e: &Vector6<f64>) -> bool {
    e.fixed_rows::<3>(0).norm() <= POSE_TOLERANCE && e.fixed_rows::<3>(3).norm() <= POSE_TOLERANCE
}

/// The null vector of a 6×7 matrix of rank 6, by the generalised cross product: component k is
/// (−1)ᵏ times the determinant of the matrix without column k (then J·n = 0, each row of J
/// being a repeated row of a 7×7 determinant). `None` at rank < 6.
fn null_vector(j: &DMatrix<f64>) -> Option<[f64; 7]> {
    let mut n = [0.0; 7];
    for (k, nk) in n.iter_mut().enumerate() {
        let minor = j.clone().remove_column(k);
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        *nk = sign * minor.determinant();
    }
    let largest = n.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (largest > SINGULAR).then_some(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ToolFrame;
    use crate::robot::{load_urdf, registry::shipped};
    use crate::sim::context::SimContext;

    fn shipped_chain(name: &str) -> ArmChain {
        let r = shipped(name).expect("a shipped robot");
        let model = load_urdf(&r.urdf_path()).unwrap();
        let tool = ToolFrame::Link(r.tool_link.into());
        SimContext::with_tool(model, &tool, None).unwrap().chain
    }

    fn panda() -> ArmChain {
        shipped_chain("panda")
    }

    /// A configuration well inside the Panda's limits, away from singularities.
    fn panda_goal() -> Joints {
        Joints::from_slice(&[0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.6])
    }

    #[test]
    fn the_null_vector_is_orthogonal_to_every_row_of_the_jacobian() {
        let chain = panda();
        let (_, j) = chain.tool_and_jacobian(&panda_goal());
        let j = DMatrix::from_iterator(6, 7, j.iter().copied());
        let n = null_vector(&j).expect("a regular configuration");
        let norm = n.iter().map(|x| x * x).sum::<f64>().sqrt();
        // An independent check: J·n = 0, and n is, up to sign, the eigenvector of JᵀJ with
        // the smallest eigenvalue.
        let jn = &j * nalgebra::DVector::from_column_slice(&n);
        assert!(jn.norm() <= 1e-12 * norm.max(1.0), "J·n = {jn}");
        let jtj = j.transpose() * &j;
        let eig = jtj.symmetric_eigen();
        let smallest = (0..7)
            .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))
            .unwrap();
        let v = eig.eigenvectors.column(smallest);
        let cos = (v.dot(&nalgebra::DVector::from_column_slice(&n)) / norm).abs();
        assert!(cos > 1.0 - 1e-9, "cos = {cos}");
    }

    #[test]
    fn every_member_holds_the_goals_pose_and_moves_its_driver() {
        let chain = panda();
        let goal = panda_goal();
        let family = SelfMotion::through(&chain, &goal).expect("a family");
        let target = chain.fk(&goal);
        let mut moved = 0;
        for offset in [-0.4, -0.2, -0.05, 0.0, 0.05, 0.2, 0.4] {
            let Some(q) = family.at(offset) else { continue };
            let pose = chain.fk(&q);
            assert!((pose.position - target.position).norm() <= 1e-9, "{offset}");
            assert!(
                pose.orientation.angle_to(&target.orientation) <= 1e-8,
                "{offset}"
            );
            let d = family.driver();
            assert!((q[d] - goal[d] - offset).abs() <= 1e-15, "{offset}");
            if offset != 0.0 {
                let change = (0..7).fold(0.0f64, |m, k| m.max((q[k] - goal[k]).abs()));
                assert!(
                    change >= offset.abs() - 1e-12,
                    "a member differs from the goal"
                );
                moved += 1;
            }
        }
        assert!(
            moved >= 4,
            "the family reaches at least ±0.2 rad here ({moved} members)"
        );
        // Deterministic: the same offset gives the same bits.
        assert_eq!(family.at(0.3), family.at(0.3));
    }

    #[test]
    fn a_chain_without_a_one_dimensional_self_motion_has_no_family() {
        let chain = shipped_chain("ur5");
        assert!(SelfMotion::through(&chain, &chain.zeros()).is_none());
    }
}
