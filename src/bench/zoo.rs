//! The default model zoo: every architecture × seed, trained on demand with the project's own
//! `train` procedure when a member is missing.
use crate::commands::train::{train_model, TrainArgs};
use crate::error::Result;
use crate::kinematics::ArmChain;
use crate::solvers::registry::MODEL_FILE;
use std::path::{Path, PathBuf};

pub const ARCHITECTURES: [&str; 3] = ["original", "improved", "focused"];

pub fn member_name(arch: &str, seed: u64) -> String {
    format!("{arch}-s{seed}")
}

/// Returns the zoo's model folders, training the missing ones.
pub fn ensure_zoo(
    chain: &ArmChain,
    dir: &Path,
    seeds: &[u64],
    samples: usize,
    epochs: usize,
) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for arch in ARCHITECTURES {
        for &seed in seeds {
            let folder = dir.join(member_name(arch, seed));
            if !folder.join(MODEL_FILE).exists() {
                eprintln!(
                    "training zoo member {} ({samples} samples, ≤ {epochs} epochs)",
                    member_name(arch, seed)
                );
                let args = TrainArgs {
                    arch: arch.into(),
                    seed,
                    samples,
                    epochs,
                    loss: "fk".into(),
                    show_progress: true,
                };
                train_model(chain, &args, &folder)?;
            }
            out.push(folder);
        }
    }
    Ok(out)
}

/// (architecture, seed) of a zoo member name like `improved-s2`, if it is one.
pub fn parse_member(name: &str) -> Option<(String, u64)> {
    let (arch, seed) = name.rsplit_once("-s")?;
    ARCHITECTURES.contains(&arch).then_some(())?;
    Some((arch.to_string(), seed.parse().ok()?))
}
