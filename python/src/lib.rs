//! # bks-python
//!
//! The native half (`bks._native`) of the Python package `bks` (PyO3, abi3 wheel built by
//! maturin; the Python half lives in `python/bks/`). It binds the public library APIs as they
//! are, so that Python sees the same numbers and the same one-line error messages as the `bks`
//! command line (DESIGN §3):
//!
//! * [`run_cli`]: any `bks` subcommand from its argument vector, run with `--json` through
//!   [`bks_validation::cli::common::capture_json`]: the JSON object the binary would print,
//!   or a `ValueError` carrying the exact line the binary prints after `bks: `;
//! * [`Operator`]: an operator of `bks-operators` (SPEC §2) built from the same flags as
//!   `bks approx` (`cli::approx::OperatorArgs`), applied to a Python callable (called once per
//!   functional node or quadrature node, never per x), to samples (t, f) (exact cell means of
//!   the piecewise-linear interpolant) or to a `--function` expression, and evaluated on a
//!   numpy array with the GIL released (SPEC §2.2 item 6, coefficient form);
//! * [`simulate`]: `bks simulate` (SPEC §4) that also returns the recording as numpy arrays.
//!
//! Long calls release the GIL (`Python::detach`); only the user's callable needs it.

use anyhow::anyhow;
use bks_controller::sim::Signal;
use bks_operators::{Func, Prepared, Samples};
use bks_validation::cli;
use clap::{Parser, Subcommand};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;

/// The `bks` subcommands, as in the binary's `src/main.rs` (argument structs shared).
#[derive(Debug, Parser)]
#[command(name = "bks", no_binary_name = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Approx(cli::approx::Args),
    Moments(cli::moments::Args),
    Tune(cli::tune::Args),
    Table1(cli::table1::Args),
    Dynamics(cli::dynamics::Args),
    Simulate(cli::simulate::Args),
    Validate(cli::validate::Args),
    Sweep(cli::sweep::Args),
    Loop(cli::loop_::Args),
}

/// `bks approx`'s operator flags alone (for [`Operator::new`]).
#[derive(Debug, Parser)]
#[command(name = "bks approx", no_binary_name = true)]
struct OperatorCli {
    #[command(flatten)]
    op: cli::approx::OperatorArgs,
}

