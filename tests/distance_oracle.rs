//! The crate's one distance routine (`sim::distance`) against an independent oracle
//! (`common/distance_oracle.rs`: closed forms, feature enumeration and separating axes in f64, no
//! GJK): random pairs of every shape combination the harness uses, and the goal clearances that
//! the certificates claim.
#[path = "common/distance_oracle.rs"]
mod oracle;
use iknet_bench::robot::Geometry;
use iknet_bench::sim::distance::{proximity, signed_distance, Shape};
use iknet_bench::sim::{ObstacleShape, SimContext, Suite};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use oracle::OracleShape;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The bound on |ours − oracle| (m).
const MAX_ERROR: f64 = 1e-5;
const PAIRS_PER_COMBINATION: u64 = 100_000;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Box,
    Sphere,
    Capsule,
}

fn shapes(kind: Kind, rng: &mut ChaCha8Rng) -> (Shape, OracleShape) {
    let mut len = || rng.random_range(0.0025..0.075);
    match kind {
        Kind::Box => {
            let half = Vector3::new(len(), len(), len());
            (Shape::cuboid(half), OracleShape::Box { half })
        }
        Kind::Sphere => {
            let radius = len();
            (Shape::ball(radius), OracleShape::Sphere { radius })
        }
        Kind::Capsule => {
            let (half_height, radius) = (len(), len() / 2.0);
            (
                Shape::capsule_z(half_height, radius),
                OracleShape::Capsule {
                    half_height,
                    radius,
                },
            )
        }
    }
}

fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    let angle = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    UnitQuaternion::from_scaled_axis(axis.normalize() * angle)
}

/// Shape 2's orientation relative to shape 1: random, exactly aligned (up to a quarter turn about
/// an axis, so faces or edges meet face-on or edge-on), or within 1e-7..1e-2 rad of that.
fn relative_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let quarter = |rng: &mut ChaCha8Rng| {
        let axis =
            [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()][rng.random_range(0..3)];
        UnitQuaternion::from_axis_angle(
            &axis,
            rng.random_range(0..4) as f64 * 0.5 * std::f64::consts::PI,
        )
    };
    match rng.random_range(0..4) {
        0 | 1 => random_rotation(rng),
        2 => quarter(rng),
        _ => {
            let tilt = 10f64.powf(rng.random_range(-7.0..-2.0));
            let axis = random_rotation(rng) * Vector3::x_axis();
            quarter(rng) * UnitQuaternion::from_axis_angle(&axis, tilt)
        }
    }
}

/// A random pair: shape 2 along a random direction from shape 1, either anywhere from deep
/// overlap to 200 mm apart, or placed (by bisection on the oracle) within ±5 mm of touching.
fn random_pair(
    kinds: (Kind, Kind),
    rng: &mut ChaCha8Rng,
) -> (
    Isometry3<f64>,
    Shape,
    OracleShape,
    Isometry3<f64>,
    Shape,
    OracleShape,
) {
    let (s1, o1) = shapes(kinds.0, rng);
    let (s2, o2) = shapes(kinds.1, rng);
    let r1 = random_rotation(rng);
    let r2 = r1 * relative_rotation(rng);
    let c1 = Vector3::new(
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(0.0..0.4),
    );
    let dir = (random_rotation(rng) * Vector3::x_axis()).into_inner();
    let p1 = Isometry3::from_parts(Translation3::from(c1), r1);
    let at = |t: f64| Isometry3::from_parts(Translation3::from(c1 + dir * t), r2);
    let reach = s1.local_bounding_sphere().1 + s2.local_bounding_sphere().1;
    let t = if rng.random_bool(0.5) {
        rng.random_range(0.0..reach + 0.2)
    } else {
        let target = rng.random_range(-0.005..0.005);
        let (mut lo, mut hi) = (0.0, reach + 0.01);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if oracle::signed_distance(&p1, &o1, &at(mid), &o2) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    (p1, s1, o1, at(t), s2, o2)
}

struct Errors {
    max_error: f64,
    max_error_apart: f64,
    max_asymmetry: f64,
    worst: String,
    penetrating: u64,
}

fn check_combination(kinds: (Kind, Kind), seed: u64) -> Errors {
    let per_pair: Vec<(f64, f64, String, bool)> = (0..PAIRS_PER_COMBINATION)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed * 1_000_003 + i);
            let (p1, s1, o1, p2, s2, o2) = random_pair(kinds, &mut rng);
            let truth = oracle::signed_distance(&p1, &o1, &p2, &o2);
            let ours = signed_distance(&p1, &s1, &p2, &s2);
            let swapped = signed_distance(&p2, &s2, &p1, &s1);
            let error = (ours - truth).abs();
            let what = format!(
                "pair {i}: ours {ours:.9} oracle {truth:.9} ({o1:?} at {p1} / {o2:?} at {p2})"
            );
            (error, (ours - swapped).abs(), what, truth < 0.0)
        })
        .collect();
    let worst = per_pair
        .iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("pairs");
    Errors {
        max_error: worst.0,
        max_error_apart: per_pair
            .iter()
            .filter(|p| !p.3)
            .map(|p| p.0)
            .fold(0.0, f64::max),
        max_asymmetry: per_pair.iter().map(|p| p.1).fold(0.0, f64::max),
        worst: worst.2.clone(),
        penetrating: per_pair.iter().filter(|p| p.3).count() as u64,
    }
}

