//! The robots shipped in `robots/<name>/`, and how a `--robot` value names one: a shipped name
//! (or alias) or the path of any URDF a user brings.
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// A robot description shipped with the project.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShippedRobot {
    pub name: &'static str,
    pub aliases: &'static [&'static str],
    /// The project's URDF, relative to `robots/`.
    pub urdf: &'static str,
    /// The link whose pose the IK solves for (the reference URDF's TCP frame).
    pub tool_link: &'static str,
    /// The reference description it was written against, relative to the shared reference
    /// folder (`util::reference::reference_dir`).
    pub reference_urdf: &'static str,
    /// The reference SRDF (self-collision pairs), when the arm's vendor publishes one.
    pub reference_srdf: Option<&'static str>,
}

/// The robot when none is named: the paper's arm.
pub const DEFAULT_ROBOT: &str = "omx";

pub const SHIPPED: [ShippedRobot; 4] = [
    ShippedRobot {
        name: "omx",
        aliases: &["open_manipulator_x"],
        urdf: "open_manipulator_x/open_manipulator_x.urdf",
        tool_link: "end_effector_link",
        reference_urdf: "open_manipulator_x/open_manipulator_x.urdf",
        reference_srdf: None,
    },
    ShippedRobot {
        name: "so101",
        aliases: &[],
        urdf: "so101/so101.urdf",
        tool_link: "gripper_frame_link",
        reference_urdf: "robots/so101/so101.urdf",
        reference_srdf: None,
    },
    ShippedRobot {
        name: "ur5",
        aliases: &[],
        urdf: "ur5/ur5.urdf",
        tool_link: "tool0",
        reference_urdf: "robots/ur5/ur5_robot.urdf",
        reference_srdf: Some("robots/ur5/ur5.srdf"),
    },
    ShippedRobot {
        name: "panda",
        aliases: &["franka_panda"],
        urdf: "panda/panda.urdf",
        tool_link: "panda_hand_tcp",
        reference_urdf: "robots/panda/panda.urdf",
        reference_srdf: Some("robots/panda/panda.srdf"),
    },
];

impl ShippedRobot {
    pub fn urdf_path(&self) -> PathBuf {
        robots_dir().join(self.urdf)
    }
}

/// The project's `robots/` folder.
pub fn robots_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

/// A shipped robot by name or alias.
pub fn shipped(name: &str) -> Option<&'static ShippedRobot> {
    SHIPPED
        .iter()
        .find(|r| r.name == name || r.aliases.contains(&name))
}

/// What a `--robot` value resolves to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotSource {
    /// The shipped robot's name, or the URDF's file stem.
    pub name: String,
    pub urdf: PathBuf,
    /// The tool link: the shipped robot's, else none (the chain's default rule applies).
    pub tool_link: Option<String>,
}

/// `omx | so101 | ur5 | panda` (or an alias), else a path to a URDF file.
pub fn resolve_robot(spec: &str) -> Result<RobotSource> {
    if let Some(r) = shipped(spec) {
        return Ok(RobotSource {
            name: r.name.into(),
            urdf: r.urdf_path(),
            tool_link: Some(r.tool_link.into()),
        });
    }
    let path = Path::new(spec);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
        || path.is_file()
    {
        return Ok(RobotSource {
            name: path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| spec.into()),
            urdf: path.to_path_buf(),
            tool_link: None,
        });
    }
    let names: Vec<&str> = SHIPPED.iter().map(|r| r.name).collect();
    Err(Error::Invalid(format!(
        "--robot `{spec}`: not a shipped robot ({}) nor a .urdf file",
        names.join(", ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_aliases_and_paths_resolve() {
        let omx = resolve_robot("open_manipulator_x").unwrap();
        assert_eq!(omx.name, "omx");
        assert_eq!(omx.urdf, super::super::default_urdf_path());
        assert_eq!(
            resolve_robot("panda").unwrap().tool_link.as_deref(),
            Some("panda_hand_tcp")
        );
        let mine = resolve_robot("some/dir/my_arm.urdf").unwrap();
        assert_eq!((mine.name.as_str(), mine.tool_link), ("my_arm", None));
        let e = resolve_robot("ur10").unwrap_err().to_string();
        assert!(
            e.contains("ur10") && e.contains("omx, so101, ur5, panda"),
            "{e}"
        );
    }

    #[test]
    fn every_shipped_urdf_is_in_the_repository() {
        for r in SHIPPED {
            assert!(
                r.urdf_path().is_file(),
                "{} missing",
                r.urdf_path().display()
            );
        }
    }
}