/// The binary's one-line form of a message (`main.rs`: lines trimmed, blank lines dropped,
/// joined by spaces).
pub fn one_line(text: &str) -> String {
    text.split('\n')
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The binary's line for a clap error (`main.rs` `clap_line`): the lines up to the first blank
/// line or `Usage:`, on one line, without `error: `, cut to 400 characters.
pub fn clap_line(rendered: &str) -> String {
    let head: Vec<&str> = rendered
        .lines()
        .take_while(|l| !l.trim().is_empty() && !l.starts_with("Usage:"))
        .collect();
    let line = one_line(&head.join("\n"));
    let line = line.trim_start_matches("error: ");
    let line = cli::common::shorten(line, 400);
    if line.is_empty() {
        "invalid arguments".into()
    } else {
        line
    }
}

/// The binary's line for a command error (`main.rs` `finish`: `{e:#}` on one line).
pub fn error_line(e: &anyhow::Error) -> String {
    one_line(&format!("{e:#}"))
}

fn value_error(e: &anyhow::Error) -> PyErr {
    PyValueError::new_err(error_line(e))
}

fn parse<P: Parser>(argv: &[String]) -> PyResult<P> {
    P::try_parse_from(argv).map_err(|e| PyValueError::new_err(clap_line(&e.render().to_string())))
}

/// Runs one `bks` subcommand (DESIGN §3) from its arguments (without the program name, e.g.
/// `["tune", "--s", "0.55", "--json"]`) and returns the JSON text it prints; the GIL is released
/// while it runs. Errors: `ValueError` with the line the binary prints after `bks: `.
#[pyfunction]
pub fn run_cli(py: Python<'_>, argv: Vec<String>) -> PyResult<String> {
    let parsed: Cli = parse(&argv)?;
    // `table1` reads a process-wide "expression budget spent" flag that an earlier call's
    // expression may have set; each command starts clean, as in a fresh `bks` process.
    cli::approx::reset_budget_spent();
    let value = py
        .detach(|| {
            cli::common::capture_json(|| match &parsed.command {
                Command::Approx(a) => cli::approx::run(a),
                Command::Moments(a) => cli::moments::run(a),
                Command::Tune(a) => cli::tune::run(a),
                Command::Table1(a) => cli::table1::run(a),
                Command::Dynamics(a) => cli::dynamics::run(a),
                Command::Simulate(a) => cli::simulate::run(a),
                Command::Validate(a) => cli::validate::run(a),
                Command::Sweep(a) => cli::sweep::run(a),
                Command::Loop(a) => cli::loop_::run(a),
            })
        })
        .map_err(|e| value_error(&e))?;
    serde_json::to_string(&value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// `bks simulate ARGS --json` (SPEC §4, one closed-loop run) with the GIL released. Returns
/// `(json_text, t, signals)`: the binary's JSON object, the sample times (s) and a dict of the
/// recorded signals (`Signal::name` → array of shape (samples, dof); `d_hat` is NaN where the
/// controller gives no estimate).
#[pyfunction]
pub fn simulate<'py>(
    py: Python<'py>,
    argv: Vec<String>,
) -> PyResult<(String, Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
    let mut full = vec!["simulate".to_string()];
    full.extend(argv);
    let parsed: Cli = parse(&full)?;
    let Command::Simulate(args) = parsed.command else {
        return Err(PyValueError::new_err("simulate: not a simulate command"));
    };
    let (value, rec) = py
        .detach(|| {
            let mut rec = None;
            let v = cli::common::capture_json(|| {
                rec = Some(cli::simulate::run_recorded(&args)?);
                Ok(())
            })?;
            rec.map(|r| (v, r))
                .ok_or_else(|| anyhow!("bks simulate: no recording"))
        })
        .map_err(|e| value_error(&e))?;
    let json = serde_json::to_string(&value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let t = PyArray1::from_slice(py, rec.times());
    let signals = PyDict::new(py);
    let (len, dof) = (rec.len(), rec.dof());
    for s in Signal::ALL {
        let flat = PyArray1::from_slice(py, rec.signal(s));
        let a: Bound<'py, PyArray2<f64>> = flat.reshape([len, dof])?;
        signals.set_item(s.name(), a)?;
    }
    Ok((json, t, signals))
}

/// An operator L_n of `bks-operators` (SPEC §2), built from `bks approx`'s flags.
#[pyclass(module = "bks._native", frozen)]
pub struct Operator {
    op: bks_operators::Operator,
}

/// The first x outside [0, 1] (NaN included), in the message `bks approx --x` gives.
fn check_xs(xs: &[f64]) -> anyhow::Result<()> {
    match xs.iter().position(|x| !(0.0..=1.0).contains(x)) {
        Some(i) => Err(anyhow!("--x: item {} is {}; allowed: [0, 1]", i + 1, xs[i])),
        None => Ok(()),
    }
}

/// Evaluates `p` at every x (already checked) into a new numpy array, GIL released.
fn eval_array<'py>(py: Python<'py>, p: &Prepared, xs: &[f64]) -> Bound<'py, PyArray1<f64>> {
    let out = py.detach(|| {
        xs.iter()
            .map(|&x| p.eval_unchecked(x))
            .collect::<Vec<f64>>()
    });
    PyArray1::from_vec(py, out)
}

impl Operator {
    fn prepared_from_callable(&self, f: &Bound<'_, PyAny>) -> PyResult<Prepared> {
        let failure: RefCell<Option<PyErr>> = RefCell::new(None);
        let call = |t: f64| -> f64 {
            if failure.borrow().is_some() {
                return f64::NAN;
            }
            match f.call1((t,)).and_then(|v| v.extract::<f64>()) {
                Ok(v) => v,
                Err(e) => {
                    *failure.borrow_mut() = Some(e);
                    f64::NAN
                }
            }
        };
        let prepared = self.op.prepare(&Func(call));
        if let Some(e) = failure.into_inner() {
            return Err(e);
        }
        prepared.map_err(|e| value_error(&cli::approx::flag_error(e)))
    }
}

#[pymethods]
impl Operator {
    /// Builds the operator from `bks approx`'s operator flags, e.g.
    /// `["--operator", "bks", "--n", "6", "--lambdas=-2,4,5.5,4,-2"]`. Errors: `ValueError`
    /// with the binary's line.
    #[new]
    fn new(argv: Vec<String>) -> PyResult<Self> {
        let parsed: OperatorCli = parse(&argv)?;
        let op = parsed.op.build().map_err(|e| value_error(&e))?;
        Ok(Self { op })
    }

    /// The operator's name (`bernstein`, `bk`, …).
    #[getter]
    fn name(&self) -> &'static str {
        self.op.spec().name()
    }

    /// The index n.
    #[getter]
    fn n(&self) -> usize {
        self.op.spec().n()
    }

    /// Degree of the coefficient form.
    #[getter]
    fn degree(&self) -> usize {
        self.op.degree()
    }

    /// Whether the basis is non-negative on [0, 1] (shapes inside their positivity ranges).
    #[getter]
    fn positive(&self) -> bool {
        self.op.is_positive()
    }

    /// The parameters as JSON text (the `params` object of `bks approx --json`).
    #[getter]
    fn params_json(&self) -> String {
        cli::approx::params_json(self.op.spec()).to_string()
    }

    /// L_n(f; x) for a Python callable f(t) -> float: f is called once per functional node or
    /// quadrature node while the coefficient form is prepared (never per x); the evaluation
    /// at `x` (contiguous float64, in [0, 1]) runs with the GIL released. An exception raised
    /// by f propagates unchanged.
    fn approx_callable<'py>(
        &self,
        py: Python<'py>,
        f: &Bound<'py, PyAny>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = x.as_slice()?;
        check_xs(xs).map_err(|e| value_error(&e))?;
        let p = self.prepared_from_callable(f)?;
        Ok(eval_array(py, &p, xs))
    }

    /// L_n(f; x) for samples (t, f): the operator applied to their piecewise-linear
    /// interpolant (exact cell means, as `bks approx --samples`).
    fn approx_samples<'py>(
        &self,
        py: Python<'py>,
        t: Vec<f64>,
        f: Vec<f64>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = x.as_slice()?;
        check_xs(xs).map_err(|e| value_error(&e))?;
        let s = Samples::new(t, f).map_err(|e| value_error(&cli::approx::flag_error(e)))?;
        let p = py
            .detach(|| self.op.prepare(&s))
            .map_err(|e| value_error(&cli::approx::flag_error(e)))?;
        Ok(eval_array(py, &p, xs))
    }

    /// L_n(f; x) for a `bks approx --function` expression in x (evalexpr syntax, the same
    /// functions and work budget as the command line).
    fn approx_expr<'py>(
        &self,
        py: Python<'py>,
        expr: &str,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let xs = x.as_slice()?;
        check_xs(xs).map_err(|e| value_error(&e))?;
        let e = cli::approx::Expr::parse(expr).map_err(|e| value_error(&e))?;
        let p = self.op.prepare(&Func(|t| e.eval(t)));
        e.check_budget().map_err(|e| value_error(&e))?;
        let p = p.map_err(|e| value_error(&cli::approx::flag_error(e)))?;
        Ok(eval_array(py, &p, xs))
    }

    fn __repr__(&self) -> String {
        format!(
            "Operator({:?}, {}, params={})",
            self.op.spec().name(),
            self.op.spec().n(),
            cli::approx::params_json(self.op.spec())
        )
    }
}

/// The native module `bks._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_class::<Operator>()?;
    Ok(())
}
