//! `bks table1` (DESIGN §3): the paper's Table 1 as a procedure (SPEC §2.4).
//!
//! ```text
//! bks table1 [--function EXPR]… [--n LIST] [--optimize] [--grid M] [--stancu-a A --stancu-b B]
//!            [--bks-paper-like box-fraction|zero] [--lambda-range positivity|literature]
//!            [--objective max-abs|least-squares] [--curves DIR [--curves-n-max N]]
//!            [--operator durrmeyer|genuine-durrmeyer]… [--json]
//! ```
//! `--operator` (repeatable) adds rows for user operators of the open design (issue 18),
//! built through `Operator::from_parts` like any user crate would.
//! Rows for BK, q-BK (q = 0.6 and q_n = 1 − 1/n²), α-BK (α = 0.5), λ-BK (λ = −0.3) and BKS
//! (the paper's λ at n = 6; `--bks-paper-like` at other n), plus with `--optimize` the optimal
//! α*, λ*, BKS λ* (the LP of `bks_operators::optimize`, parameters inside the positivity box),
//! each next to the paper's Table 1 number and its caveat. Defaults: the functions of
//! `bks_operators::table1::default_functions` (sin(10x), exp(x), sin(2πx), |x − 0.5| and the
//! Case 2 disturbance −50·h(10x; 6, 8)), n = 6,40, a uniform 2001-point grid, a = b = 0.
//! `--function` takes an evalexpr expression in `x` (parsed by `bks approx`'s [`Expr`]),
//! repeatable; it replaces the defaults.
//!
//! `--curves DIR` also writes the error-vs-n curves (n = 2..N, default N = 200, 1001-point
//! grid; optimal shapes at n = 2..20, 30, 40, 60, 80, 100, 150, 200): `DIR/curves.csv` and one
//! SVG per function (`DIR/curves_<k>.svg`), with fitted rates in the legend and the
//! Shisha–Mond bound dashed. All input is validated before anything is written.
//!
//! JSON keys: rows (function, operator, variant, label, n, params, max_abs_error,
//! paper_max_abs_error, solver), grid, stancu_a, stancu_b, bks_paper_like, functions,
//! paper_table1, caveat, smallest, curves.

use super::approx::Expr;
use super::common::{parse_list, print_json, write_atomic};
use crate::report::svg::{Figure, LineChart, Series};
use anyhow::{anyhow, bail, Result};
use bks_operators::optimize::{BksPaperLike, LambdaRange, Objective, SolveOptions};
use bks_operators::table1::{
    default_functions, error_curves, run_table1, Curve, CurvesConfig, ExtraOperator, NamedFunction,
    ParamValue, Table1, Table1Config, Table1Row, CAVEAT, PAPER_TABLE1,
};
use serde_json::{json, Value as Json};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Arguments of `bks table1`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Test function f(x) on [0,1] (evalexpr expression in x); repeatable; replaces the defaults.
    #[arg(long = "function", allow_hyphen_values = true)]
    pub functions: Vec<String>,
    /// Degrees, comma-separated (each >= 2).
    #[arg(long, default_value = "6,40")]
    pub n: String,
    /// Add the optimal-shape rows (alpha*, lambda*, BKS lambda*).
    #[arg(long)]
    pub optimize: bool,
    /// Uniform grid points on [0,1] for the max error (>= 2).
    #[arg(long, default_value_t = 2001, allow_negative_numbers = true)]
    pub grid: usize,
    /// Stancu cell shift a of alpha-BK, lambda-BK, BKS (0 <= a <= b).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub stancu_a: f64,
    /// Stancu cell shift b.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub stancu_b: f64,
    /// BKS lambda at n != 6: box-fraction (the paper's n = 6 vector by relative box position) or zero.
    #[arg(long, default_value = "box-fraction")]
    pub bks_paper_like: String,
    /// Range of lambda-BK's lambda when optimising: positivity ([-n,1]) or literature ([-1,1]).
    #[arg(long, default_value = "positivity")]
    pub lambda_range: String,
    /// Objective of the optimisation: max-abs (LP) or least-squares (QP).
    #[arg(long, default_value = "max-abs")]
    pub objective: String,
    /// Write error-vs-n curves (CSV + SVG) into this directory.
    #[arg(long)]
    pub curves: Option<PathBuf>,
    /// Largest n of the curves (>= 3).
    #[arg(long, default_value_t = 200, allow_negative_numbers = true)]
    pub curves_n_max: usize,
    /// Raise the resource bounds (degrees, grid) to their large values (README "Limits").
    #[arg(long)]
    pub allow_large: bool,
    /// Extra rows for user operators: durrmeyer, genuine-durrmeyer (repeatable).
    #[arg(long = "operator")]
    pub operators: Vec<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

