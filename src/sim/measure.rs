//! Per-scene measurements: contacts (from rapier's events and contact manifolds), clearance (exact
//! distances of `sim::distance` every step) and task metrics (end-effector error, smoothness, settling).
use crate::kinematics::{Joints, MAX_JOINTS};
use crate::sim::arm::{Owner, SimWorld};
use crate::sim::convert::{iso_from_rapier, vec_from_rapier};
use crate::sim::distance::{signed_distance, Shape};
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Mutex;

/// Collects rapier's events during one step (rapier calls the handler from the stepping thread;
/// the mutexes are uncontended and only satisfy the handler's `Sync` bound).
#[derive(Default)]
pub struct EventCollector {
    collisions: Mutex<Vec<CollisionEvent>>,
    forces: Mutex<Vec<(ColliderHandle, ColliderHandle, f32)>>,
}

impl EventHandler for EventCollector {
    fn handle_collision_event(
        &self,
        _: &RigidBodySet,
        _: &ColliderSet,
        event: CollisionEvent,
        _: Option<&ContactPair>,
    ) {
        if let Ok(mut v) = self.collisions.lock() {
            v.push(event);
        }
    }

    fn handle_contact_force_event(
        &self,
        _: Real,
        _: &RigidBodySet,
        _: &ColliderSet,
        pair: &ContactPair,
        force: Real,
    ) {
        if let Ok(mut v) = self.forces.lock() {
            v.push((pair.collider1, pair.collider2, force));
        }
    }

    fn handle_soft_body_tear_event(&self, _: &SoftBodySet, _: &SoftBodyTearEvent) {}
}

impl EventCollector {
    fn drain(
        &self,
    ) -> (
        Vec<CollisionEvent>,
        Vec<(ColliderHandle, ColliderHandle, f32)>,
    ) {
        let c = self
            .collisions
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        let f = self
            .forces
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        (c, f)
    }
}

fn key(h: ColliderHandle) -> (u32, u32) {
    h.into_raw_parts()
}

/// Contact bookkeeping. Link–obstacle contacts count per (link, obstacle) pair; a link has
/// several colliders, so an onset is the pair going from no touching collider pair to one.
#[derive(Debug, Default, Clone)]
pub struct ContactMeter {
    owner: BTreeMap<(u32, u32), Owner>,
    /// Touching collider pairs (ordered keys for a deterministic iteration order).
    active: BTreeSet<((u32, u32), (u32, u32))>,
    handles: BTreeMap<(u32, u32), ColliderHandle>,
    per_pair: BTreeMap<(Owner, Owner), usize>,
    pub onsets: usize,
    pub distinct_pairs: BTreeSet<(usize, usize)>,
    pub contact_time: f64,
    pub max_penetration: f64,
    pub max_force: f64,
    pub self_onsets: usize,
    pub self_contact_time: f64,
    pub first_contact_time: Option<f64>,
    /// Obstacles whose appearance the arm has blocked so far (each counts as one contact onset).
    blocked: BTreeSet<usize>,
}

fn classify(a: Owner, b: Owner) -> Option<(Owner, Owner, bool)> {
    match (a, b) {
        (Owner::Link(_), Owner::Obstacle(_)) => Some((a, b, false)),
        (Owner::Obstacle(_), Owner::Link(_)) => Some((b, a, false)),
        (Owner::Link(x), Owner::Link(y)) => {
            Some((Owner::Link(x.min(y)), Owner::Link(x.max(y)), true))
        }
        _ => None,
    }
}

impl ContactMeter {
    pub fn new(world: &SimWorld) -> Self {
        let mut m = ContactMeter::default();
        for &(h, o) in &world.owners {
            m.owner.insert(key(h), o);
            m.handles.insert(key(h), h);
        }
        m
    }

