//! Building the rapier world: the arm from its URDF as one multibody with a fixed base, servo
//! motors on the chain's joints, side links (fingers, jaws) held, and obstacles as kinematic
//! position-based bodies.
use crate::error::{Error, Result};
use crate::kinematics::serial::side_joint_position;
use crate::kinematics::{ArmChain, Joints, SideJoints};
use crate::robot::srdf::PairSource;
use crate::robot::{JointKind, RobotModel};
use crate::sim::convert::vec_to_rapier;
use crate::sim::geometry::{obstacle_collider_shape, ArmGeometry};
use crate::sim::scenes::scene::Scene;
use crate::sim::servo::ServoConfig;
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, UrdfRobotHandles};
use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Arc;

/// Finger opening (m): the prismatic gripper joints sit at their upper limit.
pub const GRIPPER_OPEN: f64 = 0.019;
/// Where absent obstacles wait: far below the table, out of every link's reach.
pub const PARKING_DEPTH: f64 = -10.0;

/// Where absent obstacle `i` waits (apart from the others, so parked obstacles never touch).
pub fn parking(i: usize) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(i as f64, 0.0, PARKING_DEPTH)
}

/// The parsed robot, ready to be cloned into each scene's world (parsing once per run).
#[derive(Clone)]
pub struct ArmTemplate {
    robot: UrdfRobot,
    /// Index into `robot.joints` of the chain's joints, in chain order.
    arm_joints: Vec<usize>,
    finger_joints: Vec<usize>,
    /// URDF link names of the model as loaded (before merging); `Owner::Link` indexes this.
    pub link_names: Vec<String>,
    /// Per `robot.links` (after merging), per collider: its index into `link_names`.
    collider_links: Vec<Vec<usize>>,
    /// The link pairs (indices into `link_names`, smaller first) whose contacts are computed,
    /// when the robot's SRDF disables pairs rapier would otherwise collide; `None`: every pair
    /// of links not joined by a joint collides.
    checked_pairs: Option<Arc<BTreeSet<(usize, usize)>>>,
    pub engine: EngineConfig,
}

/// How the gripper fingers are modelled. Neither has a servo of its own in the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FingerModel {
    /// Welded to link5 at the open position (colliders, mass and inertia merged): 4 DOFs.
    Rigid,
    /// Prismatic DOFs held open by a stiff, force-limited (10 N) motor: 6 DOFs. The 1 g fingers
    /// lose against kinematic obstacles (the solver lets them sink up to ~30 mm into a finger
    /// instead of stopping the arm), so obstacles effectively pass through the gripper.
    Sprung,
}

/// Engine settings of the arm's world.
#[derive(Debug, Clone)]
pub struct EngineConfig {
    /// rapier substeps per step (`num_solver_iterations`); each recomputes the multibody mass
    /// matrix, the dominant cost.
    pub substeps: usize,
    /// PGS sweeps per substep (`num_internal_pgs_iterations`): cheap, and what makes the servo
    /// motors converge (see `tests/sim_servo.rs`).
    pub pgs_iterations: usize,
    pub fingers: FingerModel,
    /// rapier's `length_unit`: scales the prediction distance (0.02·unit), the CCD slop and the
    /// velocity caps. rapier's default 1.0 is for metre-sized bodies; our links are 2–5 cm, so
    /// a 20 mm prediction distance spans half a link.
    pub length_unit: f32,
    /// Natural frequency (Hz) of the contact constraints' softness, for every contact the arm
    /// makes: rapier applies `contact_softness` (30 Hz default) to contacts with kinematic
    /// bodies and `static_contact_softness` (60 Hz) to fixed ones; both are set to this. A
    /// softer contact is a spring k = m_eff·ω², so the steady depth under a servo's push is
    /// F / (m_eff·ω²): tens of mm at 30 Hz for the light distal links.
    pub contact_hz: f32,
    /// Damping ratio of the contact softness (rapier's default ζ = 10, for piles and stacks).
    pub contact_damping: f32,
    /// Speculative-contact distance (m), at least. It must exceed a link's travel in one step,
    /// or the link is already inside the obstacle when its contact first exists: a link driven
    /// at full torque reaches ~2 m/s, 9 mm per 1/240 s step, and the 2 mm that `length_unit`
    /// 0.1 implies let it sink 4 mm at impact (tests/sim_contacts.rs).
    pub prediction_distance: f32,
    /// The fastest a point of the arm moves (m/s): the largest joint speed limit times the
    /// reach. The prediction distance is at least its travel in one step; the SO-101 (10 rad/s)
    /// sank 8 mm into a box at impact with 10 mm.
    pub fastest_point_speed: f32,
}

