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

/// The 1-based line of the `i`-th (0-based) `[[name]]` array-of-tables header, if present.
pub fn line_of_array_table(text: &str, name: &str, i: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = strip_comment(l).trim();
            t.starts_with("[[") && header_of(l).as_deref() == Some(name)
        })
        .nth(i)
        .map(|(k, _)| k + 1)
}

/// Reads a scenario (or robot) TOML file with the bounds of [`crate::limits::read_text_file`]:
/// regular files only, at most [`crate::limits::MAX_TOML_BYTES`]; the error names the file.
pub fn read_toml_file(path: &Path) -> Result<String, ScenarioError> {
    crate::limits::read_text_file("file", path, crate::limits::MAX_TOML_BYTES).map_err(|e| {
        let msg = e.to_string();
        let shown = format!("file {}: ", path.display());
        ScenarioError {
            file: path.to_path_buf(),
            line: None,
            key: None,
            message: msg.strip_prefix(&shown).unwrap_or(&msg).to_string(),
        }
    })
}

/// Resource and range checks of one closed-loop run (`bks simulate`, and reusable by `bks
/// sweep`): every quantity that sizes an allocation or a loop is bounded by
/// [`crate::limits::Limits`] before the simulator is built. Issues name the scenario key.
pub fn check_simulation(s: &bks_controller::Scenario, lim: &crate::limits::Limits) -> Vec<Issue> {
    use bks_controller::sim::IntegratorSpec;
    let mut v = Vec::new();
    for (key, x) in [
        ("duration", s.duration),
        ("control_dt", s.control_dt),
        ("plant_dt", s.plant_dt),
    ] {
        if !(x.is_finite() && x > 0.0) {
            v.push(Issue::new(
                key,
                format!("is {x}; allowed: a finite number > 0 s"),
            ));
        }
    }
    if !v.is_empty() {
        return v;
    }
    let over = |what: &str, ratio: f64, bound: usize, unit: &str| {
        format!(
            "{what} = {ratio:.6e}; allowed: at most {bound} {unit}{}",
            lim.hint()
        )
    };
    let steps = s.duration / s.control_dt;
    if steps > lim.control_steps() as f64 {
        v.push(Issue::new(
            "duration",
            over(
                "duration / control_dt",
                steps,
                lim.control_steps(),
                "control steps",
            ),
        ));
    }
    let plant_steps = s.duration / s.plant_dt;
    if plant_steps > lim.plant_steps() as f64 {
        v.push(Issue::new(
            "plant_dt",
            over(
                "duration / plant_dt",
                plant_steps,
                lim.plant_steps(),
                "plant steps (the vibration-noise table has 2 samples per plant step)",
            ),
        ));
    }
    if matches!(s.integrator, IntegratorSpec::Rk4) {
        let sub = s.control_dt / s.plant_dt;
        if sub > crate::limits::MAX_SUBSTEPS as f64 {
            v.push(Issue::new(
                "plant_dt",
                format!(
                    "control_dt / plant_dt = {sub:.6e}; allowed: at most {} RK4 substeps per control step",
                    crate::limits::MAX_SUBSTEPS
                ),
            ));
        }
    }
    if let IntegratorSpec::DormandPrince { rtol, atol } = s.integrator {
        // Below ~100 ε the error estimate is rounding noise and the step size collapses.
        let floor = 100.0 * f64::EPSILON;
        if !(rtol.is_finite() && rtol >= floor && rtol <= 1.0) {
            v.push(Issue::new(
                "integrator.rtol",
                format!("is {rtol}; allowed: [{floor:e}, 1]"),
            ));
        }
        if !(atol.is_finite() && atol > 0.0 && atol <= 1.0) {
            v.push(Issue::new(
                "integrator.atol",
                format!("is {atol}; allowed: (0, 1]"),
            ));
        }
    }
    if s.record_every == 0 {
        v.push(Issue::new("record_every", "is 0; allowed: an integer >= 1"));
    } else if steps / s.record_every as f64 > lim.recorded() as f64 {
        v.push(Issue::new(
            "record_every",
            over(
                "duration / control_dt / record_every",
                steps / s.record_every as f64,
                lim.recorded(),
                "recorded samples (11 signals x DOF x 8 bytes each)",
            ),
        ));
    }
    for (key, x) in [
        ("limits.q_max", s.limits.q_max),
        ("limits.qd_max", s.limits.qd_max),
    ] {
        if !(x.is_finite() && x > 0.0) {
            v.push(Issue::new(
                key,
                format!("is {x}; allowed: a finite number > 0"),
            ));
        }
    }
    if s.disturbance.case > 4 {
        v.push(Issue::new(
            "disturbance.case",
            format!("is {}; allowed: 0..=4", s.disturbance.case),
        ));
    }
    v
}

