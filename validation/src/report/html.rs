//! `index.html`: a single self-contained page (inline CSS, inline SVG figures, no scripts, no
//! external resources) with the same content as `report.md`.

use super::svg::esc;
use super::{Report, Table};

const CSS: &str = "body{font-family:Helvetica,Arial,sans-serif;max-width:1320px;margin:2em auto;padding:0 1em;color:#111;line-height:1.45}\
table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.9em}th,td{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}\
th{background:#f3f3f3}caption{font-weight:bold;text-align:left;padding:4px 0}figure{margin:1em 0 2em}figcaption{font-style:italic;color:#444}\
.holds{background:#e3f6e3}.does_not_hold{background:#fbe3e3}.holds_only_when{background:#fff4d6}.not_measured{background:#eee;color:#666}\
svg{max-width:100%;height:auto}code{background:#f3f3f3;padding:0 3px}";

fn table(t: &Table, out: &mut String) {
    out.push_str("<table>");
    if !t.caption.is_empty() {
        out.push_str(&format!("<caption>{}</caption>", esc(&t.caption)));
    }
    out.push_str("<tr>");
    for h in &t.header {
        out.push_str(&format!("<th>{}</th>", esc(h)));
    }
    out.push_str("</tr>");
    for r in &t.rows {
        out.push_str("<tr>");
        for c in r {
            out.push_str(&format!("<td>{}</td>", esc(c)));
        }
        out.push_str("</tr>");
    }
    out.push_str("</table>\n");
}

/// An HTML id for a section title: ASCII letters and digits kept, everything else `-`.
fn section_id(title: &str) -> String {
    let mut id: String = title
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    id.truncate(40);
    format!("s-{}", id.trim_matches('-'))
}

/// Renders the whole report as one HTML page.
pub fn render(r: &Report) -> String {
    let s = &r.summary;
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{CSS}</style></head><body>\n<h1>{}</h1>\n<p>{} — {} run. Every number is in <code>summary.json</code>; signals are in the CSV files.</p>\n",
        esc(&r.title),
        esc(&r.title),
        esc(&s.tool),
        if s.quick { "quick (--quick)" } else { "full" }
    );
    out.push_str(&format!(
        "<h2>Verdicts</h2>\n<p>{}</p>\n",
        esc(&s.verdict_counts())
    ));
    out.push_str("<table class=\"verdicts\"><tr><th>claim</th><th>statement</th><th>verdict</th><th>decisive comparison: median [interval], n</th></tr>");
    for c in &s.claims {
        out.push_str(&format!(
            "<tr class=\"{}\"><td><a href=\"#{}\">{}</a></td><td>{}</td><td><b>{}</b></td><td>{}</td></tr>",
            esc(&c.verdict_kind),
            esc(&section_id(&format!("{} — evidence: {}", c.id, c.verdict))),
            esc(&c.id),
            esc(&c.claim),
            esc(&super::verdict_cell(c)),
            esc(&super::headline_text(c)),
        ));
    }
    out.push_str("</table>\n<p>Each claim's rule, evidence and every comparison are in its section below (click the claim).</p>\n");
    if !s.components.is_empty() {
        let mut t = Table::new("Components", &["component", "status"]);
        for (k, v) in &s.components {
            t.row(vec![k.clone(), v.clone()]);
        }
        table(&t, &mut out);
    }
    for sec in &r.sections {
        out.push_str(&format!(
            "<h2 id=\"{}\">{}</h2>\n",
            esc(&section_id(&sec.title)),
            esc(&sec.title)
        ));
        for p in &sec.paragraphs {
            out.push_str(&format!("<p>{}</p>\n", esc(p)));
        }
        for t in &sec.tables {
            table(t, &mut out);
        }
        for name in &sec.figures {
            if let Some(f) = r.figures.iter().find(|f| &f.name == name) {
                out.push_str(&format!(
                    "<figure id=\"{}\">{}<figcaption>{} (<a href=\"{}.svg\">{}.svg</a>)</figcaption></figure>\n",
                    esc(&f.name),
                    f.svg.trim_end(),
                    esc(&f.caption),
                    esc(&f.name),
                    esc(&f.name)
                ));
            }
        }
    }
    out.push_str("<h2>Timings</h2>\n");
    let mut t = Table::new("", &["stage", "wall time [s]"]);
    for (k, v) in &s.timings {
        t.row(vec![k.clone(), format!("{v:.3}")]);
    }
    table(&t, &mut out);
    out.push_str("</body></html>\n");
    out
}

#[cfg(test)]
mod tests {
    use crate::report::tests::sample_report;

    #[test]
    fn html_is_self_contained_and_escaped() {
        let h = super::render(&sample_report());
        assert!(h.starts_with("<!DOCTYPE html>"));
        assert!(h.contains("<svg"), "figure inlined");
        assert!(!h.contains("src=\"http") && !h.contains("<script"));
        assert!(h.contains("para &amp; &lt;b&gt;"));
        assert!(h.contains("class=\"not_measured\""));
        assert!(h.trim_end().ends_with("</html>"));
    }
}
