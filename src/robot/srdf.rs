//! Self-collision pairs: which pairs of links with collision geometry the simulator and the
//! measurements check against each other. From the SRDF's `<disable_collisions>` when the robot
//! has one (MoveIt's setup assistant writes them: adjacent links, pairs that never touch, pairs
//! in contact at the default pose), always without adjacent links; else every non-adjacent pair.
use super::model::RobotModel;
use crate::error::{Error, Result};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The link pairs an SRDF disables (by name, as written).
#[derive(Debug, Clone, PartialEq)]
pub struct Srdf {
    pub path: PathBuf,
    pub disabled: Vec<(String, String)>,
}

pub fn load_srdf(path: &Path) -> Result<Srdf> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_srdf(&text, path)
}

pub fn parse_srdf(text: &str, path: &Path) -> Result<Srdf> {
    let err = |message: String| Error::Urdf {
        path: path.to_path_buf(),
        message,
    };
    let doc = roxmltree::Document::parse(text).map_err(|e| err(format!("malformed SRDF: {e}")))?;
    let mut disabled = Vec::new();
    for node in doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
    {
        let attr = |name: &str| {
            node.attribute(name).map(String::from).ok_or_else(|| {
                let line = doc.text_pos_at(node.range().start).row;
                err(format!(
                    "line {line}: <disable_collisions> without `{name}`"
                ))
            })
        };
        disabled.push((attr("link1")?, attr("link2")?));
    }
    Ok(Srdf {
        path: path.to_path_buf(),
        disabled,
    })
}

/// The robot's SRDF beside its URDF: the one with the same stem, else the folder's only SRDF
/// whose `<robot name>` is the URDF's (MoveIt configurations and vendor folders name it after the
/// robot, as `ur5.srdf` beside `ur5_robot.urdf`). An unreadable candidate is not a match.
pub fn sibling_srdf(model: &RobotModel) -> Option<PathBuf> {
    let same_stem = model.source.with_extension("srdf");
    if same_stem.is_file() {
        return Some(same_stem);
    }
    let folder = model.source.parent()?;
    let mut named: Vec<PathBuf> = std::fs::read_dir(folder)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "srdf"))
        .filter(|p| srdf_robot_name(p).as_deref() == Some(model.name.as_str()))
        .collect();
    (named.len() == 1).then(|| named.remove(0))
}

/// The `name` of an SRDF's root `<robot>` element, `None` when the file is not such a document.
fn srdf_robot_name(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    let root = doc.root_element();
    root.has_tag_name("robot")
        .then(|| root.attribute("name").map(String::from))
        .flatten()
}

/// Where the self-collision pairs came from.
#[derive(Debug, Clone, PartialEq)]
pub enum PairSource {
    Srdf(PathBuf),
    NonAdjacent,
}

/// The pairs (model link indices, smaller first, sorted) among `links` to check for
/// self-collision, and where the rule came from. Two links are adjacent when a joint joins them,
/// directly or through links without collision geometry. An SRDF naming a link the model lacks
/// is an error naming both files.
pub fn self_collision_pairs(
    model: &RobotModel,
    links: &[usize],
    srdf: Option<&Srdf>,
) -> Result<(Vec<(usize, usize)>, PairSource)> {
    let mut skip: BTreeSet<(usize, usize)> = BTreeSet::new();
    let ordered = |a: usize, b: usize| (a.min(b), a.max(b));
    for &l in links {
        if let Some(p) = geometric_parent(model, l) {
            skip.insert(ordered(l, p));
        }
    }
    if let Some(s) = srdf {
        for (a, b) in &s.disabled {
            let index = |name: &str| {
                model.link_index(name).ok_or_else(|| Error::Urdf {
                    path: s.path.clone(),
                    message: format!(
                        "<disable_collisions> names link `{name}`, which {} does not have",
                        model.source.display()
                    ),
                })
            };
            skip.insert(ordered(index(a)?, index(b)?));
        }
    }
    let mut pairs = Vec::new();
    for (i, &a) in links.iter().enumerate() {
        for &b in &links[i + 1..] {
            if a != b && !skip.contains(&ordered(a, b)) {
                pairs.push(ordered(a, b));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let source = match srdf {
        Some(s) => PairSource::Srdf(s.path.clone()),
        None => PairSource::NonAdjacent,
    };
    Ok((pairs, source))
}

/// The nearest ancestor of `link` that has collision geometry.
fn geometric_parent(model: &RobotModel, link: usize) -> Option<usize> {
    let mut current = model.parent_joint(link)?.parent;
    loop {
        if !model.links[current].collisions.is_empty() {
            return Some(current);
        }
        current = model.parent_joint(current)?.parent;
    }
}
