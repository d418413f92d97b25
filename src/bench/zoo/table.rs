//! `zoo.csv`: how each zoo network of a run was trained (recipe, best epoch, training time,
//! weights digest), from the zoo's manifest and each member's `model.json`; rendered as the
//! report's zoo section.
use crate::bench::report::document::{Block, Table};
use crate::bench::zoo::manifest::ZooManifest;
use crate::error::Result;
use crate::nets::import::checkpoint::load_metadata;
use crate::nets::{Architecture, InputEncoding};
use crate::schema::zoo::ZooRow;
use crate::solvers::registry::MODEL_FILE;
use std::path::Path;

/// A row for every solver spec that is a member folder of `zoo_dir` pinned by its manifest, in
/// the order of `specs`.
pub fn rows(zoo_dir: &Path, specs: &[String]) -> Result<Vec<ZooRow>> {
    let Some(manifest) = ZooManifest::read(zoo_dir)? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for spec in specs {
        let folder = Path::new(spec);
        if folder.parent() != Some(zoo_dir) {
            continue;
        }
        let Some(entry) = folder
            .file_name()
            .and_then(|n| manifest.member(&n.to_string_lossy()))
        else {
            continue;
        };
        let meta = load_metadata(&folder.join(MODEL_FILE))?;
        out.push(ZooRow {
            solver: entry.name.clone(),
            architecture: Architecture::parse(&entry.architecture)
                .map_err(|e| e.context(format!("{}: {}", manifest_file(zoo_dir), entry.name)))?,
            seed: entry.seed,
            input_encoding: InputEncoding::parse(&entry.input_encoding)
                .map_err(|e| e.context(format!("{}: {}", manifest_file(zoo_dir), entry.name)))?,
            samples: entry.samples,
            max_epochs: entry.max_epochs,
            best_epoch: meta.training.metrics.get("best_epoch").copied(),
            best_val_loss: meta.training.metrics.get("best_val_loss").copied(),
            training_seconds: entry.training_seconds,
            weights_sha256: meta.weights_sha256,
        });
    }
    Ok(out)
}

fn manifest_file(zoo_dir: &Path) -> String {
    zoo_dir
        .join(crate::bench::zoo::manifest::MANIFEST_FILE)
        .display()
        .to_string()
}

/// The report's zoo section (`zoo.md`).
pub fn blocks(rows: &[ZooRow]) -> Vec<Block> {
    if rows.is_empty() {
        return vec![Block::Paragraph("No zoo networks in this run.".into())];
    }
    let opt = |v: Option<f64>, digits: usize| v.map_or("–".into(), |v| format!("{v:.digits$}"));
    let t = Table::with_columns(
        "network | input | samples | max epochs | best epoch | best val loss | training (s) | weights SHA-256",
    )
    .with_rows(rows, |r| {
        vec![
            r.solver.clone(),
            r.input_encoding.name().to_string(),
            r.samples.to_string(),
            r.max_epochs.to_string(),
            opt(r.best_epoch, 0),
            opt(r.best_val_loss, 5),
            opt(r.training_seconds, 0),
            r.weights_sha256.chars().take(12).collect(),
        ]
    });
    vec![
        Block::Paragraph(
            "How each zoo network was trained (from the zoo's manifest.json and model.json; \
             training time is wall clock where the member was trained, two members at a time \
             on the machine's cores):"
                .into(),
        ),
        Block::Table(t),
    ]
}
