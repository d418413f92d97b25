//! `manifest.json` of a zoo folder: per member, its recipe, the SHA-256 of every shipped file and
//! the wall-clock time of its training. `bench` writes it when it trains members and checks it
//! before it uses one, so a changed or damaged checkpoint is an error naming the file, never a
//! silently different benchmark. The committed zoo (`models/zoo/`) ships with its manifest.
use crate::error::{Error, Result};
use crate::util::atomic_file::write_bytes_atomically;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

pub const MANIFEST_FILE: &str = "manifest.json";
const FORMAT_VERSION: u32 = 1;
/// The files of a member that the manifest pins, the first two required. The training log is
/// not among them: it holds machine paths and timings.
pub const MEMBER_FILES: [&str; 3] = ["model.json", "model.safetensors", "training_curve.csv"];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZooManifest {
    pub format_version: u32,
    /// Sorted by name.
    pub members: Vec<ManifestMember>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestMember {
    /// Folder name inside the zoo, e.g. `improved-s1`.
    pub name: String,
    pub architecture: String,
    pub seed: u64,
    pub samples: usize,
    pub max_epochs: usize,
    pub input_encoding: String,
    /// Wall-clock seconds of its training run as `bench` measured it (machine and load
    /// dependent; `None` when it was trained outside `bench`).
    pub training_seconds: Option<f64>,
    /// File name → SHA-256 (lower-case hex) of each of `MEMBER_FILES` present.
    pub sha256: BTreeMap<String, String>,
}

impl Default for ZooManifest {
    fn default() -> Self {
        ZooManifest {
            format_version: FORMAT_VERSION,
            members: Vec::new(),
        }
    }
}

impl ZooManifest {
    /// The manifest of `dir`, or `None` when the folder has none.
    pub fn read(dir: &Path) -> Result<Option<Self>> {
        let path = dir.join(MANIFEST_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io(&path, e)),
        };
        let m: ZooManifest = serde_json::from_str(&text).map_err(|e| Error::ModelFile {
            path: path.clone(),
            message: format!("not a zoo manifest: {e}"),
        })?;
        if m.format_version != FORMAT_VERSION {
            return Err(Error::ModelFile {
                path,
                message: format!(
                    "format_version {} (this build reads {FORMAT_VERSION})",
                    m.format_version
                ),
            });
        }
        Ok(Some(m))
    }

    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Invalid(format!("zoo manifest: {e}")))?;
        text.push('\n');
        write_bytes_atomically(&dir.join(MANIFEST_FILE), text.as_bytes())
    }

    pub fn member(&self, name: &str) -> Option<&ManifestMember> {
        self.members.iter().find(|m| m.name == name)
    }

    /// Adds `member`, replacing the entry of the same name.
    pub fn upsert(&mut self, member: ManifestMember) {
        self.members.retain(|m| m.name != member.name);
        self.members.push(member);
        self.members.sort_by(|a, b| a.name.cmp(&b.name));
    }
}

/// SHA-256 of each of `MEMBER_FILES` in `folder` (the optional ones when present).
pub fn file_digests(folder: &Path) -> Result<BTreeMap<String, String>> {
    let mut out = BTreeMap::new();
    for (i, name) in MEMBER_FILES.iter().enumerate() {
        let path = folder.join(name);
        match std::fs::read(&path) {
            Ok(bytes) => {
                out.insert(name.to_string(), format!("{:x}", Sha256::digest(&bytes)));
            }
            Err(e) if i >= 2 && e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(Error::io(&path, e)),
        }
    }
    Ok(out)
}

/// Checks that `folder`'s files are exactly the ones `entry` pins.
pub fn verify(folder: &Path, entry: &ManifestMember) -> Result<()> {
    let found = file_digests(folder)?;
    for (file, want) in &entry.sha256 {
        let got = found.get(file).map(String::as_str).unwrap_or("(missing)");
        if got != want {
            return Err(Error::ModelFile {
                path: folder.join(file),
                message: format!(
                    "SHA-256 {got} does not match {} ({want}); restore the file (git checkout) \
                     or regenerate the zoo with `bench --retrain`",
                    folder
                        .parent()
                        .map(|d| d.join(MANIFEST_FILE).display().to_string())
                        .unwrap_or_else(|| MANIFEST_FILE.into())
                ),
            });
        }
    }
    if let Some(extra) = found.keys().find(|f| !entry.sha256.contains_key(*f)) {
        return Err(Error::ModelFile {
            path: folder.join(extra),
            message: "is not pinned by the zoo manifest; regenerate the zoo with `bench --retrain`"
                .into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn member(dir: &Path) -> ManifestMember {
        ManifestMember {
            name: "improved-s1".into(),
            architecture: "improved".into(),
            seed: 1,
            samples: 10,
            max_epochs: 1,
            input_encoding: "rot6d".into(),
            training_seconds: Some(1.5),
            sha256: file_digests(dir).unwrap(),
        }
    }

    #[test]
    fn a_changed_or_missing_file_fails_verification_naming_it() {
        let zoo = tempfile::tempdir().unwrap();
        let dir = zoo.path().join("improved-s1");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("model.json"), "{}").unwrap();
        std::fs::write(dir.join("model.safetensors"), [1u8, 2, 3]).unwrap();
        let entry = member(&dir);
        // SHA-256 of "{}", an independent truth (sha256sum).
        assert_eq!(
            entry.sha256["model.json"],
            "44136fa355b3678a1146ad16f7e8649e94fb4fc21fe77e8310c060f61caaff8a"
        );
        verify(&dir, &entry).unwrap();
        std::fs::write(dir.join("model.safetensors"), [1u8, 2, 4]).unwrap();
        let e = verify(&dir, &entry).unwrap_err().to_string();
        assert!(
            e.contains("model.safetensors") && e.contains("manifest.json"),
            "{e}"
        );
        std::fs::write(dir.join("model.safetensors"), [1u8, 2, 3]).unwrap();
        std::fs::write(dir.join("training_curve.csv"), "epoch\n").unwrap();
        let e = verify(&dir, &entry).unwrap_err().to_string();
        assert!(
            e.contains("training_curve.csv") && e.contains("not pinned"),
            "{e}"
        );
        std::fs::remove_file(dir.join("training_curve.csv")).unwrap();
        std::fs::remove_file(dir.join("model.json")).unwrap();
        assert!(verify(&dir, &entry).is_err());
    }

    #[test]
    fn manifest_round_trips_and_keeps_members_sorted() {
        let zoo = tempfile::tempdir().unwrap();
        assert_eq!(ZooManifest::read(zoo.path()).unwrap(), None);
        std::fs::write(zoo.path().join("model.json"), "{}").unwrap();
        std::fs::write(zoo.path().join("model.safetensors"), [0u8]).unwrap();
        let mut m = ZooManifest::default();
        let mut b = member(zoo.path());
        b.name = "original-s1".into();
        m.upsert(b);
        let a = member(zoo.path());
        m.upsert(a.clone());
        m.upsert(a);
        assert_eq!(m.members.len(), 2);
        assert_eq!(m.members[0].name, "improved-s1");
        m.write(zoo.path()).unwrap();
        assert_eq!(ZooManifest::read(zoo.path()).unwrap(), Some(m));
        std::fs::write(zoo.path().join(MANIFEST_FILE), "{\"format_version\": 1}").unwrap();
        let e = ZooManifest::read(zoo.path()).unwrap_err().to_string();
        assert!(e.contains("manifest.json") && e.contains("members"), "{e}");
    }
}
