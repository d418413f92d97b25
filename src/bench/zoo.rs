//! The default model zoo: every architecture × seed, trained on demand with the project's own
//! `train` procedure when a member is missing.
use crate::commands::train::{train_model, TrainArgs};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::nets::checkpoint::load_metadata;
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
            if folder.join(MODEL_FILE).exists() {
                check_recipe(&folder, samples, epochs)?;
            } else {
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

/// A zoo member trained with another recipe would silently stand in for the configured one:
/// refuse it, naming both recipes. Checkpoints written before recipes were recorded pass
/// with a notice.
fn check_recipe(folder: &Path, samples: usize, epochs: usize) -> Result<()> {
    let weights = folder.join(MODEL_FILE);
    let meta = load_metadata(&weights).map_err(|e| Error::Invalid(e.to_string()))?;
    match meta.recipe {
        None => {
            eprintln!(
                "note: {} records no training recipe; using it as the configured zoo member",
                folder.display()
            );
            Ok(())
        }
        Some(r) if r.samples == samples && r.max_epochs == epochs => Ok(()),
        Some(r) => Err(Error::Invalid(format!(
            "{}: trained with {} samples and ≤ {} epochs, but the configuration asks for {samples} \
             samples and ≤ {epochs} epochs; point zoo_dir elsewhere or delete the folder to retrain",
            folder.display(),
            r.samples,
            r.max_epochs
        ))),
    }
}

/// (architecture, seed) of a zoo member name like `improved-s2`, if it is one.
pub fn parse_member(name: &str) -> Option<(String, u64)> {
    let (arch, seed) = name.rsplit_once("-s")?;
    ARCHITECTURES.contains(&arch).then_some(())?;
    Some((arch.to_string(), seed.parse().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::default_robot;

    #[test]
    fn a_member_trained_with_another_recipe_is_refused() {
        let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let first = ensure_zoo(&chain, dir.path(), &[1], 200, 1).unwrap();
        assert_eq!(first.len(), 3);
        // Same recipe: reused as is.
        let stamp = |p: &Path| std::fs::read(p.join(MODEL_FILE)).unwrap();
        let before = stamp(&first[1]);
        ensure_zoo(&chain, dir.path(), &[1], 200, 1).unwrap();
        assert_eq!(stamp(&first[1]), before);
        let e = ensure_zoo(&chain, dir.path(), &[1], 300, 1)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("trained with 200 samples") && e.contains("asks for 300"),
            "{e}"
        );
    }
}
