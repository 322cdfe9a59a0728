//! A small, dependency-free SVG line-chart writer: axes with "nice" 1-2-5 ticks, tick labels,
//! axis labels, a title, a legend, several series (solid or dashed), shaded time bands (e.g. the
//! disturbance window) and min/max decimation for long signals, so a 10 s run at 1 kHz stays a
//! light file without losing its envelope. Non-finite samples break the line instead of
//! corrupting the path. Several charts compose into a [`Figure`] (a grid of panels).

use crate::error::{Result, ValidationError};
use std::fmt::Write as _;

/// Okabe–Ito colour-blind-safe palette.
const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442",
];

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Abscissae (same length as `y`).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Draw dashed.
    pub dashed: bool,
    /// Explicit stroke colour (CSS colour); `None` takes the palette colour of its position.
    pub colour: Option<String>,
}

impl Series {
    /// A solid series.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            dashed: false,
            colour: None,
        }
    }

    /// The same series with an explicit colour (e.g. one colour per controller across panels).
    pub fn colour(mut self, colour: &str) -> Self {
        self.colour = Some(colour.to_string());
        self
    }

    /// The same series, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A shaded vertical band `[x0, x1]` with a label (e.g. the disturbance window).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Left edge (data units).
    pub x0: f64,
    /// Right edge.
    pub x1: f64,
    /// Label drawn at the top of the band.
    pub label: String,
}

/// A line chart.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis (with units).
    pub x_label: String,
    /// Label of the vertical axis (with units).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Shaded bands.
    pub bands: Vec<Band>,
    /// Width in px.
    pub width: f64,
    /// Height in px.
    pub height: f64,
}

const MARGIN_L: f64 = 68.0;
const MARGIN_R: f64 = 16.0;
const MARGIN_T: f64 = 30.0;
const MARGIN_B: f64 = 44.0;

