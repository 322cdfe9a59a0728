//! Two more dependency-free SVG figures for the validation-v2 report (issue 15, items 5 and 7):
//!
//! * [`Heatmap`] — a grid of cells coloured by a signed value on a diverging scale centred at 0
//!   (Okabe–Ito green below 0 = candidate better, vermillion above), each labelled with its value;
//!   a cell without a finite value is drawn grey, hatched and labelled `n/a`, never dropped or
//!   coloured as if it were 0. A marked cell (e.g. "the 95 % interval excludes 0") carries `*`.
//! * [`ForestPlot`] — one row per paired comparison: the median paired difference as a dot and
//!   its interval as a bar, a dashed line at 0, the row label on the left and `median [lo, hi],
//!   n` on the right. Generic over a list of [`ForestRow`] (label, median, lo, hi, n), so any
//!   comparison — the claims' headlines, the per-loop comparisons — can be drawn.
//!
//! Both validate their input at render time and return [`ValidationError::Report`] naming the
//! figure and the offending row or cell.

use super::svg::{esc, nice_ticks, tick_label};
use crate::error::{Result, ValidationError};
use std::fmt::Write as _;

fn bad(what: &str, message: String) -> ValidationError {
    ValidationError::Report {
        what: what.to_string(),
        message,
    }
}

/// A heatmap: `values[r][c]` for row labels `rows` and column labels `cols`.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title (first line).
    pub title: String,
    /// Subtitle (second line: units, colour meaning).
    pub subtitle: String,
    /// Name of the row factor.
    pub row_key: String,
    /// Name of the column factor.
    pub col_key: String,
    /// Row labels (top to bottom).
    pub rows: Vec<String>,
    /// Column labels (left to right).
    pub cols: Vec<String>,
    /// Cell values, `rows.len()` rows of `cols.len()` values; non-finite = no value.
    pub values: Vec<Vec<f64>>,
    /// Cells marked with `*` (same shape as `values`, or empty for none).
    pub marks: Vec<Vec<bool>>,
    /// Decimals of the cell labels.
    pub decimals: usize,
}

impl Heatmap {
    fn check(&self) -> Result<()> {
        let what = format!("heatmap `{}`", self.title);
        if self.rows.is_empty() || self.cols.is_empty() {
            return Err(bad(
                &what,
                format!(
                    "{} rows x {} columns; allowed: at least 1 x 1",
                    self.rows.len(),
                    self.cols.len()
                ),
            ));
        }
        if self.values.len() != self.rows.len() {
            return Err(bad(
                &what,
                format!(
                    "{} value rows for {} row labels",
                    self.values.len(),
                    self.rows.len()
                ),
            ));
        }
        for (i, r) in self.values.iter().enumerate() {
            if r.len() != self.cols.len() {
                return Err(bad(
                    &what,
                    format!(
                        "row {} has {} values for {} columns",
                        i + 1,
                        r.len(),
                        self.cols.len()
                    ),
                ));
            }
        }
        if !self.marks.is_empty()
            && (self.marks.len() != self.rows.len()
                || self.marks.iter().any(|m| m.len() != self.cols.len()))
        {
            return Err(bad(
                &what,
                "marks must have the shape of values (or be empty)".into(),
            ));
        }
        Ok(())
    }

    /// Width and height of the rendered SVG, px.
    pub fn size(&self) -> (f64, f64) {
        let (cw, ch, left, top) = (92.0, 34.0, 130.0, 84.0);
        (
            (left + cw * self.cols.len() as f64 + 20.0).max(560.0),
            top + ch * self.rows.len() as f64 + 40.0,
        )
    }

