//! The paper's figures and the summary metrics of one closed-loop run
//! (docs/design.md §7). Reads results; runs nothing (simulating is
//! [`crate::master`]'s, the scenario [`crate::paper`]'s).
//!
//! Input is a [`Table`]: a `time` column and columns named
//! `component.variable` with the components `plant` and `controller` and the
//! variable names of docs/design.md §5 (`plant.eta.x`, `plant.immersion`,
//! `controller.disturbanceEstimate.X`, ...). A table comes from the master's
//! results in memory ([`Table::from_row_major`]) or from its `results.csv`
//! ([`Table::from_csv_path`]).
//!
//! - [`metrics::summarize`] computes the [`metrics::Summary`] written to
//!   `summary.json`.
//! - [`figures::draw_all`] draws the PNG figures, optionally with a second run
//!   (the same scenario with `observer.order = 2`) beside the first.
//!
//! The figures' text is drawn with DejaVu Sans, embedded in the binary from
//! `assets/fonts/` (licence beside it), so drawing needs no font installed on
//! the machine and no system font library.

pub mod figures;
pub mod metrics;
#[cfg(test)]
mod tests;

pub use figures::draw_all;
pub use metrics::{summarize, Summary};

use std::fmt;
use std::path::{Path, PathBuf};

/// What can go wrong while reading a table, computing metrics or drawing.
#[derive(Debug)]
pub enum ReportError {
    /// A file could not be read, written or created.
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A CSV text is malformed.
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Column lengths disagree, there is no row, or time is not increasing.
    Shape(String),
    /// A column the metric or figure needs is not in the table.
    MissingColumn(String),
    /// The embedded font could not be registered with the plotting library.
    Font(String),
    /// Plotting or PNG encoding failed for one figure.
    Draw {
        /// The figure being drawn.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReportError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ReportError::Parse { line, message } => write!(f, "CSV line {line}: {message}"),
            ReportError::Shape(m) => write!(f, "malformed results table: {m}"),
            ReportError::MissingColumn(c) => write!(f, "results table has no column `{c}`"),
            ReportError::Font(m) => write!(f, "font for the figures unavailable: {m}"),
            ReportError::Draw { path, message } => {
                write!(f, "drawing {} failed: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for ReportError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ReportError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Results of one run: a time column and named value columns of the same
/// length. Names are `component.variable` (e.g. `plant.eta.x`); integer and
/// boolean outputs are stored as numbers (true = 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    time: Vec<f64>,
    columns: Vec<(String, Vec<f64>)>,
}

impl Table {
    /// A table from a time column and named columns. Every column must have
    /// as many values as `time`, there must be at least one row, times must
    /// be finite and non-decreasing, and names must be unique and not `time`.
    pub fn new(time: Vec<f64>, columns: Vec<(String, Vec<f64>)>) -> Result<Table, ReportError> {
        if time.is_empty() {
            return Err(ReportError::Shape("no rows".into()));
        }
        if let Some(k) = time.iter().position(|t| !t.is_finite()) {
            return Err(ReportError::Shape(format!("time of row {k} is not finite")));
        }
        if let Some(k) = time.windows(2).position(|w| w[1] < w[0]) {
            return Err(ReportError::Shape(format!(
                "time decreases from row {k} to row {}",
                k + 1
            )));
        }
        for (i, (name, values)) in columns.iter().enumerate() {
            if values.len() != time.len() {
                return Err(ReportError::Shape(format!(
                    "column `{name}` has {} values, time has {}",
                    values.len(),
                    time.len()
                )));
            }
            if name == "time" || columns[..i].iter().any(|(n, _)| n == name) {
                return Err(ReportError::Shape(format!("duplicate column `{name}`")));
            }
        }
        Ok(Table { time, columns })
    }

    /// A table from the master's in-memory layout: `names[0]` is `time`,
    /// `data` holds `names.len()` values per row, row after row.
    pub fn from_row_major<S: AsRef<str>>(names: &[S], data: &[f64]) -> Result<Table, ReportError> {
        let n = names.len();
        if n == 0 || names[0].as_ref() != "time" {
            return Err(ReportError::Shape("the first column must be `time`".into()));
        }
        if !data.len().is_multiple_of(n) {
            return Err(ReportError::Shape(format!(
                "{} values do not fill rows of {n} columns",
                data.len()
            )));
        }
        let column = |j: usize| {
            data.iter()
                .skip(j)
                .step_by(n)
                .copied()
                .collect::<Vec<f64>>()
        };
        let columns = (1..n)
            .map(|j| (names[j].as_ref().to_string(), column(j)))
            .collect();
        Table::new(column(0), columns)
    }

    /// A table from CSV text: a header line of names, the first of which is
    /// `time`, then one line of numbers per row (`nan`, `inf`, `-inf`
    /// accepted; names may be double-quoted; blank lines are skipped).
    pub fn from_csv_str(text: &str) -> Result<Table, ReportError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or(ReportError::Parse {
            line: 1,
            message: "empty file, expected a header line".into(),
        })?;
        let names: Vec<String> = header
            .split(',')
            .map(|s| s.trim().trim_matches('"').to_string())
            .collect();
        let mut data = Vec::new();
        for (i, line) in lines {
            let before = data.len();
            for field in line.split(',') {
                let v = field
                    .trim()
                    .parse::<f64>()
                    .map_err(|_| ReportError::Parse {
                        line: i + 1,
                        message: format!("`{}` is not a number", field.trim()),
                    })?;
                data.push(v);
            }
            if data.len() - before != names.len() {
                return Err(ReportError::Parse {
                    line: i + 1,
                    message: format!(
                        "{} fields, the header has {}",
                        data.len() - before,
                        names.len()
                    ),
                });
            }
        }
        Table::from_row_major(&names, &data)
    }

    /// A table from a CSV file such as the master's `results.csv` (format of
    /// [`Table::from_csv_str`]).
    pub fn from_csv_path(path: &Path) -> Result<Table, ReportError> {
        let text = std::fs::read_to_string(path).map_err(|source| ReportError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Table::from_csv_str(&text)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Always false: a table has at least one row.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The time column (s).
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// Column names, without `time`, in table order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|(n, _)| n.as_str())
    }

    /// The column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The column `name`, or [`ReportError::MissingColumn`].
    pub fn require(&self, name: &str) -> Result<&[f64], ReportError> {
        self.column(name)
            .ok_or_else(|| ReportError::MissingColumn(name.to_string()))
    }

    /// Adds or replaces the column `name`; its length must equal
    /// [`Table::len`].
    pub fn set_column(&mut self, name: &str, values: Vec<f64>) -> Result<(), ReportError> {
        if values.len() != self.len() {
            return Err(ReportError::Shape(format!(
                "column `{name}` has {} values, time has {}",
                values.len(),
                self.len()
            )));
        }
        if name == "time" {
            return Err(ReportError::Shape("`time` is not a value column".into()));
        }
        match self.columns.iter_mut().find(|(n, _)| n == name) {
            Some((_, v)) => *v = values,
            None => self.columns.push((name.to_string(), values)),
        }
        Ok(())
    }

    /// The medium phase per row (1 submerged, 2 crossing, 3 in air):
    /// `plant.phase` if present, else derived from `plant.immersion` λ
    /// (1 if λ ≥ 1, 3 if λ ≤ 0, 2 otherwise).
    pub fn phases(&self) -> Result<Vec<i32>, ReportError> {
        if let Some(p) = self.column("plant.phase") {
            return Ok(p.iter().map(|v| v.round() as i32).collect());
        }
        let lambda = self.require("plant.immersion")?;
        Ok(lambda
            .iter()
            .map(|&l| {
                if l >= 1.0 {
                    1
                } else if l <= 0.0 {
                    3
                } else {
                    2
                }
            })
            .collect())
    }
}
