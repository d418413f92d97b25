//! README.md states numbers about the committed reference run (`results/reference/`) only inside
//! generated blocks, and this test keeps those blocks equal to what the reference files say.
//!
//! A generated block is the text between `<!-- generated:NAME -->` and `<!-- /generated:NAME -->`
//! (each marker on a line of its own). For every block the test knows (`bench-time`,
//! `headline`, `leaderboard`), it renders the text from `summary.json`, `leaderboard.csv` and
//! `correlation.csv`, read by column name, and asserts that README.md holds exactly that text.
//! It also asserts that:
//!
//! - every block appears exactly once, and README.md has no generated block the test does not
//!   render (a hand-written block would go unchecked);
//! - README.md has at most 200 lines;
//! - outside the generated blocks no line states a measurement-like number: a decimal number
//!   followed by `%` or `mm`, or an integer followed by `%` (except in "95% CI"). Integers with
//!   `mm` (definitions such as "final error ≤ 5 mm") are allowed.
//!
//! After `results/reference/` is regenerated, rewrite the blocks instead of checking them:
//!
//! ```sh
//! IKNET_BENCH_BLESS_README=1 cargo test --release --test readme_numbers
//! ```
//!
//! and review the change to README.md (`git diff README.md`) before committing it.
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Set to `1` to rewrite README.md's generated blocks from the reference files.
const BLESS_VAR: &str = "IKNET_BENCH_BLESS_README";
const README_MAX_LINES: usize = 200;
/// Rows of the leaderboard shown in README.md (the rest is in `leaderboard.md`).
const LEADERBOARD_ROWS: usize = 12;
const LEADERBOARD_MD: &str = "results/reference/leaderboard.md";
const BALANCE_STUDY_MD: &str = "results/reference/balance_study.md";

/// One CSV row: column name → cell text.
type Row = HashMap<String, String>;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn reference_file(name: &str) -> PathBuf {
    root().join("results/reference").join(name)
}

