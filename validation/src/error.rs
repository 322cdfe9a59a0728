//! The typed error of the validation library (DESIGN §4: one `#[non_exhaustive]` thiserror enum
//! per library crate, with numeric payloads). The `bks` binary wraps it in `anyhow`.

use std::path::PathBuf;

/// Everything that can go wrong in the validation library.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// A signal was empty where at least one sample is needed.
    #[error("{what}: empty signal")]
    EmptySignal {
        /// Which signal (e.g. `tracking error`).
        what: String,
    },
    /// Two signals that must be sample-aligned have different lengths.
    #[error("{what}: length {got} does not match the time vector's length {expected}")]
    LengthMismatch {
        /// Which signal.
        what: String,
        /// Its length.
        got: usize,
        /// The length of the time vector.
        expected: usize,
    },
    /// A sample is NaN or infinite.
    #[error("{what}: sample {index} is {value}; allowed: a finite number")]
    NonFinite {
        /// Which signal.
        what: String,
        /// Index of the first offending sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// The time vector is not strictly increasing.
    #[error("time vector: t[{index}] = {value} is not greater than the previous sample")]
    TimeNotIncreasing {
        /// Index of the first offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A time window is empty, reversed or holds no sample.
    #[error("window [{start}, {end}) s: {reason}")]
    BadWindow {
        /// Window start, s.
        start: f64,
        /// Window end, s.
        end: f64,
        /// Why it is unusable.
        reason: String,
    },
    /// A parameter is outside its allowed range.
    #[error("{name} = {value}; allowed: {allowed}")]
    BadParameter {
        /// Parameter name.
        name: String,
        /// Value given.
        value: f64,
        /// Allowed range, in words.
        allowed: String,
    },
    /// A scenario file could not be read, parsed or checked.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// Writing the report failed.
    #[error("{path}: {message}")]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A component crate (operators, observer-tuning, controller) reported an error.
    #[error("{component}: {message}")]
    Component {
        /// Which component and call.
        component: String,
        /// Its error message.
        message: String,
    },
    /// A `bks sweep` input (flag, directory, shard) is unusable.
    #[error("{what}: {message}")]
    Sweep {
        /// The flag, file or directory at fault (e.g. `--shard 0/0`).
        what: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A figure or table could not be built from the data given.
    #[error("{what}: {message}")]
    Report {
        /// Which figure or table.
        what: String,
        /// What is wrong.
        message: String,
    },
}

/// A scenario file problem, located: `FILE:LINE: key `KEY`: message`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.render())]
pub struct ScenarioError {
    /// The scenario file.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Dotted key path (e.g. `plant.duration`), when known.
    pub key: Option<String>,
    /// What is wrong, on one line.
    pub message: String,
}

impl ScenarioError {
    fn render(&self) -> String {
        let mut s = self.file.display().to_string();
        if let Some(line) = self.line {
            s.push_str(&format!(":{line}"));
        }
        s.push_str(": ");
        if let Some(key) = &self.key {
            s.push_str(&format!("key `{key}`: "));
        }
        // One line whatever the message echoes: a user string with a newline in it (found by
        // the scenario_toml fuzz target: `robot = "a\nb"` came back in "unknown robot `…`")
        // is shown escaped.
        for ch in self.message.chars() {
            match ch {
                '\n' => s.push_str("\\n"),
                '\r' => s.push_str("\\r"),
                c => s.push(c),
            }
        }
        s
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = ValidationError> = std::result::Result<T, E>;

impl ValidationError {
    /// Wraps a component crate's error.
    pub fn component(component: &str, e: impl std::fmt::Display) -> Self {
        ValidationError::Component {
            component: component.into(),
            message: e.to_string(),
        }
    }
}
