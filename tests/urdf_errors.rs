//! Malformed robot descriptions are rejected with a message naming the file and the element.
use iknet_bench::robot::urdf_loader::parse_urdf;
use std::path::Path;

const GOOD: &str = r#"<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;

fn err(text: &str) -> String {
    parse_urdf(text, Path::new("bad.urdf"))
        .unwrap_err()
        .to_string()
}

#[test]
fn good_file_parses() {
    let m = parse_urdf(GOOD, Path::new("good.urdf")).unwrap();
    assert_eq!(m.links.len(), 2);
    assert_eq!(m.joints[0].origin.translation.z, 0.1);
}

#[test]
fn missing_link_is_named() {
    let e = err(&GOOD.replace(r#"<child link="b"/>"#, r#"<child link="nope"/>"#));
    assert!(
        e.contains("bad.urdf") && e.contains("joint `j`") && e.contains("`nope` does not exist"),
        "{e}"
    );
}

#[test]
fn cycle_is_detected() {
    let text = GOOD.replace(
        "</robot>",
        r#"<joint name="back" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#,
    );
    let e = err(&text);
    assert!(e.contains("cycle"), "{e}");
}

#[test]
fn bad_number_is_reported() {
    let e = err(&GOOD.replace(r#"xyz="0 0 0.1""#, r#"xyz="0 zero 0.1""#));
    assert!(e.contains("bad.urdf") && e.contains("malformed"), "{e}");
    let e = err(&GOOD.replace(r#"lower="-1""#, r#"lower="2""#));
    assert!(e.contains("joint `j`") && e.contains("lower"), "{e}");
}

#[test]
fn unknown_joint_type_is_named() {
    let e = err(&GOOD.replace(r#"type="revolute""#, r#"type="telescopic""#));
    assert!(e.contains("joint `j`") && e.contains("telescopic"), "{e}");
}

#[test]
fn not_xml_is_reported() {
    let e = err("this is not a robot");
    assert!(e.contains("bad.urdf"), "{e}");
}
