//! The model zoo: every architecture × seed. The default zoo is committed (`models/zoo/`, pinned
//! by its `manifest.json`); other zoos, and members missing from one, are trained on demand with
//! the project's own `train` procedure, and `bench --retrain` trains the configured members anew.
pub mod manifest;
pub mod table;
use crate::bench::zoo::manifest::{ManifestMember, ZooManifest, MEMBER_FILES};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::nets::import::checkpoint::load_metadata;
use crate::nets::training::loss::LossConfig;
use crate::nets::Architecture;
use crate::nets::InputEncoding;
use crate::solvers::registry::MODEL_FILE;
use crate::train::{expected_recipe, train_model, TrainSettings};
use crate::util::messages::note;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// How every member of a zoo is trained (each architecture × seed gets the same recipe).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZooRecipe {
    pub samples: usize,
    pub epochs: usize,
    /// The networks' input encoding (`quaternion`, the paper's, or `rot6d`).
    pub input: InputEncoding,
}

/// The arm a zoo is trained for: its chain (in-process training) and the URDF it was loaded
/// from (passed to child `train` processes as `--urdf`, so both train for the same arm).
#[derive(Debug, Clone, Copy)]
pub struct ZooArm<'a> {
    pub chain: &'a ArmChain,
    pub urdf: &'a Path,
}

pub fn member_name(arch: &str, seed: u64) -> String {
    format!("{arch}-s{seed}")
}

/// Returns the zoo's model folders, training the missing ones with up to `jobs` at a time.
///
/// Members are trained by child `iknet-bench train` processes when this runs inside the
/// `iknet-bench` binary (libtorch's RNG is process-global, so two trainings in one process
/// would interleave their dropout draws); elsewhere (library users, unit tests) one after
/// another in this process. Both give the same weights: `train` uses one intra-op thread.
/// Child processes get the arm's URDF (`--urdf`), so the job count cannot change the arm.
///
/// A member the zoo's manifest pins must match it byte for byte (else an error naming the file);
/// a complete member the manifest lacks is pinned as it is; every member trained here is pinned
/// with its training time. `retrain` trains every configured member anew.
pub fn ensure_zoo(
    arm: ZooArm,
    dir: &Path,
    architectures: &[String],
    seeds: &[u64],
    recipe: &ZooRecipe,
    jobs: usize,
    retrain: bool,
) -> Result<Vec<PathBuf>> {
    let ZooRecipe {
        samples, epochs, ..
    } = *recipe;
    let mut manifest = ZooManifest::read(dir)?.unwrap_or_default();
    let mut pinned_now = false;
    let mut out = Vec::new();
    let mut missing = Vec::new();
    for name in architectures {
        let arch = Architecture::parse(name)
            .map_err(|e| e.context("zoo_architectures"))?
            .as_str();
        for &seed in seeds {
            let name = member_name(arch, seed);
            let folder = dir.join(&name);
            if retrain {
                remove_member_files(&folder)?;
            }
            let complete =
                folder.join(MODEL_FILE).exists() && check_member(&folder, arch, seed, recipe)?;
            if complete {
                match manifest.member(&name) {
                    Some(entry) => manifest::verify(&folder, entry)?,
                    None => {
                        note(&format!(
                            "note: pinning {} in {}",
                            folder.display(),
                            dir.join(manifest::MANIFEST_FILE).display()
                        ));
                        manifest.upsert(manifest_entry(&folder, arch, seed, recipe, None)?);
                        pinned_now = true;
                    }
                }
            } else {
                missing.push(Member {
                    arch,
                    seed,
                    folder: folder.clone(),
                });
            }
            out.push(folder);
        }
    }
    if missing.is_empty() {
        if pinned_now {
            manifest.write(dir)?;
        }
        return Ok(out);
    }
    note(&format!(
        "training {} zoo member(s) in {} ({samples} samples, ≤ {epochs} epochs each)",
        missing.len(),
        dir.display()
    ));
    let cwd = std::env::current_dir().unwrap_or_default();
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Some(hint) = committed_zoo_elsewhere(dir, &cwd, checkout) {
        note(&hint);
    }
    let seconds = match trainer_executable() {
        Some(exe) if jobs > 1 && missing.len() > 1 => {
            train_in_subprocesses(&exe, arm.urdf, &missing, recipe, jobs)?
        }
        _ => {
            let mut seconds = Vec::new();
            for m in &missing {
                note(&format!(
                    "training zoo member {}",
                    member_name(m.arch, m.seed)
                ));
                let started = std::time::Instant::now();
                remove_stale_temporaries(&m.folder);
                let args = TrainSettings {
                    arch: m.arch.into(),
                    seed: m.seed,
                    samples,
                    max_epochs: epochs,
                    loss: None,
                    input_encoding: recipe.input.name().into(),
                    show_progress: true,
                };
                train_model(arm.chain, &args, &m.folder)?;
                seconds.push(started.elapsed().as_secs_f64());
            }
            seconds
        }
    };
    for (m, secs) in missing.iter().zip(seconds) {
        manifest.upsert(manifest_entry(
            &m.folder,
            m.arch,
            m.seed,
            recipe,
            Some(secs),
        )?);
    }
    manifest.write(dir)?;
    Ok(out)
}

