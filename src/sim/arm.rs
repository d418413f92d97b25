//! Building the rapier world: the arm from its URDF as one multibody with a fixed base, servo
//! motors on joint1..4, fingers held open, and obstacles as kinematic position-based bodies.
use super::convert::vec_to_rapier;
use super::geometry::obstacle_shape;
use super::scene::Scene;
use super::servo::ServoConfig;
use crate::error::{Error, Result};
use crate::kinematics::{Joints, N_JOINTS};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use std::path::Path;

/// Finger opening (m): the prismatic gripper joints sit at their upper limit.
pub const GRIPPER_OPEN: f64 = 0.019;
/// Where absent obstacles wait: far below the table, out of every link's reach.
pub const PARKING_DEPTH: f64 = -10.0;

/// The parsed robot, ready to be cloned into each scene's world (parsing once per run).
#[derive(Clone)]
pub struct ArmTemplate {
    robot: UrdfRobot,
    /// Index into `robot.joints` of joint1..4.
    arm_joints: [usize; N_JOINTS],
    finger_joints: Vec<usize>,
    /// Per `robot.links`: the URDF link name.
    pub link_names: Vec<String>,
}

impl ArmTemplate {
    pub fn load(
        urdf: &Path,
        joint_names: &[String; N_JOINTS],
        servo: &ServoConfig,
    ) -> Result<Self> {
        let err = |m: String| Error::Urdf {
            path: urdf.to_path_buf(),
            message: m,
        };
        let options = UrdfLoaderOptions {
            make_roots_fixed: true,
            // Adjacent links touch at their joints by construction; all other pairs collide.
            enable_joint_collisions: false,
            collider_blueprint: ColliderBuilder::default()
                .density(0.0)
                .active_events(ActiveEvents::COLLISION_EVENTS | ActiveEvents::CONTACT_FORCE_EVENTS),
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            ..UrdfLoaderOptions::default()
        };
        let (mut robot, urdf_robot) = UrdfRobot::from_file(urdf, options, None)
            .map_err(|e| err(format!("rapier URDF loader: {e:#}")))?;
        let name_of =
            |j: &rapier3d_urdf::UrdfJoint| urdf_robot.joints[j.urdf_joint_index].name.clone();
        let mut arm_joints = [usize::MAX; N_JOINTS];
        let mut finger_joints = Vec::new();
        for (i, j) in robot.joints.iter().enumerate() {
            let name = name_of(j);
            if let Some(k) = joint_names.iter().position(|n| *n == name) {
                arm_joints[k] = i;
            } else if urdf_robot.joints[j.urdf_joint_index].joint_type
                == rapier3d_urdf::urdf_rs::JointType::Prismatic
            {
                finger_joints.push(i);
            }
        }
        if let Some(k) = arm_joints.iter().position(|&i| i == usize::MAX) {
            return Err(err(format!(
                "joint `{}` is missing from the rapier model",
                joint_names[k]
            )));
        }
        for &i in &arm_joints {
            let j = &mut robot.joints[i].joint;
            j.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
            j.set_motor_max_force(JointAxis::AngX, servo.max_torque as f32);
            j.set_motor_position(
                JointAxis::AngX,
                0.0,
                servo.stiffness as f32,
                servo.damping as f32,
            );
        }
        // Fingers have no servo of their own in the benchmark: hold them at the open position.
        for &i in &finger_joints {
            let j = &mut robot.joints[i].joint;
            j.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
            j.set_motor_max_force(JointAxis::LinX, 10.0);
            j.set_motor_position(JointAxis::LinX, GRIPPER_OPEN as f32, 2000.0, 5.0);
        }
        let link_names = robot
            .links
            .iter()
            .map(|l| urdf_robot.links[l.urdf_link_index].name.clone())
            .collect();
        Ok(ArmTemplate {
            robot,
            arm_joints,
            finger_joints,
            link_names,
        })
    }
}

/// Who owns a collider.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Owner {
    /// Index into `ArmTemplate::link_names`.
    Link(usize),
    Obstacle(usize),
}

pub struct ObstacleBody {
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    pub present: bool,
}

/// One scene's physics world. Each scene owns its pipeline, so scenes run in parallel without
/// sharing state (and the result does not depend on which thread ran it).
pub struct SimWorld {
    pub gravity: Vector,
    pub params: IntegrationParameters,
    pub pipeline: PhysicsPipeline,
    pub islands: IslandManager,
    pub broad_phase: DefaultBroadPhase,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub soft_bodies: SoftBodySet,
    pub ccd: CCDSolver,
    pub arm_joints: [MultibodyJointHandle; N_JOINTS],
    /// Every collider of the world with its owner, in insertion order.
    pub owners: Vec<(ColliderHandle, Owner)>,
    pub obstacles: Vec<ObstacleBody>,
}