fn parse_ns(text: &str, lim: &crate::limits::Limits) -> Result<Vec<usize>> {
    let max = lim.table1_degree();
    let ns = parse_list("--n", text)?;
    if ns.len() > 100 {
        bail!("--n: {} degrees; allowed: at most 100", ns.len());
    }
    ns.into_iter()
        .enumerate()
        .map(|(i, v)| {
            if v.fract() != 0.0 || !(2.0..=max as f64).contains(&v) {
                bail!(
                    "--n: item {} is {v}; allowed: an integer in [2, {max}] (each n builds every operator of the table){}",
                    i + 1,
                    lim.hint()
                )
            }
            Ok(v as usize)
        })
        .collect()
}

fn function_of(text: &str) -> Result<NamedFunction> {
    let e = Mutex::new(Expr::parse(text)?);
    Ok(NamedFunction::new(text, move |x| match e.lock() {
        Ok(g) => g.eval(x),
        Err(_) => f64::NAN,
    }))
}

/// The library configuration from the flags (every flag validated here or by the library
/// before anything is written).
pub fn config(args: &Args) -> Result<Table1Config> {
    let lim = crate::limits::Limits::new(args.allow_large);
    let functions = if args.functions.is_empty() {
        default_functions()
    } else {
        args.functions
            .iter()
            .map(|t| function_of(t))
            .collect::<Result<_>>()?
    };
    let bks_paper_like = match args.bks_paper_like.as_str() {
        "box-fraction" => BksPaperLike::BoxFraction,
        "zero" => BksPaperLike::Zero,
        o => bail!("--bks-paper-like: `{o}`; allowed: box-fraction, zero"),
    };
    let lambda_range = match args.lambda_range.as_str() {
        "positivity" => LambdaRange::Positivity,
        "literature" => LambdaRange::Literature,
        o => bail!("--lambda-range: `{o}`; allowed: positivity, literature"),
    };
    let objective = match args.objective.as_str() {
        "max-abs" => Objective::MaxAbs,
        "least-squares" => Objective::LeastSquares,
        o => bail!("--objective: `{o}`; allowed: max-abs, least-squares"),
    };
    if args.grid < 2 {
        bail!("--grid {}: allowed: an integer >= 2", args.grid);
    }
    lim.at_most(
        "--grid",
        args.grid,
        lim.points(),
        "grid points of the max error",
    )?;
    for (flag, v) in [("--stancu-a", args.stancu_a), ("--stancu-b", args.stancu_b)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{flag}: {v}; allowed: a finite number >= 0");
        }
    }
    if args.stancu_a > args.stancu_b {
        bail!(
            "--stancu-a: {} exceeds --stancu-b {}; allowed: 0 <= a <= b",
            args.stancu_a,
            args.stancu_b
        );
    }
    if args.curves.is_some() && args.curves_n_max < 3 {
        bail!(
            "--curves-n-max {}: allowed: an integer >= 3",
            args.curves_n_max
        );
    }
    lim.at_most(
        "--curves-n-max",
        args.curves_n_max,
        lim.table1_degree(),
        "every n up to it builds every operator",
    )?;
    if let Some(dir) = &args.curves {
        if let Ok(m) = std::fs::symlink_metadata(dir) {
            if !m.is_dir() {
                bail!(
                    "--curves {}: exists and is not a directory; allowed: a directory (created if missing)",
                    dir.display()
                );
            }
        }
    }
    let mut extra = Vec::new();
    for name in &args.operators {
        let (name, label): (&'static str, &str) = match name.as_str() {
            "durrmeyer" => ("durrmeyer", "Durrmeyer"),
            "genuine-durrmeyer" => ("genuine-durrmeyer", "genuine Durrmeyer"),
            o => bail!("--operator: `{o}`; allowed: durrmeyer, genuine-durrmeyer"),
        };
        if extra.iter().any(|e: &ExtraOperator| e.name == name) {
            bail!("--operator: `{name}` given twice");
        }
        extra.push(ExtraOperator {
            name,
            label: label.into(),
            make: std::sync::Arc::new(move |n| {
                super::approx::user_operator(name, n).map_err(|_| {
                    bks_operators::Error::OutOfRange {
                        name: "n",
                        value: n as f64,
                        allowed: bks_operators::Interval::closed(
                            1.0,
                            super::approx::DURRMEYER_MAX_N as f64,
                        ),
                    }
                })
            }),
        });
    }
    Ok(Table1Config {
        extra,
        functions,
        ns: parse_ns(&args.n, &lim)?,
        grid: args.grid,
        optimize: args.optimize,
        stancu_a: args.stancu_a,
        stancu_b: args.stancu_b,
        bks_paper_like,
        lambda_range,
        solve: SolveOptions::with_objective(objective),
        ..Table1Config::default()
    })
}

