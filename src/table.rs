//! Numeric CSV tables (load series, measured track profiles, user spectra), read with polars.
//!
//! Every cell is read as text first and parsed here, so that a bad cell is reported with its
//! file, its line in the file (the header is line 1; comment lines are not counted) and the
//! column name, instead of a column silently turning into strings or nulls.

use crate::error::{truncate, Error, InputError};
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// A CSV file's numeric columns, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericTable {
    pub path: PathBuf,
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
    /// File line (1-based) of every data row; empty when unknown (then the header is taken as
    /// line 1 and every later line as a data row).
    pub lines: Vec<usize>,
}

impl NumericTable {
    /// Pick `--column` or the only column of the file.
    pub fn select_column(&self, column: Option<&str>) -> Result<(&[f64], String), Error> {
        match column {
            Some(c) => Ok((self.column(c)?, c.to_string())),
            None if self.names.len() == 1 => Ok((&self.columns[0], self.names[0].clone())),
            None => Err(InputError::new(format!(
                "the file has several columns ({}); choose one with --column",
                self.names.join(", ")
            ))
            .in_file(&self.path)
            .field("--column")
            .into()),
        }
    }

    /// Refuse a series whose range (max − min) is not a finite number (values near ±1.8e308).
    pub fn check_span(&self, lo: f64, hi: f64, column: &str) -> Result<(), Error> {
        if (hi - lo).is_finite() && (hi + lo).is_finite() {
            return Ok(());
        }
        Err(InputError::new(format!(
            "the series spans {} to {}: its cycle ranges overflow (exceed 1.8e308); scale the column",
            crate::render::num_exact(lo),
            crate::render::num_exact(hi)
        ))
        .in_file(&self.path)
        .field(format!("column {column}"))
        .into())
    }

    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Column by name, or an error that lists the columns the file has.
    pub fn column(&self, name: &str) -> Result<&[f64], Error> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => Err(InputError::new(format!(
                "no such column; the file has: {}",
                self.names.join(", ")
            ))
            .in_file(&self.path)
            .field("--column")
            .value(name)
            .into()),
        }
    }

    /// Index of a column by name, if present.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// File line of data row `i` (0-based) when the file has no comment or blank lines: the
    /// header is line 1. Prefer [`NumericTable::line_of`].
    pub fn line_of_row(i: usize) -> usize {
        i + 2
    }

    /// File line of data row `i` (0-based), counting comment and blank lines.
    pub fn line_of(&self, i: usize) -> usize {
        self.lines
            .get(i)
            .copied()
            .unwrap_or_else(|| Self::line_of_row(i))
    }

    /// 1-based position of column `name` in a row (the "column" of a CSV location), 0 when
    /// the table has no such column.
    pub fn col_of(&self, name: &str) -> usize {
        self.index_of(name).map_or(0, |i| i + 1)
    }

    /// An error about the cell of row `i` (0-based) in column `name`: file, line, cell number,
    /// column name and value.
    pub fn cell_error(
        &self,
        i: usize,
        name: &str,
        value: impl std::fmt::Display,
        msg: impl Into<String>,
    ) -> Error {
        InputError::new(msg)
            .in_file(&self.path)
            .at(self.line_of(i), self.col_of(name))
            .field(format!("column {name}"))
            .value(value)
            .into()
    }
}

