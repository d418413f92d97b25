//! Writes `robots/<name>/<name>.srdf` for the shipped arms that have reference meshes: MoveIt's
//! setup-assistant rule, computed here on the reference collision meshes rather than copied. A pair of links is disabled when it is adjacent (joined by a joint through
//! links without geometry), in collision at the zero configuration (clamped into the limits:
//! `Default`), in collision in every sample (`Always`), or in none of `SAMPLES` seeded uniform
//! configurations above the table (`Never`; a configuration counts when every moving link's mesh
//! stays above the base plane z = 0, since below it the arm hits the table first). Our box
//! geometry encloses the meshes, so a pair the meshes never bring into contact only collides as
//! an artefact of the boxes.
//!
//!
//! One exception, [`VENDOR_PHANTOMS`]: pairs the arm's vendor SRDF disables that our enclosing
//! boxes bring into contact far more often than the meshes do (the UR5's forearm against wrist 2
//! and wrist 3: the boxes' corners reach around the wrist housings). They are disabled with
//! reason `Vendor`; the counts this example prints say how often the meshes touch.
//!
//! Run: `cargo run --release --example write_srdf [ROBOT…]` (needs the shared reference
//! folder; all three arms without arguments).
use iknet_bench::kinematics::{ArmChain, Joints, SideJoints, ToolFrame};
use iknet_bench::robot::mesh::mesh_in_link_frame;
use iknet_bench::robot::srdf::self_collision_pairs;
use iknet_bench::robot::{load_urdf, registry};
use iknet_bench::sim::distance::{intersects, Shape};
use iknet_bench::util::reference::reference_dir;
use rand::{Rng, SeedableRng};
use std::fmt::Write;

const SAMPLES: usize = 10_000;

/// (robot, link, link) pairs disabled as the vendor's SRDF (ROS-Industrial's UR5 MoveIt
/// configuration, `ur5.srdf` of the shared reference) disables them: within 6.9 mm (the UR5's
/// start margin) in 87% of start-like configurations with our boxes, 8.5% with the meshes.
const VENDOR_PHANTOMS: [(&str, &str, &str); 2] = [
    ("ur5", "forearm_link", "wrist_2_link"),
    ("ur5", "forearm_link", "wrist_3_link"),
];

/// Whether every link that moves (attached after a joint) stays above the base plane z = 0.
pub fn above_table(chain: &ArmChain, meshes: &[Vec<Shape>], q: &Joints) -> bool {
    let frames = chain.link_frames(q);
    chain
        .links
        .iter()
        .zip(meshes)
        .zip(&frames)
        .all(|((link, shapes), f)| {
            link.attached_after == 0 || shapes.iter().all(|s| s.lowest_z(f) >= 0.0)
        })
}

fn main() -> iknet_bench::Result<()> {
    let asked: Vec<String> = std::env::args().skip(1).collect();
    for name in ["so101", "ur5", "panda"] {
        if !asked.is_empty() && !asked.iter().any(|a| a == name) {
            continue;
        }
        let shipped = registry::shipped(name).expect("a shipped robot");
        let reference = load_urdf(&reference_dir().join(shipped.reference_urdf))?;
        let tool = ToolFrame::Link(shipped.tool_link.into());
        let chain = ArmChain::new(&reference, &tool, SideJoints { opening: 0.0 })?;
        // Per chain link, its meshes in the link frame.
        let mut hulls: Vec<Vec<Shape>> = Vec::new();
        for link in &chain.links {
            let mut shapes = Vec::new();
            for c in &reference.links[link.link].collisions {
                if let Some(mesh) = mesh_in_link_frame(c) {
                    shapes.extend(Shape::trimesh(&mesh?));
                }
            }
            hulls.push(shapes);
        }
        let model_links: Vec<usize> = chain.links.iter().map(|l| l.link).collect();
        let (pairs, _) = self_collision_pairs(&reference, &model_links, None)?;
        let index = |m: usize| chain.links.iter().position(|l| l.link == m).unwrap();
        let pairs: Vec<(usize, usize)> = pairs.iter().map(|&(a, b)| (index(a), index(b))).collect();
        let collide = |q: &Joints, (a, b): (usize, usize)| {
            let frames = chain.link_frames(q);
            hulls[a].iter().any(|sa| {
                hulls[b]
                    .iter()
                    .any(|sb| intersects(&frames[a], sa, &frames[b], sb))
            })
        };
        let zero = chain.clamp(&chain.zeros());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut counts = vec![0usize; pairs.len()];
        let mut drawn = 0;
        for _ in 0..SAMPLES {
            let q = loop {
                drawn += 1;
                let q = Joints::from_fn(chain.dof(), |k| {
                    rng.random_range(chain.lower[k]..=chain.upper[k])
                });
                if above_table(&chain, &hulls, &q) {
                    break q;
                }
            };
            for (c, &p) in counts.iter_mut().zip(&pairs) {
                *c += collide(&q, p) as usize;
            }
        }
        let mut out = String::new();
        writeln!(out, "<?xml version=\"1.0\"?>").unwrap();
        writeln!(
            out,
            "<!-- Written by examples/write_srdf.rs: self-collision pairs of {name}, from its reference meshes over {SAMPLES} seeded configurations (see the example). -->"
        )
        .unwrap();
        writeln!(out, "<robot name=\"{name}\">").unwrap();
        let link_name = |i: usize| &chain.links[i].name;
        let all: Vec<(usize, usize)> = (0..chain.links.len())
            .flat_map(|a| (a + 1..chain.links.len()).map(move |b| (a, b)))
            .collect();
        let (mut checked, mut disabled) = (0, 0);
        let phantom = |a: usize, b: usize| {
            VENDOR_PHANTOMS
                .iter()
                .any(|&(r, x, y)| r == name && x == link_name(a) && y == link_name(b))
        };
        for (a, b) in all {
            let pair = pairs.iter().position(|&p| p == (a, b));
            let reason = match pair {
                None => Some("Adjacent"),
                Some(_) if collide(&zero, (a, b)) => Some("Default"),
                Some(i) if counts[i] == SAMPLES => Some("Always"),
                Some(i) if counts[i] == 0 => Some("Never"),
                Some(_) if phantom(a, b) => Some("Vendor"),
                Some(_) => None,
            };
            if let Some(i) = pair {
                if counts[i] > 0 && counts[i] < SAMPLES {
                    println!(
                        "{name}: {} x {}: meshes in contact in {} of {SAMPLES} samples{}",
                        link_name(a),
                        link_name(b),
                        counts[i],
                        reason.map_or(String::new(), |r| format!(" (disabled: {r})"))
                    );
                }
            }
            match reason {
                Some(r) => {
                    disabled += 1;
                    writeln!(
                        out,
                        "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{r}\"/>",
                        link_name(a),
                        link_name(b)
                    )
                    .unwrap()
                }
                None => checked += 1,
            }
        }
        writeln!(out, "</robot>").unwrap();
        let path = registry::robots_dir()
            .join(shipped.urdf)
            .with_extension("srdf");
        std::fs::write(&path, out).map_err(|e| iknet_bench::Error::io(&path, e))?;
        println!(
            "{}: {disabled} pairs disabled, {checked} checked ({SAMPLES} of {drawn} draws above the table)",
            path.display()
        );
    }
    Ok(())
}
