//! Shared test helpers.
#![allow(dead_code)]
use std::path::PathBuf;

/// `../shared/reference` beside the checkout, or None with a printed notice (outside users lack it).
pub fn shared_reference(what: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference");
    if p.join(what).exists() {
        Some(p)
    } else {
        eprintln!(
            "NOTICE: skipping: {} not found (the shared reference data is absent)",
            p.join(what).display()
        );
        None
    }
}

pub fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_iknet-bench"))
}
