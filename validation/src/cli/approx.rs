//! `bks approx` (DESIGN §3): evaluate L_n(f; x) for one operator of `bks-operators`.
//!
//! ```text
//! bks approx --operator OP --n N [params] (--function EXPR | --samples CSV) (--x LIST | --grid M) [--json]
//! ```
//! OP ∈ `bernstein, bk, ks, q-bk, alpha-bk, lambda-bk, bks, stancu, durrmeyer,
//! genuine-durrmeyer` (the last two are user operators of the open design, defined in
//! `operators/examples/user_ops` and built with `Operator::from_parts`; no parameters, n in
//! [1, 2043]). Parameters (SPEC §1):
//! `--stancu-a`, `--stancu-b` (ks, alpha-bk, lambda-bk, bks; default 0), `--q` (q-bk, required),
//! `--shape-alpha` (alpha-bk, required), `--shape-lambda` (lambda-bk, required), `--lambdas`
//! (bks; n−1 values; default the paper's (−2,4,5.5,4,−2) for n = 6 and all zeros otherwise),
//! `--polya`, `--node-beta`, `--node-gamma`, `--schurer-p` (stancu; default 0). A flag that is
//! not a parameter of OP is an error. `--allow-nonpositive` is the explicit opt-in for shapes
//! outside their positivity ranges.
//!
//! `--function` is an evalexpr expression in `x` (floats: write `1.0/3.0`, integer division
//! truncates); `exp ln sqrt sin cos tan abs tanh atan` and the constants `pi`, `e` are
//! available besides evalexpr's `math::*`. `--samples` is a CSV of `t,f` rows (optional header,
//! `#` comments); the operator is then applied to the piecewise-linear interpolant.
//!
//! JSON keys: operator, n, params, degree, positive, x, value, exact and max_abs_error (with
//! `--function`; `null` with `--samples`, which report interpolant and
//! max_abs_error_vs_interpolant instead).

use super::common::{parse_list, print_json};
use anyhow::{anyhow, bail, Result};
use bks_operators::{
    Error as OpError, Func, Operator, OperatorSpec, Prepared, Samples, ShapePolicy,
};
use evalexpr::{
    build_operator_tree, ContextWithMutableFunctions, ContextWithMutableVariables,
    DefaultNumericTypes, Function, HashMapContext, Node, Value,
};
use serde_json::{json, Value as Json};
use std::cell::RefCell;

/// The user-side operators of `bks-operators`' examples (issue 18 item 5): the CLI builds them
/// through the same open design a user crate would.
#[path = "../../../operators/examples/user_ops/mod.rs"]
pub mod user_ops;

/// Largest n of the Durrmeyer-type operators: their Gauss rule (G = ⌈(n + 5)/2⌉ points,
/// at most `bks_operators::open::MAX_GAUSS_POINTS` = 1024) must be exact for degree n + 4.
pub const DURRMEYER_MAX_N: usize = 2 * bks_operators::open::MAX_GAUSS_POINTS - 5;