fn read_csv(name: &str) -> Vec<Row> {
    let path = reference_file(name);
    let mut reader = csv::Reader::from_path(&path)
        .unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
    let headers = reader
        .headers()
        .unwrap_or_else(|e| panic!("{}: no header: {e}", path.display()))
        .clone();
    reader
        .records()
        .map(|record| {
            let record = record.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            headers
                .iter()
                .zip(record.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn cell<'a>(row: &'a Row, column: &str) -> &'a str {
    row.get(column)
        .unwrap_or_else(|| panic!("no column `{column}` in row {row:?}"))
}

fn number(row: &Row, column: &str) -> f64 {
    let text = cell(row, column);
    text.parse()
        .unwrap_or_else(|e| panic!("column `{column}`: `{text}` is not a number: {e}"))
}

/// The reference run's files that README.md reports on.
struct Reference {
    /// `leaderboard.csv`, in rank order.
    leaderboard: Vec<Row>,
    correlation: Vec<Row>,
    summary: serde_json::Value,
}

impl Reference {
    fn load() -> Self {
        let summary_path = reference_file("summary.json");
        let summary_text = std::fs::read_to_string(&summary_path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", summary_path.display()));
        let summary = serde_json::from_str(&summary_text)
            .unwrap_or_else(|e| panic!("{}: {e}", summary_path.display()));
        Reference {
            leaderboard: read_csv("leaderboard.csv"),
            correlation: read_csv("correlation.csv"),
            summary,
        }
    }

    fn solver(&self, name: &str) -> &Row {
        self.leaderboard
            .iter()
            .find(|r| cell(r, "solver") == name)
            .unwrap_or_else(|| panic!("leaderboard.csv has no row for `{name}`"))
    }

    /// The rows of solvers run by the paper's executor (`direct`): no `+executor` suffix.
    fn direct_rows(&self) -> impl Iterator<Item = &Row> {
        self.leaderboard
            .iter()
            .filter(|r| !cell(r, "solver").contains('+'))
    }

    /// The highest-ranked zoo network (an `<architecture>-s<seed>` row, run `direct`).
    fn best_zoo_network(&self) -> &Row {
        let architectures: Vec<&str> = self
            .config("zoo_architectures")
            .as_array()
            .expect("summary.json: config.zoo_architectures is a list")
            .iter()
            .map(|a| a.as_str().expect("architecture names are strings"))
            .collect();
        self.direct_rows()
            .find(|r| {
                let solver = cell(r, "solver");
                architectures.iter().any(|a| {
                    solver
                        .strip_prefix(a)
                        .and_then(|rest| rest.strip_prefix("-s"))
                        .is_some_and(|seed| seed.chars().all(|c| c.is_ascii_digit()))
                })
            })
            .expect("leaderboard.csv has a zoo network row")
    }

    fn study(&self, scope: &str, outcome: &str, design: &str) -> &Row {
        self.correlation
            .iter()
            .find(|r| {
                cell(r, "scope") == scope
                    && cell(r, "outcome") == outcome
                    && cell(r, "design") == design
            })
            .unwrap_or_else(|| panic!("correlation.csv has no row {scope} / {outcome} / {design}"))
    }

    fn config(&self, key: &str) -> &serde_json::Value {
        self.summary
            .get("config")
            .and_then(|c| c.get(key))
            .unwrap_or_else(|| panic!("summary.json has no config.{key}"))
    }
}

/// `x` with `decimals` decimals and a typographic minus sign.
fn fixed(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}").replace('-', "−")
}

/// An integer with thousands separators: 2000 → "2,000".
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A percentage column with its CI columns: "71.9% [69.9, 73.8]".
fn pct_with_ci(row: &Row, column: &str) -> String {
    let stem = column.trim_end_matches("_pct");
    format!(
        "{}% [{}, {}]",
        fixed(number(row, column), 1),
        fixed(number(row, &format!("{stem}_ci_lo")), 1),
        fixed(number(row, &format!("{stem}_ci_hi")), 1)
    )
}

/// An effect of `correlation.csv` with its CI and verdict:
/// "0.005 [−0.050, 0.065], no evidence …".
fn effect_with_verdict(row: &Row) -> String {
    format!(
        "{} [{}, {}], {}",
        fixed(number(row, "effect"), 3),
        fixed(number(row, "ci_lo"), 3),
        fixed(number(row, "ci_hi"), 3),
        cell(row, "verdict")
    )
}

fn render_bench_time(reference: &Reference) -> String {
    let seconds = reference.summary["total_s"]
        .as_f64()
        .expect("summary.json: total_s is a number");
    format!(
        "- `./scripts/bench.sh` with the default configuration, after compiling: {} s (the \
         reference run's `total_s` in `results/reference/summary.json`).\n",
        thousands(seconds.round() as u64)
    )
}

fn render_headline(reference: &Reference) -> String {
    let analytic = reference.solver("analytic");
    let planned = reference.solver("analytic+planned");
    let planned_filtered = reference.solver("analytic+planned+filtered");
    let best = reference.best_zoo_network();
    let collisions: Vec<f64> = reference
        .direct_rows()
        .map(|r| number(r, "collision_pct"))
        .collect();
    let lowest = collisions.iter().copied().fold(f64::INFINITY, f64::min);
    let highest = collisions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let suites: Vec<&str> = reference
        .config("suites")
        .as_array()
        .expect("summary.json: config.suites is a list")
        .iter()
        .map(|s| s.as_str().expect("suite names are strings"))
        .collect();
    let scenes = reference
        .config("scenes")
        .as_u64()
        .expect("summary.json: config.scenes is a count");
    let seed = reference
        .config("seed")
        .as_u64()
        .expect("summary.json: config.seed is a number");
    let clearance = reference.study("networks", "min_clearance_mm", "within_scene");
    let collided = reference.study("networks", "collided", "within_scene");

    let mut out = String::new();
    writeln!(
        out,
        "- Setup: the {} suites, {} certified-feasible scenes each (seed {seed}); {} \
         leaderboard rows.",
        suites
            .iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(" and "),
        thousands(scenes),
        reference.leaderboard.len()
    )
    .unwrap();
    writeln!(
        out,
        "- Run `direct` (the paper's executor), the exact analytic solver succeeds in {} of {} \
         scenes; the best network, `{}` (median IK error {} mm), in {}. Every `direct` solver \
         collides in {}–{}% of the scenes.",
        pct_with_ci(analytic, "success_5mm_pct"),
        thousands(number(analytic, "scenes") as u64),
        cell(best, "solver"),
        fixed(number(best, "ik_error_mm_median"), 2),
        pct_with_ci(best, "success_5mm_pct"),
        fixed(lowest, 1),
        fixed(highest, 1)
    )
    .unwrap();
    writeln!(
        out,
        "- Under the obstacle-aware executors, `analytic+planned` succeeds in {} with {}% \
         collisions, `analytic+planned+filtered` in {} with {}%.",
        pct_with_ci(planned, "success_5mm_pct"),
        fixed(number(planned, "collision_pct"), 1),
        pct_with_ci(planned_filtered, "success_5mm_pct"),
        fixed(number(planned_filtered, "collision_pct"), 1)
    )
    .unwrap();
    writeln!(
        out,
        "- The paper's claim that more balanced attributions go with safer motion, tested within \
         scenes between networks (controlling ln(1 + IK error), {} rows on {} scenes): balance \
         vs minimum clearance {}; vs collision {} ([balance_study.md]({BALANCE_STUDY_MD})).",
        thousands(number(clearance, "n") as u64),
        thousands(number(clearance, "n_units") as u64),
        effect_with_verdict(clearance),
        effect_with_verdict(collided)
    )
    .unwrap();
    out
}

fn render_leaderboard(reference: &Reference) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "The top {LEADERBOARD_ROWS} of the {} rows of `results/reference/leaderboard.csv`:",
        reference.leaderboard.len()
    )
    .unwrap();
    out.push('\n');
    out.push_str(
        "| rank (group) | solver | success % [95% CI] | collision % | IK error mm (median) | \
         final error mm (median) |\n",
    );
    out.push_str("|---|---|---|---:|---:|---:|\n");
    for row in reference.leaderboard.iter().take(LEADERBOARD_ROWS) {
        writeln!(
            out,
            "| {} ({}) | `{}` | {} | {} | {} | {} |",
            cell(row, "rank"),
            cell(row, "rank_group"),
            cell(row, "solver"),
            pct_with_ci(row, "success_5mm_pct").replace('%', ""),
            fixed(number(row, "collision_pct"), 1),
            fixed(number(row, "ik_error_mm_median"), 2),
            fixed(number(row, "final_error_mm_median"), 2)
        )
        .unwrap();
    }
    out.push('\n');
    writeln!(
        out,
        "Every row, with success at 10 and 20 mm, the paired difference to the analytic solver, \
         per-stratum rates and the planning failures: [leaderboard.md]({LEADERBOARD_MD})."
    )
    .unwrap();
    out
}