impl EngineConfig {
    /// The defaults, with the fastest point speed of an arm whose joints turn at most
    /// `max_joint_speed` (rad/s) and whose tool reaches `reach` (m) from the base.
    pub fn for_arm(max_joint_speed: f64, reach: f64) -> Self {
        EngineConfig {
            fastest_point_speed: (max_joint_speed * reach) as f32,
            ..EngineConfig::default()
        }
    }

    /// The speculative-contact distance at step `dt` (s).
    pub fn prediction_at(&self, dt: f64) -> f32 {
        self.prediction_distance
            .max(self.fastest_point_speed * dt as f32)
    }
}

impl Default for EngineConfig {
    fn default() -> Self {
        EngineConfig {
            substeps: 2,
            pgs_iterations: 2,
            fingers: FingerModel::Rigid,
            // Tolerances for cm-sized links and 240 Hz contacts: stiffer contacts (480 and
            // 1000 Hz) change the penetration tail by < 1 mm, so the softness does not limit it
            // (docs/physics.md).
            length_unit: 0.1,
            contact_hz: 240.0,
            contact_damping: 10.0,
            prediction_distance: 0.01,
            fastest_point_speed: 0.0,
        }
    }
}

/// Mass properties of a URDF inertial in its link frame (as the rapier URDF loader builds them).
fn urdf_mass_properties(i: &rapier3d_urdf::urdf_rs::Inertial) -> MassProperties {
    let o = &i.origin.xyz;
    let t = &i.inertia;
    let m = |v: f64| v as f32;
    MassProperties::with_inertia_matrix(
        Vector::new(m(o[0]), m(o[1]), m(o[2])),
        m(i.mass.value),
        rapier3d::math::Matrix::from_cols(
            Vector::new(m(t.ixx), m(t.ixy), m(t.ixz)),
            Vector::new(m(t.ixy), m(t.iyy), m(t.iyz)),
            Vector::new(m(t.ixz), m(t.iyz), m(t.izz)),
        ),
    )
}