    /// Several heatmaps side by side in one SVG document (each keeps its own colour scale).
    ///
    /// # Errors
    /// No maps, or any map's own error.
    pub fn side_by_side(maps: &[Heatmap]) -> Result<String> {
        if maps.is_empty() {
            return Err(bad("heatmap row", "no heatmaps".into()));
        }
        let mut x = 0.0;
        let mut h: f64 = 0.0;
        let mut inner = String::new();
        for m in maps {
            let svg = m.render()?;
            let (w, hh) = m.size();
            // A nested <svg> placed at x: the document's own root, offset.
            inner.push_str(&svg.trim_end().replacen(
                "<svg ",
                &format!("<svg x=\"{x}\" y=\"0\" "),
                1,
            ));
            x += w;
            h = h.max(hh);
        }
        Ok(format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{x}" height="{h}" viewBox="0 0 {x} {h}">{inner}</svg>
"#
        ))
    }

    /// The heatmap as a standalone SVG document.
    ///
    /// # Errors
    /// No rows or columns; `values` or `marks` not of the shape rows × cols.
    pub fn render(&self) -> Result<String> {
        self.check()?;
        let (cw, ch, left, top) = (92.0, 34.0, 130.0, 84.0);
        let (w, h) = self.size();
        let vmax = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="{w}" height="{h}" fill="white"/>"#
        );
        s.push_str(r##"<defs><pattern id="hatch" width="6" height="6" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="6" height="6" fill="#e4e4e4"/><line x1="0" y1="0" x2="0" y2="6" stroke="#aaa" stroke-width="2"/></pattern></defs>"##);
        let _ = write!(
            s,
            r##"<text x="8" y="18" font-size="13" font-weight="bold" fill="#111">{}</text><text x="8" y="36" fill="#333">{}</text>"##,
            esc(&self.title),
            esc(&self.subtitle)
        );
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#111">{}</text><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#111">{}</text>"##,
            left + cw * self.cols.len() as f64 / 2.0,
            top - 26.0,
            esc(&self.col_key),
            left - 8.0,
            top - 8.0,
            esc(&self.row_key)
        );
        for (ci, c) in self.cols.iter().enumerate() {
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#333">{}</text>"##,
                left + cw * (ci as f64 + 0.5),
                top - 8.0,
                esc(c)
            );
        }
        for (ri, r) in self.rows.iter().enumerate() {
            let y = top + ch * ri as f64;
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#333">{}</text>"##,
                left - 8.0,
                y + ch / 2.0 + 4.0,
                esc(r)
            );
            for ci in 0..self.cols.len() {
                let x = left + cw * ci as f64;
                let v = self.values[ri][ci];
                let mark = self.marks.get(ri).and_then(|m| m.get(ci)).copied() == Some(true);
                let (fill, label, ink) = if v.is_finite() {
                    let t = if vmax > 0.0 {
                        (v / vmax).clamp(-1.0, 1.0)
                    } else {
                        0.0
                    };
                    let (r0, g0, b0) = if t < 0.0 {
                        (0.0, 158.0, 115.0)
                    } else {
                        (213.0, 94.0, 0.0)
                    };
                    let a = 0.85 * t.abs();
                    let mix = |c: f64| (255.0 + (c - 255.0) * a).round() as u8;
                    let d = self.decimals;
                    (
                        format!("#{:02x}{:02x}{:02x}", mix(r0), mix(g0), mix(b0)),
                        format!("{v:+.d$}{}", if mark { "*" } else { "" }),
                        if a > 0.55 { "#fff" } else { "#111" },
                    )
                } else {
                    ("url(#hatch)".to_string(), "n/a".to_string(), "#555")
                };
                let _ = write!(
                    s,
                    r##"<rect x="{x:.1}" y="{y:.1}" width="{cw}" height="{ch}" fill="{fill}" stroke="#fff"/><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{ink}">{}</text>"##,
                    x + cw / 2.0,
                    y + ch / 2.0 + 4.0,
                    esc(&label)
                );
            }
        }
        s.push_str("</svg>\n");
        Ok(s)
    }
}

/// Longest row label drawn in a forest plot, characters (longer labels end in `…`).
pub const LABEL_CHARS: usize = 66;