#[test]
fn every_shape_combination_matches_the_oracle() {
    use Kind::*;
    let combinations = [
        (Box, Box),
        (Box, Sphere),
        (Box, Capsule),
        (Sphere, Sphere),
        (Sphere, Capsule),
        (Capsule, Capsule),
    ];
    for (n, kinds) in combinations.into_iter().enumerate() {
        let e = check_combination(kinds, n as u64 + 1);
        println!(
            "{kinds:?}: {PAIRS_PER_COMBINATION} pairs ({} overlapping), max |ours − oracle| {:.2e} m ({:.2e} m apart), \
             max |d(a,b) − d(b,a)| {:.2e} m",
            e.penetrating, e.max_error, e.max_error_apart, e.max_asymmetry
        );
        assert!(e.max_error <= MAX_ERROR, "{kinds:?}: {}", e.worst);
        assert!(
            e.max_asymmetry <= MAX_ERROR,
            "{kinds:?}: asymmetric by {}",
            e.max_asymmetry
        );
        assert!(
            e.penetrating > PAIRS_PER_COMBINATION / 10,
            "{kinds:?}: too few overlapping pairs"
        );
    }
}

#[test]
fn closed_forms() {
    let at = |x: f64, y: f64, z: f64| Isometry3::translation(x, y, z);
    // sphere–sphere: |c1 − c2| − r1 − r2
    let d = signed_distance(
        &at(0.0, 0.0, 0.0),
        &Shape::ball(0.03),
        &at(0.1, 0.05, -0.02),
        &Shape::ball(0.02),
    );
    let truth = (0.1f64 * 0.1 + 0.05 * 0.05 + 0.02 * 0.02).sqrt() - 0.05;
    assert!((d - truth).abs() < 1e-12, "{d} vs {truth}");
    // sphere–capsule (capsule along z, half-height 0.04): centre to segment − radii
    let cap = Shape::capsule_z(0.04, 0.015);
    for (p, seg_z) in [
        ((0.07, 0.02, 0.01), 0.01),
        ((0.03, -0.05, 0.09), 0.04),
        ((-0.06, 0.0, -0.2), -0.04),
    ] {
        let d = signed_distance(
            &at(p.0, p.1, p.2),
            &Shape::ball(0.02),
            &at(0.0, 0.0, 0.0),
            &cap,
        );
        let truth = (p.0 * p.0 + p.1 * p.1 + (p.2 - seg_z) * (p.2 - seg_z)).sqrt() - 0.035;
        assert!((d - truth).abs() < 1e-12, "{p:?}: {d} vs {truth}");
    }
    // Two boxes edge to edge: unit cubes (half 0.01), the second turned 45° about z and about x,
    // its lower edge 3 mm above the first's top face centre line: distance 3 mm.
    let half = Vector3::new(0.01, 0.01, 0.01);
    let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4);
    let lift = 0.01 + 0.003 + 0.01 * std::f64::consts::SQRT_2;
    let p2 = Isometry3::from_parts(Translation3::new(0.0, 0.0, lift), turned);
    let d = signed_distance(
        &at(0.0, 0.0, 0.0),
        &Shape::cuboid(half),
        &p2,
        &Shape::cuboid(half),
    );
    assert!((d - 0.003).abs() < 1e-12, "{d}");
    // Overlapping face to face by 2 mm: −2 mm, with the normal along the overlap axis.
    let c = proximity(
        &at(0.0, 0.0, 0.0),
        &Shape::cuboid(half),
        &at(0.018, 0.004, 0.0),
        &Shape::cuboid(half),
        0.0,
    )
    .expect("overlapping");
    assert!((c.distance + 0.002).abs() < 1e-9, "{c:?}");
    assert!((c.normal1 - Vector3::x()).norm() < 1e-9, "{c:?}");
}

