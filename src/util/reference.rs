//! Where the shared reference data lives (the ROBOTIS URDF and meshes, the upstream IKNet weights
//! and the real-robot recording): `../shared/reference` beside the checkout, or the folder named
//! by `IKNET_BENCH_REFERENCE`. Everything that reads the data finds it through [`reference_dir`].
use crate::util::messages::note;
use std::path::PathBuf;

/// The environment variable that overrides the reference folder.
pub const REFERENCE_ENV: &str = "IKNET_BENCH_REFERENCE";

/// The reference folder: `$IKNET_BENCH_REFERENCE` when set and non-empty, else
/// `../shared/reference` beside the checkout. It may not exist (outside users lack it).
pub fn reference_dir() -> PathBuf {
    match std::env::var_os(REFERENCE_ENV) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference"),
    }
}

/// The upstream IKNet folder: its weights (`iknet.pth`) and the real-robot recording
/// (`kinematics_pose.csv`, `joint_states.csv`).
pub fn upstream_dir() -> PathBuf {
    reference_dir().join("iknet_upstream")
}

/// For tests that need the reference data: the reference folder when `needed` (a path inside
/// it) exists. When it does not, outside users get a printed notice and `None` (the test then
/// passes without checking anything), but under CI (the `CI` variable set) the test fails, so a
/// missing folder is never silently skipped there.
pub fn reference_for_test(test: &str, needed: &str) -> Option<PathBuf> {
    let in_ci = std::env::var_os("CI").is_some_and(|v| !v.is_empty());
    let found = found_or_skip(test, reference_dir(), needed, in_ci);
    if found.is_none() {
        log_skip(std::env::var_os(SKIP_LOG_ENV), test, needed);
    }
    found
}

/// The environment variable naming a file where skipped tests are listed, one a line:
/// `scripts/test.sh` sets it and prints the count after the run, because cargo hides the
/// notices of passing tests.
pub const SKIP_LOG_ENV: &str = "IKNET_BENCH_SKIP_LOG";

/// Appends `test` to the skip log at `path` (the value of [`SKIP_LOG_ENV`]), if one is named.
fn log_skip(path: Option<std::ffi::OsString>, test: &str, needed: &str) {
    use std::io::Write;
    let Some(path) = path.filter(|p| !p.is_empty()) else {
        return;
    };
    // Best effort: a log that cannot be written only loses the count, never fails the test.
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
    {
        let _ = writeln!(f, "{test}: needs {needed}");
    }
}

/// [`reference_for_test`] for a file of the upstream IKNet folder: that folder ([`upstream_dir`])
/// when `file` is in it, else the same notice / CI failure.
pub fn upstream_for_test(test: &str, file: &str) -> Option<PathBuf> {
    reference_for_test(test, &format!("iknet_upstream/{file}")).map(|d| d.join("iknet_upstream"))
}

/// [`reference_for_test`] with the folder and the CI flag given (testable without touching the
/// process environment, which other tests read concurrently).
fn found_or_skip(test: &str, dir: PathBuf, needed: &str, in_ci: bool) -> Option<PathBuf> {
    let path = dir.join(needed);
    if path.exists() {
        return Some(dir);
    }
    assert!(
        !in_ci,
        "{test}: reference data not found at {} and CI is set: the reference folder must be \
         present in CI (set {REFERENCE_ENV} to its location)",
        path.display()
    );
    note(&format!(
        "NOTICE: skipping {test}: reference data not found at {} (set {REFERENCE_ENV})",
        path.display()
    ));
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn present_data_is_found_in_and_outside_ci() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("data.csv"), "x\n").unwrap();
        for in_ci in [false, true] {
            let found = found_or_skip("t", dir.path().to_path_buf(), "data.csv", in_ci);
            assert_eq!(found.as_deref(), Some(dir.path()));
        }
    }

    #[test]
    fn skips_are_appended_to_the_named_log() {
        let dir = tempfile::tempdir().unwrap();
        let log = dir.path().join("skips.txt");
        log_skip(Some(log.clone().into()), "a", "x.csv");
        log_skip(Some(log.clone().into()), "b", "y.csv");
        log_skip(None, "c", "z.csv");
        let text = std::fs::read_to_string(&log).unwrap();
        assert_eq!(text, "a: needs x.csv\nb: needs y.csv\n");
    }

    #[test]
    fn missing_data_is_skipped_outside_ci() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            found_or_skip("t", dir.path().to_path_buf(), "absent.csv", false),
            None
        );
    }

    #[test]
    #[should_panic(expected = "reference data not found")]
    fn missing_data_fails_in_ci() {
        let dir = tempfile::tempdir().unwrap();
        found_or_skip("t", dir.path().to_path_buf(), "absent.csv", true);
    }
}
