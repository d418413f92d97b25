//! Executing a solver on scenes: plan the end effector's straight path, solve every waypoint of
//! every scene in ONE `solve_batch` call (open loop), then simulate the scenes in parallel, one
//! rapier pipeline per scene, results in scene order.
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints, Pose};
use crate::sim::arm::{ArmTemplate, EngineConfig, SimWorld};
use crate::sim::executor::{
    Commander, EpisodeSetup, ExecutionStats, Executor, ExecutorConfig, Observation,
};
use crate::sim::measure::{
    body_positions_finite, ClearanceMeter, ContactMeter, EventCollector, TaskMeter,
};
use crate::sim::scenes::scene::Scene;
use crate::sim::scenes::waypoints::{plan_waypoints_with, unreachable_waypoints};
use crate::sim::servo::ServoConfig;
use crate::solvers::{ExactIk, IkSolution, IkSolver, IkStatus};
use nalgebra::Vector3;
use rayon::prelude::*;

#[derive(Debug, Clone)]
pub struct SimConfig {
    pub dt: f64,
    pub waypoints: usize,
    pub timeout: f64,
    pub servo: ServoConfig,
    /// Engine settings (baked into the template: call `SimContext::reload_template` after a change).
    pub engine: EngineConfig,
    /// A joint speed above this (rad/s) means the simulation blew up.
    pub runaway_velocity: f64,
    /// How the solver's answers become set-points (`direct` by default).
    pub executor: ExecutorConfig,
}

impl SimConfig {
    pub fn new(chain: &ArmChain) -> Self {
        SimConfig {
            dt: 1.0 / 240.0,
            waypoints: 20,
            timeout: 3.0,
            servo: ServoConfig::for_chain(chain),
            engine: EngineConfig::for_arm(
                chain.max_velocity.iter().copied().fold(0.0, f64::max),
                crate::sim::scenes::generate::reach(chain),
            ),
            runaway_velocity: 100.0,
            executor: ExecutorConfig {
                planner: crate::sim::planner::PlannerConfig::for_dof(chain.dof()),
                ..ExecutorConfig::default()
            },
        }
    }

    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(Error::Invalid(m));
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.05) {
            return bad(format!("--dt must be in (0, 0.05] s, got {}", self.dt));
        }
        if self.waypoints == 0 || self.waypoints > 10_000 {
            return bad(format!(
                "--waypoints must be in 1..=10000, got {}",
                self.waypoints
            ));
        }
        if !(self.timeout.is_finite() && self.timeout > 0.0 && self.timeout <= 600.0) {
            return bad(format!(
                "--timeout must be in (0, 600] s, got {}",
                self.timeout
            ));
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    #[default]
    Settled,
    Timeout,
    Diverged,
}

impl EndReason {
    pub fn as_str(&self) -> &'static str {
        match self {
            EndReason::Settled => "settled",
            EndReason::Timeout => "timeout",
            EndReason::Diverged => "diverged",
        }
    }
}

/// Every metric of one scene-episode.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneResult {
    pub diverged: bool,
    pub end: EndReason,
    pub sim_time: f64,
    pub steps: usize,
    pub n_obstacles: usize,
    pub ik_failures: usize,
    /// Waypoints of the scene's plan out of the exact IK's reach (solver-independent).
    pub unreachable_waypoints: usize,
    pub final_error_mm: f64,
    pub final_orientation_error_deg: f64,
    /// FK of the solver's goal joints (its answer for the target, unclamped) vs the target, in
    /// mm: pure IK accuracy, no physics.
    pub ik_error_mm: f64,
    pub time_to_5mm: Option<f64>,
    /// Since when the end effector stayed within 5 mm of the target until the episode ended.
    pub within_5mm_since: Option<f64>,
    pub settle_time: Option<f64>,
    pub ee_path_length: f64,
    pub jerk_rms: f64,
    pub joint_limit_hits: usize,
    pub contact_onsets: usize,
    pub contact_pairs: usize,
    pub first_contact_time: Option<f64>,
    pub contact_time: f64,
    pub max_penetration_mm: f64,
    pub max_contact_force: f64,
    pub self_contact_onsets: usize,
    pub self_contact_time: f64,
    /// Minimum link–obstacle distance (mm); negative = deepest penetration found by parry; NaN if
    /// no obstacle was ever present.
    pub min_clearance_mm: f64,
    pub min_clearance_time: f64,
    pub critical_link: String,
    pub critical_obstacle: Option<usize>,
    /// The executor and what it reports (planning, filter, null-space refinement).
    pub executor: Executor,
    pub execution: ExecutionStats,
}