/// Welds every leaf link that is not on the chain (fixed tool frames, fingers, jaws) onto its
/// parent, its joint held where [`SideJoints`] puts it (prismatic fingers at `GRIPPER_OPEN`): the
/// colliders move to the parent body at the pose they have there, the masses and inertias are
/// summed (parallel-axis) into the parent's, and the link and its joint leave the multibody. Side
/// links carry no servo in the benchmark, so this only removes degrees of freedom that each cost
/// a row and column of the multibody mass matrix.
///
/// Returns, per remaining link and per collider, the index of the URDF link it came from.
fn weld_leaves(
    robot: &mut UrdfRobot,
    model: &RobotModel,
    chain_joints: &[usize],
) -> Result<Vec<Vec<usize>>> {
    use rapier3d_urdf::urdf_rs::JointType;
    let urdf = &model.parsed.0;
    let side = SideJoints {
        opening: GRIPPER_OPEN,
    };
    let n = robot.links.len();
    let mut origin: Vec<Vec<usize>> = (0..n)
        .map(|i| vec![i; robot.links[i].colliders.len()])
        .collect();
    let mut mprops: Vec<MassProperties> = robot
        .links
        .iter()
        .map(|l| urdf_mass_properties(&urdf.links[l.urdf_link_index].inertial))
        .collect();
    let mut welded = vec![false; n];
    let mut changed = vec![false; n];
    loop {
        let is_leaf =
            |l: usize, joints: &[rapier3d_urdf::UrdfJoint]| !joints.iter().any(|j| j.link1 == l);
        let Some(ji) = robot.joints.iter().position(|j| {
            let parent_dynamic = robot.links[j.link1].body.is_dynamic();
            parent_dynamic
                && !chain_joints.contains(&j.source_urdf_joint_index())
                && is_leaf(j.link2, &robot.joints)
        }) else {
            break;
        };
        let j = robot.joints.remove(ji);
        let source = j.source_urdf_joint_index();
        let held =
            side_joint_position(model, &model.joints[source], side).map_err(|m| Error::Urdf {
                path: model.source.clone(),
                message: m,
            })? as f32;
        // rapier's joint frames put the URDF axis along x.
        let motion = match urdf.joints[source].joint_type {
            JointType::Prismatic => Pose::from_translation(Vector::new(held, 0.0, 0.0)),
            JointType::Revolute | JointType::Continuous => {
                Pose::from_rotation(Rotation::from_rotation_x(held))
            }
            _ => Pose::IDENTITY,
        };
        let (p, c) = (j.link1, j.link2);
        // Child pose in the parent frame: frame1 · the held motion · frame2⁻¹.
        let rel = j.joint.local_frame1 * motion * j.joint.local_frame2.inverse();
        let moved: Vec<_> = std::mem::take(&mut robot.links[c].colliders);
        for mut co in moved {
            // Not yet attached: the collider's pose is its pose in the link frame.
            let local = *co.collider.position();
            co.collider.set_position(rel * local);
            robot.links[p].colliders.push(co);
        }
        let from = std::mem::take(&mut origin[c]);
        origin[p].extend(from);
        let m = mprops[c].transform_by(&rel);
        mprops[p] += m;
        welded[c] = true;
        changed[p] = true;
    }
    for (i, l) in robot.links.iter_mut().enumerate() {
        if changed[i] {
            l.body.set_additional_mass_properties(mprops[i], false);
        }
    }
    // Drop the welded links and renumber the joints' endpoints.
    let mut new_index = vec![usize::MAX; n];
    let mut k = 0;
    for i in 0..n {
        if !welded[i] {
            new_index[i] = k;
            k += 1;
        }
    }
    let mut i = 0;
    robot.links.retain(|_| {
        i += 1;
        !welded[i - 1]
    });
    for j in &mut robot.joints {
        j.link1 = new_index[j.link1];
        j.link2 = new_index[j.link2];
    }
    Ok(origin
        .into_iter()
        .zip(welded)
        .filter(|(_, w)| !w)
        .map(|(o, _)| o)
        .collect())
}

