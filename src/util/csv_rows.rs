//! Typed result files: every result CSV is a list of one `#[derive(Serialize, Deserialize)]` row
//! type, written and read with the csv crate, so a column is added in one place and every field is
//! quoted as CSV requires. Row types may nest structs (e.g. a scene row plus the bench's
//! attribution columns); the csv crate writes headers only for flat structs, so the header comes
//! from `header_of`, which walks the nesting.
//!
//! Numbers are written with a fixed number of decimals so that files are byte-identical across
//! runs and thread counts: `fixed::<N>` always formats (NaN prints as `NaN`), `finite::<N>` writes an
//! empty cell for a non-finite value (read back as NaN), `finite_opt::<N>` an empty cell for `None`.
use crate::error::{Error, Result};
use crate::util::atomic_file::write_atomically;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::Path;

/// `{x:.N}` whatever `x` is.
pub fn fixed<const N: usize, S: Serializer>(x: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.collect_str(&format_args!("{x:.N$}"))
}

/// `{x:.N}` for a finite `x`, else an empty cell.
pub fn finite<const N: usize, S: Serializer>(
    x: &f64,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.collect_str(&format_args!("{x:.N$}"))
    } else {
        s.serialize_str("")
    }
}

/// `{x:.N}` for a finite `Some(x)`, else an empty cell.
pub fn finite_opt<const N: usize, S: Serializer>(
    x: &Option<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match x {
        Some(v) if v.is_finite() => s.collect_str(&format_args!("{v:.N$}")),
        _ => s.serialize_str(""),
    }
}