    /// Processes one step's events; `t` is the time at the end of the step.
    ///
    /// rapier reports a pair as started as soon as it has speculative contacts (within the
    /// prediction distance, before anything touches). The events say which pairs to inspect;
    /// a pair counts as touching only while its deepest manifold point has distance ≤ 0.
    pub fn after_step(&mut self, world: &SimWorld, events: &EventCollector, t: f64, dt: f64) {
        let (collisions, forces) = events.drain();
        for e in collisions {
            let (h1, h2) = (key(e.collider1()), key(e.collider2()));
            if !self.owner.contains_key(&h1) || !self.owner.contains_key(&h2) {
                continue;
            }
            let pk = (h1.min(h2), h1.max(h2));
            if e.started() {
                self.active.insert(pk);
            } else {
                self.active.remove(&pk);
            }
        }
        let mut now: BTreeMap<(Owner, Owner), bool> = BTreeMap::new();
        // A pair the solver pushed apart this step is touching whatever its manifold distance.
        for (c1, c2, f) in forces {
            let (Some(&o1), Some(&o2)) = (self.owner.get(&key(c1)), self.owner.get(&key(c2)))
            else {
                continue;
            };
            if let Some((a, b, is_self)) = classify(o1, o2) {
                if f > 0.0 {
                    now.insert((a, b), is_self);
                }
                if !is_self {
                    self.max_force = self.max_force.max(f as f64);
                }
            }
        }
        for &(k1, k2) in &self.active {
            let (Some(&o1), Some(&o2)) = (self.owner.get(&k1), self.owner.get(&k2)) else {
                continue;
            };
            let Some((a, b, is_self)) = classify(o1, o2) else {
                continue;
            };
            let (Some(&h1), Some(&h2)) = (self.handles.get(&k1), self.handles.get(&k2)) else {
                continue;
            };
            let depth = world
                .narrow_phase
                .contact_pair(h1, h2)
                .and_then(|p| p.find_deepest_contact().map(|(_, c)| -(c.dist as f64)));
            if let Some(d) = depth.filter(|d| *d >= 0.0) {
                now.insert((a, b), is_self);
                if !is_self {
                    self.max_penetration = self.max_penetration.max(d);
                }
            }
        }
        for (&(a, b), &is_self) in &now {
            if self.per_pair.get(&(a, b)).copied().unwrap_or(0) == 0 {
                if is_self {
                    self.self_onsets += 1;
                } else {
                    self.onsets += 1;
                    self.first_contact_time.get_or_insert(t);
                    if let (Owner::Link(l), Owner::Obstacle(ob)) = (a, b) {
                        self.distinct_pairs.insert((l, ob));
                    }
                }
            }
        }
        // An obstacle that could not appear because a link occupied its spot met the arm: one
        // onset per obstacle, without a penetration (see `sim/obstacles.rs`).
        for (i, ob) in world.obstacles.iter().enumerate() {
            if ob.blocked_appearances > 0 && self.blocked.insert(i) {
                self.onsets += 1;
                self.first_contact_time.get_or_insert(t);
            }
        }
        self.per_pair = now.keys().map(|k| (*k, 1)).collect();
        if now.values().any(|s| !s) {
            self.contact_time += dt;
        }
        if now.values().any(|s| *s) {
            self.self_contact_time += dt;
        }
    }
}

/// Minimum distance between arm link colliders and present obstacles.
#[derive(Debug, Clone)]
pub struct ClearanceMeter {
    /// Per arm collider: its handle, URDF link and f64 shape.
    arm: Vec<(ColliderHandle, usize, Shape)>,
    /// Per obstacle collider: its handle, obstacle index and f64 shape.
    obstacles: Vec<(ColliderHandle, usize, Shape)>,
    pub min: f64,
    pub min_time: f64,
    pub critical_link: Option<usize>,
    pub critical_obstacle: Option<usize>,
    /// Scratch list of candidate pairs (lower bound, arm index, obstacle index).
    candidates: Vec<(f64, usize, usize)>,
    /// Scratch list of present obstacles' bounding spheres (index, centre, radius).
    spheres: Vec<(usize, Vector3<f64>, f64)>,
    /// Scratch poses of this step, per arm collider and per obstacle (`None`: not measured).
    arm_poses: Vec<Option<Isometry3<f64>>>,
    obstacle_poses: Vec<Option<Isometry3<f64>>>,
}