/// What a render needs from an episode: joints over time, the executor's plans and where the
/// safety filter acted. Recording reads the executor, never feeds back: a traced episode's
/// result equals an untraced one's.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub times: Vec<f64>,
    pub joints: Vec<Joints>,
    /// The joint paths the executor committed to, with the time each was made: the first plan
    /// and, when the episode replanned, the last one (empty for executors that do not plan).
    pub plans: Vec<PlannedPath>,
    /// Per recorded step: the safety filter modified the command that led to it.
    pub filter_active: Vec<bool>,
}

/// One plan of a trace: the time it was made and its joint waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPath {
    pub time: f64,
    pub joints: Vec<Joints>,
}

impl Trace {
    /// Records the joints reached at `t` and whether the safety filter shaped the command that
    /// led there.
    fn record_step(&mut self, t: f64, q: Joints, filter_active: bool) {
        self.times.push(t);
        self.joints.push(q);
        self.filter_active.push(filter_active);
    }

    /// Records the executor's current plan made at `t` when it is not the one recorded last:
    /// the first plan stays, a later one replaces the previous later one.
    fn record_plan(&mut self, t: f64, path: Option<&[(f64, Joints)]>) {
        let Some(path) = path else { return };
        let joints: Vec<Joints> = path.iter().map(|(_, q)| *q).collect();
        if self.plans.last().is_some_and(|p| p.joints == joints) {
            return;
        }
        if self.plans.len() >= 2 {
            self.plans.pop();
        }
        self.plans.push(PlannedPath { time: t, joints });
    }
}

/// The end effector's path from the start pose to the target: K poses the arm can take (see
/// `scenes/waypoints.rs`), the last one exactly the target.
pub fn plan_waypoints(exact: &ExactIk, scene: &Scene, k: usize) -> Vec<Pose> {
    plan_waypoints_with(exact, scene, k).0
}

/// Waypoints of `scene`'s plan that the robot's exact IK cannot reach.
pub fn scene_unreachable_waypoints(exact: &ExactIk, scene: &Scene, k: usize) -> usize {
    unreachable_waypoints(exact, &plan_waypoints_with(exact, scene, k).0)
}

/// Solves the waypoints of many scenes with ONE solver call (a neural solver's overhead is per call).
pub fn solve_scenes(
    solver: &dyn IkSolver,
    exact: &ExactIk,
    scenes: &[Scene],
    k: usize,
) -> Result<Vec<Vec<IkSolution>>> {
    let sols: Vec<IkSolution> = if solver.follows_path() {
        use rayon::prelude::*;
        let per_scene: Vec<Vec<IkSolution>> = scenes
            .par_iter()
            .map(|s| solver.solve_path(&s.start, &plan_waypoints(exact, s, k)))
            .collect::<Result<_>>()?;
        per_scene.into_iter().flatten().collect()
    } else {
        let poses: Vec<Pose> = scenes
            .iter()
            .flat_map(|s| plan_waypoints(exact, s, k))
            .collect();
        solver.solve_all(&poses)?
    };
    let dof = exact.chain().dof();
    if let Some(s) = sols.iter().find(|s| s.joints.len() != dof) {
        return Err(Error::Invalid(format!(
            "solver `{}` answers {} joints; the robot has {dof}",
            solver.name(),
            s.joints.len()
        )));
    }
    Ok(sols.chunks(k).map(|c| c.to_vec()).collect())
}

