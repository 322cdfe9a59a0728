//! Scenario files (`validation/scenarios/*.toml`): reading, parsing and checking, with every error
//! on one line naming the **file, line and key** (`FILE:LINE: key `KEY`: message`).
//!
//! The scenario type itself belongs to the controller crate (a serde `Deserialize` with
//! `deny_unknown_fields`); this loader is generic over any `T: DeserializeOwned`, so it plugs in
//! unchanged. Semantic checks (a negative duration, a missing robot, …) come from the [`Check`]
//! trait, implemented here for the concrete scenario types.
//!
//! Locating errors: toml's error carries a byte span; its start is converted to a 1-based line.
//! The key is taken, in this order, from the message (serde names the key in "unknown field
//! `x`" and "missing field `x`"), else from the text at the span: the `key =` on that line,
//! prefixed by the enclosing `[table]` header, giving a dotted path such as `plant.duration`.
//! Semantic issues name a dotted key; its line is found by the same scan in reverse.

use crate::error::ScenarioError;
use serde::de::DeserializeOwned;
use std::path::Path;

/// One semantic problem: the dotted key and what is wrong with its value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Dotted key path, e.g. `duration` or `noise.sigma`.
    pub key: String,
    /// What is wrong, e.g. `is -1; allowed: > 0`.
    pub message: String,
}

impl Issue {
    /// An issue on `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Semantic checks a parsed scenario must pass (beyond what serde checks).
pub trait Check {
    /// Every problem found; empty if the scenario is usable.
    fn check(&self) -> Vec<Issue>;
}

/// Reads and parses `path` (errors name the file; see the module docs).
pub fn load<T: DeserializeOwned + Check>(path: &Path) -> Result<T, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: path.to_path_buf(),
        line: None,
        key: None,
        message: format!("cannot read: {e}"),
    })?;
    parse(&text, path)
}

/// Parses scenario text; `file` is only used in error messages.
pub fn parse<T: DeserializeOwned + Check>(text: &str, file: &Path) -> Result<T, ScenarioError> {
    let value: T = parse_unchecked(text, file)?;
    if let Some(issue) = value.check().into_iter().next() {
        return Err(ScenarioError {
            file: file.to_path_buf(),
            line: line_of_key(text, &issue.key),
            key: Some(issue.key),
            message: issue.message,
        });
    }
    Ok(value)
}

/// Parses scenario text without semantic checks.
pub fn parse_unchecked<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, ScenarioError> {
    toml::from_str::<T>(text).map_err(|e| {
        let message = one_line(e.message());
        let span = e.span();
        let line = span.as_ref().map(|s| line_of_offset(text, s.start));
        let key = key_from_message(&message).map(|k| match span.as_ref() {
            // serde names the bare key; prefix the enclosing table.
            Some(s) => qualify(&table_at(text, s.start), &k),
            None => k,
        });
        let key = key.or_else(|| span.as_ref().and_then(|s| key_at(text, s.start)));
        ScenarioError {
            file: file.to_path_buf(),
            line,
            key,
            message,
        }
    })
}

fn one_line(s: &str) -> String {
    s.split('\n')
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// 1-based line of byte `offset` in `text` (offsets past the end give the last line).
pub fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    // Count on bytes: a span never starts inside a multi-byte character, and '\n' is ASCII.
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn key_from_message(msg: &str) -> Option<String> {
    for pat in [
        "unknown field `",
        "missing field `",
        "duplicate field `",
        "duplicate key `",
    ] {
        if let Some(i) = msg.find(pat) {
            let rest = &msg[i + pat.len()..];
            if let Some(j) = rest.find('`') {
                return Some(rest[..j].to_string());
            }
        }
    }
    None
}

fn qualify(table: &str, key: &str) -> String {
    if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    }
}

/// Strips a `# comment` that is not inside a string (good enough for headers and `key =`).
fn strip_comment(line: &str) -> &str {
    let mut in_str: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match (in_str, ch) {
            (None, '"') | (None, '\'') => in_str = Some(ch),
            (Some(q), c) if c == q => in_str = None,
            (None, '#') => return &line[..i],
            _ => {}
        }
    }
    line
}

fn header_of(line: &str) -> Option<String> {
    let l = strip_comment(line).trim();
    if let Some(inner) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
        return Some(normalise_key(inner));
    }
    l.strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .map(normalise_key)
}

fn normalise_key(k: &str) -> String {
    k.split('.')
        .map(|p| p.trim().trim_matches('"').trim_matches('\''))
        .collect::<Vec<_>>()
        .join(".")
}

fn key_of(line: &str) -> Option<String> {
    let l = strip_comment(line);
    let eq = l.find('=')?;
    let k = l[..eq].trim();
    if k.is_empty() || k.starts_with('[') {
        return None;
    }
    Some(normalise_key(k))
}

/// The dotted path of the table enclosing byte `offset` (empty for the root table).
fn table_at(text: &str, offset: usize) -> String {
    let line = line_of_offset(text, offset);
    text.lines()
        .take(line)
        .filter_map(header_of)
        .last()
        .unwrap_or_default()
}