/// One step's minimum: distance (m, negative = penetration depth), link, obstacle.
pub type StepClearance = (f64, usize, usize);

impl ClearanceMeter {
    pub fn new(world: &SimWorld) -> Self {
        let mut arm = Vec::new();
        let mut obstacles = Vec::new();
        for &(h, o) in &world.owners {
            let Some(c) = world.colliders.get(h) else {
                continue;
            };
            let shape = Shape::from_rapier(c.shape());
            match o {
                Owner::Link(l) => arm.push((h, l, shape)),
                Owner::Obstacle(i) => obstacles.push((h, i, shape)),
            }
        }
        ClearanceMeter {
            arm,
            obstacles,
            min: f64::INFINITY,
            min_time: f64::NAN,
            critical_link: None,
            critical_obstacle: None,
            candidates: Vec::new(),
            spheres: Vec::new(),
            arm_poses: Vec::new(),
            obstacle_poses: Vec::new(),
        }
    }

    /// Exact minimum over all (link collider, present obstacle) pairs. Bounding spheres give a
    /// lower bound per pair; pairs are visited in bound order and the scan stops once the bound
    /// exceeds the best exact distance, so the minimum stays exact while far pairs are skipped.
    pub fn measure(&mut self, world: &SimWorld) -> Option<StepClearance> {
        self.candidates.clear();
        self.spheres.clear();
        // Each collider's pose is converted to f64 once per step, for its bound and its distances.
        let pose = |h: &ColliderHandle| {
            world
                .colliders
                .get(*h)
                .map(|c| iso_from_rapier(c.position()))
        };
        self.obstacle_poses.clear();
        for (oi, (h, _, shape)) in self.obstacles.iter().enumerate() {
            let present = world.obstacles.get(oi).is_some_and(|o| o.present);
            let p = if present { pose(h) } else { None };
            if let Some(p) = &p {
                let (centre, radius) = shape.bounding_sphere(p);
                self.spheres.push((oi, centre, radius));
            }
            self.obstacle_poses.push(p);
        }
        if self.spheres.is_empty() {
            return None;
        }
        self.arm_poses.clear();
        for (ai, (h, _, shape)) in self.arm.iter().enumerate() {
            let p = pose(h);
            self.arm_poses.push(p);
            let Some(p) = &p else {
                continue;
            };
            let (centre, radius) = shape.bounding_sphere(p);
            for &(oi, oc, or) in &self.spheres {
                let lb = (centre - oc).norm() - radius - or;
                self.candidates.push((lb, ai, oi));
            }
        }
        // Same result as scanning the pairs in (bound, arm, obstacle) order and stopping once the
        // bound exceeds the best distance, without sorting: a pair is evaluated only if its bound
        // is below the best distance so far, starting from the pair with the smallest bound; ties
        // in distance go to the pair first in that order.
        let order = |a: &(f64, usize, usize), b: &(f64, usize, usize)| {
            a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2))
        };
        let first = *self.candidates.iter().min_by(|a, b| order(a, b))?;
        let mut best = (self.exact(first.1, first.2)?, first);
        for &c in &self.candidates {
            if c == first || c.0 > best.0 {
                continue;
            }
            let Some(d) = self.exact(c.1, c.2) else {
                continue;
            };
            if d < best.0 || (d == best.0 && order(&c, &best.1).is_lt()) {
                best = (d, c);
            }
        }
        let (d, (_, ai, oi)) = best;
        Some((d, self.arm[ai].1, self.obstacles[oi].1))
    }

    /// Distance between arm collider `ai` and obstacle `oi` at this step's poses (negative =
    /// penetration depth).
    fn exact(&self, ai: usize, oi: usize) -> Option<f64> {
        let pa = self.arm_poses.get(ai)?.as_ref()?;
        let po = self.obstacle_poses.get(oi)?.as_ref()?;
        Some(signed_distance(
            pa,
            &self.arm[ai].2,
            po,
            &self.obstacles[oi].2,
        ))
    }

    pub fn record(&mut self, c: Option<StepClearance>, t: f64) {
        if let Some((d, l, o)) = c {
            if d < self.min {
                self.min = d;
                self.min_time = t;
                self.critical_link = Some(l);
                self.critical_obstacle = Some(o);
            }
        }
    }
}

