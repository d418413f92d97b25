//! Self-collision pairs: every non-adjacent pair without an SRDF (adjacency across links without
//! geometry), the SRDF's disabled pairs removed with one, checked against the vendors' SRDFs.
mod common;
use iknet_bench::robot::srdf::{parse_srdf, self_collision_pairs, PairSource};
use iknet_bench::robot::{load_urdf, RobotModel, SHIPPED};
use std::path::Path;

fn collision_links(model: &RobotModel) -> Vec<usize> {
    (0..model.links.len())
        .filter(|&l| !model.links[l].collisions.is_empty())
        .collect()
}

fn names(model: &RobotModel, pairs: &[(usize, usize)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|&(a, b)| (model.links[a].name.clone(), model.links[b].name.clone()))
        .collect()
}

#[test]
fn without_an_srdf_every_non_adjacent_pair_is_checked() {
    let ur5 = SHIPPED.iter().find(|r| r.name == "ur5").unwrap();
    let model = load_urdf(&ur5.urdf_path()).unwrap();
    let links = collision_links(&model);
    let (pairs, source) = self_collision_pairs(&model, &links, None).unwrap();
    assert_eq!(source, PairSource::NonAdjacent);
    // 7 links with geometry in a chain: 21 pairs, 6 of them adjacent.
    assert_eq!((links.len(), pairs.len()), (7, 15));
    let named = names(&model, &pairs);
    assert!(named.contains(&("base_link".into(), "upper_arm_link".into())));
    assert!(!named.contains(&("base_link".into(), "shoulder_link".into())));
    // Panda: the hand hangs off link7 through link8, which has no geometry: still adjacent.
    let panda = SHIPPED.iter().find(|r| r.name == "panda").unwrap();
    let model = load_urdf(&panda.urdf_path()).unwrap();
    let (pairs, _) = self_collision_pairs(&model, &collision_links(&model), None).unwrap();
    let named = names(&model, &pairs);
    assert!(!named.contains(&("panda_link7".into(), "panda_hand".into())));
    assert!(named.contains(&("panda_link6".into(), "panda_hand".into())));
}

#[test]
fn vendor_srdfs_agree_with_the_adjacency_rule_and_remove_their_pairs() {
    for r in SHIPPED.iter().filter(|r| r.reference_srdf.is_some()) {
        let srdf_rel = r.reference_srdf.unwrap();
        let test = format!("vendor_srdfs_agree_{}", r.name);
        let Some(reference) = common::shared_reference(&test, srdf_rel) else {
            continue;
        };
        let srdf = iknet_bench::robot::srdf::load_srdf(&reference.join(srdf_rel)).unwrap();
        let model = load_urdf(&r.urdf_path()).unwrap();
        let links = collision_links(&model);
        let (without, _) = self_collision_pairs(&model, &links, None).unwrap();
        let (with, source) = self_collision_pairs(&model, &links, Some(&srdf)).unwrap();
        assert!(matches!(source, PairSource::Srdf(_)));
        // Every pair the rule calls adjacent is one the vendor disabled too.
        let all = links.len() * (links.len() - 1) / 2;
        let disabled: Vec<(String, String)> = srdf.disabled.clone();
        let is_disabled = |a: &str, b: &str| {
            disabled
                .iter()
                .any(|(x, y)| (x == a && y == b) || (x == b && y == a))
        };
        let adjacent: Vec<(usize, usize)> = (0..links.len())
            .flat_map(|i| (i + 1..links.len()).map(move |j| (i, j)))
            .map(|(i, j)| (links[i].min(links[j]), links[i].max(links[j])))
            .filter(|p| !without.contains(p))
            .collect();
        for (a, b) in names(&model, &adjacent) {
            assert!(
                is_disabled(&a, &b),
                "{}: adjacent {a}–{b} not disabled by the SRDF",
                r.name
            );
        }
        eprintln!(
            "{}: {} links with geometry, {all} pairs; {} adjacent; SRDF disables {} → {} checked",
            r.name,
            links.len(),
            adjacent.len(),
            srdf.disabled.len(),
            with.len()
        );
        assert!(with.len() < without.len());
        for (a, b) in names(&model, &with) {
            assert!(!is_disabled(&a, &b));
        }
    }
}