/// One row of a forest plot: a paired comparison's point value and interval.
#[derive(Debug, Clone, PartialEq)]
pub struct ForestRow {
    /// Row label (what was compared, under which conditions).
    pub label: String,
    /// Point value (e.g. the median paired difference).
    pub median: f64,
    /// Lower end of the interval (`None`: no interval, e.g. n < 2).
    pub lo: Option<f64>,
    /// Upper end of the interval.
    pub hi: Option<f64>,
    /// Number of pairs.
    pub n: usize,
}

/// A forest plot of [`ForestRow`]s (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ForestPlot {
    /// Title.
    pub title: String,
    /// Label of the value axis (with units and the sign convention).
    pub x_label: String,
    /// The rows, top to bottom.
    pub rows: Vec<ForestRow>,
    /// Decimals of the numbers on the right.
    pub decimals: usize,
}

impl ForestPlot {
    /// Checks the rows: at least one; each with a non-empty label, a finite median, n ≥ 1, both
    /// interval ends or neither, finite, and lo ≤ median ≤ hi.
    ///
    /// # Errors
    /// [`ValidationError::Report`] naming the plot and the first bad row.
    pub fn check(&self) -> Result<()> {
        let what = format!("forest plot `{}`", self.title);
        if self.rows.is_empty() {
            return Err(bad(
                &what,
                "no rows; allowed: at least one comparison".into(),
            ));
        }
        for (i, r) in self.rows.iter().enumerate() {
            let e = |m: String| bad(&what, format!("row {} (`{}`): {m}", i + 1, r.label));
            if r.label.trim().is_empty() {
                return Err(e("empty label".into()));
            }
            if !r.median.is_finite() {
                return Err(e(format!("median {}; allowed: finite", r.median)));
            }
            if r.n == 0 {
                return Err(e("n = 0; allowed: n >= 1".into()));
            }
            match (r.lo, r.hi) {
                (None, None) => {}
                (Some(lo), Some(hi)) => {
                    if !(lo.is_finite() && hi.is_finite()) {
                        return Err(e(format!("interval [{lo}, {hi}]; allowed: finite ends")));
                    }
                    if !(lo <= r.median && r.median <= hi) {
                        return Err(e(format!(
                            "interval [{lo}, {hi}] does not contain the median {}; allowed: lo <= median <= hi",
                            r.median
                        )));
                    }
                }
                _ => return Err(e("one interval end given; allowed: both or neither".into())),
            }
        }
        Ok(())
    }