impl SimWorld {
    pub fn build(template: &ArmTemplate, scene: &Scene, dt: f64) -> Result<Self> {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let handles = template.robot.clone().insert_using_multibody_joints(
            &mut bodies,
            &mut colliders,
            &mut multibody_joints,
            UrdfMultibodyOptions::empty(),
        );
        let missing = || Error::Invalid("the arm's joints did not form one multibody".into());
        let arm_joints = template.arm_joints.map(|i| handles.joints[i].joint);
        if arm_joints.iter().any(Option::is_none) {
            return Err(missing());
        }
        let arm_joints = arm_joints.map(|h| h.unwrap_or_else(|| unreachable!()));
        let mut owners = Vec::new();
        for (li, l) in handles.links.iter().enumerate() {
            for c in &l.colliders {
                owners.push((c.handle, Owner::Link(li)));
            }
        }

        // Start configuration: generalized coordinates are displaced from zero, then the link
        // poses follow by forward kinematics.
        {
            let (mb, _) = multibody_joints
                .get_mut(arm_joints[0])
                .ok_or_else(missing)?;
            let mut disp = vec![0.0f32; mb.ndofs()];
            let dof = |mb: &Multibody, link: usize| mb.link(link).map(|l| l.assembly_id());
            for k in 0..N_JOINTS {
                let h = handles.joints[template.arm_joints[k]]
                    .joint
                    .ok_or_else(missing)?;
                let link = multibody_joints.get(h).ok_or_else(missing)?.1;
                let (mb, _) = multibody_joints.get(arm_joints[0]).ok_or_else(missing)?;
                let d = dof(mb, link).ok_or_else(missing)?;
                disp[d] = scene.start[k] as f32;
            }
            for &fi in &template.finger_joints {
                if let Some(h) = handles.joints[fi].joint {
                    let link = multibody_joints.get(h).ok_or_else(missing)?.1;
                    let (mb, _) = multibody_joints.get(arm_joints[0]).ok_or_else(missing)?;
                    let d = dof(mb, link).ok_or_else(missing)?;
                    disp[d] = GRIPPER_OPEN as f32;
                }
            }
            let (mb, _) = multibody_joints
                .get_mut(arm_joints[0])
                .ok_or_else(missing)?;
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&bodies, false);
            mb.update_rigid_bodies(&mut bodies, false);
        }

        let mut obstacles = Vec::with_capacity(scene.obstacles.len());
        for (i, o) in scene.obstacles.iter().enumerate() {
            let (p, present) = match o.position(0.0) {
                Some(p) => (p, true),
                None => (parking(i), false),
            };
            let body = bodies.insert(
                RigidBodyBuilder::kinematic_position_based().translation(vec_to_rapier(&p)),
            );
            let collider = colliders.insert_with_parent(
                ColliderBuilder::new(obstacle_shape(&o.shape))
                    .active_events(
                        ActiveEvents::COLLISION_EVENTS | ActiveEvents::CONTACT_FORCE_EVENTS,
                    )
                    // Kinematic obstacles must also report touching the fixed base link.
                    .active_collision_types(
                        ActiveCollisionTypes::default() | ActiveCollisionTypes::KINEMATIC_FIXED,
                    )
                    .enabled(present),
                body,
                &mut bodies,
            );
            owners.push((collider, Owner::Obstacle(i)));
            obstacles.push(ObstacleBody {
                body,
                collider,
                present,
            });
        }

        // Contact recycling would keep manifold distances stale by up to 5 cm while a pair drifts
        // slowly; the penetration depths reported here must be current, so every pair is updated.
        let params = IntegrationParameters {
            dt: dt as f32,
            contact_recycling: false,
            ..IntegrationParameters::default()
        };
        Ok(SimWorld {
            gravity: Vector::new(0.0, 0.0, -9.81),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            arm_joints,
            owners,
            obstacles,
        })
    }

    /// Joint positions and velocities of joint1..4 (f64 at the edge).
    pub fn joint_state(&self) -> (Joints, Joints) {
        let mut q = [f64::NAN; N_JOINTS];
        let mut v = [f64::NAN; N_JOINTS];
        for k in 0..N_JOINTS {
            if let Some((mb, link)) = self.multibody_joints.get(self.arm_joints[k]) {
                if let Some(l) = mb.link(link) {
                    q[k] = l.joint().coords()[3] as f64;
                    v[k] = mb.joint_velocity(l).get(0).copied().unwrap_or(f32::NAN) as f64;
                }
            }
        }
        (q, v)
    }

    /// Servo set-points: position and feed-forward velocity per joint.
    pub fn command(&mut self, target: &Joints, velocity: &Joints, servo: &ServoConfig) {
        for k in 0..N_JOINTS {
            if let Some((mb, link)) = self.multibody_joints.get_mut(self.arm_joints[k]) {
                if let Some(l) = mb.link_mut(link) {
                    l.joint.data.set_motor(
                        JointAxis::AngX,
                        target[k] as f32,
                        velocity[k] as f32,
                        servo.stiffness as f32,
                        servo.damping as f32,
                    );
                }
            }
        }
    }

    /// Moves obstacles to where their motion puts them at time `t` (the end of the coming step).
    pub fn place_obstacles(&mut self, scene: &Scene, t: f64) {
        for (i, (o, ob)) in scene
            .obstacles
            .iter()
            .zip(self.obstacles.iter_mut())
            .enumerate()
        {
            let p = o.position(t);
            let Some(body) = self.bodies.get_mut(ob.body) else {
                continue;
            };
            match p {
                Some(p) if ob.present => body.set_next_kinematic_translation(vec_to_rapier(&p)),
                Some(p) => {
                    // Appearing: teleport (no sweep from the parking spot), then enable collisions.
                    let pose = Pose::from_translation(vec_to_rapier(&p));
                    body.set_position(pose, true);
                    body.set_next_kinematic_position(pose);
                    if let Some(c) = self.colliders.get_mut(ob.collider) {
                        c.set_enabled(true);
                    }
                    ob.present = true;
                }
                None => body.set_next_kinematic_translation(vec_to_rapier(&parking(i))),
            }
        }
    }

    pub fn step<E: EventHandler>(&mut self, events: &E) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            events,
        );
    }
}

fn parking(i: usize) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(i as f64, 0.0, PARKING_DEPTH)
}