fn param_json(v: &ParamValue) -> Json {
    match v {
        ParamValue::Scalar(x) => json!(x),
        ParamValue::List(l) => json!(l),
    }
}

fn row_json(r: &Table1Row) -> Json {
    let params: serde_json::Map<String, Json> = r
        .params
        .iter()
        .map(|p| (p.name.to_string(), param_json(&p.value)))
        .collect();
    json!({
        "function": r.function,
        "operator": r.operator,
        "variant": r.variant.name(),
        "label": r.label,
        "n": r.n,
        "params": params,
        "max_abs_error": r.max_abs_error,
        "paper_max_abs_error": r.paper_max_abs_error,
        "solver": r.solver.as_ref().map(|s| json!({
            "objective": s.objective.name(),
            "status": s.status.name(),
            "iterations": s.iterations,
            "objective_value": s.objective_value,
        })),
    })
}

fn smallest_json(t: &Table1, cfg: &Table1Config) -> Json {
    let mut out = Vec::new();
    for f in &cfg.functions {
        for &n in &cfg.ns {
            let paper = t.smallest(f.name(), n, false);
            let all = t.smallest(f.name(), n, true);
            out.push(json!({
                "function": f.name(),
                "n": n,
                "paper_params": paper.map(|r| r.label.clone()),
                "all_rows": all.map(|r| r.label.clone()),
            }));
        }
    }
    Json::Array(out)
}