/// Runs one episode. Never panics: a panic inside the physics engine is caught and reported as a
/// diverged scene.
pub fn run_episode(
    template: &ArmTemplate,
    exact: &ExactIk,
    scene: &Scene,
    solutions: &[IkSolution],
    cfg: &SimConfig,
    trace: Option<&mut Trace>,
) -> Result<SceneResult> {
    let mut local = Trace::default();
    let want_trace = trace.is_some();
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut episode = Episode::new(template, exact, scene, solutions, cfg)?;
        let finish = episode.run(want_trace.then_some(&mut local));
        Ok(episode.result(finish))
    }));
    if let Some(t) = trace {
        *t = local;
    }
    match r {
        Ok(r) => r,
        Err(_) => Ok(diverged_result(
            exact.chain(),
            scene,
            solutions,
            scene_unreachable_waypoints(exact, scene, cfg.waypoints),
            cfg.executor.kind,
        )),
    }
}

/// FK of the last waypoint's solution (the solver's answer for the target) vs the target (mm).
fn ik_error_mm(chain: &ArmChain, scene: &Scene, solutions: &[IkSolution]) -> f64 {
    solutions.last().map_or(f64::NAN, |s| {
        (chain.fk(&s.joints).position - scene.target.position).norm() * 1000.0
    })
}

/// Waypoints whose solution the solver did not report as `Ok`.
fn ik_failures(solutions: &[IkSolution]) -> usize {
    solutions
        .iter()
        .filter(|s| s.status != IkStatus::Ok)
        .count()
}

fn diverged_result(
    chain: &ArmChain,
    scene: &Scene,
    solutions: &[IkSolution],
    unreachable_waypoints: usize,
    executor: Executor,
) -> SceneResult {
    SceneResult {
        diverged: true,
        end: EndReason::Diverged,
        sim_time: 0.0,
        steps: 0,
        n_obstacles: scene.obstacles.len(),
        ik_failures: ik_failures(solutions),
        unreachable_waypoints,
        final_error_mm: f64::NAN,
        final_orientation_error_deg: f64::NAN,
        ik_error_mm: ik_error_mm(chain, scene, solutions),
        time_to_5mm: None,
        within_5mm_since: None,
        settle_time: None,
        ee_path_length: f64::NAN,
        jerk_rms: f64::NAN,
        joint_limit_hits: 0,
        contact_onsets: 0,
        contact_pairs: 0,
        first_contact_time: None,
        contact_time: 0.0,
        max_penetration_mm: 0.0,
        max_contact_force: 0.0,
        self_contact_onsets: 0,
        self_contact_time: 0.0,
        min_clearance_mm: f64::NAN,
        min_clearance_time: f64::NAN,
        critical_link: String::new(),
        critical_obstacle: None,
        executor,
        execution: ExecutionStats::default(),
    }
}

/// One episode's world, meters and executor while its steps run.
struct Episode<'a> {
    template: &'a ArmTemplate,
    exact: &'a ExactIk,
    chain: &'a ArmChain,
    scene: &'a Scene,
    solutions: &'a [IkSolution],
    cfg: &'a SimConfig,
    world: SimWorld,
    events: EventCollector,
    contacts: ContactMeter,
    clearance: ClearanceMeter,
    task: TaskMeter,
    observation: Observation,
    commander: Commander,
}

/// How the step loop ended.
struct Finish {
    end: EndReason,
    steps: usize,
    /// Joint positions after the last step that did not diverge.
    q: Joints,
    /// When the final stretch of rest on the goal began.
    settle_time: Option<f64>,
}

/// Consecutive steps at rest on the goal once every set-point has been issued; `hold_steps` of
/// them settle the episode.
struct Settling {
    hold_steps: usize,
    settled_for: usize,
    since: Option<f64>,
}

impl Settling {
    /// Counts a step at `t` with the arm at rest or not; true once it has rested long enough.
    fn settled(&mut self, at_rest: bool, t: f64) -> bool {
        if at_rest {
            self.settled_for += 1;
            if self.settled_for == 1 {
                self.since = Some(t);
            }
            self.settled_for >= self.hold_steps
        } else {
            self.settled_for = 0;
            self.since = None;
            false
        }
    }
}

