//! `scenes.csv` read back as named columns: every report is a function of this file alone.
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

pub struct SceneTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    index: HashMap<String, usize>,
}

impl SceneTable {
    pub fn read(path: &Path) -> Result<Self> {
        let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        let mut rdr = csv::Reader::from_reader(f);
        let header: Vec<String> = rdr
            .headers()
            .map_err(|e| Error::Csv {
                path: path.into(),
                message: e.to_string(),
            })?
            .iter()
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| Error::Csv {
                path: path.into(),
                message: e.to_string(),
            })?;
            rows.push(rec.iter().map(String::from).collect());
        }
        let index = header
            .iter()
            .enumerate()
            .map(|(i, h)| (h.clone(), i))
            .collect();
        let t = SceneTable {
            header,
            rows,
            index,
        };
        for c in [
            "solver",
            "suite",
            "index",
            "status",
            "contact_onsets",
            "min_clearance_mm",
            "final_error_mm",
            "contact_time_s",
        ] {
            t.col(c).map_err(|_| Error::Csv {
                path: path.into(),
                message: format!("missing column `{c}`"),
            })?;
        }
        Ok(t)
    }

    pub fn col(&self, name: &str) -> Result<usize> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| Error::Invalid(format!("scenes table has no column `{name}`")))
    }

    /// Numeric value of a cell; empty or unparsable cells are NaN (e.g. "never reached").
    pub fn num(&self, row: &[String], name: &str) -> f64 {
        self.index
            .get(name)
            .and_then(|&i| row.get(i))
            .and_then(|s| s.parse().ok())
            .unwrap_or(f64::NAN)
    }

    pub fn text<'a>(&self, row: &'a [String], name: &str) -> &'a str {
        self.index
            .get(name)
            .and_then(|&i| row.get(i))
            .map(String::as_str)
            .unwrap_or("")
    }

    /// Solvers in order of first appearance.
    pub fn solvers(&self) -> Vec<String> {
        let mut seen = Vec::new();
        for r in &self.rows {
            let s = self.text(r, "solver").to_string();
            if !seen.contains(&s) {
                seen.push(s);
            }
        }
        seen
    }
}