#[test]
fn bad_srdfs_are_errors_naming_the_file() {
    let e = parse_srdf(
        "<robot><disable_collisions link1=\"a\"/>",
        Path::new("x.srdf"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("x.srdf") && e.contains("malformed"), "{e}");
    let e = parse_srdf(
        "<robot><disable_collisions link1=\"a\"/></robot>",
        Path::new("x.srdf"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("x.srdf") && e.contains("link2"), "{e}");
    let srdf = parse_srdf(
        "<robot><disable_collisions link1=\"panda_link0\" link2=\"gripper\"/></robot>",
        Path::new("y.srdf"),
    )
    .unwrap();
    let panda = SHIPPED.iter().find(|r| r.name == "panda").unwrap();
    let model = load_urdf(&panda.urdf_path()).unwrap();
    let e = self_collision_pairs(&model, &collision_links(&model), Some(&srdf))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("y.srdf") && e.contains("`gripper`") && e.contains("panda.urdf"),
        "{e}"
    );
}

/// The project's own SRDFs (`cargo run --release --example write_srdf`, MoveIt's rule on the
/// reference meshes) load against the project's URDFs, and where they disagree with the vendors'
/// SRDFs the reference meshes say why: every pair the vendor disables but we check does collide
/// in some configuration, found here by a fresh seeded search on the meshes themselves.
#[test]
fn shipped_srdfs_load_and_their_disagreements_with_the_vendors_are_real_contacts() {
    use iknet_bench::kinematics::{ArmChain, Joints, SideJoints, ToolFrame};
    use iknet_bench::robot::mesh::mesh_in_link_frame;
    use iknet_bench::sim::distance::{intersects, Shape};
    use iknet_bench::sim::geometry::ArmGeometry;
    use rand::{Rng, SeedableRng};
    for robot in SHIPPED.iter().filter(|r| r.name != "omx") {
        let model = load_urdf(&robot.urdf_path()).unwrap();
        let tool = ToolFrame::Link(robot.tool_link.into());
        let chain = ArmChain::new(&model, &tool, SideJoints { opening: 0.0 }).unwrap();
        let geometry = ArmGeometry::new(&model, &chain).unwrap();
        assert!(
            matches!(geometry.pair_source, PairSource::Srdf(_)),
            "{}: no SRDF beside the URDF",
            robot.name
        );
        let Some(srdf) = robot.reference_srdf else {
            continue;
        };
        let Some(dir) = common::shared_reference("shipped_srdfs", srdf) else {
            return;
        };
        let vendor = iknet_bench::robot::srdf::load_srdf(&dir.join(srdf)).unwrap();
        let disabled_by_vendor = |a: &str, b: &str| {
            vendor
                .disabled
                .iter()
                .any(|(x, y)| (x == a && y == b) || (x == b && y == a))
        };
        let ours = geometry.checked_names();
        let disputed: Vec<&(String, String)> = ours
            .iter()
            .filter(|(a, b)| disabled_by_vendor(a, b))
            .collect();
        println!(
            "{}: {} pairs checked, {} of them disabled by the vendor: {disputed:?}",
            robot.name,
            ours.len(),
            disputed.len()
        );
        let reference = load_urdf(&dir.join(robot.reference_urdf)).unwrap();
        let rchain = ArmChain::new(&reference, &tool, SideJoints { opening: 0.0 }).unwrap();
        let meshes = |name: &str| -> (usize, Vec<Shape>) {
            let i = rchain.links.iter().position(|l| l.name == name).unwrap();
            let link = &reference.links[rchain.links[i].link];
            let shapes = link
                .collisions
                .iter()
                .filter_map(mesh_in_link_frame)
                .filter_map(|m| Shape::trimesh(&m.unwrap()))
                .collect();
            (i, shapes)
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        for (a, b) in disputed {
            let ((ia, sa), (ib, sb)) = (meshes(a), meshes(b));
            let witness = (0..20_000).find_map(|_| {
                let q = Joints::from_fn(rchain.dof(), |k| {
                    rng.random_range(rchain.lower[k]..=rchain.upper[k])
                });
                let f = rchain.link_frames(&q);
                let touch = sa
                    .iter()
                    .any(|x| sb.iter().any(|y| intersects(&f[ia], x, &f[ib], y)));
                touch.then_some(q)
            });
            println!("  {a} × {b}: the meshes touch at {witness:?}");
            assert!(witness.is_some(), "{a} × {b} never touch on the meshes");
        }
    }
}

/// A two-link URDF named `robot` (a geometry-less world link, so the loader has a root).
fn two_link_urdf(robot: &str) -> String {
    format!(
        r#"<robot name="{robot}">
  <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="b"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"#
    )
}

fn srdf_naming(robot: &str) -> String {
    format!("<robot name=\"{robot}\"><disable_collisions link1=\"a\" link2=\"b\"/></robot>\n")
}

/// The SRDF beside a URDF: the same stem first, else the folder's only SRDF naming the URDF's
/// robot (`ur5.srdf` beside `ur5_robot.urdf`, as the vendor folder has it); none when two match
/// or the name differs.
#[test]
fn the_srdf_beside_a_urdf_is_found_by_stem_or_by_robot_name() {
    use iknet_bench::robot::srdf::sibling_srdf;
    let dir = std::env::temp_dir().join(format!("iknet_srdf_lookup_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("arm_robot.urdf");
    std::fs::write(&urdf, two_link_urdf("arm")).unwrap();
    let model = load_urdf(&urdf).unwrap();
    assert_eq!(sibling_srdf(&model), None, "no SRDF yet");
    std::fs::write(dir.join("other.srdf"), srdf_naming("other")).unwrap();
    assert_eq!(sibling_srdf(&model), None, "an SRDF of another robot");
    std::fs::write(dir.join("arm.srdf"), srdf_naming("arm")).unwrap();
    assert_eq!(
        sibling_srdf(&model),
        Some(dir.join("arm.srdf")),
        "by robot name"
    );
    std::fs::write(dir.join("arm_copy.srdf"), srdf_naming("arm")).unwrap();
    assert_eq!(sibling_srdf(&model), None, "two SRDFs name the robot");
    std::fs::write(dir.join("arm_robot.srdf"), srdf_naming("whatever")).unwrap();
    assert_eq!(
        sibling_srdf(&model),
        Some(dir.join("arm_robot.srdf")),
        "by stem"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The vendor UR5 folder as a user brings it: its `ur5.srdf` is used.
#[test]
fn the_reference_ur5_urdf_picks_up_its_vendor_srdf() {
    let ur5 = SHIPPED.iter().find(|r| r.name == "ur5").unwrap();
    let test = "the_reference_ur5_urdf_picks_up_its_vendor_srdf";
    let Some(reference) = common::shared_reference(test, ur5.reference_urdf) else {
        return;
    };
    let model = load_urdf(&reference.join(ur5.reference_urdf)).unwrap();
    let found = iknet_bench::robot::srdf::sibling_srdf(&model).expect("ur5.srdf is found");
    assert_eq!(found.file_name().unwrap(), "ur5.srdf");
}