impl ArmTemplate {
    /// Builds the rapier multibody from the robot as loaded (its URDF is not read again). The
    /// servoed joints are `chain`'s, in chain order; every other joint is a side joint, welded
    /// (`FingerModel::Rigid`) or, for prismatic fingers, held by a spring (`Sprung`).
    pub fn load(
        model: &RobotModel,
        chain: &ArmChain,
        geometry: &ArmGeometry,
        servo: &ServoConfig,
        engine: &EngineConfig,
    ) -> Result<Self> {
        let err = |m: String| Error::Urdf {
            path: model.source.clone(),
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
            // A URDF's meshes collide as their convex hulls, as the f64 geometry measures them
            // (`sim::geometry::distance_shape`); triangle meshes would make every contact a
            // thin-shell one and cost ~100× per step.
            mesh_converter: Some(MeshConverter::ConvexHull),
            ..UrdfLoaderOptions::default()
        };
        let urdf_robot = &model.parsed.0;
        // Meshes are named relative to the URDF's folder.
        let mesh_dir = model.source.parent().unwrap_or(Path::new("."));
        let mut robot = UrdfRobot::from_robot(urdf_robot, options, mesh_dir);
        let link_names: Vec<String> = robot
            .links
            .iter()
            .map(|l| urdf_robot.links[l.urdf_link_index].name.clone())
            .collect();
        // Indices into `model.joints`, which is also the order of `urdf_robot.joints`.
        let chain_joints = chain
            .joint_names
            .iter()
            .map(|name| {
                model
                    .joints
                    .iter()
                    .position(|j| &j.name == name)
                    .ok_or_else(|| err(format!("the chain's joint `{name}` is not in the URDF")))
            })
            .collect::<Result<Vec<usize>>>()?;
        let collider_links = match engine.fingers {
            FingerModel::Rigid => weld_leaves(&mut robot, model, &chain_joints)?,
            FingerModel::Sprung => (0..robot.links.len())
                .map(|i| vec![i; robot.links[i].colliders.len()])
                .collect(),
        };
        let mut arm_joints = vec![usize::MAX; chain_joints.len()];
        let mut finger_joints = Vec::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if let Some(k) = chain_joints.iter().position(|&c| c == j.urdf_joint_index) {
                arm_joints[k] = i;
            } else if model.joints[j.urdf_joint_index].kind == JointKind::Prismatic {
                finger_joints.push(i);
            }
        }
        if let Some(k) = arm_joints.iter().position(|&i| i == usize::MAX) {
            return Err(err(format!(
                "joint `{}` is missing from the rapier model",
                model.joints[chain_joints[k]].name
            )));
        }
        for (k, &i) in arm_joints.iter().enumerate() {
            let j = &mut robot.joints[i].joint;
            j.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
            j.set_motor_max_force(JointAxis::AngX, servo.max_torque[k] as f32);
            j.set_motor_position(
                JointAxis::AngX,
                0.0,
                servo.stiffness[k] as f32,
                servo.damping[k] as f32,
            );
        }
        // Fingers have no servo of their own in the benchmark: hold them at the open position.
        for &i in &finger_joints {
            let j = &mut robot.joints[i].joint;
            j.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
            j.set_motor_max_force(JointAxis::LinX, 10.0);
            j.set_motor_position(JointAxis::LinX, GRIPPER_OPEN as f32, 2000.0, 5.0);
        }
        let checked_pairs = match geometry.pair_source {
            PairSource::NonAdjacent => None,
            PairSource::Srdf(_) => {
                let index = |name: &str| link_names.iter().position(|n| n == name);
                let pairs = geometry.checked_names().into_iter().filter_map(|(a, b)| {
                    let (a, b) = (index(&a)?, index(&b)?);
                    Some((a.min(b), a.max(b)))
                });
                Some(Arc::new(pairs.collect()))
            }
        };
        Ok(ArmTemplate {
            robot,
            arm_joints,
            finger_joints,
            link_names,
            collider_links,
            checked_pairs,
            engine: engine.clone(),
        })
    }

    /// Number of servoed joints.
    pub fn dof(&self) -> usize {
        self.arm_joints.len()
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
    /// Script time this obstacle has spent stopped against the arm (s); see `sim/obstacles.rs`.
    pub held: f64,
    /// Steps at which its appearance was postponed because the arm occupied its spot.
    pub blocked_appearances: usize,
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
    /// The chain's joints, in chain order.
    pub arm_joints: Vec<MultibodyJointHandle>,
    /// Every collider of the world with its owner, in insertion order.
    pub owners: Vec<(ColliderHandle, Owner)>,
    pub obstacles: Vec<ObstacleBody>,
    /// The time of the last `place_obstacles` call (s).
    pub obstacles_placed_at: f64,
    /// Drops the self-contacts of link pairs the robot's SRDF disables.
    self_filter: Option<SelfCollisionFilter>,
}

/// rapier's contact-pair filter for the arm's own links: a pair of arm colliders collides only
/// when their links are a checked pair. Arm colliders carry their link's index + 1 in
/// `user_data` (obstacles 0).
struct SelfCollisionFilter {
    checked: Arc<BTreeSet<(usize, usize)>>,
}

