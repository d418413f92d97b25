//! Embeds libtorch's library folder as an rpath in every binary of this package (the CLI, tests,
//! benches), so that `cargo run` / `cargo test` find libtorch at run time without LD_LIBRARY_PATH.
//! LIBTORCH comes from the user's environment or, by default, from `.cargo/config.toml` (`[env]`),
//! which points at the project-local copy installed by `scripts/bootstrap-libtorch.sh`.
use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-env-changed=LIBTORCH");
    if let Ok(libtorch) = std::env::var("LIBTORCH") {
        let lib = PathBuf::from(libtorch).join("lib");
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
    }
}