    /// The forest plot as a standalone SVG document.
    ///
    /// # Errors
    /// See [`ForestPlot::check`].
    pub fn render(&self) -> Result<String> {
        self.check()?;
        let longest = self
            .rows
            .iter()
            .map(|r| r.label.chars().count())
            .max()
            .unwrap_or(0)
            .min(LABEL_CHARS) as f64;
        // 7 px per character bounds a 12-px sans-serif label (measured in Chromium: the
        // longest labels of a real report were cut at 6.3 px per character).
        let left = 16.0 + 7.0 * longest;
        let (pw, right, top, rh) = (340.0, 210.0, 40.0, 22.0);
        let w = left + pw + right;
        let h = top + rh * self.rows.len() as f64 + 48.0;
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for r in &self.rows {
            for v in [Some(r.median), r.lo, r.hi].into_iter().flatten() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if hi - lo <= 0.0 {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = 0.06 * (hi - lo);
        let (x0, x1) = (lo - pad, hi + pad);
        let px = |v: f64| left + (v - x0) / (x1 - x0) * pw;
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="{w:.0}" height="{h:.0}" fill="white"/>"#
        );
        let _ = write!(
            s,
            r##"<text x="8" y="20" font-size="13" font-weight="bold" fill="#111">{}</text>"##,
            esc(&self.title)
        );
        let bottom = top + rh * self.rows.len() as f64;
        let (ticks, step) = nice_ticks(x0, x1, 6);
        for t in ticks {
            let x = px(t);
            let _ = write!(
                s,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{bottom:.1}" stroke="#eee"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" font-size="11" fill="#333">{}</text>"##,
                bottom + 15.0,
                tick_label(t, step)
            );
        }
        let z = px(0.0);
        let _ = write!(
            s,
            r##"<line x1="{z:.1}" y1="{:.1}" x2="{z:.1}" y2="{bottom:.1}" stroke="#555" stroke-dasharray="4,3"/>"##,
            top - 6.0
        );
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#111">{}</text>"##,
            left + pw / 2.0,
            bottom + 34.0,
            esc(&self.x_label)
        );
        let d = self.decimals;
        for (i, r) in self.rows.iter().enumerate() {
            let y = top + rh * (i as f64 + 0.5);
            if i % 2 == 0 {
                let _ = write!(
                    s,
                    r##"<rect x="0" y="{:.1}" width="{w:.0}" height="{rh}" fill="#f7f7f7"/>"##,
                    y - rh / 2.0
                );
            }
            let mut label: String = r.label.chars().take(LABEL_CHARS - 1).collect();
            if r.label.chars().count() > LABEL_CHARS - 1 {
                label.push('…');
            }
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#111">{}</text>"##,
                left - 8.0,
                y + 4.0,
                esc(&label)
            );
            let colour = match (r.lo, r.hi) {
                (_, Some(hi)) if hi < 0.0 => "#009E73",
                (Some(lo), _) if lo > 0.0 => "#D55E00",
                _ => "#555555",
            };
            if let (Some(a), Some(b)) = (r.lo, r.hi) {
                let _ = write!(
                    s,
                    r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"/>"##,
                    px(a),
                    px(b)
                );
            }
            let _ = write!(
                s,
                r##"<circle cx="{:.1}" cy="{y:.1}" r="4" fill="{colour}"/>"##,
                px(r.median)
            );
            let num = match (r.lo, r.hi) {
                (Some(a), Some(b)) => format!("{:+.d$} [{a:+.d$}, {b:+.d$}], n={}", r.median, r.n),
                _ => format!("{:+.d$} (no interval), n={}", r.median, r.n),
            };
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#111">{}</text>"##,
                left + pw + 10.0,
                y + 4.0,
                esc(&num)
            );
        }
        s.push_str("</svg>\n");
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(label: &str, m: f64, lo: Option<f64>, hi: Option<f64>, n: usize) -> ForestRow {
        ForestRow {
            label: label.into(),
            median: m,
            lo,
            hi,
            n,
        }
    }

    fn plot(rows: Vec<ForestRow>) -> ForestPlot {
        ForestPlot {
            title: "t".into(),
            x_label: "x".into(),
            rows,
            decimals: 2,
        }
    }

    #[test]
    fn forest_plot_rejects_bad_rows_naming_them() {
        let cases = [
            (vec![], "no rows"),
            (vec![row("", 1.0, None, None, 3)], "empty label"),
            (vec![row("a", f64::NAN, None, None, 3)], "median NaN"),
            (vec![row("a", 1.0, None, None, 0)], "n = 0"),
            (vec![row("a", 1.0, Some(0.0), None, 3)], "one interval end"),
            (
                vec![
                    row("ok", 0.0, None, None, 1),
                    row("b", 1.0, Some(2.0), Some(3.0), 3),
                ],
                "row 2 (`b`): interval [2, 3] does not contain",
            ),
            (
                vec![row("c", 1.0, Some(f64::NEG_INFINITY), Some(3.0), 3)],
                "finite ends",
            ),
        ];
        for (rows, want) in cases {
            let e = plot(rows).render().unwrap_err().to_string();
            assert!(e.contains("forest plot `t`") && e.contains(want), "{e}");
        }
    }

    #[test]
    fn forest_plot_draws_one_dot_per_row_and_bars_only_for_intervals() {
        let svg = plot(vec![
            row("better", -2.0, Some(-3.0), Some(-1.0), 20),
            row("worse", 1.0, Some(0.5), Some(1.5), 20),
            row("unclear", 0.1, Some(-0.5), Some(0.7), 20),
            row("single <pair>", 0.3, None, None, 1),
        ])
        .render()
        .unwrap();
        assert_eq!(svg.matches("<circle").count(), 4);
        assert_eq!(svg.matches("stroke-width=\"2\"").count(), 3);
        // Colour follows the interval: green below 0, vermillion above, grey across.
        assert!(svg.contains(r##"<circle cx="##));
        assert_eq!(svg.matches("fill=\"#009E73\"").count(), 1);
        assert_eq!(svg.matches("fill=\"#D55E00\"").count(), 1);
        assert!(svg.contains("single &lt;pair&gt;"));
        assert!(svg.contains("+0.30 (no interval), n=1"));
        assert!(svg.contains("-2.00 [-3.00, -1.00], n=20"));
        assert!(!svg.contains("NaN"));
    }

    fn map(values: Vec<Vec<f64>>) -> Heatmap {
        Heatmap {
            title: "m".into(),
            subtitle: "s".into(),
            row_key: "r".into(),
            col_key: "c".into(),
            rows: vec!["r1".into(), "r2".into()],
            cols: vec!["c1".into(), "c2".into()],
            values,
            marks: vec![],
            decimals: 1,
        }
    }

    #[test]
    fn heatmap_marks_non_finite_cells_and_never_panics() {
        let svg = map(vec![vec![f64::NAN, -1.0], vec![f64::INFINITY, 2.0]])
            .render()
            .unwrap();
        assert_eq!(svg.matches(">n/a<").count(), 2);
        assert_eq!(svg.matches("url(#hatch)").count(), 2);
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert!(svg.contains(">-1.0<") && svg.contains(">+2.0<"));
        // All cells without a value: still renders, every cell marked.
        let svg = map(vec![vec![f64::NAN; 2]; 2]).render().unwrap();
        assert_eq!(svg.matches(">n/a<").count(), 4);
    }

    #[test]
    fn heatmaps_side_by_side_are_offset_and_checked() {
        let a = map(vec![vec![1.0, -1.0]; 2]);
        let svg = Heatmap::side_by_side(&[a.clone(), a.clone()]).unwrap();
        assert_eq!(svg.matches("<svg").count(), 3);
        assert!(svg.contains(r#"<svg x="0" y="0" "#) && svg.contains(r#"<svg x="560" y="0" "#));
        assert!(svg.contains(r#"width="1120""#));
        assert!(Heatmap::side_by_side(&[]).is_err());
        let mut bad = a;
        bad.values.pop();
        assert!(Heatmap::side_by_side(&[map(vec![vec![0.0; 2]; 2]), bad]).is_err());
    }

    #[test]
    fn heatmap_shape_errors_are_typed() {
        for (v, want) in [
            (vec![vec![1.0, 2.0]], "1 value rows for 2 row labels"),
            (
                vec![vec![1.0, 2.0], vec![1.0]],
                "row 2 has 1 values for 2 columns",
            ),
        ] {
            let e = map(v).render().unwrap_err().to_string();
            assert!(e.contains("heatmap `m`") && e.contains(want), "{e}");
        }
        let mut m = map(vec![vec![1.0, 2.0]; 2]);
        m.marks = vec![vec![true]];
        assert!(m.render().is_err());
        m.marks = vec![vec![true, false], vec![false, false]];
        assert_eq!(m.render().unwrap().matches("*<").count(), 1);
        m.rows.clear();
        m.values.clear();
        m.marks.clear();
        assert!(m.render().unwrap_err().to_string().contains("0 rows"));
    }
}
