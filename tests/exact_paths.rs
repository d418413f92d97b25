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

/// Largest joint distance between `joints[i]` at `times[i]` and where `path` is at that time.
fn lag_behind(path: &[(f64, Joints)], times: &[f64], joints: &[Joints]) -> f64 {
    times
        .iter()
        .zip(joints)
        .map(|(t, q)| {
            let p = path_at(path, *t);
            (0..q.len())
                .map(|k| (q[k] - p[k]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Largest joint distance of any recorded configuration from the polyline `plan`.
fn distance_from_polyline(plan: &[Joints], joints: &[Joints]) -> f64 {
    let off_segment = |q: &Joints, a: &Joints, b: &Joints| {
        let n = q.len();
        let l2: f64 = (0..n).map(|k| (b[k] - a[k]).powi(2)).sum();
        let dot: f64 = (0..n).map(|k| (q[k] - a[k]) * (b[k] - a[k])).sum();
        let u = if l2 > 0.0 {
            (dot / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (0..n)
            .map(|k| (q[k] - (a[k] + u * (b[k] - a[k]))).abs())
            .fold(0.0, f64::max)
    };
    joints
        .iter()
        .map(|q| {
            plan.windows(2)
                .map(|w| off_segment(q, &w[0], &w[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The simulated arm is where its certificate and its plans assume it: under `direct`, within
/// 0.12 rad of the set-point path the certificate computed (`executor_path`) at every step of
/// the `straight` scenes among 12 static and 12 dynamic ones (the others may block the arm);
/// under `planned`, within 0.05 rad of its planned joint path
/// (scenes planned once, without self-contact). Without acceleration limits on the set-point,
/// the UR5 left its planned path by up to 0.59 rad (median 0.042) and hit obstacles the plan
/// cleared, and the SO-101 ran 0.9 rad behind its certificate (measured: so101 0.065, ur5 0.049,
/// panda 0.095 rad behind; 0.015, 0.002, 0.003 rad off the plan, over 20 scenes per suite; the
/// SO-101 0.043 since static scene 5, a narrow one, got a plan with more sampling rounds).
#[test]
fn the_simulated_arm_tracks_its_certificate_path_and_its_plans() {
    use iknet_bench::sim::{run_episode, solve_scenes, Executor, Trace};
    for robot in NEW_ARMS {
        let ctx = shipped_context(robot);
        let cert = &ctx.generator.certifier.config;
        let (mut worst_lag, mut worst_off_plan) = (0.0f64, 0.0f64);
        for (suite, index) in (0..12).flat_map(|i| [(Suite::Static, i), (Suite::Dynamic, i)]) {
            let scene = ctx.generator.generate(suite, 0, index).unwrap();
            let waypoints = plan_waypoints(&ctx.exact, &scene, ctx.config.waypoints);
            let targets = exact_targets(&ctx.exact, &scene.start, &waypoints);
            let (path, _) = executor_path(scene.start, targets, &cert.servo, cert.dt, cert.horizon);
            let solutions =
                solve_scenes(&ctx.exact, &ctx.exact, std::slice::from_ref(&scene), 20).unwrap();
            for executor in [Executor::Direct, Executor::Planned] {
                let mut cfg = ctx.config.clone();
                cfg.executor.kind = executor;
                let mut trace = Trace::default();
                let r = run_episode(
                    &ctx.template,
                    &ctx.exact,
                    &scene,
                    &solutions[0],
                    &cfg,
                    Some(&mut trace),
                )
                .unwrap();
                let straight = scene.certificate.stratum == Stratum::Straight;
                if executor == Executor::Direct && straight && r.contact_onsets == 0 {
                    worst_lag = worst_lag.max(lag_behind(&path, &trace.times, &trace.joints));
                } else if suite == Suite::Static
                    && trace.plans.len() == 1
                    && r.self_contact_onsets == 0
                {
                    let off = distance_from_polyline(&trace.plans[0].joints, &trace.joints);
                    worst_off_plan = worst_off_plan.max(off);
                }
            }
        }
        eprintln!("{robot}: behind the certificate's path ≤ {worst_lag:.4} rad, off the plan ≤ {worst_off_plan:.4} rad");
        assert!(
            worst_lag <= 0.12,
            "{robot}: {worst_lag} rad behind the certificate's path"
        );
        assert!(
            worst_off_plan <= 0.05,
            "{robot}: {worst_off_plan} rad off its plan"
        );
    }
}