/// The blocks README.md must hold, each rendered from the reference files.
fn expected_blocks(reference: &Reference) -> Vec<(&'static str, String)> {
    vec![
        ("bench-time", render_bench_time(reference)),
        ("headline", render_headline(reference)),
        ("leaderboard", render_leaderboard(reference)),
    ]
}

fn open_marker(name: &str) -> String {
    format!("<!-- generated:{name} -->")
}

fn close_marker(name: &str) -> String {
    format!("<!-- /generated:{name} -->")
}

/// Byte range of the body of block `name` (between its marker lines) in `text`.
fn block_range(text: &str, name: &str) -> std::ops::Range<usize> {
    let open = format!("{}\n", open_marker(name));
    let close = format!("{}\n", close_marker(name));
    let starts: Vec<usize> = text.match_indices(&open).map(|(i, _)| i).collect();
    assert_eq!(
        starts.len(),
        1,
        "README.md must hold the line `{}` exactly once",
        open_marker(name)
    );
    let body_start = starts[0] + open.len();
    let body_end = body_start
        + text[body_start..]
            .find(&close)
            .unwrap_or_else(|| panic!("README.md: `{}` is never closed", open_marker(name)));
    body_start..body_end
}

/// Names of every generated block opened in `text`.
fn block_names(text: &str) -> Vec<String> {
    let prefix = "<!-- generated:";
    text.lines()
        .filter_map(|line| line.trim().strip_prefix(prefix))
        .filter_map(|rest| rest.strip_suffix(" -->"))
        .map(str::to_string)
        .collect()
}

/// `text` with the bodies of every generated block removed, as (line number, line) pairs.
fn lines_outside_blocks(text: &str) -> Vec<(usize, &str)> {
    let mut inside: Option<String> = None;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        match &inside {
            Some(name) if trimmed == close_marker(name) => inside = None,
            Some(_) => {}
            None => match trimmed
                .strip_prefix("<!-- generated:")
                .and_then(|r| r.strip_suffix(" -->"))
            {
                Some(name) => inside = Some(name.to_string()),
                None => out.push((i + 1, line)),
            },
        }
    }
    out
}