impl<'a> Episode<'a> {
    fn new(
        template: &'a ArmTemplate,
        exact: &'a ExactIk,
        scene: &'a Scene,
        solutions: &'a [IkSolution],
        cfg: &'a SimConfig,
    ) -> Result<Self> {
        let chain = exact.chain();
        let world = SimWorld::build(template, scene, cfg.dt)?;
        let events = EventCollector::default();
        let contacts = ContactMeter::new(&world);
        let clearance = ClearanceMeter::new(&world);
        let task = TaskMeter::new(scene.target.position);
        let targets: Vec<Joints> = solutions.iter().map(|s| chain.clamp(&s.joints)).collect();
        let mut observation = Observation::new(scene);
        observation.sense(scene, 0.0, cfg.dt);
        let commander = Commander::new(
            &cfg.executor,
            EpisodeSetup {
                chain,
                exact,
                scene,
                targets,
                timeout: cfg.timeout,
                servo: &cfg.servo,
                observation: &observation,
            },
        )?;
        Ok(Episode {
            template,
            exact,
            chain,
            scene,
            solutions,
            cfg,
            world,
            events,
            contacts,
            clearance,
            task,
            observation,
            commander,
        })
    }

    /// Steps until the arm settles on the goal, the simulation diverges or the timeout.
    fn run(&mut self, mut trace: Option<&mut Trace>) -> Finish {
        let dt = self.cfg.dt;
        let max_steps = (self.cfg.timeout / dt).ceil() as usize;
        let mut settling = Settling {
            hold_steps: (self.cfg.servo.settle_hold / dt).ceil().max(1.0) as usize,
            settled_for: 0,
            since: None,
        };
        let (mut q, _) = self.world.joint_state();
        let mut end = EndReason::Timeout;
        let mut steps = 0;
        if let Some(t) = trace.as_deref_mut() {
            t.record_step(0.0, q, false);
            t.record_plan(0.0, self.commander.current_path());
        }
        for step in 1..=max_steps {
            let t = step as f64 * dt;
            let state = self.advance(&q, t);
            steps = step;
            let Some((qn, v)) = state else {
                end = EndReason::Diverged;
                break;
            };
            q = qn;
            self.measure(&q, t);
            if let Some(tr) = trace.as_deref_mut() {
                tr.record_step(t, q, self.commander.filter_active());
                // A replan in this step's update was made seeing the obstacles at t − dt.
                tr.record_plan(t - dt, self.commander.current_path());
            }
            if self.commander.finished() && settling.settled(self.at_rest(&q, &v), t) {
                end = EndReason::Settled;
                break;
            }
        }
        Finish {
            end,
            steps,
            q,
            settle_time: settling.since,
        }
    }

    /// Senses, commands and steps the world to time `t` from joints `q`: the new joint positions
    /// and velocities, or `None` if the simulation blew up.
    fn advance(&mut self, q: &Joints, t: f64) -> Option<(Joints, Joints)> {
        let (cfg, dt) = (self.cfg, self.cfg.dt);
        // The executor senses the obstacles where the world placed them, never ahead.
        if cfg.executor.kind != Executor::Direct {
            self.observation.sense(self.scene, t - dt, dt);
        }
        let (sp, sv) = self.commander.update(q, &self.observation, dt, &cfg.servo);
        self.world.command(&sp, &sv, &cfg.servo);
        self.world.place_obstacles(self.scene, t);
        self.world.step(&self.events);
        let (qn, v) = self.world.joint_state();
        let finite = qn.iter().chain(v.iter()).all(|x| x.is_finite());
        if !finite
            || v.iter().any(|x| x.abs() > cfg.runaway_velocity)
            || !body_positions_finite(&self.world)
        {
            return None;
        }
        Some((qn, v))
    }

