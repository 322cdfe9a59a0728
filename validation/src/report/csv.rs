//! CSV of signals: one header row, one column per signal, values in Rust's shortest round-trip
//! form (so a reader gets back exactly the recorded `f64`); non-finite values are written as
//! `NaN`, `inf`, `-inf`.

use crate::error::{Result, ValidationError};

/// A table of equally long numeric columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Columns, each as long as the first.
    pub columns: Vec<Vec<f64>>,
}

impl Csv {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a column.
    pub fn column(mut self, name: impl Into<String>, values: Vec<f64>) -> Self {
        self.header.push(name.into());
        self.columns.push(values);
        self
    }

    /// Renders the table; errors if the columns differ in length or a name needs quoting.
    pub fn render(&self, what: &str) -> Result<String> {
        let bad = |m: String| ValidationError::Report {
            what: what.into(),
            message: m,
        };
        let rows = self.columns.first().map_or(0, Vec::len);
        for (name, c) in self.header.iter().zip(&self.columns) {
            if c.len() != rows {
                return Err(bad(format!(
                    "column `{name}` has {} rows, expected {rows}",
                    c.len()
                )));
            }
            if name.contains([',', '"', '\n', '\r']) {
                return Err(bad(format!(
                    "column name `{name}` contains a comma, quote or newline"
                )));
            }
        }
        let mut out = self.header.join(",");
        out.push('\n');
        for r in 0..rows {
            for (i, c) in self.columns.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&c[r].to_string());
            }
            out.push('\n');
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_values() {
        let v = vec![0.1, -1e-300, 12345.678901234567];
        let s = Csv::new()
            .column("t", vec![0.0, 1.0, 2.0])
            .column("e", v.clone())
            .render("x")
            .unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "t,e");
        for (k, l) in lines[1..].iter().enumerate() {
            let back: f64 = l.split(',').nth(1).unwrap().parse().unwrap();
            assert_eq!(back, v[k]);
        }
    }

    #[test]
    fn ragged_or_bad_names_are_errors() {
        assert!(Csv::new()
            .column("a", vec![1.0])
            .column("b", vec![])
            .render("x")
            .is_err());
        assert!(Csv::new().column("a,b", vec![1.0]).render("x").is_err());
    }
}