impl PhysicsHooks for SelfCollisionFilter {
    fn filter_contact_pair(&self, c: &PairFilterContext) -> Option<SolverFlags> {
        let link = |h: ColliderHandle| {
            let d = c.colliders.get(h)?.user_data;
            (d > 0).then(|| d as usize - 1)
        };
        if let (Some(a), Some(b)) = (link(c.collider1), link(c.collider2)) {
            if !self.checked.contains(&(a.min(b), a.max(b))) {
                return None;
            }
        }
        // The default filter's rule: impulses only when a dynamic body takes part.
        let dynamic = |b: Option<RigidBodyHandle>| {
            b.and_then(|b| c.bodies.get(b))
                .is_some_and(|b| b.is_dynamic())
        };
        Some(if dynamic(c.rigid_body1) || dynamic(c.rigid_body2) {
            SolverFlags::COMPUTE_RIGID_IMPULSES
        } else {
            SolverFlags::empty()
        })
    }
}

impl SimWorld {
    /// `scene`'s world at t = 0: the template's arm at the scene's start joints, fingers open,
    /// and the obstacles where their scripts put them.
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
        let arm_joints = template
            .arm_joints
            .iter()
            .map(|&i| handles.joints[i].joint)
            .collect::<Option<Vec<_>>>()
            .ok_or_else(not_one_multibody)?;
        if scene.start.len() != arm_joints.len() {
            return Err(Error::Invalid(format!(
                "the scene starts with {} joints, the arm has {}",
                scene.start.len(),
                arm_joints.len()
            )));
        }
        let mut owners = Vec::new();
        for (li, l) in handles.links.iter().enumerate() {
            for (ci, c) in l.colliders.iter().enumerate() {
                let owner = template.collider_links[li].get(ci).copied().unwrap_or(li);
                owners.push((c.handle, Owner::Link(owner)));
            }
        }
        set_start_configuration(
            template,
            scene,
            &handles,
            arm_joints[0],
            &mut multibody_joints,
            &mut bodies,
        )?;
        let self_filter = template.checked_pairs.as_ref().map(|checked| {
            for &(h, owner) in &owners {
                if let (Owner::Link(l), Some(c)) = (owner, colliders.get_mut(h)) {
                    c.user_data = l as u128 + 1;
                    c.set_active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS);
                }
            }
            SelfCollisionFilter {
                checked: checked.clone(),
            }
        });
        let obstacles = insert_obstacles(scene, &mut bodies, &mut colliders, &mut owners);
        Ok(SimWorld {
            gravity: Vector::new(0.0, 0.0, -9.81),
            params: integration_parameters(&template.engine, dt),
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
            obstacles_placed_at: 0.0,
            self_filter,
        })
    }

    /// Joint positions and velocities of the chain's joints (f64 at the edge).
    pub fn joint_state(&self) -> (Joints, Joints) {
        let n = self.arm_joints.len();
        let mut q = Joints::from_fn(n, |_| f64::NAN);
        let mut v = q;
        for k in 0..n {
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
    pub fn command(&mut self, target: &[f64], velocity: &[f64], servo: &ServoConfig) {
        for k in 0..self.arm_joints.len() {
            if let Some((mb, link)) = self.multibody_joints.get_mut(self.arm_joints[k]) {
                if let Some(l) = mb.link_mut(link) {
                    l.joint.data.set_motor(
                        JointAxis::AngX,
                        target[k] as f32,
                        velocity[k] as f32,
                        servo.stiffness[k] as f32,
                        servo.damping[k] as f32,
                    );
                }
            }
        }
    }

    /// Advances the world by one step of `params.dt`, reporting collision and contact-force
    /// events to `events`.
    pub fn step<E: EventHandler>(&mut self, events: &E) {
        let hooks: &dyn PhysicsHooks = match &self.self_filter {
            Some(f) => f,
            None => &(),
        };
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
            hooks,
            events,
        );
    }
}

fn not_one_multibody() -> Error {
    Error::Invalid("the arm's joints did not form one multibody".into())
}