impl LineChart {
    /// An empty 640 × 300 chart.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            bands: Vec::new(),
            width: 640.0,
            height: 300.0,
        }
    }

    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a shaded band.
    pub fn band(mut self, x0: f64, x1: f64, label: impl Into<String>) -> Self {
        self.bands.push(Band {
            x0,
            x1,
            label: label.into(),
        });
        self
    }

    /// Sets the size in px.
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    fn check(&self) -> Result<()> {
        let bad = |m: String| ValidationError::Report {
            what: format!("chart `{}`", self.title),
            message: m,
        };
        if !(self.width >= 200.0
            && self.height >= 120.0
            && self.width.is_finite()
            && self.height.is_finite())
        {
            return Err(bad(format!(
                "size {}x{} px; allowed: at least 200x120",
                self.width, self.height
            )));
        }
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(bad(format!(
                    "series `{}`: {} x values but {} y values",
                    s.name,
                    s.x.len(),
                    s.y.len()
                )));
            }
        }
        Ok(())
    }

    /// The chart as a standalone SVG document. `id` must be unique within an HTML page (it
    /// names the clip path).
    pub fn render(&self, id: &str) -> Result<String> {
        self.check()?;
        let mut out = String::new();
        let _ = write!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif">"#,
            w = self.width,
            h = self.height
        );
        out.push_str(&format!(
            r#"<rect width="{}" height="{}" fill="white"/>"#,
            self.width, self.height
        ));
        self.render_into(&mut out, id, 0.0, 0.0);
        out.push_str("</svg>\n");
        Ok(out)
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
        let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if x.is_finite() && y.is_finite() {
                    xr = (xr.0.min(x), xr.1.max(x));
                    yr = (yr.0.min(y), yr.1.max(y));
                }
            }
        }
        let fix = |r: (f64, f64), pad: f64| {
            if !r.0.is_finite() {
                (0.0, 1.0)
            } else if r.1 - r.0 <= f64::EPSILON * r.0.abs().max(1e-300) {
                let d = if r.0 == 0.0 { 1.0 } else { 0.1 * r.0.abs() };
                (r.0 - d, r.1 + d)
            } else {
                let p = pad * (r.1 - r.0);
                (r.0 - p, r.1 + p)
            }
        };
        (fix(xr, 0.0), fix(yr, 0.05))
    }

    fn render_into(&self, out: &mut String, id: &str, ox: f64, oy: f64) {
        let (pw, ph) = (
            self.width - MARGIN_L - MARGIN_R,
            self.height - MARGIN_T - MARGIN_B,
        );
        let ((x0, x1), (y0, y1)) = self.ranges();
        let (xt, xstep) = nice_ticks(x0, x1, (pw / 80.0).clamp(2.0, 10.0) as usize);
        let (yt, ystep) = nice_ticks(y0, y1, (ph / 45.0).clamp(2.0, 8.0) as usize);
        let px = |x: f64| MARGIN_L + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| MARGIN_T + ph - (y - y0) / (y1 - y0) * ph;
        let cid = format!("clip-{}", sanitize_id(id));
        let _ = write!(out, r#"<g transform="translate({ox},{oy})">"#);
        let _ = write!(
            out,
            r#"<defs><clipPath id="{cid}"><rect x="{MARGIN_L}" y="{MARGIN_T}" width="{pw}" height="{ph}"/></clipPath></defs>"#
        );
        // Bands.
        for b in &self.bands {
            let (a, c) = (px(b.x0.max(x0)), px(b.x1.min(x1)));
            if c > a {
                let _ = write!(
                    out,
                    r##"<rect x="{a:.2}" y="{MARGIN_T}" width="{:.2}" height="{ph}" fill="#999" fill-opacity="0.15"/><text x="{:.2}" y="{:.2}" font-size="10" fill="#555" text-anchor="middle">{}</text>"##,
                    c - a,
                    0.5 * (a + c),
                    MARGIN_T + 11.0,
                    esc(&b.label)
                );
            }
        }
        // Grid and ticks.
        for &t in &xt {
            let x = px(t);
            let _ = write!(
                out,
                r##"<line x1="{x:.2}" y1="{MARGIN_T}" x2="{x:.2}" y2="{:.2}" stroke="#e5e5e5"/><text x="{x:.2}" y="{:.2}" font-size="11" text-anchor="middle" fill="#333">{}</text>"##,
                MARGIN_T + ph,
                MARGIN_T + ph + 15.0,
                tick_label(t, xstep)
            );
        }
        for &t in &yt {
            let y = py(t);
            let _ = write!(
                out,
                r##"<line x1="{MARGIN_L}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#e5e5e5"/><text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end" fill="#333">{}</text>"##,
                MARGIN_L + pw,
                MARGIN_L - 5.0,
                y + 4.0,
                tick_label(t, ystep)
            );
        }
        // Zero line, if inside.
        if y0 < 0.0 && y1 > 0.0 {
            let y = py(0.0);
            let _ = write!(
                out,
                r##"<line x1="{MARGIN_L}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#bbb"/>"##,
                MARGIN_L + pw
            );
        }
        // Frame.
        let _ = write!(
            out,
            r##"<rect x="{MARGIN_L}" y="{MARGIN_T}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
        );
        // Series.
        let _ = write!(
            out,
            r#"<g clip-path="url(#{cid})" fill="none" stroke-width="1.3" stroke-linejoin="round">"#
        );
        for (i, s) in self.series.iter().enumerate() {
            // The same colour as the series' legend entry (its own colour, else the palette's).
            let colour = esc(s.colour.as_deref().unwrap_or(PALETTE[i % PALETTE.len()]));
            let dash = if s.dashed {
                r#" stroke-dasharray="5,3""#
            } else {
                ""
            };
            let idx = decimate(&s.x, &s.y, x0, x1, pw as usize);
            let mut d = String::new();
            let mut pen_up = true;
            for k in idx {
                let (x, y) = (s.x[k], s.y[k]);
                if !(x.is_finite() && y.is_finite()) {
                    pen_up = true;
                    continue;
                }
                let _ = write!(
                    d,
                    "{}{:.2},{:.2}",
                    if pen_up { "M" } else { "L" },
                    px(x),
                    py(y)
                );
                pen_up = false;
            }
            if !d.is_empty() {
                let _ = write!(out, r#"<path d="{d}" stroke="{colour}"{dash}/>"#);
            }
        }
        out.push_str("</g>");
        // Title and axis labels.
        let _ = write!(
            out,
            r##"<text x="{:.2}" y="18" font-size="13" font-weight="bold" text-anchor="middle" fill="#111">{}</text>"##,
            MARGIN_L + pw / 2.0,
            esc(&self.title)
        );
        let _ = write!(
            out,
            r##"<text x="{:.2}" y="{:.2}" font-size="12" text-anchor="middle" fill="#111">{}</text>"##,
            MARGIN_L + pw / 2.0,
            self.height - 8.0,
            esc(&self.x_label)
        );
        let _ = write!(
            out,
            r##"<text transform="translate(14,{:.2}) rotate(-90)" font-size="12" text-anchor="middle" fill="#111">{}</text>"##,
            MARGIN_T + ph / 2.0,
            esc(&self.y_label)
        );
        // Legend (top right, inside the plot).
        if !self.series.is_empty() {
            let longest = self
                .series
                .iter()
                .map(|s| s.name.chars().count())
                .max()
                .unwrap_or(0) as f64;
            let lw = 34.0 + 6.2 * longest;
            let lh = 6.0 + 15.0 * self.series.len() as f64;
            // The corner whose box covers the fewest drawn points (ties: top right, top left,
            // bottom right, bottom left), so the legend hides as little data as possible.
            let corners = [
                (MARGIN_L + pw - lw - 6.0, MARGIN_T + 6.0),
                (MARGIN_L + 6.0, MARGIN_T + 6.0),
                (MARGIN_L + pw - lw - 6.0, MARGIN_T + ph - lh - 6.0),
                (MARGIN_L + 6.0, MARGIN_T + ph - lh - 6.0),
            ];
            let mut hidden = [0usize; 4];
            for s in &self.series {
                for k in decimate(&s.x, &s.y, x0, x1, pw as usize) {
                    let (x, y) = (s.x[k], s.y[k]);
                    if !(x.is_finite() && y.is_finite()) {
                        continue;
                    }
                    let (u, v) = (px(x), py(y));
                    for (h, &(cx, cy)) in hidden.iter_mut().zip(&corners) {
                        if u >= cx && u <= cx + lw && v >= cy && v <= cy + lh {
                            *h += 1;
                        }
                    }
                }
            }
            let best = (0..4).min_by_key(|&i| (hidden[i], i)).unwrap_or(0);
            let (lx, ly) = corners[best];
            let _ = write!(
                out,
                r##"<rect x="{lx:.2}" y="{ly:.2}" width="{lw:.2}" height="{lh:.2}" fill="white" fill-opacity="0.85" stroke="#aaa"/>"##
            );
            for (i, s) in self.series.iter().enumerate() {
                let colour = esc(s.colour.as_deref().unwrap_or(PALETTE[i % PALETTE.len()]));
                let dash = if s.dashed {
                    r#" stroke-dasharray="5,3""#
                } else {
                    ""
                };
                let y = ly + 13.0 + 15.0 * i as f64;
                let _ = write!(
                    out,
                    r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.2}" y="{:.2}" font-size="11" fill="#111">{}</text>"##,
                    lx + 6.0,
                    y - 4.0,
                    lx + 26.0,
                    y - 4.0,
                    lx + 30.0,
                    y,
                    esc(&s.name)
                );
            }
        }
        out.push_str("</g>");
    }
}