/// The dotted key whose `key = value` line contains byte `offset`, or the table header there.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let line_no = line_of_offset(text, offset);
    let line = text.lines().nth(line_no - 1)?;
    if let Some(h) = header_of(line) {
        return Some(h);
    }
    // A value continued over several lines: walk back to the line holding `key =`.
    let lines: Vec<&str> = text.lines().take(line_no).collect();
    let key = lines.iter().rev().find_map(|l| key_of(l))?;
    Some(qualify(&table_at(text, offset), &key))
}

/// The 1-based line defining the dotted `key` (as `[table]` + `name =`, or a dotted `a.b =`),
/// or the line of its table header if the key itself is absent.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let mut table = String::new();
    let mut header_line = None;
    for (i, line) in text.lines().enumerate() {
        if let Some(h) = header_of(line) {
            if h == key {
                return Some(i + 1);
            }
            if key.starts_with(&format!("{h}.")) && header_line.is_none() {
                header_line = Some(i + 1);
            }
            table = h;
            continue;
        }
        if let Some(k) = key_of(line) {
            if qualify(&table, &k) == key {
                return Some(i + 1);
            }
        }
    }
    header_line
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Plant {
        duration: f64,
        dt: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Scn {
        name: String,
        robot: Option<String>,
        plant: Plant,
        #[serde(default)]
        seeds: Vec<u64>,
    }

    impl Check for Scn {
        fn check(&self) -> Vec<Issue> {
            let mut v = Vec::new();
            if self.robot.is_none() {
                v.push(Issue::new("robot", "missing; allowed: puma560, planar2"));
            }
            if self.plant.duration.is_nan() || self.plant.duration <= 0.0 {
                v.push(Issue::new(
                    "plant.duration",
                    format!("is {}; allowed: > 0 s", self.plant.duration),
                ));
            }
            v
        }
    }

    const GOOD: &str = r#"# a scenario
name = "case1"
robot = "puma560"
seeds = [1, 2, 3]

[plant]
duration = 10.0
dt = 0.0005
"#;

    fn err(text: &str) -> ScenarioError {
        parse::<Scn>(text, Path::new("scenarios/x.toml")).unwrap_err()
    }

    #[test]
    fn good_file_parses() {
        let s: Scn = parse(GOOD, Path::new("x.toml")).unwrap();
        assert_eq!(s.name, "case1");
        assert_eq!(s.plant.dt, 0.0005);
        assert_eq!(s.seeds, vec![1, 2, 3]);
    }

    #[test]
    fn unknown_key_names_file_line_and_key() {
        let e = err(&GOOD.replace("dt = 0.0005", "dt = 0.0005\nstep = 3"));
        assert_eq!(e.line, Some(9), "{e}");
        assert_eq!(e.key.as_deref(), Some("plant.step"), "{e}");
        let s = e.to_string();
        assert!(
            s.starts_with("scenarios/x.toml:9: key `plant.step`: unknown field"),
            "{s}"
        );
        assert!(!s.contains('\n'));
    }

    #[test]
    fn wrong_type_names_the_key_from_the_span() {
        let e = err(&GOOD.replace("duration = 10.0", "duration = \"long\""));
        assert_eq!(e.line, Some(7), "{e}");
        assert_eq!(e.key.as_deref(), Some("plant.duration"), "{e}");
        assert!(e.message.contains("invalid type"), "{e}");
    }

    #[test]
    fn missing_field_is_named() {
        let e = err(&GOOD.replace("dt = 0.0005\n", ""));
        assert_eq!(e.key.as_deref(), Some("plant.dt"), "{e}");
        assert!(e.message.contains("missing field"), "{e}");
        assert!(e.line.is_some());
    }

    #[test]
    fn syntax_error_has_a_line() {
        let e = err(&GOOD.replace("seeds = [1, 2, 3]", "seeds = [1, 2,"));
        assert!(e.line.is_some(), "{e}");
        assert!(!e.to_string().contains('\n'));
    }

    #[test]
    fn semantic_checks_name_file_line_and_key() {
        let e = err(&GOOD.replace("duration = 10.0", "duration = -1.0"));
        assert_eq!(
            e.to_string(),
            "scenarios/x.toml:7: key `plant.duration`: is -1; allowed: > 0 s"
        );
        let e = err(&GOOD.replace("robot = \"puma560\"\n", ""));
        assert_eq!(e.key.as_deref(), Some("robot"));
        assert_eq!(e.line, None);
        assert!(e
            .to_string()
            .starts_with("scenarios/x.toml: key `robot`: missing"));
    }

    #[test]
    fn unreadable_file_names_the_file() {
        let e = load::<Scn>(Path::new("/nonexistent/dir/s.toml")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("/nonexistent/dir/s.toml: cannot read"),
            "{e}"
        );
    }

    #[test]
    fn line_helpers() {
        assert_eq!(line_of_offset("a\nb\nc", 0), 1);
        assert_eq!(line_of_offset("a\nb\nc", 2), 2);
        assert_eq!(line_of_offset("a\nb\nc", 99), 3);
        assert_eq!(line_of_key(GOOD, "plant.dt"), Some(8));
        assert_eq!(line_of_key(GOOD, "name"), Some(2));
        assert_eq!(line_of_key(GOOD, "plant.nothing"), Some(6));
        assert_eq!(line_of_key(GOOD, "nothing"), None);
        assert_eq!(strip_comment("a = \"#x\" # c"), "a = \"#x\" ");
    }
}