/// Split one CSV line into cells (commas outside double quotes; quotes are kept).
fn split_cells(line: &str) -> Vec<&str> {
    let mut cells = Vec::new();
    let (mut start, mut quoted) = (0, false);
    for (i, b) in line.bytes().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b',' if !quoted => {
                cells.push(&line[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    cells.push(&line[start..]);
    cells
}

/// Read a CSV file with a header row whose cells are all finite numbers. Lines starting with
/// `#` are comments; blank lines are skipped. The file must be a regular UTF-8 file of at most
/// [`crate::input::MAX_CSV_BYTES`]. Errors name the file, the line (counting every line), the
/// cell number in the row (as the column of the location) and the column name.
pub fn read_numeric_csv(path: &Path) -> Result<NumericTable, Error> {
    let bytes = crate::input::read_bytes(path, crate::input::MAX_CSV_BYTES)?;
    if bytes.is_empty() {
        return Err(
            InputError::new("the file is empty; expected a header row and data rows")
                .in_file(path)
                .into(),
        );
    }
    let text = crate::input::text_from_bytes(bytes, path)?;
    parse_numeric_csv(&text, path)
}

/// Parse CSV `text` read from `origin` (see [`read_numeric_csv`]).
pub fn parse_numeric_csv(text: &str, origin: &Path) -> Result<NumericTable, Error> {
    let path = origin;
    // Structure first, with real line numbers: header, then rows of as many cells.
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut lines: Vec<usize> = Vec::new();
    let mut body = String::with_capacity(text.len());
    for (k, raw) in text.split('\n').enumerate() {
        let line_no = k + 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let cells = split_cells(line);
        match &header {
            None => {
                let names: Vec<String> = cells
                    .iter()
                    .map(|c| c.trim().trim_matches('"').to_string())
                    .collect();
                for (i, n) in names.iter().enumerate() {
                    if n.is_empty() {
                        return Err(InputError::new("empty column name in the header row")
                            .in_file(path)
                            .at(line_no, i + 1)
                            .into());
                    }
                    if let Some(j) = names[..i].iter().position(|m| m == n) {
                        return Err(InputError::new(format!(
                            "column name repeated (cells {} and {}); every column needs its own name",
                            j + 1,
                            i + 1
                        ))
                        .in_file(path)
                        .at(line_no, i + 1)
                        .field("header")
                        .value(n)
                        .into());
                    }
                }
                header = Some((line_no, names));
            }
            Some((hl, names)) => {
                if cells.len() != names.len() {
                    return Err(InputError::new(format!(
                        "the row has {} cells; the header (line {hl}) has {} columns ({})",
                        cells.len(),
                        names.len(),
                        names.join(", ")
                    ))
                    .in_file(path)
                    .at(line_no, cells.len().min(names.len()) + 1)
                    .into());
                }
                lines.push(line_no);
            }
        }
        body.push_str(line);
        body.push('\n');
    }
    let Some((_, header_names)) = header else {
        return Err(InputError::new(
            "the file has only comments or blank lines; expected a header row",
        )
        .in_file(path)
        .into());
    };
    if lines.is_empty() {
        return Err(InputError::new("the file has a header but no data rows")
            .in_file(path)
            .into());
    }
    let df = CsvReadOptions::default()
        .with_has_header(true)
        // Schema length 0: every column is read as text and parsed below.
        .with_infer_schema_length(Some(0))
        .into_reader_with_file_handle(std::io::Cursor::new(body.into_bytes()))
        .finish()
        .map_err(|e| {
            // polars' own wording (with hints about its options) is not for users: keep its
            // first sentence only.
            let msg = e.to_string();
            let first = msg
                .split(['\n', ';'])
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            Error::from(
                InputError::new(format!(
                    "not a readable CSV table: {}",
                    truncate(&first, 200)
                ))
                .in_file(path),
            )
        })?;
    if df.height() != lines.len() || df.width() != header_names.len() {
        // The structure check above and polars disagree (e.g. a quoted line break): fall back to
        // counting lines from the header.
        lines.clear();
    }
    let mut names = Vec::new();
    let mut columns = Vec::new();
    for (ci, col) in df.columns().iter().enumerate() {
        let name = col.name().to_string();
        let s = col
            .as_materialized_series()
            .str()
            .map_err(|e| Error::Other(format!("{}: column {name}: {e}", path.display())))?;
        let line_of = |i: usize| {
            lines
                .get(i)
                .copied()
                .unwrap_or_else(|| NumericTable::line_of_row(i))
        };
        let mut values = Vec::with_capacity(s.len());
        for (i, cell) in s.iter().enumerate() {
            let text = cell.unwrap_or("").trim();
            let v: f64 = text.parse().map_err(|_| {
                InputError::new(if text.is_empty() {
                    "empty cell; every cell must be a number".to_string()
                } else {
                    "not a number".to_string()
                })
                .in_file(path)
                .at(line_of(i), ci + 1)
                .field(format!("column {name}"))
                .value(format!("{:?}", truncate(text, 60)))
            })?;
            if !v.is_finite() {
                return Err(InputError::new(
                    "must be a finite number (NaN, inf and values beyond ±1.8e308 are refused)",
                )
                .in_file(path)
                .at(line_of(i), ci + 1)
                .field(format!("column {name}"))
                .value(truncate(text, 60))
                .into());
            }
            values.push(v);
        }
        names.push(name);
        columns.push(values);
    }
    Ok(NumericTable {
        path: path.to_path_buf(),
        names,
        columns,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("axlelife-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn reads_columns_and_skips_comments() {
        let p = write("ok.csv", "# a comment\nt,load_n\n0,1.5\n1,-2e3\n");
        let t = read_numeric_csv(&p).unwrap();
        assert_eq!(t.names, vec!["t", "load_n"]);
        assert_eq!(t.column("load_n").unwrap(), &[1.5, -2000.0]);
        let e = t.column("nope").unwrap_err().to_string();
        assert!(e.contains("t, load_n"), "{e}");
    }

    #[test]
    fn bad_cells_name_row_and_column() {
        let p = write("bad.csv", "t,load_n\n0,1.5\n1,abc\n");
        let e = read_numeric_csv(&p).unwrap_err().to_string();
        assert!(
            e.contains(":3:") && e.contains("load_n") && e.contains("abc"),
            "{e}"
        );
        let p = write("nan.csv", "t,load_n\n0,NaN\n");
        let e = read_numeric_csv(&p).unwrap_err().to_string();
        assert!(e.contains("finite"), "{e}");
        let p = write("empty.csv", "");
        assert!(read_numeric_csv(&p)
            .unwrap_err()
            .to_string()
            .contains("empty"));
        let p = write("hdr.csv", "t,load_n\n");
        assert!(read_numeric_csv(&p)
            .unwrap_err()
            .to_string()
            .contains("no data rows"));
    }
}
