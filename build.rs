//! Embeds libtorch's library folder as an rpath in every binary of this package (the CLI, tests,
//! benches), so that `cargo run` / `cargo test` find libtorch at run time without LD_LIBRARY_PATH.
//! LIBTORCH comes from the user's environment or, by default, from `.cargo/config.toml` (`[env]`),
//! which points at the project-local copy installed by `scripts/bootstrap-libtorch.sh`.
//!
//! Also records the commit the binary is built from (`IKNET_BENCH_BUILD_COMMIT`, "unknown" outside
//! a git checkout), so `summary.json` names the code that produced a run rather than whatever
//! the checkout holds when the binary runs.
use std::path::{Path, PathBuf};
use std::process::Command;

/// `git rev-parse HEAD` of the package's checkout, if there is one.
fn build_commit(dir: &Path) -> Option<String> {
    let out = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(dir)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Rebuild when HEAD moves: HEAD itself, the branch it points at, and packed refs.
fn watch_git_head(dir: &Path) {
    let git = dir.join(".git");
    let head = git.join("HEAD");
    println!("cargo:rerun-if-changed={}", head.display());
    println!(
        "cargo:rerun-if-changed={}",
        git.join("packed-refs").display()
    );
    if let Ok(text) = std::fs::read_to_string(&head) {
        if let Some(branch) = text.trim().strip_prefix("ref: ") {
            println!("cargo:rerun-if-changed={}", git.join(branch).display());
        }
    }
}

fn main() {
    let dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    watch_git_head(&dir);
    let commit = build_commit(&dir).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=IKNET_BENCH_BUILD_COMMIT={commit}");
    println!("cargo:rerun-if-env-changed=LIBTORCH");
    if let Ok(libtorch) = std::env::var("LIBTORCH") {
        let lib = PathBuf::from(libtorch).join("lib");
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
    }
}