/// The user operator `name` at degree n, built through the open design.
pub fn user_operator(name: &str, n: usize) -> Result<Operator> {
    if !(1..=DURRMEYER_MAX_N).contains(&n) {
        bail!("--n: {n}; allowed: an integer in [1, {DURRMEYER_MAX_N}] for --operator {name}");
    }
    let op = match name {
        "durrmeyer" => user_ops::durrmeyer(n),
        "genuine-durrmeyer" => user_ops::genuine_durrmeyer(n),
        other => bail!("--operator: `{other}` is not a user operator"),
    };
    op.map_err(|e| anyhow!("--operator {name} --n {n}: {e}"))
}
/// Operator selection and parameters, shared by `approx` and `moments`.
#[derive(Debug, Clone, clap::Args)]
pub struct OperatorArgs {
    /// Operator: bernstein, bk, ks, q-bk, alpha-bk, lambda-bk, bks, stancu, durrmeyer, genuine-durrmeyer.
    #[arg(long)]
    pub operator: String,
    /// Degree n (m for stancu).
    #[arg(long, allow_negative_numbers = true)]
    pub n: usize,
    /// Stancu cell shift a (0 <= a <= b).
    #[arg(long, allow_hyphen_values = true)]
    pub stancu_a: Option<f64>,
    /// Stancu cell shift b.
    #[arg(long, allow_hyphen_values = true)]
    pub stancu_b: Option<f64>,
    /// BKS shape parameters, n-1 comma-separated values (use --lambdas=-2,4,...).
    #[arg(long, allow_hyphen_values = true)]
    pub lambdas: Option<String>,
    /// alpha-Bernstein shape in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub shape_alpha: Option<f64>,
    /// lambda-Bernstein shape in [-n, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub shape_lambda: Option<f64>,
    /// q in (0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<f64>,
    /// Polya increment (stancu), >= 0.
    #[arg(long, allow_hyphen_values = true)]
    pub polya: Option<f64>,
    /// Node shift beta (stancu).
    #[arg(long, allow_hyphen_values = true)]
    pub node_beta: Option<f64>,
    /// Node shift gamma (stancu).
    #[arg(long, allow_hyphen_values = true)]
    pub node_gamma: Option<f64>,
    /// Schurer extension p (stancu).
    #[arg(long, allow_negative_numbers = true)]
    pub schurer_p: Option<usize>,
    /// Explicit opt-in: accept shape parameters outside their positivity ranges.
    #[arg(long)]
    pub allow_nonpositive: bool,
    /// Raise the resource bounds (degree, points) to their large values (README "Limits").
    #[arg(long)]
    pub allow_large: bool,
}

/// Maps a library error to a one-line message naming the offending flag.
pub fn flag_error(e: OpError) -> anyhow::Error {
    let flag = match &e {
        OpError::OutOfRange { name, .. } => format!("--{}", name.replace('_', "-")),
        OpError::ShapeOutsideBox { .. }
        | OpError::WrongCount {
            name: "lambdas", ..
        } => "--lambdas".into(),
        OpError::StancuOrder { .. } => "--stancu-a/--stancu-b".into(),
        OpError::Samples { .. } | OpError::OutsideSamples { .. } => "--samples".into(),
        OpError::NonFiniteFunction { .. } | OpError::Quadrature { .. } => "--function".into(),
        _ => "bks".into(),
    };
    anyhow!("{flag}: {e}")
}