/// Measurement-like numbers in `line`: a decimal number followed by `%` or `mm`, or an integer
/// followed by `%` (except "95% CI").
fn measurement_like_numbers(line: &str) -> Vec<String> {
    let chars: Vec<char> = line.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit() || (i > 0 && chars[i - 1].is_alphanumeric()) {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len()
            && (chars[i].is_ascii_digit()
                || ((chars[i] == '.' || chars[i] == ',')
                    && chars.get(i + 1).is_some_and(char::is_ascii_digit)))
        {
            i += 1;
        }
        let token: String = chars[start..i].iter().collect();
        let mut j = i;
        if chars
            .get(j)
            .is_some_and(|c| *c == ' ' || *c == '\u{a0}' || *c == '\u{202f}')
        {
            j += 1;
        }
        let rest: String = chars[j..].iter().collect();
        let decimal = token.contains('.');
        let percent = rest.starts_with('%') && !rest.starts_with("% CI");
        let millimetres = rest.starts_with("mm") && decimal;
        if percent {
            found.push(format!("{token}%"));
        } else if millimetres {
            found.push(format!("{token} mm"));
        }
    }
    found
}

fn check_outside_blocks(text: &str) {
    let offending: Vec<String> = lines_outside_blocks(text)
        .into_iter()
        .flat_map(|(n, line)| {
            measurement_like_numbers(line)
                .into_iter()
                .map(move |number| format!("line {n}: `{number}` in: {line}"))
        })
        .collect();
    assert!(
        offending.is_empty(),
        "README.md states measurement-like numbers outside its generated blocks; state \
         reference numbers in a generated block (tests/readme_numbers.rs) and other \
         measurements in docs/findings.md:\n{}",
        offending.join("\n")
    );
}

fn check_length(text: &str) {
    let lines = text.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, more than {README_MAX_LINES}: move detail to docs/"
    );
}

fn bless(path: &Path, text: &str, blocks: &[(&str, String)]) -> String {
    let mut text = text.to_string();
    for (name, body) in blocks {
        let range = block_range(&text, name);
        if text[range.clone()] != *body {
            eprintln!("README.md: rewrote the generated block `{name}`");
            text.replace_range(range, body);
        }
    }
    std::fs::write(path, &text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    text
}

#[test]
fn readme_states_the_reference_run_as_its_files_say() {
    let path = root().join("README.md");
    let mut text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let reference = Reference::load();
    let blocks = expected_blocks(&reference);

    let mut known: Vec<&str> = blocks.iter().map(|(name, _)| *name).collect();
    known.sort_unstable();
    let mut present = block_names(&text);
    present.sort();
    assert_eq!(
        present, known,
        "README.md's generated blocks differ from the ones this test renders"
    );

    if std::env::var(BLESS_VAR).is_ok_and(|v| v == "1") {
        text = bless(&path, &text, &blocks);
    }
    let stale: Vec<String> = blocks
        .iter()
        .filter(|(name, body)| text[block_range(&text, name)] != **body)
        .map(|(name, body)| {
            format!(
                "block `{name}` differs from results/reference/.\n--- README.md:\n{}--- \
                 expected:\n{body}",
                &text[block_range(&text, name)]
            )
        })
        .collect();
    assert!(
        stale.is_empty(),
        "{}\nIf results/reference/ changed on purpose, run `{BLESS_VAR}=1 cargo test --release \
         --test readme_numbers` and review the diff.",
        stale.join("\n")
    );
    check_length(&text);
    check_outside_blocks(&text);
}

#[test]
fn measurement_like_numbers_are_recognised() {
    assert_eq!(
        measurement_like_numbers("succeeds in 71.9% of 2,000 scenes, 3.55 mm off"),
        ["71.9%", "3.55 mm"]
    );
    assert_eq!(measurement_like_numbers("collides in 27% of them"), ["27%"]);
    assert!(measurement_like_numbers("final error ≤ 5 mm, Wilson 95% CI, 1.2 GB, s2").is_empty());
}

#[test]
fn thousands_separators() {
    assert_eq!(thousands(7), "7");
    assert_eq!(thousands(1085), "1,085");
    assert_eq!(thousands(60000), "60,000");
    assert_eq!(thousands(1234567), "1,234,567");
}