/// Rust's shortest round-trip `Display` of `x` (not the csv crate's ryu form: `3` not `3.0`).
pub fn display<S: Serializer>(x: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// Rust's `Debug` form of `x` (always with a decimal point or exponent: `3.0`, `1e-7`).
pub fn debug<S: Serializer>(x: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.collect_str(&format_args!("{x:?}"))
}

/// `display` for `Some(x)`, else an empty cell.
pub fn display_opt<S: Serializer>(x: &Option<f64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    match x {
        Some(v) => s.collect_str(v),
        None => s.serialize_str(""),
    }
}

/// Reads a number cell; an empty cell (written for "none" or a non-finite value) is NaN. Parsing
/// goes through the csv crate's own number reader, so a bad cell's error names its column.
pub fn nan_if_empty<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Reads an optional number cell; empty = `None`.
pub fn none_if_empty<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<f64>, D::Error> {
    Option::<f64>::deserialize(d)
}

/// Defines `#[serde(with = "csv_rows::NAME")]` modules: a number cell with `$decimals` decimals
/// written by `$write` ([`finite`] / [`finite_opt`]: empty when not finite / `None`) and read back
/// by `$read` ([`nan_if_empty`] / [`none_if_empty`]).
macro_rules! cell_format {
    ($(#[$doc:meta])* $name:ident, $ty:ty, $write:ident, $read:ident, $decimals:literal) => {
        $(#[$doc])*
        pub mod $name {
            use serde::Serializer;

            pub use super::$read as deserialize;

            pub fn serialize<S: Serializer>(x: &$ty, s: S) -> std::result::Result<S::Ok, S::Error> {
                super::$write::<$decimals, S>(x, s)
            }
        }
    };
}

cell_format!(
    /// 6 decimals, empty = NaN: the pair the per-scene rows use for every metric.
    finite6, f64, finite, nan_if_empty, 6
);
cell_format!(
    /// 4 decimals, empty = NaN: percentages that may be undefined (leaderboard planning shares).
    finite4, f64, finite, nan_if_empty, 4
);
cell_format!(
    /// 3 decimals, empty = NaN: wall-clock times in ms.
    finite3, f64, finite, nan_if_empty, 3
);
cell_format!(
    /// An optional number with 6 decimals; empty = `None`.
    finite6_opt, Option<f64>, finite_opt, none_if_empty, 6
);
cell_format!(
    /// 5 decimals, empty = `None`: effects, confidence bounds and p-values of the study tables.
    finite5_opt, Option<f64>, finite_opt, none_if_empty, 5
);

/// The column names of a row type: its field names, a struct-valued field contributing its own
/// fields in its place (as the csv crate writes the values).
pub fn header_of<T: Serialize + Default>() -> Vec<String> {
    super::csv_header::column_names(&T::default()).unwrap_or_default()
}

/// A row type of a result file: its columns in order.
pub trait CsvRow: Serialize + DeserializeOwned {
    fn columns() -> Vec<String>;
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    let line = e.position().map(|p| p.line());
    match (line, e.kind()) {
        (Some(line), csv::ErrorKind::Deserialize { err, .. }) => Error::CsvField {
            path: path.to_path_buf(),
            line,
            field: err
                .field()
                .map(|f| f.to_string())
                .unwrap_or_else(|| "?".into()),
            message: err.kind().to_string(),
        },
        _ => Error::Csv {
            path: path.to_path_buf(),
            message: e.to_string(),
        },
    }
}

/// Writes `rows` under the header of `T` to `path` atomically (nothing appears on failure).
pub fn write_rows<T: CsvRow>(path: &Path, rows: &[T]) -> Result<()> {
    write_atomically(path, |w| {
        let mut csv = csv::WriterBuilder::new().has_headers(false).from_writer(w);
        csv.write_record(T::columns())
            .map_err(|e| csv_error(path, e))?;
        for r in rows {
            csv.serialize(r).map_err(|e| csv_error(path, e))?;
        }
        csv.flush().map_err(|e| Error::io(path, e))
    })
}

/// Writes a table whose columns are known only at run time (a chain's joints), atomically.
pub fn write_table(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<()> {
    write_atomically(path, |w| {
        let mut csv = csv::WriterBuilder::new().has_headers(false).from_writer(w);
        csv.write_record(header).map_err(|e| csv_error(path, e))?;
        for r in rows {
            csv.write_record(r).map_err(|e| csv_error(path, e))?;
        }
        csv.flush().map_err(|e| Error::io(path, e))
    })
}

/// The rows as CSV text (for callers that embed or hash it).
pub fn to_csv_string<T: CsvRow>(rows: &[T]) -> Result<String> {
    let mut csv = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let path = Path::new("<memory>");
    csv.write_record(T::columns())
        .map_err(|e| csv_error(path, e))?;
    for r in rows {
        csv.serialize(r).map_err(|e| csv_error(path, e))?;
    }
    let bytes = csv
        .into_inner()
        .map_err(|e| Error::Invalid(format!("csv buffer: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::Invalid(format!("csv text: {e}")))
}

/// One row as (column, cell text) pairs, exactly as the CSV would hold them.
pub fn named_fields<T: CsvRow>(row: &T) -> Result<Vec<(String, String)>> {
    let text = to_csv_string(std::slice::from_ref(row))?;
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| csv_error(Path::new("<memory>"), e))?
        .iter()
        .map(String::from)
        .collect();
    let record = rdr
        .records()
        .next()
        .transpose()
        .map_err(|e| csv_error(Path::new("<memory>"), e))?
        .unwrap_or_default();
    Ok(header
        .into_iter()
        .zip(record.iter().map(String::from))
        .collect())
}

/// Reads a file written by `write_rows::<T>`; the header must be exactly `T`'s columns, and a bad
/// cell names the file, line and field.
pub fn read_rows<T: CsvRow>(path: &Path) -> Result<Vec<T>> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rdr = csv::Reader::from_reader(f);
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| csv_error(path, e))?
        .iter()
        .map(String::from)
        .collect();
    let expected = T::columns();
    if header != expected {
        let missing: Vec<&String> = expected.iter().filter(|c| !header.contains(c)).collect();
        return Err(Error::Csv {
            path: path.to_path_buf(),
            message: format!(
                "unexpected header (written by another version?); missing columns: {missing:?}"
            ),
        });
    }
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| csv_error(path, e))?;
        let line = rec.position().map_or(0, |p| p.line());
        let row: T = rec.deserialize(None).map_err(|e| match e.kind() {
            csv::ErrorKind::Deserialize { err, .. } => Error::CsvField {
                path: path.to_path_buf(),
                line,
                field: err
                    .field()
                    .and_then(|i| expected.get(i as usize).cloned())
                    .unwrap_or_else(|| "?".into()),
                message: err.kind().to_string(),
            },
            _ => csv_error(path, e),
        })?;
        rows.push(row);
    }
    Ok(rows)
}

/// Implements `CsvRow` for a struct whose columns are its field names (a nested struct's in its
/// place).
#[macro_export]
macro_rules! flat_csv_row {
    ($($t:ty),+ $(,)?) => {
        $(impl $crate::util::csv_rows::CsvRow for $t {
            fn columns() -> Vec<String> {
                $crate::util::csv_rows::header_of::<$t>()
            }
        })+
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
    struct Part {
        name: String,
        #[serde(serialize_with = "finite::<3, _>", deserialize_with = "nan_if_empty")]
        value: f64,
    }
    #[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
    struct Extra {
        #[serde(
            serialize_with = "finite_opt::<2, _>",
            deserialize_with = "none_if_empty"
        )]
        when: Option<f64>,
    }
    #[derive(Debug, Default, Clone, PartialEq, Serialize, Deserialize)]
    struct Nested {
        part: Part,
        extra: Extra,
    }
    flat_csv_row!(Part, Nested);

    /// A struct in the middle of a row: its columns stand in its place, renames respected.
    #[test]
    fn header_walks_nested_structs() {
        #[derive(Default, Serialize)]
        struct Middle {
            #[serde(rename = "renamed")]
            b: u64,
            c: Option<String>,
        }
        #[derive(Default, Serialize)]
        struct Row {
            a: bool,
            middle: Middle,
            nested: Nested,
            d: f64,
        }
        assert_eq!(
            header_of::<Row>(),
            ["a", "renamed", "c", "name", "value", "when", "d"]
        );
        // A sequence is no cell: no header rather than a wrong one.
        #[derive(Default, Serialize)]
        struct WithList {
            v: Vec<f64>,
        }
        assert!(header_of::<WithList>().is_empty());
    }

    #[test]
    fn nested_rows_round_trip_with_quoting_and_empty_cells() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        let rows = vec![
            Nested {
                part: Part {
                    name: "a,\"b\"".into(),
                    value: 1.0 / 3.0,
                },
                extra: Extra { when: None },
            },
            Nested {
                part: Part {
                    name: "c".into(),
                    value: f64::INFINITY,
                },
                extra: Extra { when: Some(2.5) },
            },
        ];
        write_rows(&path, &rows).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "name,value,when\n\"a,\"\"b\"\"\",0.333,\nc,,2.50\n");
        let back: Vec<Nested> = read_rows(&path).unwrap();
        assert_eq!(back[0].part.name, "a,\"b\"");
        assert_eq!(back[0].part.value, 0.333);
        assert!(back[1].part.value.is_nan());
        assert_eq!(back[1].extra.when, Some(2.5));
    }

    #[test]
    fn a_bad_cell_names_file_line_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.csv");
        std::fs::write(&path, "name,value\nok,1.0\nbad,abc\n").unwrap();
        let e = read_rows::<Part>(&path).unwrap_err().to_string();
        assert!(
            e.contains("bad.csv") && e.contains(":3:") && e.contains("value"),
            "{e}"
        );
        std::fs::write(&path, "name,other\nok,1.0\n").unwrap();
        let e = read_rows::<Part>(&path).unwrap_err().to_string();
        assert!(e.contains("bad.csv") && e.contains("value"), "{e}");
    }

    #[test]
    fn fixed_prints_nan_and_finite_prints_empty() {
        #[derive(Default, Serialize, Deserialize)]
        struct Both {
            #[serde(serialize_with = "fixed::<2, _>")]
            a: f64,
            #[serde(serialize_with = "finite::<2, _>")]
            b: f64,
        }
        flat_csv_row!(Both);
        let s = to_csv_string(&[Both {
            a: f64::NAN,
            b: f64::NAN,
        }])
        .unwrap();
        assert_eq!(s, "a,b\nNaN,\n");
    }
}