/// A grid of charts with an overall title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title above the grid.
    pub title: String,
    /// Panels, row-major.
    pub panels: Vec<LineChart>,
    /// Number of columns (≥ 1).
    pub columns: usize,
}

impl Figure {
    /// A figure of `panels` in `columns` columns.
    pub fn new(title: impl Into<String>, panels: Vec<LineChart>, columns: usize) -> Self {
        Self {
            title: title.into(),
            panels,
            columns: columns.max(1),
        }
    }

    /// The figure as a standalone SVG document (`id` as in [`LineChart::render`]). The cell
    /// size is the largest panel size.
    pub fn render(&self, id: &str) -> Result<String> {
        if self.panels.is_empty() {
            return Err(ValidationError::Report {
                what: format!("figure `{}`", self.title),
                message: "no panels".into(),
            });
        }
        for p in &self.panels {
            p.check()?;
        }
        let cw = self.panels.iter().map(|p| p.width).fold(0.0, f64::max);
        let ch = self.panels.iter().map(|p| p.height).fold(0.0, f64::max);
        let cols = self.columns.min(self.panels.len());
        let rows = self.panels.len().div_ceil(cols);
        let head = 28.0;
        let (w, h) = (cw * cols as f64, head + ch * rows as f64);
        let mut out = String::new();
        let _ = write!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif"><rect width="{w}" height="{h}" fill="white"/>"#
        );
        let _ = write!(
            out,
            r##"<text x="{:.2}" y="19" font-size="15" font-weight="bold" text-anchor="middle" fill="#000">{}</text>"##,
            w / 2.0,
            esc(&self.title)
        );
        for (i, p) in self.panels.iter().enumerate() {
            let (r, c) = (i / cols, i % cols);
            p.render_into(
                &mut out,
                &format!("{id}-{i}"),
                c as f64 * cw,
                head + r as f64 * ch,
            );
        }
        out.push_str("</svg>\n");
        Ok(out)
    }
}