fn fmt_params(r: &Table1Row) -> String {
    r.params
        .iter()
        .filter(|p| !matches!(&p.value, ParamValue::List(l) if l.len() > 8))
        .filter(|p| !(p.name.starts_with("stancu") && p.value == ParamValue::Scalar(0.0)))
        .map(|p| match &p.value {
            ParamValue::Scalar(v) => format!("{}={v:.6}", p.name),
            ParamValue::List(l) => format!(
                "{}=({})",
                p.name,
                l.iter()
                    .map(|v| format!("{v:.4}"))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn print_table(t: &Table1, cfg: &Table1Config) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 1 as a procedure (SPEC §2.4): max |L_n f − f| on {} uniform points of [0,1], \
         Stancu a = {}, b = {}",
        t.grid, t.stancu_a, t.stancu_b
    );
    for f in &cfg.functions {
        for &n in &cfg.ns {
            let _ = writeln!(s, "\nf(x) = {}   n = {n}", f.name());
            let _ = writeln!(
                s,
                "  {:<44} {:>14} {:>10}  params",
                "operator", "max_abs_error", "paper"
            );
            for r in t.rows_for(f.name(), n) {
                let label: String = if r.label.chars().count() > 44 {
                    let mut l: String = r.label.chars().take(41).collect();
                    l.push_str("...");
                    l
                } else {
                    r.label.clone()
                };
                let paper = r
                    .paper_max_abs_error
                    .map(|v| format!("{v:.5}"))
                    .unwrap_or_else(|| "—".into());
                let _ = writeln!(
                    s,
                    "  {label:<44} {:>14.6} {paper:>10}  {}",
                    r.max_abs_error,
                    fmt_params(r)
                );
            }
            if let Some(b) = t.smallest(f.name(), n, false) {
                let _ = writeln!(s, "  smallest with the paper's parameters: {}", b.label);
            }
        }
    }
    let _ = writeln!(s, "\nCaveat: {CAVEAT}");
    crate::outln!("{}", s.trim_end())
}

fn slug(k: usize) -> String {
    format!("curves_{k}.svg")
}

fn curves_csv(curves: &[Curve]) -> String {
    let mut s = String::from(
        "function,operator,variant,label,n,max_abs_error,shisha_mond_bound,fitted_rate,verdict\n",
    );
    let q = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    for c in curves {
        for (i, n) in c.ns.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{},{},{},{n},{:e},{},{},{:?}",
                q(&c.function),
                c.operator,
                c.variant.name(),
                q(&c.label),
                c.errors[i],
                c.shisha_mond[i]
                    .map(|b| format!("{b:e}"))
                    .unwrap_or_default(),
                c.rate,
                c.verdict
            );
        }
    }
    s
}

fn log_series(name: String, ns: &[usize], ys: &[Option<f64>]) -> Series {
    let (x, y): (Vec<f64>, Vec<f64>) = ns
        .iter()
        .zip(ys)
        .filter_map(|(&n, y)| {
            y.filter(|v| *v > 0.0)
                .map(|v| ((n as f64).log10(), v.log10()))
        })
        .unzip();
    Series::new(name, x, y)
}

fn curves_svg(function: &str, curves: &[&Curve], k: usize) -> Result<String> {
    let mut all = LineChart::new(
        format!("max |L_n f − f|, f = {function}"),
        "log10 n",
        "log10 max error",
    )
    .size(760.0, 380.0);
    for c in curves {
        let ys: Vec<Option<f64>> = c.errors.iter().map(|e| Some(*e)).collect();
        all = all.with(log_series(
            format!("{} (rate {:.2})", c.label, c.rate),
            &c.ns,
            &ys,
        ));
    }
    let mut bound = LineChart::new(
        "errors and the Shisha–Mond bound 2ω(f; √max μ2) (dashed)",
        "log10 n",
        "log10 error / bound",
    )
    .size(760.0, 380.0);
    for c in curves.iter().filter(|c| {
        matches!(
            (c.operator, c.variant.name()),
            ("bk", "paper") | ("bks", "paper")
        )
    }) {
        let ys: Vec<Option<f64>> = c.errors.iter().map(|e| Some(*e)).collect();
        bound = bound.with(log_series(c.label.clone(), &c.ns, &ys));
        bound =
            bound.with(log_series(format!("bound, {}", c.label), &c.ns, &c.shisha_mond).dashed());
    }
    Figure::new(format!("Error vs n: {function}"), vec![all, bound], 1)
        .render(&format!("table1-curves-{k}"))
        .map_err(|e| anyhow!("--curves: {e}"))
}

