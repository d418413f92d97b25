//! The exact solver's path on the arms beside the OpenManipulator-X: each waypoint's answer is
//! the one nearest the previous (the start for the first), so the path stays on one branch; and
//! what the certificates of those arms promise about that path, recomputed here from the scene
//! alone: self-clearance along a straight path, arrival before the horizon with the servos' lag
//! to spare, and appearing obstacles clear of where the arm may lag.
mod common;
use common::shipped_context;
use iknet_bench::kinematics::{Joints, Pose};
use iknet_bench::sim::geometry::obstacle_shape;
use iknet_bench::sim::runner::plan_waypoints;
use iknet_bench::sim::scenes::generate::LAG_WINDOW;
use iknet_bench::sim::scenes::waypoints::{exact_targets, executor_path, path_at};
use iknet_bench::sim::{SimContext, Stratum, Suite};
use iknet_bench::solvers::IkStatus;

const NEW_ARMS: [&str; 3] = ["so101", "ur5", "panda"];

fn largest_step(start: &Joints, answers: &[Joints]) -> f64 {
    std::iter::once(start)
        .chain(answers)
        .zip(answers)
        .map(|(a, b)| {
            (0..a.len())
                .map(|k| (a[k] - b[k]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn position_error(ctx: &SimContext, q: &Joints, pose: &Pose) -> f64 {
    (ctx.chain.fk(q).position - pose.position).norm()
}

/// Every answer of the path reaches its waypoint, and consecutive answers move little: the
/// largest joint step of a path (median over 20 scenes) stays below 1 rad (measured: so101
/// 0.10, ur5 0.42, panda 0.65) and no larger than with stateless answers (each pose's preferred
/// branch), which jump 4.4 and 4.2 rad on the UR5 and the Panda.
#[test]
fn the_exact_path_stays_on_one_branch() {
    for robot in NEW_ARMS {
        let ctx = shipped_context(robot);
        let (mut following, mut stateless) = (vec![], vec![]);
        for index in 0..20 {
            let scene = ctx.generator.generate(Suite::Static, 0, index).unwrap();
            let waypoints = plan_waypoints(&ctx.exact, &scene, ctx.config.waypoints);
            let path = ctx.exact.solve_path(&scene.start, &waypoints);
            for (s, p) in path.iter().zip(&waypoints) {
                assert_eq!(s.status, IkStatus::Ok, "{robot} scene {index}");
                assert!(position_error(&ctx, &s.joints, p) < 1e-6, "{robot} {index}");
                assert!(ctx.chain.within_limits(&s.joints, 1e-12), "{robot} {index}");
            }
            let answers: Vec<Joints> = path.iter().map(|s| s.joints).collect();
            following.push(largest_step(&scene.start, &answers));
            let own: Vec<Joints> = waypoints
                .iter()
                .map(|p| ctx.exact.solve_one(p).joints)
                .collect();
            stateless.push(largest_step(&scene.start, &own));
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (f, s) = (median(&mut following), median(&mut stateless));
        eprintln!("{robot}: largest joint step, median of 20 paths: following {f:.3} rad, stateless {s:.3} rad");
        assert!(f < 1.0, "{robot}: {f}");
        assert!(f <= s, "{robot}: following {f} > stateless {s}");
    }
}

/// On the UR5 (joints of ±2π) the first answer is, of every closed-form branch with every joint
/// turned by whole turns within its limits, the one nearest the start: brute force over the
/// 3^6 turn combinations of each branch.
#[test]
fn the_ur5_path_starts_at_the_branch_nearest_the_start_by_brute_force() {
    use iknet_bench::solvers::reference::ReferenceIk;
    let ctx = shipped_context("ur5");
    let serial = iknet_bench::kinematics::SerialChain::from_model(
        &ctx.model,
        &iknet_bench::kinematics::ToolFrame::Link("tool0".into()),
        iknet_bench::kinematics::SideJoints { opening: 0.0 },
    )
    .unwrap();
    let reference = ReferenceIk::new(&ctx.model, serial, Default::default());
    let turn = std::f64::consts::TAU;
    for index in 0..10 {
        let scene = ctx.generator.generate(Suite::Static, 0, index).unwrap();
        let first = plan_waypoints(&ctx.exact, &scene, ctx.config.waypoints)[0];
        let mut best = (f64::INFINITY, vec![]);
        for branch in reference.branches(&first) {
            for code in 0..3usize.pow(6) {
                let q: Vec<f64> = (0..6)
                    .map(|k| branch[k] + turn * ((code / 3usize.pow(k as u32)) % 3) as f64 - turn)
                    .collect();
                if !(0..6).all(|k| q[k] >= ctx.chain.lower[k] && q[k] <= ctx.chain.upper[k]) {
                    continue;
                }
                let d = (0..6)
                    .map(|k| (q[k] - scene.start[k]).abs())
                    .fold(0.0, f64::max);
                if d < best.0 {
                    best = (d, q);
                }
            }
        }
        let got = ctx.exact.solve_path(&scene.start, &[first])[0].joints;
        let diff = (0..6)
            .map(|k| (got[k] - best.1[k]).abs())
            .fold(0.0, f64::max);
        assert!(
            diff < 1e-9,
            "scene {index}: {got:?} vs brute force {:?}",
            best.1
        );
    }
}

/// Distance from the arm at `q` to obstacle `o` of `scene` where it is at time `t` (absent: ∞).
fn obstacle_distance(
    ctx: &SimContext,
    scene: &iknet_bench::sim::Scene,
    o: usize,
    q: &Joints,
    t: f64,
) -> f64 {
    let ob = &scene.obstacles[o];
    let Some(at) = ob.position(t) else {
        return f64::INFINITY;
    };
    let shape = obstacle_shape(&ob.shape);
    let pose = nalgebra::Isometry3::translation(at.x, at.y, at.z);
    let poses = ctx.geometry.shape_poses(&ctx.chain, q);
    ctx.geometry
        .shapes
        .iter()
        .zip(&poses)
        .map(|(s, p)| iknet_bench::sim::distance::distance(p, &s.shape, &pose, &shape))
        .fold(f64::INFINITY, f64::min)
}

/// What a `straight` certificate promises on these arms, recomputed: the exact path (from the
/// scene's start) keeps the start's self-clearance margin (3 mm × scale) and arrives
/// 2 × LAG_WINDOW before the horizon; in the dynamic suite every appearing obstacle is clear of
/// the arm, by the path margin, wherever the exact path puts it during the LAG_WINDOW before it
/// appears (the generator's rule for every feasible scene). The OpenManipulator-X keeps its
/// original certificates (no self margin, no slack).
#[test]
fn straight_certificates_keep_the_self_margin_arrival_slack_and_lag_window() {
    let omx = shipped_context("omx");
    assert_eq!(omx.generator.certifier.config.self_margin, None);
    assert_eq!(omx.generator.certifier.config.arrival_slack, 0.0);
    for robot in NEW_ARMS {
        let ctx = shipped_context(robot);
        let scale = ctx.generator.config.scale;
        let cert = &ctx.generator.certifier.config;
        let (mut straight, mut appearing) = (0, 0);
        for suite in [Suite::Static, Suite::Dynamic] {
            for index in 0..15 {
                let scene = ctx.generator.generate(suite, 0, index).unwrap();
                let waypoints = plan_waypoints(&ctx.exact, &scene, cert.waypoints);
                let targets = exact_targets(&ctx.exact, &scene.start, &waypoints);
                let (path, _) =
                    executor_path(scene.start, targets, &cert.servo, cert.dt, cert.horizon);
                for (o, ob) in scene.obstacles.iter().enumerate() {
                    let Some(at) = ob.motion.appears_at() else {
                        continue;
                    };
                    appearing += 1;
                    for i in 0..=10 {
                        let t = (at - LAG_WINDOW * i as f64 / 10.0).max(0.0);
                        let d = obstacle_distance(&ctx, &scene, o, &path_at(&path, t), at);
                        assert!(
                            d >= cert.path_margin,
                            "{robot} {index}: {d} at {t} (appears {at})"
                        );
                    }
                }
                if scene.certificate.stratum != Stratum::Straight {
                    continue;
                }
                straight += 1;
                let arrival = path.last().unwrap().0;
                assert!(
                    arrival <= cert.horizon - 2.0 * LAG_WINDOW,
                    "{robot} {index}: {arrival}"
                );
                for (_, q) in &path {
                    let c = ctx
                        .geometry
                        .self_clearance(&ctx.geometry.shape_poses(&ctx.chain, q));
                    assert!(
                        c >= 0.003 * scale,
                        "{robot} {suite:?} {index}: self-clearance {c}"
                    );
                }
            }
        }
        eprintln!("{robot}: {straight} straight scenes, {appearing} appearing obstacles checked");
    }
}