/// The manifest entry of a complete member folder.
fn manifest_entry(
    folder: &Path,
    arch: &str,
    seed: u64,
    recipe: &ZooRecipe,
    training_seconds: Option<f64>,
) -> Result<ManifestMember> {
    Ok(ManifestMember {
        name: member_name(arch, seed),
        architecture: arch.to_string(),
        seed,
        samples: recipe.samples,
        max_epochs: recipe.epochs,
        input_encoding: recipe.input.name().to_string(),
        training_seconds,
        sha256: manifest::file_digests(folder)?,
    })
}

/// Deletes a member's checkpoint files and training log (for `--retrain`).
fn remove_member_files(folder: &Path) -> Result<()> {
    for name in MEMBER_FILES.iter().chain(&["train.log"]) {
        let path = folder.join(name);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(Error::io(&path, e)),
        }
    }
    Ok(())
}

struct Member {
    arch: &'static str,
    seed: u64,
    folder: PathBuf,
}

/// A hint when a relative `dir` is absent under `cwd` but `checkout` (the checkout that built
/// this binary) has it: run from another folder, the default `models/zoo` would otherwise train
/// the whole zoo anew (an hour or more) without saying that the committed one was one `cd` away.
fn committed_zoo_elsewhere(dir: &Path, cwd: &Path, checkout: &Path) -> Option<String> {
    if dir.is_absolute() || cwd.join(dir).exists() {
        return None;
    }
    let committed = checkout.join(dir);
    committed.join(manifest::MANIFEST_FILE).is_file().then(|| {
        format!(
            "note: {} does not exist under the current folder, so it is trained from scratch; \
             the committed zoo is {} (run from the checkout, or stop and set zoo_dir = \"{}\" \
             in a --config file)",
            dir.display(),
            committed.display(),
            committed.display()
        )
    })
}

/// The running binary, if it is `iknet-bench` (and so has the `train` subcommand).
fn trainer_executable() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    (exe.file_stem()? == "iknet-bench").then_some(exe)
}