fn oracle_shape_of_geometry(g: &Geometry) -> OracleShape {
    match g {
        Geometry::Box { size } => OracleShape::Box { half: size / 2.0 },
        other => panic!("the default arm has only boxes, not {other:?}"),
    }
}

fn oracle_shape_of_obstacle(s: &ObstacleShape) -> OracleShape {
    match *s {
        ObstacleShape::Sphere { radius } => OracleShape::Sphere { radius },
        ObstacleShape::Box { half_extents } => OracleShape::Box {
            half: Vector3::from(half_extents),
        },
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => OracleShape::Capsule {
            half_height,
            radius,
        },
    }
}

/// The goal clearance a static scene's certificate should claim, by the oracle: the best IK
/// branch's minimum over every arm shape and obstacle (the obstacles never move).
fn oracle_goal_clearance_mm(ctx: &SimContext, scene: &iknet_bench::sim::Scene) -> f64 {
    let certifier = &ctx.generator.certifier;
    let geometry = &certifier.geometry;
    certifier
        .ik
        .solve_all(&scene.target)
        .iter()
        .map(|q| {
            let poses = geometry.shape_poses(&certifier.chain, q);
            let mut min = f64::INFINITY;
            for (s, p) in geometry.shapes.iter().zip(&poses) {
                for o in &scene.obstacles {
                    let at = Isometry3::translation(o.base.x, o.base.y, o.base.z);
                    let d = oracle::signed_distance(
                        p,
                        &oracle_shape_of_geometry(&s.geometry),
                        &at,
                        &oracle_shape_of_obstacle(&o.shape),
                    );
                    min = min.min(d);
                }
            }
            min * 1000.0
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The certificates of the first 150 static scenes of seed 0 (the ones where parry's box–box
/// distance overstated the goal clearance by up to 10.5 mm, index 78 among them) claim what the
/// oracle computes: equal below the certifier's exact range (50 mm), at least that above it, and
/// never below the 10 mm goal margin.
#[test]
fn static_certificates_claim_the_oracle_goal_clearance() {
    let ctx = SimContext::load(None).unwrap();
    let checked: Vec<(u64, f64, f64)> = (0..150u64)
        .into_par_iter()
        .map(|i| {
            let s = ctx.generator.generate(Suite::Static, 0, i).unwrap();
            (
                i,
                s.certificate.goal_clearance_mm,
                oracle_goal_clearance_mm(&ctx, &s),
            )
        })
        .collect();
    for (i, claimed, truth) in checked {
        assert!(
            truth >= 10.0 - 1e-6,
            "index {i}: oracle goal clearance {truth} mm below the margin"
        );
        if truth < 50.0 {
            assert!(
                (claimed - truth).abs() < 1e-3,
                "index {i}: certificate {claimed} mm, oracle {truth} mm"
            );
        } else {
            assert!(
                claimed >= 50.0 - 1e-3,
                "index {i}: certificate {claimed} mm, oracle {truth} mm"
            );
        }
    }
}

/// The generator's target check uses the obstacles' own closed-form point distance
/// (`ObstacleShape::signed_distance`): it agrees with the oracle (a sphere of radius 0) on random
/// points inside, near and around every obstacle shape.
#[test]
fn obstacle_point_distance_matches_the_oracle() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let centre = Vector3::new(0.1, -0.05, 0.2);
    let at = Isometry3::translation(centre.x, centre.y, centre.z);
    let mut worst: f64 = 0.0;
    for i in 0..30_000 {
        let mut len = || rng.random_range(0.0025..0.075);
        let shape = match i % 3 {
            0 => ObstacleShape::Sphere { radius: len() },
            1 => ObstacleShape::Box {
                half_extents: [len(), len(), len()],
            },
            _ => ObstacleShape::Capsule {
                half_height: len(),
                radius: len(),
            },
        };
        let p = centre
            + Vector3::new(
                rng.random_range(-0.15..0.15),
                rng.random_range(-0.15..0.15),
                rng.random_range(-0.15..0.15),
            );
        let truth = oracle::signed_distance(
            &Isometry3::translation(p.x, p.y, p.z),
            &OracleShape::Sphere { radius: 0.0 },
            &at,
            &oracle_shape_of_obstacle(&shape),
        );
        worst = worst.max((shape.signed_distance(&centre, &p) - truth).abs());
    }
    assert!(worst < 1e-12, "largest deviation {worst} m");
}