/// End-effector and joint-trajectory metrics.
#[derive(Debug, Clone)]
pub struct TaskMeter {
    target: Vector3<f64>,
    last_ee: Option<Vector3<f64>>,
    history: Vec<Joints>,
    jerk_sq: f64,
    jerk_n: usize,
    at_limit: [bool; MAX_JOINTS],
    pub path_length: f64,
    pub time_to_5mm: Option<f64>,
    /// When the end effector last entered the 5 mm ball around the target (None while outside).
    pub within_5mm_since: Option<f64>,
    pub limit_hits: usize,
}

/// The tightest success radius (m): `success_5mm`, `time_to_success_s`.
pub const SUCCESS_RADIUS_M: f64 = 0.005;

/// A joint counts as at its limit within this distance (rad).
const LIMIT_BAND: f64 = 1e-3;

impl TaskMeter {
    pub fn new(target: Vector3<f64>) -> Self {
        TaskMeter {
            target,
            last_ee: None,
            history: Vec::with_capacity(4),
            jerk_sq: 0.0,
            jerk_n: 0,
            at_limit: [false; MAX_JOINTS],
            path_length: 0.0,
            time_to_5mm: None,
            within_5mm_since: None,
            limit_hits: 0,
        }
    }

    pub fn record(
        &mut self,
        t: f64,
        dt: f64,
        q: &Joints,
        ee: &Vector3<f64>,
        lower: &Joints,
        upper: &Joints,
    ) {
        if let Some(p) = self.last_ee {
            self.path_length += (ee - p).norm();
        }
        self.last_ee = Some(*ee);
        let within = (ee - self.target).norm() <= SUCCESS_RADIUS_M;
        if self.time_to_5mm.is_none() && within {
            self.time_to_5mm = Some(t);
        }
        match (within, self.within_5mm_since) {
            (true, None) => self.within_5mm_since = Some(t),
            (false, Some(_)) => self.within_5mm_since = None,
            _ => {}
        }
        if self.history.len() == 3 {
            let h = &self.history;
            for k in 0..q.len() {
                let j = (q[k] - 3.0 * h[2][k] + 3.0 * h[1][k] - h[0][k]) / (dt * dt * dt);
                self.jerk_sq += j * j;
                self.jerk_n += 1;
            }
            self.history.remove(0);
        }
        self.history.push(*q);
        for k in 0..q.len() {
            let at = q[k] <= lower[k] + LIMIT_BAND || q[k] >= upper[k] - LIMIT_BAND;
            if at && !self.at_limit[k] {
                self.limit_hits += 1;
            }
            self.at_limit[k] = at;
        }
    }

    /// RMS joint jerk (rad/s³) from the third finite difference of the joint positions.
    pub fn jerk_rms(&self) -> f64 {
        if self.jerk_n == 0 {
            0.0
        } else {
            (self.jerk_sq / self.jerk_n as f64).sqrt()
        }
    }
}

pub fn body_positions_finite(world: &SimWorld) -> bool {
    world.bodies.iter().all(|(_, b)| {
        let p = vec_from_rapier(b.translation());
        p.iter().all(|x| x.is_finite())
    })
}