fn write_curves(dir: &Path, cfg: &Table1Config, n_max: usize) -> Result<Json> {
    let cc = CurvesConfig {
        table: cfg.clone(),
        n_max,
        ..CurvesConfig::default()
    };
    let curves = error_curves(&cc);
    if super::approx::budget_spent() {
        bail!(
            "--function: needs more than {} expression-node evaluations for the curves; allowed: a shorter expression or a smaller --curves-n-max",
            crate::limits::MAX_EXPR_WORK
        );
    }
    let curves = curves.map_err(|e| anyhow!("--curves: {e}"))?;
    // Render everything first, then write (nothing partial on a rendering error).
    let mut files = vec![("curves.csv".to_string(), curves_csv(&curves))];
    for (k, f) in cfg.functions.iter().enumerate() {
        let mine: Vec<&Curve> = curves.iter().filter(|c| c.function == f.name()).collect();
        files.push((slug(k), curves_svg(f.name(), &mine, k)?));
    }
    for (name, text) in &files {
        write_atomic(&dir.join(name), text.as_bytes())?;
    }
    let rates: Vec<Json> = curves
        .iter()
        .map(|c| {
            json!({"function": c.function, "operator": c.operator, "variant": c.variant.name(),
                   "label": c.label, "fitted_rate": c.rate, "verdict": format!("{:?}", c.verdict)})
        })
        .collect();
    Ok(json!({
        "dir": dir.display().to_string(),
        "files": files.iter().map(|f| f.0.clone()).collect::<Vec<_>>(),
        "n_max": n_max,
        "rates": rates,
    }))
}

/// Runs `bks table1`.
pub fn run(args: &Args) -> Result<()> {
    let cfg = config(args)?;
    let t = run_table1(&cfg);
    if super::approx::budget_spent() {
        bail!(
            "--function: needs more than {} expression-node evaluations for this table; allowed: a shorter expression, fewer --n or a smaller --grid",
            crate::limits::MAX_EXPR_WORK
        );
    }
    let t = t.map_err(|e| match args.functions.is_empty() {
        true => anyhow!("table1: {e}"),
        false => anyhow!("--function: table1: {e}"),
    })?;
    let curves = match &args.curves {
        Some(dir) => Some(write_curves(dir, &cfg, args.curves_n_max)?),
        None => None,
    };
    let paper: Vec<Json> = PAPER_TABLE1
        .iter()
        .map(|(op, a, b)| json!({"operator": op, "n6": a, "n40": b}))
        .collect();
    let obj = json!({
        "rows": t.rows.iter().map(row_json).collect::<Vec<_>>(),
        "grid": t.grid,
        "stancu_a": t.stancu_a,
        "stancu_b": t.stancu_b,
        "bks_paper_like": args.bks_paper_like,
        "functions": cfg.functions.iter().map(|f| f.name().to_string()).collect::<Vec<_>>(),
        "paper_table1": paper,
        "caveat": CAVEAT,
        "smallest": smallest_json(&t, &cfg),
        "curves": curves,
    });
    let input = if args.functions.is_empty() {
        format!("the default functions, --n {}", args.n)
    } else {
        format!(
            "--function {} --n {}",
            args.functions
                .iter()
                .map(|f| format!("`{}`", super::common::shorten(f, 40)))
                .collect::<Vec<_>>()
                .join(" "),
            args.n
        )
    };
    // Documented nulls: no paper number for a row, no solver for a fixed-shape row, no curves.
    super::common::require_finite(
        &obj,
        &[
            "rows.paper_max_abs_error",
            "rows.solver",
            "paper_table1.n6",
            "paper_table1.n40",
            "smallest.paper_params",
            "smallest.all_rows",
            "curves",
        ],
        &input,
    )?;
    if args.json {
        print_json(&obj)
    } else {
        print_table(&t, &cfg)?;
        if let Some(c) = curves {
            crate::outln!("curves written to {}", c["dir"].as_str().unwrap_or(""))?;
        }
        Ok(())
    }
}
