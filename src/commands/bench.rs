//! `bench` and `merge`: configuration from file/flags → the bench pipeline → its printed summary.
use crate::bench::{self, run::Shard, BenchConfig, BenchOverrides};
use crate::error::Result;
use crate::robot::load_urdf;
use std::path::{Path, PathBuf};

pub struct BenchArgs {
    pub config: Option<PathBuf>,
    pub quick: bool,
    pub overrides: BenchOverrides,
    pub shard: Option<String>,
    pub resume: bool,
}

pub fn bench(urdf: &Path, a: &BenchArgs) -> Result<String> {
    let cfg = BenchConfig::load(a.config.as_deref(), a.quick)?.with_overrides(&a.overrides);
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    bench::pipeline::bench(&cfg, &load_urdf(urdf)?, shard, a.resume, true)
}

pub fn merge(shards: &[PathBuf], out: &Path) -> Result<String> {
    bench::merge::merge(shards, out)
}

/// `correlate`: the balance-versus-safety tables from a `scenes.csv` alone.
pub fn correlate(
    scenes: &Path,
    bootstrap: usize,
    permutations: usize,
    seed: u64,
    out: &Path,
) -> Result<String> {
    let rows = bench::scene_rows::read(scenes)?;
    let study = bench::correlate::correlate(&rows, bootstrap, permutations, seed, out)?;
    Ok(format!(
        "{}\ncorrelation tables written to {}",
        study.summary,
        out.display()
    ))
}
