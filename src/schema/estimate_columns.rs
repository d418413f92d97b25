//! The estimate columns the study tables share (`correlation.csv`, `failure_attribution.csv`):
//! an estimate's 95% CI and its p-value, raw and Benjamini–Hochberg adjusted over the table's
//! family of tests.
use crate::stats;
use crate::util::csv_rows;
use serde::ser::SerializeStruct;
use serde::{Deserialize, Serialize, Serializer};

/// The columns `ci_lo, ci_hi, p_value, p_bh` of one estimate: 5 decimals, empty where undefined
/// (see `Serialize`). `p_bh` is filled in by [`adjust_bh`] once the whole family is known.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct EstimateColumns {
    pub ci_lo: Option<f64>,
    pub ci_hi: Option<f64>,
    pub p_value: Option<f64>,
    pub p_bh: Option<f64>,
}

/// One number format for the whole group: `csv_rows::finite_opt::<5>` per cell.
impl Serialize for EstimateColumns {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        struct Cell(Option<f64>);
        impl Serialize for Cell {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                csv_rows::finite_opt::<5, S>(&self.0, s)
            }
        }
        let mut row = s.serialize_struct("EstimateColumns", 4)?;
        row.serialize_field("ci_lo", &Cell(self.ci_lo))?;
        row.serialize_field("ci_hi", &Cell(self.ci_hi))?;
        row.serialize_field("p_value", &Cell(self.p_value))?;
        row.serialize_field("p_bh", &Cell(self.p_bh))?;
        row.end()
    }
}

/// Benjamini–Hochberg over the tests of `family` that have a p-value: sets their `p_bh`.
pub fn adjust_bh<'a>(family: impl IntoIterator<Item = &'a mut EstimateColumns>) {
    let mut tests: Vec<&mut EstimateColumns> =
        family.into_iter().filter(|t| t.p_value.is_some()).collect();
    let p: Vec<f64> = tests.iter().filter_map(|t| t.p_value).collect();
    if let Ok(adjusted) = stats::bh_adjust(&p) {
        for (t, a) in tests.iter_mut().zip(adjusted) {
            t.p_bh = Some(a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::flat_csv_row!(EstimateColumns);

    /// The hand-written `Serialize` writes the derived `Deserialize`'s columns: 5 decimals,
    /// empty for None, read back by name (`read_rows` checks the header).
    #[test]
    fn round_trips_through_a_csv_file() {
        let rows = vec![
            EstimateColumns {
                ci_lo: Some(-0.25),
                ci_hi: Some(1.0 / 3.0),
                p_value: Some(0.01),
                p_bh: None,
            },
            EstimateColumns::default(),
        ];
        let text = csv_rows::to_csv_string(&rows).unwrap();
        assert_eq!(
            text,
            "ci_lo,ci_hi,p_value,p_bh\n-0.25000,0.33333,0.01000,\n,,,\n"
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("inference.csv");
        csv_rows::write_rows(&path, &rows).unwrap();
        let back: Vec<EstimateColumns> = csv_rows::read_rows(&path).unwrap();
        assert_eq!(back[0].ci_hi, Some(0.33333));
        assert_eq!(back[1], EstimateColumns::default());
    }

    /// Hand-computed BH: p = (0.01, –, 0.04, 0.03) → ranks 1, 3, 2 of m = 3:
    /// 0.01·3/1 = 0.03, 0.03·3/2 = 0.045, 0.04·3/3 = 0.04 → step-up minimum 0.04 for both.
    #[test]
    fn adjusts_only_the_tests_with_a_p_value() {
        let mut t: Vec<EstimateColumns> = [Some(0.01), None, Some(0.04), Some(0.03)]
            .into_iter()
            .map(|p_value| EstimateColumns {
                p_value,
                ..Default::default()
            })
            .collect();
        adjust_bh(&mut t);
        let got: Vec<Option<f64>> = t.iter().map(|t| t.p_bh).collect();
        assert!((got[0].unwrap() - 0.03).abs() < 1e-12, "{got:?}");
        assert_eq!(got[1], None);
        assert!((got[2].unwrap() - 0.04).abs() < 1e-12, "{got:?}");
        assert!((got[3].unwrap() - 0.04).abs() < 1e-12, "{got:?}");
    }
}
