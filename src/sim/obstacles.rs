//! Moving the obstacles along their scripts — obstacles that yield to the arm.
//!
//! Obstacles are kinematic bodies: nothing the arm does can slow them, so a script that drives an
//! obstacle into the arm (or two closing-passage walls onto a finger) would press it in with
//! unbounded force, and an obstacle that appears where a link already is would start tens of mm
//! deep. Neither is physical: a real obstacle that meets the arm is stopped by it (a person, a
//! cart, a falling part — none is an infinitely strong piston). So:
//! - an obstacle touching the arm (deepest manifold point at distance ≤ 0) holds still: its script
//!   time stops while the contact lasts and resumes where it left off once the contact clears;
//! - an obstacle about to appear where it would overlap the arm waits until its spot is free; each
//!   postponed appearance is recorded, and the contact meter counts it as a contact onset (the
//!   obstacle met the arm), so `collided` stays true for the episode.
//!
//! The first touch is a contact either way, so collisions count the same as for an unyielding
//! obstacle; after it, penetration depth and contact force measure the servos pressing against
//! the obstacle, as in the static suite. The certificate checks the scripted motion against a
//! collision-free path, on which no obstacle is ever held.
use crate::sim::arm::{parking, SimWorld};
use crate::sim::convert::vec_to_rapier;
use crate::sim::scenes::scene::Scene;
use rapier3d::parry::query;
use rapier3d::prelude::*;

impl SimWorld {
    /// Moves every obstacle to its script position at time `t` (the end of the coming step),
    /// holding those in contact with the arm and postponing appearances the arm blocks.
    pub fn place_obstacles(&mut self, scene: &Scene, t: f64) {
        let elapsed = (t - self.obstacles_placed_at).max(0.0);
        self.obstacles_placed_at = t;
        for i in 0..self.obstacles.len().min(scene.obstacles.len()) {
            let touching = self.obstacles[i].present && self.obstacle_touches_arm(i);
            if touching {
                self.obstacles[i].held += elapsed;
            }
            let script_time = t - self.obstacles[i].held;
            let p = scene.obstacles[i].position(script_time);
            let ob = &self.obstacles[i];
            let (body_h, collider_h, present) = (ob.body, ob.collider, ob.present);
            match p {
                Some(_) if touching => {
                    // Holding still: the next kinematic pose is the current one (zero velocity).
                    if let Some(body) = self.bodies.get_mut(body_h) {
                        let here = *body.position();
                        body.set_next_kinematic_position(here);
                    }
                }
                Some(p) if present => {
                    if let Some(body) = self.bodies.get_mut(body_h) {
                        body.set_next_kinematic_translation(vec_to_rapier(&p));
                    }
                }
                Some(p) => {
                    let pose = Pose::from_translation(vec_to_rapier(&p));
                    if self.overlaps_arm(collider_h, &pose) {
                        self.obstacles[i].blocked_appearances += 1;
                        continue;
                    }
                    // Appearing: teleport (no sweep from the parking spot), then enable collisions.
                    if let Some(body) = self.bodies.get_mut(body_h) {
                        body.set_position(pose, true);
                        body.set_next_kinematic_position(pose);
                    }
                    if let Some(c) = self.colliders.get_mut(collider_h) {
                        c.set_enabled(true);
                    }
                    self.obstacles[i].present = true;
                }
                None => {
                    if let Some(body) = self.bodies.get_mut(body_h) {
                        body.set_next_kinematic_translation(vec_to_rapier(&parking(i)));
                    }
                }
            }
        }
    }

    /// Whether obstacle `i` touches any arm link now (deepest contact point at distance ≤ 0).
    pub fn obstacle_touches_arm(&self, i: usize) -> bool {
        let Some(ob) = self.obstacles.get(i) else {
            return false;
        };
        self.narrow_phase
            .contact_pairs_with(ob.collider)
            .filter(|pair| {
                let other = if pair.collider1 == ob.collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                !self.obstacles.iter().any(|o| o.collider == other)
            })
            .any(|pair| {
                pair.find_deepest_contact()
                    .is_some_and(|(_, contact)| contact.dist <= 0.0)
            })
    }

    /// Whether the obstacle collider `h`, placed at `pose`, would intersect any arm link.
    fn overlaps_arm(&self, h: ColliderHandle, pose: &Pose) -> bool {
        let Some(shape) = self.colliders.get(h).map(|c| c.shared_shape().clone()) else {
            return false;
        };
        self.owners
            .iter()
            .filter(|(_, o)| matches!(o, crate::sim::arm::Owner::Link(_)))
            .filter_map(|(lh, _)| self.colliders.get(*lh))
            .any(|link| {
                query::intersection_test(pose, shape.as_ref(), link.position(), link.shape())
                    .is_ok_and(|hit| hit.intersecting)
            })
    }

    /// Postponed appearances so far, summed over the obstacles.
    pub fn blocked_appearances(&self) -> usize {
        self.obstacles.iter().map(|o| o.blocked_appearances).sum()
    }
}
