//! `merge`: combines shard folders (`bench --shard i/N`) into exactly what one unsharded run
//! writes. The settings come from the shards' own `summary.json` (seed, bootstrap resamples,
//! permutations…), so no flag has to be repeated; shards whose settings disagree, duplicated or
//! missing shards are refused before anything is written.
use crate::bench::report::{self, RESULTS_README};
use crate::bench::run::{self, Shard};
use crate::bench::BenchConfig;
use crate::error::{Error, Result};
use crate::schema::bench_scenes;
use crate::schema::timings::SolverTiming;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a shard folder says about the run it belongs to.
struct ShardInfo {
    config: BenchConfig,
    shard: Shard,
    solvers: Vec<String>,
}

fn read_shard_info(dir: &Path) -> Result<ShardInfo> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::Config {
        path: path.clone(),
        message: format!("{e} — not a finished bench shard folder"),
    })?;
    let bad = |what: &str| Error::Config {
        path: path.clone(),
        message: what.to_string(),
    };
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(&format!("not JSON: {e}")))?;
    let config: BenchConfig = serde_json::from_value(v["config"].clone())
        .map_err(|e| bad(&format!("field `config`: {e}")))?;
    let shard: Shard = serde_json::from_value(v["shard"].clone())
        .map_err(|e| bad(&format!("field `shard`: {e}")))?;
    let solvers: Vec<String> = serde_json::from_value(v["solvers"].clone())
        .map_err(|e| bad(&format!("field `solvers`: {e}")))?;
    Ok(ShardInfo {
        config,
        shard,
        solvers,
    })
}

/// The settings that change results: everything but where the shard wrote and how many threads.
fn result_settings(cfg: &BenchConfig) -> serde_json::Value {
    let mut c = cfg.clone();
    c.out = PathBuf::new();
    c.threads = None;
    serde_json::to_value(&c).unwrap_or_default()
}

/// Checks that the shards belong to one run and cover it exactly; returns its configuration.
fn common_config(shard_dirs: &[PathBuf], infos: &[ShardInfo]) -> Result<BenchConfig> {
    let first = &infos[0];
    let count = first.shard.count;
    let mut seen = vec![None::<&PathBuf>; count as usize];
    for (dir, info) in shard_dirs.iter().zip(infos) {
        if result_settings(&info.config) != result_settings(&first.config)
            || info.solvers != first.solvers
        {
            return Err(Error::Merge(format!(
                "{} was run with other settings than {} (compare the `config` and `solvers` of their summary.json)",
                dir.display(),
                shard_dirs[0].display()
            )));
        }
        if info.shard.count != count {
            return Err(Error::Merge(format!(
                "{} is shard {}/{}, but {} is one of {count}",
                dir.display(),
                info.shard.index,
                info.shard.count,
                shard_dirs[0].display()
            )));
        }
        let slot = &mut seen[info.shard.index as usize];
        if let Some(other) = slot {
            return Err(Error::Merge(format!(
                "{} and {} are both shard {}/{count}",
                other.display(),
                dir.display(),
                info.shard.index
            )));
        }
        *slot = Some(dir);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&i| seen[i as usize].is_none())
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(Error::Merge(format!(
            "shards {} are missing; the merged files would not be those of one run",
            missing.join(", ")
        )));
    }
    Ok(first.config.clone())
}

/// Merges `shard_dirs` into `out`; nothing is created in `out` when the shards are refused.
pub fn merge(shard_dirs: &[PathBuf], out: &Path) -> Result<String> {
    let started = Instant::now();
    if shard_dirs.is_empty() {
        return Err(Error::Invalid(
            "merge needs at least one shard folder".into(),
        ));
    }
    let infos: Vec<ShardInfo> = shard_dirs
        .iter()
        .map(|d| read_shard_info(d))
        .collect::<Result<_>>()?;
    let mut cfg = common_config(shard_dirs, &infos)?;
    cfg.out = out.to_path_buf();
    let rows = run::merge_scene_rows(shard_dirs)?;
    let mut timings: Vec<SolverTiming> = Vec::new();
    for d in shard_dirs {
        timings.extend(csv_rows::read_rows::<SolverTiming>(&d.join("timings.csv"))?);
    }
    // Accuracy, attributions and the paper2d table do not depend on the shard: the first's.
    let first = &shard_dirs[0];
    let accuracy: Vec<crate::schema::accuracy::AccuracyRow> =
        csv_rows::read_rows(&first.join("accuracy.csv"))?;
    let paper2d: Vec<crate::schema::paper2d::Paper2dRow> =
        csv_rows::read_rows(&first.join("paper2d.csv"))?;
    let latency: Vec<crate::schema::accuracy::LatencyRow> =
        csv_rows::read_rows(&first.join("accuracy_latency.csv"))?;

    crate::bench::run::pipeline::check_writable(out)?;
    bench_scenes::write(&out.join("scenes.csv"), &rows)?;
    csv_rows::write_rows(&out.join("timings.csv"), &timings)?;
    csv_rows::write_rows(&out.join("accuracy.csv"), &accuracy)?;
    csv_rows::write_rows(&out.join("paper2d.csv"), &paper2d)?;
    csv_rows::write_rows(&out.join("accuracy_latency.csv"), &latency)?;
    let zoo: Vec<crate::schema::zoo::ZooRow> = csv_rows::read_rows(&first.join("zoo.csv"))?;
    csv_rows::write_rows(&out.join("zoo.csv"), &zoo)?;
    copy_tree(&first.join("xai"), &out.join("xai"))?;
    copy_tree(&first.join("renders"), &out.join("renders"))?;
    write_bytes_atomically(&out.join("README.md"), RESULTS_README.as_bytes())?;
    report::report(
        &cfg,
        out,
        &infos[0].solvers,
        Shard::ALL,
        &serde_json::json!({ "merged_from": shard_dirs }),
        started,
    )
}

fn copy_tree(from: &Path, to: &Path) -> Result<()> {
    if !from.exists() {
        return Ok(());
    }
    std::fs::create_dir_all(to).map_err(|e| Error::io(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if src.is_dir() {
            copy_tree(&src, &dst)?;
        } else {
            let bytes = std::fs::read(&src).map_err(|e| Error::io(&src, e))?;
            write_bytes_atomically(&dst, &bytes)?;
        }
    }
    Ok(())
}