impl OperatorArgs {
    /// Builds the [`OperatorSpec`], rejecting flags that do not belong to the operator.
    pub fn spec(&self) -> Result<OperatorSpec> {
        let op = self.operator.as_str();
        let given: [(&str, bool); 10] = [
            ("--stancu-a", self.stancu_a.is_some()),
            ("--stancu-b", self.stancu_b.is_some()),
            ("--lambdas", self.lambdas.is_some()),
            ("--shape-alpha", self.shape_alpha.is_some()),
            ("--shape-lambda", self.shape_lambda.is_some()),
            ("--q", self.q.is_some()),
            ("--polya", self.polya.is_some()),
            ("--node-beta", self.node_beta.is_some()),
            ("--node-gamma", self.node_gamma.is_some()),
            ("--schurer-p", self.schurer_p.is_some()),
        ];
        let allowed: &[&str] = match op {
            "bernstein" | "bk" | "durrmeyer" | "genuine-durrmeyer" => &[],
            "ks" => &["--stancu-a", "--stancu-b"],
            "q-bk" => &["--q"],
            "alpha-bk" => &["--stancu-a", "--stancu-b", "--shape-alpha"],
            "lambda-bk" => &["--stancu-a", "--stancu-b", "--shape-lambda"],
            "bks" => &["--stancu-a", "--stancu-b", "--lambdas"],
            "stancu" => &["--polya", "--node-beta", "--node-gamma", "--schurer-p"],
            other => bail!(
                "--operator: `{other}` is not an operator; allowed: bernstein, bk, ks, q-bk, alpha-bk, lambda-bk, bks, stancu, durrmeyer, genuine-durrmeyer"
            ),
        };
        for (flag, on) in given {
            if on && !allowed.contains(&flag) {
                bail!("{flag} is not a parameter of --operator {op}");
            }
        }
        let n = self.n;
        let lim = crate::limits::Limits::new(self.allow_large);
        lim.at_most(
            "--n",
            n,
            lim.degree(),
            "preparing an operator of degree n costs O(n^2) time",
        )?;
        if let Some(p) = self.schurer_p {
            lim.at_most(
                "--schurer-p",
                p,
                lim.degree(),
                "the Schurer extension adds p basis functions",
            )?;
        }
        let a = self.stancu_a.unwrap_or(0.0);
        let b = self.stancu_b.unwrap_or(0.0);
        let need = |v: Option<f64>, flag: &str| {
            v.ok_or_else(|| anyhow!("{flag} is required for --operator {op}"))
        };
        Ok(match op {
            "durrmeyer" => OperatorSpec::Custom {
                name: "durrmeyer",
                n,
            },
            "genuine-durrmeyer" => OperatorSpec::Custom {
                name: "genuine-durrmeyer",
                n,
            },
            "bernstein" => OperatorSpec::Bernstein { n },
            "bk" => OperatorSpec::Bk { n },
            "ks" => OperatorSpec::Ks {
                n,
                stancu_a: a,
                stancu_b: b,
            },
            "q-bk" => OperatorSpec::QBk {
                n,
                q: need(self.q, "--q")?,
            },
            "alpha-bk" => OperatorSpec::AlphaBk {
                n,
                shape_alpha: need(self.shape_alpha, "--shape-alpha")?,
                stancu_a: a,
                stancu_b: b,
            },
            "lambda-bk" => OperatorSpec::LambdaBk {
                n,
                shape_lambda: need(self.shape_lambda, "--shape-lambda")?,
                stancu_a: a,
                stancu_b: b,
            },
            "bks" => {
                let lambdas = match &self.lambdas {
                    Some(text) => parse_list("--lambdas", text)?,
                    None if n == 6 => bks_operators::basis::extended::PAPER_LAMBDAS_N6.to_vec(),
                    None => vec![0.0; n.saturating_sub(1)],
                };
                OperatorSpec::Bks {
                    n,
                    lambdas,
                    stancu_a: a,
                    stancu_b: b,
                }
            }
            _ => OperatorSpec::Stancu {
                n,
                schurer_p: self.schurer_p.unwrap_or(0),
                polya: self.polya.unwrap_or(0.0),
                node_beta: self.node_beta.unwrap_or(0.0),
                node_gamma: self.node_gamma.unwrap_or(0.0),
            },
        })
    }

    /// Builds and validates the operator.
    pub fn build(&self) -> Result<Operator> {
        let policy = if self.allow_nonpositive {
            ShapePolicy::AllowNonpositive
        } else {
            ShapePolicy::PositiveOnly
        };
        match self.spec()? {
            OperatorSpec::Custom { name, n } => user_operator(name, n),
            spec => Operator::with_policy(spec, policy).map_err(flag_error),
        }
    }
}

/// The operator's parameters as JSON.
pub fn params_json(spec: &OperatorSpec) -> Json {
    match spec {
        OperatorSpec::Ks {
            stancu_a, stancu_b, ..
        } => json!({"stancu_a": stancu_a, "stancu_b": stancu_b}),
        OperatorSpec::QBk { q, .. } => json!({ "q": q }),
        OperatorSpec::AlphaBk {
            shape_alpha,
            stancu_a,
            stancu_b,
            ..
        } => {
            json!({"shape_alpha": shape_alpha, "stancu_a": stancu_a, "stancu_b": stancu_b})
        }
        OperatorSpec::LambdaBk {
            shape_lambda,
            stancu_a,
            stancu_b,
            ..
        } => {
            json!({"shape_lambda": shape_lambda, "stancu_a": stancu_a, "stancu_b": stancu_b})
        }
        OperatorSpec::Bks {
            lambdas,
            stancu_a,
            stancu_b,
            ..
        } => {
            json!({"lambdas": lambdas, "stancu_a": stancu_a, "stancu_b": stancu_b})
        }
        OperatorSpec::Stancu {
            schurer_p,
            polya,
            node_beta,
            node_gamma,
            ..
        } => {
            json!({"schurer_p": schurer_p, "polya": polya, "node_beta": node_beta, "node_gamma": node_gamma})
        }
        _ => json!({}),
    }
}