/// Escapes text for XML/HTML.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

fn sanitize_id(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// "Nice" ticks covering [lo, hi]: a step of 1, 2 or 5 × 10^k giving about `target` intervals
/// and at least two ticks; returns the ticks inside [lo, hi] and the step.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 1.0);
    }
    // Among 1-2-5 steps around span/target, the one whose tick count is closest to
    // target + 1 with at least two ticks inside (ties: the larger step).
    let target = target.max(1);
    let raw = span / target as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let count = |step: f64| ((hi / step).floor() - (lo / step).ceil() + 1.0).max(0.0);
    let mut step = mag;
    let mut best = f64::INFINITY;
    for m in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
        let st = m * mag;
        let c = count(st);
        if c < 2.0 {
            continue;
        }
        let score = (c - (target + 1) as f64).abs();
        if score <= best {
            best = score;
            step = st;
        }
    }
    let first = (lo / step).ceil();
    let last = (hi / step).floor();
    let ticks = (0..=((last - first) as i64).clamp(0, 1000))
        .map(|i| {
            let v = (first + i as f64) * step;
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect();
    (ticks, step)
}

/// A tick label with just enough decimals for `step`; scientific for very small or large values.
pub fn tick_label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs().max(step.abs());
    if a >= 1e5 || step.abs() < 1e-3 {
        let digits = ((a.log10().floor() - step.abs().log10().floor()).max(0.0) as usize).min(6);
        let s = format!("{v:.digits$e}");
        return s.strip_suffix("e0").map(str::to_string).unwrap_or(s);
    }
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// Indices to draw for a long series: with `buckets` columns over [x0, x1], each column keeps
/// its first, minimum, maximum and last samples (in index order), so the envelope and every
/// spike survive. Short series (≤ 2 × buckets samples) are kept whole. Non-finite samples are
/// kept (they break the line).
pub fn decimate(x: &[f64], y: &[f64], x0: f64, x1: f64, buckets: usize) -> Vec<usize> {
    let n = x.len().min(y.len());
    let buckets = buckets.max(1);
    if n <= 2 * buckets || x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        return (0..n).collect();
    }
    let mut out = Vec::with_capacity(4 * buckets + 8);
    let mut cur: Option<(usize, usize, usize, usize, usize)> = None; // bucket, first, min, max, last
    let flush = |c: (usize, usize, usize, usize, usize), out: &mut Vec<usize>| {
        let mut v = [c.1, c.2, c.3, c.4];
        v.sort_unstable();
        for (i, k) in v.iter().enumerate() {
            if i == 0 || v[i - 1] != *k {
                out.push(*k);
            }
        }
    };
    for k in 0..n {
        if !(x[k].is_finite() && y[k].is_finite()) {
            if let Some(c) = cur.take() {
                flush(c, &mut out);
            }
            out.push(k);
            continue;
        }
        let b = (((x[k] - x0) / (x1 - x0)) * buckets as f64)
            .floor()
            .clamp(0.0, buckets as f64) as usize;
        match cur {
            Some(ref mut c) if c.0 == b => {
                if y[k] < y[c.2] {
                    c.2 = k;
                }
                if y[k] > y[c.3] {
                    c.3 = k;
                }
                c.4 = k;
            }
            _ => {
                if let Some(c) = cur.take() {
                    flush(c, &mut out);
                }
                cur = Some((b, k, k, k, k));
            }
        }
    }
    if let Some(c) = cur {
        flush(c, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks_are_1_2_5_multiples_inside_the_range() {
        let (t, s) = nice_ticks(0.0, 10.0, 5);
        assert_eq!(s, 2.0);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let (t, s) = nice_ticks(-0.013, 0.047, 6);
        assert_eq!(s, 0.01);
        assert_eq!(t.len(), 6);
        assert!(t.iter().all(|v| (-0.013..=0.047).contains(v)));
        assert!(t.contains(&0.0));
        // A span just under two "raw" steps still gets at least two ticks.
        let (t, _) = nice_ticks(-0.004, 0.0043, 4);
        assert!(t.len() >= 3, "{t:?}");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(2.0, 2.0), "2");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(tick_label(0.0, 0.1), "0");
        assert_eq!(tick_label(2e-4, 1e-4), "2e-4");
        assert_eq!(tick_label(-1.5e-4, 5e-5), "-1.5e-4");
        assert_eq!(tick_label(300000.0, 100000.0), "3e5");
    }

    #[test]
    fn decimation_keeps_the_envelope_and_spikes() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * 1e-4).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 7.0).sin()).collect();
        y[54_321] = 50.0;
        let idx = decimate(&x, &y, 0.0, 10.0, 500);
        assert!(idx.len() <= 4 * 501 && idx.len() >= 500, "{}", idx.len());
        assert!(idx.contains(&54_321));
        assert!(idx.contains(&0) && idx.contains(&(n - 1)));
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        let ymax = idx
            .iter()
            .map(|&k| y[k])
            .filter(|v| *v < 10.0)
            .fold(f64::MIN, f64::max);
        assert!(ymax > 0.9999);
    }

    #[test]
    fn render_is_wellformed_and_escapes_text() {
        let x: Vec<f64> = (0..5000).map(|k| k as f64 * 2e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| t.sin()).collect();
        let mut y2 = y.clone();
        y2[10] = f64::NAN;
        let c = LineChart::new("e <joint 1> & more", "t [s]", "e [rad]")
            .with(Series::new("raw", x.clone(), y))
            .with(Series::new("bks", x, y2).dashed())
            .band(6.0, 8.0, "disturbance");
        let svg = c.render("f1").unwrap();
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("e &lt;joint 1&gt; &amp; more"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert_eq!(svg.matches("<path").count(), 2);
        assert!(svg.contains("stroke-dasharray"));
        assert!(svg.contains("clip-f1"));
        // Balanced groups.
        assert_eq!(svg.matches("<g").count(), svg.matches("</g>").count());
    }

    #[test]
    fn degenerate_charts_render_or_error_cleanly() {
        // Constant and empty series still render.
        let c =
            LineChart::new("flat", "x", "y").with(Series::new("c", vec![0.0, 1.0], vec![3.0, 3.0]));
        assert!(c.render("a").is_ok());
        assert!(LineChart::new("empty", "x", "y").render("b").is_ok());
        // Mismatched lengths are an error.
        let bad = LineChart::new("bad", "x", "y").with(Series::new("c", vec![0.0], vec![]));
        assert!(bad.render("c").is_err());
        assert!(LineChart::new("tiny", "x", "y")
            .size(10.0, 10.0)
            .render("d")
            .is_err());
        assert!(Figure::new("none", vec![], 1).render("e").is_err());
    }

    #[test]
    fn legend_moves_to_the_emptiest_corner() {
        // Data fill the top right (a rising line ending high on the right) and nothing in the
        // bottom right: the legend goes to a corner other than the default top right.
        let x: Vec<f64> = (0..200).map(|k| k as f64 / 199.0).collect();
        let y: Vec<f64> = x.iter().map(|t| if *t > 0.5 { 1.0 } else { 0.0 }).collect();
        let svg = LineChart::new("t", "x", "y")
            .with(Series::new("a long series name", x, y))
            .render("l")
            .unwrap();
        let legend = svg.split(r##"fill-opacity="0.85""##).next().unwrap();
        let rect = legend.rsplit("<rect ").next().unwrap();
        let xpos: f64 = rect
            .split("x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let ypos: f64 = rect
            .split("y=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        // Top right is covered by y = 1 for x > 0.5; bottom left by y = 0 for x < 0.5: the
        // legend must take top left or bottom right, and ties prefer top left (index 1).
        assert!(xpos < 200.0 && ypos < 60.0, "legend at ({xpos}, {ypos})");
    }

    #[test]
    fn figure_grid_has_unique_clip_ids() {
        let p =
            LineChart::new("p", "x", "y").with(Series::new("s", vec![0.0, 1.0], vec![0.0, 1.0]));
        let f = Figure::new("grid", vec![p.clone(), p.clone(), p], 2);
        let svg = f.render("fig").unwrap();
        for i in 0..3 {
            assert_eq!(svg.matches(&format!("id=\"clip-fig-{i}\"")).count(), 1);
        }
        assert!(svg.contains(r#"width="1280""#));
    }
}
