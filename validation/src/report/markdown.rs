//! `report.md`: the verdict table first, then one section per experiment with its tables and
//! figure links (`![caption](name.svg)`), then timings.

use super::{Report, Table};

/// Escapes a table cell (pipes and newlines).
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn table(t: &Table, out: &mut String) {
    if !t.caption.is_empty() {
        out.push_str(&format!("**{}**\n\n", t.caption));
    }
    out.push_str(&format!(
        "| {} |\n",
        t.header
            .iter()
            .map(|h| cell(h))
            .collect::<Vec<_>>()
            .join(" | ")
    ));
    out.push_str(&format!("|{}\n", "---|".repeat(t.header.len())));
    for r in &t.rows {
        out.push_str(&format!(
            "| {} |\n",
            r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
        ));
    }
    out.push('\n');
}

/// Renders the whole report as Markdown.
pub fn render(r: &Report) -> String {
    let mut out = format!("# {}\n\n", r.title);
    let s = &r.summary;
    out.push_str(&format!(
        "{} — {} run. Open `index.html` for the same report with the figures inline; `summary.json` holds every number.\n\n",
        s.tool,
        if s.quick { "quick (`--quick`)" } else { "full" }
    ));
    out.push_str("## Verdicts\n\n");
    out.push_str(&s.verdict_counts());
    out.push_str("\n\n");
    let mut v = Table::new(
        "",
        &[
            "claim",
            "statement",
            "verdict",
            "decisive comparison: median [interval], n",
        ],
    );
    for c in &s.claims {
        v.row(vec![
            c.id.clone(),
            c.claim.clone(),
            format!("**{}**", super::verdict_cell(c)),
            super::headline_text(c),
        ]);
    }
    table(&v, &mut out);
    out.push_str("Each claim's rule, evidence and every comparison are in its section below.\n\n");
    if !s.components.is_empty() {
        let mut t = Table::new("Components", &["component", "status"]);
        for (k, v) in &s.components {
            t.row(vec![k.clone(), v.clone()]);
        }
        table(&t, &mut out);
    }
    for sec in &r.sections {
        out.push_str(&format!("## {}\n\n", sec.title));
        for p in &sec.paragraphs {
            out.push_str(p);
            out.push_str("\n\n");
        }
        for t in &sec.tables {
            table(t, &mut out);
        }
        for name in &sec.figures {
            let cap = r
                .figures
                .iter()
                .find(|f| &f.name == name)
                .map(|f| f.caption.as_str())
                .unwrap_or(name);
            out.push_str(&format!(
                "![{}]({}.svg)\n\n*{}*\n\n",
                cap.replace(['[', ']'], ""),
                name,
                cap
            ));
        }
    }
    out.push_str("## Timings\n\n");
    let mut t = Table::new("", &["stage", "wall time [s]"]);
    for (k, v) in &s.timings {
        t.row(vec![k.clone(), format!("{v:.3}")]);
    }
    table(&t, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use crate::report::tests::sample_report;

    #[test]
    fn markdown_has_verdicts_sections_figures_and_escaped_cells() {
        let md = super::render(&sample_report());
        assert!(md.starts_with("# BKS validation\n"));
        assert!(md.contains("| C4 |"));
        assert!(md.contains("**not measured (component missing: servo joint)**"));
        assert!(md.contains("| a | b\\|c |"));
        assert!(md.contains("![cap](fig01.svg)"));
        assert!(md.contains("| total | 1.500 |"));
    }
}