/// Parses `--x LIST`, checking every point is in [0, 1].
pub fn parse_x(text: &str) -> Result<Vec<f64>> {
    let xs = parse_list("--x", text)?;
    for (i, x) in xs.iter().enumerate() {
        if !(0.0..=1.0).contains(x) {
            bail!("--x: item {} is {x}; allowed: [0, 1]", i + 1);
        }
    }
    Ok(xs)
}

/// Arguments of `bks approx`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The operator and its parameters.
    #[command(flatten)]
    pub op: OperatorArgs,
    /// f as an expression in x (evalexpr syntax).
    #[arg(long, conflicts_with = "samples", allow_hyphen_values = true)]
    pub function: Option<String>,
    /// f as a CSV file of t,f samples (piecewise-linear interpolant).
    #[arg(long)]
    pub samples: Option<std::path::PathBuf>,
    /// Evaluation points, comma-separated, in [0, 1].
    #[arg(long, conflicts_with = "grid", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// Evaluate on the uniform grid of M >= 2 points of [0, 1].
    #[arg(long, allow_negative_numbers = true)]
    pub grid: Option<usize>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// A named unary function offered to `--function` expressions.
type Unary = (&'static str, fn(f64) -> f64);

/// A parsed `--function` expression f(x).
pub struct Expr {
    tree: Node<DefaultNumericTypes>,
    ctx: RefCell<HashMapContext<DefaultNumericTypes>>,
    /// Work done so far, in node evaluations (evaluations × tree size).
    work: std::cell::Cell<u64>,
    /// Tree size (nodes), the cost of one evaluation.
    size: u64,
    text: String,
}

impl Expr {
    /// Parses `text` and checks that it evaluates to a number at x = 0.5.
    pub fn parse(text: &str) -> Result<Self> {
        crate::limits::check_expression("--function", text)?;
        let tree = build_operator_tree::<DefaultNumericTypes>(text).map_err(|e| {
            anyhow!(
                "--function: cannot parse `{text}`: {}",
                one_line(&e.to_string())
            )
        })?;
        let mut ctx = HashMapContext::<DefaultNumericTypes>::new();
        let unary: [Unary; 10] = [
            ("exp", f64::exp),
            ("ln", f64::ln),
            ("sqrt", f64::sqrt),
            ("sin", f64::sin),
            ("cos", f64::cos),
            ("tan", f64::tan),
            ("abs", f64::abs),
            ("tanh", f64::tanh),
            ("atan", f64::atan),
            ("cosh", f64::cosh),
        ];
        for (name, f) in unary {
            ctx.set_function(
                name.into(),
                Function::new(move |v: &Value<DefaultNumericTypes>| {
                    Ok(Value::Float(f(v.as_number()?)))
                }),
            )
            .map_err(|e| anyhow!("--function: {e}"))?;
        }
        ctx.set_value("pi".into(), Value::Float(std::f64::consts::PI))
            .map_err(|e| anyhow!("--function: {e}"))?;
        ctx.set_value("e".into(), Value::Float(std::f64::consts::E))
            .map_err(|e| anyhow!("--function: {e}"))?;
        let size = tree.iter().count() as u64 + 1;
        let expr = Self {
            tree,
            ctx: RefCell::new(ctx),
            work: std::cell::Cell::new(0),
            size,
            text: text.to_string(),
        };
        let v = expr.try_eval(0.5).map_err(|e| {
            anyhow!(
                "--function: cannot evaluate `{text}` at x = 0.5: {}",
                one_line(&e)
            )
        })?;
        if !v.is_finite() {
            bail!("--function: `{text}` is {v} at x = 0.5");
        }
        Ok(expr)
    }

    fn try_eval(&self, x: f64) -> std::result::Result<f64, String> {
        let mut ctx = self.ctx.borrow_mut();
        ctx.set_value("x".into(), Value::Float(x))
            .map_err(|e| e.to_string())?;
        self.tree
            .eval_number_with_context(&*ctx)
            .map_err(|e| e.to_string())
    }

    /// f(x); NaN when evaluation fails (the operator then reports a non-finite value) or when
    /// the work budget [`crate::limits::MAX_EXPR_WORK`] is spent (see [`Expr::check_budget`]).
    pub fn eval(&self, x: f64) -> f64 {
        let w = self.work.get().saturating_add(self.size);
        self.work.set(w);
        if w > crate::limits::MAX_EXPR_WORK {
            BUDGET_SPENT.store(true, std::sync::atomic::Ordering::Relaxed);
            return f64::NAN;
        }
        self.try_eval(x).unwrap_or(f64::NAN)
    }

    /// The error to report instead of a non-finite value once the work budget is spent: every
    /// command that evaluates `--function` calls this after its computation, so the bound is a
    /// count of evaluations, not a timer, and the same input always gives the same answer.
    pub fn check_budget(&self) -> Result<()> {
        if self.work.get() > crate::limits::MAX_EXPR_WORK {
            bail!(
                "--function `{}`: needs more than {} node evaluations ({} nodes per evaluation); allowed: a shorter expression or a smaller --n/--grid",
                super::common::shorten(&self.text, 40),
                crate::limits::MAX_EXPR_WORK,
                self.size
            );
        }
        Ok(())
    }
}

/// Set once any [`Expr`] of this process has spent its work budget (for callers that hold the
/// expression inside a library closure, e.g. `bks table1`).
static BUDGET_SPENT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether any `--function` expression of this process ran out of its work budget
/// ([`crate::limits::MAX_EXPR_WORK`]).
pub fn budget_spent() -> bool {
    BUDGET_SPENT.load(std::sync::atomic::Ordering::Relaxed)
}

/// Clears the flag of [`budget_spent`]. For in-process callers that run several commands in one
/// process (the Python bindings call it before each command): without it, one expression over
/// its budget made every later `table1` of the process fail. Not for concurrent commands (the
/// flag is per process).
pub fn reset_budget_spent() {
    BUDGET_SPENT.store(false, std::sync::atomic::Ordering::Relaxed);
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Reads a `--samples` CSV file with the bounds of [`crate::limits`] (size, file type, rows).
pub fn read_samples(path: &std::path::Path) -> Result<Samples> {
    let text = crate::limits::read_text_file("--samples", path, crate::limits::MAX_CSV_BYTES)?;
    samples_from_text(&text, &path.display().to_string())
}

/// Parses `--samples` CSV text (`shown` names the file in errors), at most
/// [`crate::limits::MAX_CSV_ROWS`] data rows (counted before parsing).
pub fn samples_from_text(text: &str, shown: &str) -> Result<Samples> {
    let rows = text
        .lines()
        .filter(|l| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .count();
    if rows > crate::limits::MAX_CSV_ROWS + 1 {
        bail!(
            "--samples {shown}: {rows} rows; allowed: at most {}",
            crate::limits::MAX_CSV_ROWS
        );
    }
    Samples::from_csv_str(text)
        .map_err(|e| anyhow!("--samples {shown}: {}", one_line(&e.to_string())))
}

fn format_row(cells: &[String]) -> String {
    cells
        .iter()
        .map(|c| format!("{c:>22}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs `bks approx`.
pub fn run(args: &Args) -> Result<()> {
    let op = args.op.build()?;
    let lim = crate::limits::Limits::new(args.op.allow_large);
    let xs = match (&args.x, args.grid) {
        (Some(t), None) => {
            let xs = parse_x(t)?;
            lim.at_most("--x", xs.len(), lim.points(), "evaluation points")?;
            xs
        }
        (None, Some(m)) => {
            if m < 2 {
                bail!("--grid {m}: allowed: an integer >= 2");
            }
            lim.at_most(
                "--grid",
                m,
                lim.points(),
                "evaluation points, 8 bytes each per output column",
            )?;
            (0..m).map(|i| i as f64 / (m - 1) as f64).collect()
        }
        _ => bail!("--x LIST or --grid M: one of them is required"),
    };
    enum Source {
        F(Expr),
        S(Samples),
    }
    let source = match (&args.function, &args.samples) {
        (Some(text), None) => Source::F(Expr::parse(text)?),
        (None, Some(path)) => Source::S(read_samples(path)?),
        _ => bail!("--function EXPR or --samples CSV: one of them is required"),
    };
    let prepared = match &source {
        Source::F(e) => op.prepare(&Func(|t| e.eval(t))),
        Source::S(s) => op.prepare(s),
    };
    if let Source::F(e) = &source {
        e.check_budget()?;
    }
    let in_file = |e: OpError| match &args.samples {
        Some(p) if matches!(e, OpError::Samples { .. } | OpError::OutsideSamples { .. }) => {
            anyhow!("--samples {}: {e}", p.display())
        }
        _ => flag_error(e),
    };
    let prepared: Prepared = prepared.map_err(in_file)?;
    let mut values = Vec::with_capacity(xs.len());
    for &x in &xs {
        values.push(prepared.eval(x).map_err(|e| anyhow!("--x: {e}"))?);
    }
    let (label, reference): (&str, Vec<f64>) = match &source {
        Source::F(e) => ("exact", xs.iter().map(|&x| e.eval(x)).collect()),
        Source::S(s) => (
            "interpolant",
            xs.iter()
                .map(|&x| s.value(x))
                .collect::<std::result::Result<_, _>>()
                .map_err(in_file)?,
        ),
    };
    if let Source::F(e) = &source {
        e.check_budget()?;
    }
    let max_err = values
        .iter()
        .zip(&reference)
        .map(|(v, r)| (v - r).abs())
        .fold(0.0_f64, f64::max);
    let spec = op.spec();
    let mut obj = json!({
        "operator": spec.name(),
        "n": spec.n(),
        "params": params_json(spec),
        "degree": op.degree(),
        "positive": op.is_positive(),
        "x": xs,
        "value": values,
    });
    let m = obj.as_object_mut().expect("object");
    let input = match (&source, &args.function, &args.samples) {
        (Source::F(_), Some(f), _) => format!(
            "--operator {} --n {} --function `{}`",
            spec.name(),
            spec.n(),
            super::common::shorten(f, 60)
        ),
        (_, _, Some(p)) => format!(
            "--operator {} --n {} --samples {}",
            spec.name(),
            spec.n(),
            p.display()
        ),
        _ => "the given input".into(),
    };
    let nullable: &[&str] = match source {
        Source::F(_) => {
            m.insert("exact".into(), json!(reference));
            m.insert("max_abs_error".into(), json!(max_err));
            &[]
        }
        Source::S(_) => {
            m.insert("exact".into(), Json::Null);
            m.insert("max_abs_error".into(), Json::Null);
            m.insert("interpolant".into(), json!(reference));
            m.insert("max_abs_error_vs_interpolant".into(), json!(max_err));
            &["exact", "max_abs_error"]
        }
    };
    super::common::require_finite(&obj, nullable, &input)?;
    if args.json {
        print_json(&obj)
    } else {
        crate::outln!("{} n = {} {}", spec.name(), spec.n(), params_json(spec))?;
        crate::outln!(
            "{}",
            format_row(&["x".into(), "value".into(), label.into(), "abs error".into()])
        )?;
        for ((x, v), r) in xs.iter().zip(&values).zip(&reference) {
            crate::outln!(
                "{}",
                format_row(&[
                    format!("{x}"),
                    format!("{v:.15e}"),
                    format!("{r:.15e}"),
                    format!("{:.3e}", (v - r).abs())
                ])
            )?;
        }
        crate::outln!("max abs error vs {label}: {max_err:.3e}")?;
        Ok(())
    }
}
