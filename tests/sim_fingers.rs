//! The rigid finger model (fingers welded to link5 at the open position) puts every finger
//! collider exactly where the sprung model (prismatic DOFs held open) has it, with the same owner.
mod common;

use iknet_bench::sim::arm::Owner;
use iknet_bench::sim::{FingerModel, SimContext, SimWorld};

fn world(fingers: FingerModel, q: [f64; 4]) -> (SimContext, SimWorld) {
    let mut ctx = SimContext::load(None).unwrap();
    ctx.config.engine.fingers = fingers;
    ctx.reload_template().unwrap();
    let scene = common::obstacle_free_scene(q);
    let w = SimWorld::build(&ctx.template, &scene, ctx.config.dt).unwrap();
    (ctx, w)
}

#[test]
fn welded_fingers_match_the_sprung_model() {
    for q in [
        [0.0, 0.0, 0.0, 0.0],
        [0.7, -1.0, 0.3, 1.2],
        [-1.5, 0.5, 0.5, -0.9],
    ] {
        let (ctx, rigid) = world(FingerModel::Rigid, q);
        let (_, sprung) = world(FingerModel::Sprung, q);
        let (mr, _) = rigid.multibody_joints.get(rigid.arm_joints[0]).unwrap();
        let (ms, _) = sprung.multibody_joints.get(sprung.arm_joints[0]).unwrap();
        assert_eq!((mr.ndofs(), ms.ndofs()), (4, 6));
        let poses = |w: &SimWorld| {
            let mut v: Vec<(Owner, [f32; 7])> = w
                .owners
                .iter()
                .map(|&(h, o)| {
                    // Collider poses sync on the next step; compose body pose and offset instead.
                    let c = &w.colliders[h];
                    let body = w.bodies[c.parent().unwrap()].position();
                    let p = *body * *c.position_wrt_parent().unwrap();
                    let (t, r) = (p.translation, p.rotation);
                    (o, [t.x, t.y, t.z, r.x, r.y, r.z, r.w])
                })
                .collect();
            v.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.partial_cmp(&b.1).unwrap()));
            v
        };
        let (a, b) = (poses(&rigid), poses(&sprung));
        assert_eq!(a.len(), b.len());
        for ((oa, pa), (ob, pb)) in a.iter().zip(&b) {
            assert_eq!(oa, ob);
            let d = pa
                .iter()
                .zip(pb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f32::max);
            assert!(d < 1e-5, "{q:?} {oa:?}: {pa:?} vs {pb:?}");
        }
        let fingers = a
            .iter()
            .filter(|(o, _)| matches!(o, Owner::Link(l) if ctx.template.link_names[*l].starts_with("gripper")))
            .count();
        assert_eq!(fingers, 4);
    }
}