/// Start configuration: generalized coordinates are displaced from zero (the chain's joints to
/// `scene.start`, the fingers to `GRIPPER_OPEN`), then the link poses follow by forward
/// kinematics. `root` is any joint handle of the arm's multibody.
fn set_start_configuration(
    template: &ArmTemplate,
    scene: &Scene,
    handles: &UrdfRobotHandles<Option<MultibodyJointHandle>>,
    root: MultibodyJointHandle,
    multibody_joints: &mut MultibodyJointSet,
    bodies: &mut RigidBodySet,
) -> Result<()> {
    let missing = not_one_multibody;
    let (mb, _) = multibody_joints.get_mut(root).ok_or_else(missing)?;
    let mut disp = vec![0.0f32; mb.ndofs()];
    let dof = |mb: &Multibody, link: usize| mb.link(link).map(|l| l.assembly_id());
    for k in 0..template.arm_joints.len() {
        let h = handles.joints[template.arm_joints[k]]
            .joint
            .ok_or_else(missing)?;
        let link = multibody_joints.get(h).ok_or_else(missing)?.1;
        let (mb, _) = multibody_joints.get(root).ok_or_else(missing)?;
        let d = dof(mb, link).ok_or_else(missing)?;
        disp[d] = scene.start[k] as f32;
    }
    for &fi in &template.finger_joints {
        if let Some(h) = handles.joints[fi].joint {
            let link = multibody_joints.get(h).ok_or_else(missing)?.1;
            let (mb, _) = multibody_joints.get(root).ok_or_else(missing)?;
            let d = dof(mb, link).ok_or_else(missing)?;
            disp[d] = GRIPPER_OPEN as f32;
        }
    }
    let (mb, _) = multibody_joints.get_mut(root).ok_or_else(missing)?;
    mb.apply_displacements(&disp);
    mb.forward_kinematics(bodies, false);
    mb.update_rigid_bodies(bodies, false);
    Ok(())
}

/// One kinematic position-based body per obstacle, at its t = 0 position, or parked with its
/// collider disabled if it is absent then; each collider is appended to `owners`.
fn insert_obstacles(
    scene: &Scene,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
    owners: &mut Vec<(ColliderHandle, Owner)>,
) -> Vec<ObstacleBody> {
    let mut obstacles = Vec::with_capacity(scene.obstacles.len());
    for (i, o) in scene.obstacles.iter().enumerate() {
        let (p, present) = match o.position(0.0) {
            Some(p) => (p, true),
            None => (parking(i), false),
        };
        let body = bodies
            .insert(RigidBodyBuilder::kinematic_position_based().translation(vec_to_rapier(&p)));
        let collider = colliders.insert_with_parent(
            ColliderBuilder::new(obstacle_collider_shape(&o.shape))
                .active_events(ActiveEvents::COLLISION_EVENTS | ActiveEvents::CONTACT_FORCE_EVENTS)
                // Kinematic obstacles must also report touching the fixed base link.
                .active_collision_types(
                    ActiveCollisionTypes::default() | ActiveCollisionTypes::KINEMATIC_FIXED,
                )
                .enabled(present),
            body,
            bodies,
        );
        owners.push((collider, Owner::Obstacle(i)));
        obstacles.push(ObstacleBody {
            body,
            collider,
            present,
            held: 0.0,
            blocked_appearances: 0,
        });
    }
    obstacles
}

fn integration_parameters(sc: &EngineConfig, dt: f64) -> IntegrationParameters {
    // One softness for kinematic and fixed counterparts alike: the obstacles are kinematic,
    // and rapier's stiffer static softness would otherwise apply to the base link only.
    let softness = SpringCoefficients::new(sc.contact_hz, sc.contact_damping);
    // Contact recycling would keep manifold distances stale by up to 5 cm while a pair drifts
    // slowly; the penetration depths reported here must be current, so every pair is updated.
    IntegrationParameters {
        dt: dt as f32,
        contact_recycling: false,
        num_solver_iterations: sc.substeps,
        num_internal_pgs_iterations: sc.pgs_iterations,
        length_unit: sc.length_unit,
        normalized_prediction_distance: sc.prediction_at(dt) / sc.length_unit,
        contact_softness: softness,
        static_contact_softness: softness,
        ..IntegrationParameters::default()
    }
}