/// Runs `train` for each member in child processes, `jobs` at a time; each child's output
/// goes to `<member>/train.log`. The first failure stops the others and names its log. Returns
/// each member's wall-clock training seconds, in the order of `members`.
fn train_in_subprocesses(
    exe: &Path,
    urdf: &Path,
    members: &[Member],
    recipe: &ZooRecipe,
    jobs: usize,
) -> Result<Vec<f64>> {
    use std::process::{Child, Command, Stdio};
    let bar = ProgressBar::new(members.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("zoo [{bar:30}] {pos}/{len} trained {msg} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let spawn = |m: &Member| -> Result<(Child, PathBuf)> {
        std::fs::create_dir_all(&m.folder).map_err(|e| Error::io(&m.folder, e))?;
        remove_stale_temporaries(&m.folder);
        let log_path = m.folder.join("train.log");
        let log = std::fs::File::create(&log_path).map_err(|e| Error::io(&log_path, e))?;
        let log2 = log.try_clone().map_err(|e| Error::io(&log_path, e))?;
        let child = Command::new(exe)
            .arg("--urdf")
            .arg(urdf)
            .arg("train")
            .args(["--arch", m.arch])
            .args(["--seed", &m.seed.to_string()])
            .args(["--samples", &recipe.samples.to_string()])
            .args(["--epochs", &recipe.epochs.to_string()])
            .args(["--input-encoding", recipe.input.name()])
            .arg("--no-progress")
            .arg("--out")
            .arg(&m.folder)
            .stdin(Stdio::null())
            .stdout(log)
            .stderr(log2)
            .spawn()
            .map_err(|e| Error::io(exe, e))?;
        Ok((child, log_path))
    };
    let mut seconds = vec![0.0; members.len()];
    let mut queue = members.iter().enumerate();
    // Every way out of this function (error, panic) kills and reaps the children still running,
    // so none keeps writing into the zoo after bench has given up.
    let mut running = Running {
        children: Vec::new(),
        bar,
    };
    loop {
        while running.children.len() < jobs {
            let Some((index, m)) = queue.next() else {
                break;
            };
            let (child, log) = spawn(m)?;
            running.children.push(Trainee {
                child,
                log,
                name: member_name(m.arch, m.seed),
                index,
                started: std::time::Instant::now(),
            });
        }
        if running.children.is_empty() {
            break;
        }
        let names: Vec<&str> = running.children.iter().map(|r| r.name.as_str()).collect();
        running.bar.set_message(names.join(", "));
        let mut i = 0;
        while i < running.children.len() {
            match running.children[i].child.try_wait() {
                Ok(None) => i += 1,
                Ok(Some(status)) => {
                    let Trainee {
                        log,
                        name,
                        index,
                        started,
                        ..
                    } = running.children.swap_remove(i);
                    seconds[index] = started.elapsed().as_secs_f64();
                    if !status.success() {
                        let text = std::fs::read_to_string(&log).unwrap_or_default();
                        let tail: Vec<&str> = text.lines().rev().take(5).collect();
                        let tail: Vec<&str> = tail.into_iter().rev().collect();
                        return Err(Error::Training(format!(
                            "training zoo member {name} failed ({status}); see {}:\n{}",
                            log.display(),
                            tail.join("\n")
                        )));
                    }
                    running.bar.inc(1);
                }
                Err(e) => {
                    return Err(Error::from(e).context(format!(
                        "waiting for the training of zoo member {}",
                        running.children[i].name
                    )))
                }
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    Ok(seconds)
}

/// A running training child.
struct Trainee {
    child: std::process::Child,
    log: PathBuf,
    name: String,
    /// Its position in the members list.
    index: usize,
    started: std::time::Instant,
}

/// Running training children and the progress bar.
struct Running {
    children: Vec<Trainee>,
    bar: ProgressBar,
}

impl Drop for Running {
    fn drop(&mut self) {
        for t in &mut self.children {
            let _ = t.child.kill();
            let _ = t.child.wait();
        }
        self.bar.finish_and_clear();
    }
}

/// Temporary files a killed save left behind (`tempfile` names start with `.tmp`).
fn remove_stale_temporaries(folder: &Path) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(".tmp") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Whether an existing member folder is a complete checkpoint of the configured recipe.
/// Ok(false): weights without readable metadata (an interrupted save), so retrain it. Err: a
/// complete checkpoint of another architecture, seed, objective or recipe, which would
/// otherwise silently stand in for the configured one. Checkpoints written before recipes
/// were recorded pass with a notice.
fn check_member(folder: &Path, arch: &str, seed: u64, recipe: &ZooRecipe) -> Result<bool> {
    let ZooRecipe {
        samples, epochs, ..
    } = *recipe;
    let weights = folder.join(MODEL_FILE);
    let Ok(meta) = load_metadata(&weights) else {
        note(&format!(
            "note: {} has weights but no readable metadata (interrupted save?); retraining it",
            folder.display()
        ));
        return Ok(false);
    };
    let trained_arch = meta.arch.architecture_name();
    let mismatch = |what: String| {
        Err(Error::ModelFile {
            path: folder.to_path_buf(),
            message: format!("{what}; point zoo_dir elsewhere or delete the folder to retrain"),
        })
    };
    if trained_arch != arch || meta.training.seed != Some(seed) {
        return mismatch(format!(
            "holds {trained_arch} seed {:?}, not {arch} seed {seed}",
            meta.training.seed
        ));
    }
    if meta.arch.input != recipe.input {
        return mismatch(format!(
            "has input encoding {}, the configuration asks for {}",
            meta.arch.input.name(),
            recipe.input.name()
        ));
    }
    let zoo_objective = crate::train::default_objective(meta.arch.architecture);
    if meta.training.objective != Some(zoo_objective) {
        return mismatch(format!(
            "trained with objective {:?}, the zoo trains {trained_arch} on {zoo_objective:?}",
            meta.training.objective
        ));
    }
    // Same recipe, other loss numerics (f32 autograd and libtorch's dropout before they were
    // recorded): other weights, so it must not stand in for a member this build would train.
    let loss_numerics = meta.training.loss.as_ref().and_then(|l| l.gradient);
    if loss_numerics != LossConfig::default().gradient {
        return mismatch(format!(
            "trained with loss numerics {loss_numerics:?}, this build trains with {:?}",
            LossConfig::default().gradient
        ));
    }
    let expected = expected_recipe(samples, epochs);
    match meta.training.recipe {
        None => {
            note(&format!(
                "note: {} records no training recipe; using it as the configured zoo member",
                folder.display()
            ));
            Ok(true)
        }
        Some(r) if r == expected => Ok(true),
        Some(r) if r.samples != samples || r.max_epochs != epochs => mismatch(format!(
            "trained with {} samples and ≤ {} epochs, but the configuration asks for {samples} \
             samples and ≤ {epochs} epochs",
            r.samples, r.max_epochs
        )),
        Some(r) => mismatch(format!(
            "trained with recipe {r:?}, but this build trains with {expected:?}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::default_robot;

    fn arm(chain: &ArmChain) -> ZooArm<'_> {
        static URDF: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
        ZooArm {
            chain,
            urdf: URDF.get_or_init(crate::robot::default_urdf_path),
        }
    }

    /// `samples` samples, 1 epoch, the paper's quaternion input.
    fn tiny(samples: usize) -> ZooRecipe {
        ZooRecipe {
            samples,
            epochs: 1,
            input: InputEncoding::Quaternion,
        }
    }

    #[test]
    fn an_absent_relative_zoo_names_the_committed_one() {
        let checkout = Path::new(env!("CARGO_MANIFEST_DIR"));
        let zoo = Path::new("models/zoo");
        let elsewhere = tempfile::tempdir().unwrap();
        let hint = committed_zoo_elsewhere(zoo, elsewhere.path(), checkout).expect("a hint");
        assert!(
            hint.contains(&checkout.join(zoo).display().to_string()),
            "{hint}"
        );
        // In the checkout, as an absolute path, or where nothing is committed: no hint.
        assert_eq!(committed_zoo_elsewhere(zoo, checkout, checkout), None);
        assert_eq!(
            committed_zoo_elsewhere(&checkout.join(zoo), elsewhere.path(), checkout),
            None
        );
        let nothing = Path::new("models/no-such-zoo");
        assert_eq!(
            committed_zoo_elsewhere(nothing, elsewhere.path(), checkout),
            None
        );
    }

    #[test]
    fn a_member_trained_with_another_recipe_is_refused() {
        let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let all: Vec<String> = Architecture::ALL.map(|a| a.as_str().to_string()).to_vec();
        // The message of a refused `ensure_zoo` call.
        let refused = |archs: &[String], seeds: &[u64], recipe: &ZooRecipe| {
            ensure_zoo(arm(&chain), dir.path(), archs, seeds, recipe, 2, false)
                .unwrap_err()
                .to_string()
        };
        let first = ensure_zoo(arm(&chain), dir.path(), &all, &[1], &tiny(200), 2, false).unwrap();
        assert_eq!(first.len(), Architecture::ALL.len());
        // Same recipe: reused as is.
        let stamp = |p: &Path| std::fs::read(p.join(MODEL_FILE)).unwrap();
        let before = stamp(&first[1]);
        ensure_zoo(arm(&chain), dir.path(), &all, &[1], &tiny(200), 2, false).unwrap();
        assert_eq!(stamp(&first[1]), before);
        let e = refused(&all, &[1], &tiny(300));
        assert!(
            e.contains("trained with 200 samples") && e.contains("asks for 300"),
            "{e}"
        );
        // A member trained before the loss numerics were recorded (no `loss.gradient`: f32
        // autograd, other weights) does not stand in for this build's member.
        let meta_path = first[1].join("model.json");
        let original = std::fs::read_to_string(&meta_path).unwrap();
        let mut meta: serde_json::Value = serde_json::from_str(&original).unwrap();
        meta["loss"]
            .as_object_mut()
            .unwrap()
            .remove("gradient")
            .unwrap();
        std::fs::write(&meta_path, meta.to_string()).unwrap();
        let e = refused(&all, &[1], &tiny(200));
        assert!(e.contains("loss numerics None"), "{e}");
        std::fs::write(&meta_path, original).unwrap();
        // Weights without metadata (a save killed between its renames): retrained, not refused.
        std::fs::remove_file(first[0].join("model.json")).unwrap();
        ensure_zoo(arm(&chain), dir.path(), &all, &[1], &tiny(200), 2, false).unwrap();
        assert!(first[0].join("model.json").is_file());
        // A folder holding another seed's checkpoint is refused.
        let s2 = dir.path().join("focused-s2");
        std::fs::create_dir_all(&s2).unwrap();
        for f in ["model.json", "model.safetensors"] {
            std::fs::copy(first[2].join(f), s2.join(f)).unwrap();
        }
        let e = refused(&["focused".into()], &[2], &tiny(200));
        assert!(e.contains("not focused seed 2"), "{e}");
        let e = refused(&["resnet".into()], &[1], &tiny(200));
        assert!(e.contains("unknown architecture `resnet`"), "{e}");
        // A member of the same recipe with the other input encoding does not stand in.
        let rot6d = ZooRecipe {
            input: InputEncoding::Rot6d,
            ..tiny(200)
        };
        let e = refused(&all, &[1], &rot6d);
        assert!(
            e.contains("input encoding quaternion") && e.contains("asks for rot6d"),
            "{e}"
        );
        // A pinned member whose weights changed is refused, naming the file; `retrain` trains
        // it anew, to the same bytes (training is deterministic), and records its time.
        let weights = first[1].join(MODEL_FILE);
        let good = std::fs::read(&weights).unwrap();
        let mut bad = good.clone();
        *bad.last_mut().unwrap() ^= 1;
        std::fs::write(&weights, &bad).unwrap();
        let e = refused(&all, &[1], &tiny(200));
        assert!(
            e.contains("model.safetensors") && e.contains("does not match"),
            "{e}"
        );
        let improved = ["improved".to_string()];
        ensure_zoo(
            arm(&chain),
            dir.path(),
            &improved,
            &[1],
            &tiny(200),
            2,
            true,
        )
        .unwrap();
        assert_eq!(std::fs::read(&weights).unwrap(), good);
        let manifest = ZooManifest::read(dir.path()).unwrap().unwrap();
        let entry = manifest.member("improved-s1").unwrap();
        assert!(entry.training_seconds.is_some_and(|t| t > 0.0));
        assert_eq!(manifest.members.len(), Architecture::ALL.len());
    }
}