    /// Feeds the step that ended at `t` with joints `q` to the meters.
    fn measure(&mut self, q: &Joints, t: f64) {
        let dt = self.cfg.dt;
        self.contacts.after_step(&self.world, &self.events, t, dt);
        let c = self.clearance.measure(&self.world);
        self.clearance.record(c, t);
        let ee = self.chain.fk(q).position;
        self.task
            .record(t, dt, q, &ee, &self.chain.lower, &self.chain.upper);
    }

    /// Joints `q` within the settle tolerance of the goal and velocities `v` below the settle
    /// velocity.
    fn at_rest(&self, q: &Joints, v: &Joints) -> bool {
        let servo = &self.cfg.servo;
        let last = self.commander.goal();
        let near = (0..q.len()).all(|k| (q[k] - last[k]).abs() <= servo.settle_tolerance);
        let slow = v.iter().all(|x| x.abs() <= servo.settle_velocity);
        near && slow
    }

    fn result(&self, finish: Finish) -> SceneResult {
        let (chain, scene, cfg) = (self.chain, self.scene, self.cfg);
        let (contacts, clearance, task) = (&self.contacts, &self.clearance, &self.task);
        let Finish {
            end,
            steps,
            q,
            settle_time,
        } = finish;
        let diverged = end == EndReason::Diverged;
        let final_pose = chain.fk(&q);
        let (pe, oe) = final_pose.error_to(&scene.target);
        let mm = |x: f64| x * 1000.0;
        SceneResult {
            diverged,
            end,
            sim_time: steps as f64 * cfg.dt,
            steps,
            n_obstacles: scene.obstacles.len(),
            ik_failures: ik_failures(self.solutions),
            unreachable_waypoints: scene_unreachable_waypoints(self.exact, scene, cfg.waypoints),
            final_error_mm: if diverged { f64::NAN } else { mm(pe) },
            final_orientation_error_deg: if diverged { f64::NAN } else { oe.to_degrees() },
            ik_error_mm: ik_error_mm(chain, scene, self.solutions),
            time_to_5mm: task.time_to_5mm,
            within_5mm_since: if diverged {
                None
            } else {
                task.within_5mm_since
            },
            settle_time: if end == EndReason::Settled {
                settle_time
            } else {
                None
            },
            ee_path_length: task.path_length,
            jerk_rms: task.jerk_rms(),
            joint_limit_hits: task.limit_hits,
            contact_onsets: contacts.onsets,
            contact_pairs: contacts.distinct_pairs.len(),
            first_contact_time: contacts.first_contact_time,
            contact_time: contacts.contact_time,
            max_penetration_mm: mm(contacts.max_penetration),
            max_contact_force: contacts.max_force,
            self_contact_onsets: contacts.self_onsets,
            self_contact_time: contacts.self_contact_time,
            min_clearance_mm: if clearance.min.is_finite() {
                mm(clearance.min)
            } else {
                f64::NAN
            },
            min_clearance_time: clearance.min_time,
            critical_link: clearance
                .critical_link
                .map(|l| self.template.link_names[l].clone())
                .unwrap_or_default(),
            critical_obstacle: clearance.critical_obstacle,
            executor: cfg.executor.kind,
            execution: self.commander.stats(),
        }
    }
}

/// Simulates scenes in parallel on `pool`; results in scene order whatever the thread count.
pub fn run_scenes(
    template: &ArmTemplate,
    exact: &ExactIk,
    scenes: &[Scene],
    solutions: &[Vec<IkSolution>],
    cfg: &SimConfig,
    pool: &rayon::ThreadPool,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<SceneResult>> {
    pool.install(|| {
        scenes
            .par_iter()
            .zip(solutions.par_iter())
            .map(|(s, sol)| {
                let r = run_episode(template, exact, s, sol, cfg, None);
                on_done();
                r
            })
            .collect()
    })
}

pub fn ee_positions(chain: &ArmChain, trace: &Trace) -> Vec<Vector3<f64>> {
    trace.joints.iter().map(|q| chain.fk(q).position).collect()
}