/// Locates a scenario error of the controller crate (`Scenario::build`) at its key, when the
/// error names one (`duration`, `record_every`, `initial_offset`, …).
pub fn locate_build_error(text: &str, file: &Path, e: &bks_controller::Error) -> ScenarioError {
    use bks_controller::Error as E;
    let what: Option<&str> = match e {
        E::InvalidParameter { what, .. }
        | E::WrongLength { what, .. }
        | E::NonFinite { what, .. } => Some(*what),
        _ => None,
    };
    let key = what.and_then(|w| {
        let w = w.split([' ', '(']).next().unwrap_or(w);
        [
            "duration",
            "control_dt",
            "plant_dt",
            "record_every",
            "initial_offset",
            "initial_velocity_offset",
            "limits",
            "nominal",
            "noise",
            "disturbance",
            "reference",
            "robot",
        ]
        .iter()
        .find(|k| w == **k || w.starts_with(&format!("{k}.")))
        .map(|_| w.to_string())
    });
    let key = key.or_else(|| {
        // Errors of the parts name their part in free text.
        let msg = e.to_string();
        [
            "noise",
            "nominal",
            "disturbance",
            "reference",
            "robot_model",
            "limits",
        ]
        .iter()
        .find(|k| msg.contains(**k))
        .map(|k| k.to_string())
    });
    ScenarioError {
        file: file.to_path_buf(),
        line: key.as_deref().and_then(|k| line_of_key(text, k)),
        key,
        message: e.to_string(),
    }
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
    fn simulation_bounds_are_checked_before_building() {
        use crate::limits::Limits;
        let (small, large) = (Limits::new(false), Limits::new(true));
        let mut s = bks_controller::Scenario::default();
        assert!(
            check_simulation(&s, &small).is_empty(),
            "the reference run is within bounds"
        );
        s.duration = 3600.0; // 3.6e6 control steps at 1 kHz
        let v = check_simulation(&s, &small);
        assert_eq!(v[0].key, "duration", "{v:?}");
        assert!(v[0].message.contains("--allow-large"), "{v:?}");
        s.record_every = 100;
        assert!(
            check_simulation(&s, &large).is_empty(),
            "{:?}",
            check_simulation(&s, &large)
        );
        s.duration = 10.0;
        s.record_every = 0;
        assert_eq!(check_simulation(&s, &small)[0].key, "record_every");
        s.record_every = 1;
        s.control_dt = 1e-9;
        assert_eq!(check_simulation(&s, &large)[0].key, "duration");
        s.control_dt = 1e-3;
        s.plant_dt = 1e-9;
        assert_eq!(check_simulation(&s, &large)[0].key, "plant_dt");
        s.plant_dt = f64::NAN;
        assert_eq!(check_simulation(&s, &small)[0].key, "plant_dt");
    }

    #[test]
    fn array_table_lines() {
        let t = "name = \"a\"\n[[link]]\nmass = 1\n[[link]] # second\nmass = -1\n";
        assert_eq!(line_of_array_table(t, "link", 0), Some(2));
        assert_eq!(line_of_array_table(t, "link", 1), Some(4));
        assert_eq!(line_of_array_table(t, "link", 2), None);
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
