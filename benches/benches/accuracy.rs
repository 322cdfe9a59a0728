//! Approximation error as a benchmark (issue 8 item 2): the sup-norm error
//! max_g |L_n f(x_g) − f(x_g)| of each operator at n = 6, 40, 400 for the Table 1 functions
//! ([`bks_operators::table1::default_functions`]) on the Table 1 grid (2001 uniform points on
//! [0, 1]), reported through criterion so that accuracy regressions show up next to speed
//! regressions.
//!
//! How it is reported (three places):
//! * criterion, with a custom [`Measurement`] ([`SupError`]) whose value is the error: every
//!   `accuracy/<function>/<operator>/<n>` line prints the error where the other benches print a
//!   time (criterion's label stays `time:`; the unit is `sup_err`, scaled as `e-3 sup_err` ...),
//!   and `target/criterion/accuracy/.../new/estimates.json` holds it like any timing. The value
//!   is constant, so criterion's t-test cannot call a change significant (p = NaN): its
//!   `change:` line shows the relative change, and the next item flags it;
//! * `benches/accuracy.csv` (committed): rewritten on every run; before rewriting, each value is
//!   compared with the committed one and every change larger than 1e-9 (relative) is printed as
//!   `ACCURACY REGRESSION` / `accuracy improved` — and shows in `git diff`;
//! * a table on stdout.
//!
//! Rows: BK; KS (a = 0.3, b = 0.8); q-BK (q = 0.6, the paper's; and q_n = 1 − 1/n²); α-BK
//! (α = 0.5); λ-BK (λ = −0.3); BKS (the paper's λ at n = 6, the table1 module's box-fraction
//! paper-like vector at other n); Stancu–Pólya (34) with the paper's parameters (polya = 0.5,
//! β = 0.7, γ = 0.1, p = 0). The q-BK, α-BK, λ-BK and BKS rows (and BK) come from
//! [`run_table1`] without the optimisation (so they equal `bks table1` at n = 6, 40, including
//! its narrow-cell quadrature fallback); KS and Stancu are computed here the same way
//! (prepare, then [`convergence::sup_error`] on the same grid).
//!
//! Run: `cargo bench -p bks-benches --bench accuracy` (≈ 10 s; filter with e.g. `-- bks`).
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API

use bks_operators::convergence;
use bks_operators::table1::{run_table1, NamedFunction, Robust, Table1Config, Variant};
use bks_operators::{Operator, OperatorSpec};
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// Degrees of the accuracy group.
const NS: [usize; 3] = [6, 40, 400];
/// Grid points of the sup norm (the Table 1 grid).
const GRID: usize = 2001;
/// KS Stancu shifts (0 ≤ a ≤ b).
const KS_A: f64 = 0.3;
const KS_B: f64 = 0.8;
/// Relative change of an error that is reported against the committed CSV.
const REL_CHANGE: f64 = 1e-9;

/// A measurement whose value is a sup-norm error (dimensionless, of the function's units).
/// The bench routine returns `error × iters`; criterion divides by the iteration count.
struct SupError;

impl Measurement for SupError {
    type Intermediate = ();
    type Value = f64;
    fn start(&self) -> Self::Intermediate {}
    fn end(&self, _: Self::Intermediate) -> Self::Value {
        0.0
    }
    fn add(&self, v1: &f64, v2: &f64) -> f64 {
        v1 + v2
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, value: &f64) -> f64 {
        *value
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &SupErrorFormatter
    }
}

struct SupErrorFormatter;

/// (scale, unit) for the magnitude of `typical`: engineering exponents, ASCII units.
fn unit_of(typical: f64) -> (f64, &'static str) {
    const UNITS: [(f64, &str); 7] = [
        (1.0, "sup_err"),
        (1e-3, "e-3 sup_err"),
        (1e-6, "e-6 sup_err"),
        (1e-9, "e-9 sup_err"),
        (1e-12, "e-12 sup_err"),
        (1e-15, "e-15 sup_err"),
        (1e-18, "e-18 sup_err"),
    ];
    let t = typical.abs();
    UNITS
        .iter()
        .copied()
        .find(|(s, _)| t >= *s)
        .unwrap_or(UNITS[UNITS.len() - 1])
}

impl ValueFormatter for SupErrorFormatter {
    fn scale_values(&self, typical_value: f64, values: &mut [f64]) -> &'static str {
        let (s, u) = unit_of(typical_value);
        values.iter_mut().for_each(|v| *v /= s);
        u
    }
    fn scale_throughputs(&self, typical: f64, _: &Throughput, values: &mut [f64]) -> &'static str {
        self.scale_values(typical, values) // no throughput is set on this group
    }
    fn scale_for_machines(&self, _: &mut [f64]) -> &'static str {
        "sup_err"
    }
}

/// One measured row.
struct Row {
    function: String,
    /// Short operator label (part of the benchmark id).
    operator: String,
    variant: &'static str,
    n: usize,
    error: f64,
    label: String,
}

impl Row {
    fn key(&self) -> (String, String, usize) {
        (self.function.clone(), self.operator.clone(), self.n)
    }
}

fn ks_or_stancu(n: usize, stancu: bool) -> OperatorSpec {
    if stancu {
        OperatorSpec::Stancu {
            n,
            schurer_p: 0,
            polya: 0.5,
            node_beta: 0.7,
            node_gamma: 0.1,
        }
    } else {
        OperatorSpec::Ks {
            n,
            stancu_a: KS_A,
            stancu_b: KS_B,
        }
    }
}

fn own_error(spec: OperatorSpec, f: &NamedFunction, grid: &[f64]) -> f64 {
    let op = Operator::new(spec).expect("valid operator");
    let p = op.prepare(&Robust(f)).expect("prepare");
    convergence::sup_error(&p, |x| f.eval(x), grid).expect("sup error")
}

/// Computes every row (≈ 1–2 s).
fn compute_rows() -> Vec<Row> {
    let cfg = Table1Config {
        ns: NS.to_vec(),
        grid: GRID,
        optimize: false,
        ..Table1Config::default()
    };
    let table = run_table1(&cfg).expect("run_table1");
    let grid = convergence::uniform_grid(GRID).expect("grid");
    let mut rows = Vec::new();
    for f in &cfg.functions {
        for &n in &NS {
            let from_table = |operator: &'static str, variant: Variant, short: String| {
                let r = table
                    .rows_for(f.name(), n)
                    .find(|r| r.operator == operator && r.variant == variant)
                    .expect("table1 row");
                Row {
                    function: f.name().to_string(),
                    operator: short,
                    variant: variant.name(),
                    n,
                    error: r.max_abs_error,
                    label: r.label.clone(),
                }
            };
            rows.push(from_table("bk", Variant::Paper, "bk".into()));
            let ks = own_error(ks_or_stancu(n, false), f, &grid);
            rows.push(Row {
                function: f.name().to_string(),
                operator: format!("ks(a={KS_A};b={KS_B})"),
                variant: "fixed",
                n,
                error: ks,
                label: format!("KS (a = {KS_A}, b = {KS_B})"),
            });
            rows.push(from_table(
                "q-bk",
                Variant::Paper,
                format!("q-bk(q={})", cfg.q),
            ));
            rows.push(from_table("q-bk", Variant::Convergent, "q-bk(q_n)".into()));
            rows.push(from_table(
                "alpha-bk",
                Variant::Paper,
                format!("alpha-bk(alpha={})", cfg.shape_alpha),
            ));
            rows.push(from_table(
                "lambda-bk",
                Variant::Paper,
                format!("lambda-bk(lambda={})", cfg.shape_lambda),
            ));
            rows.push(from_table("bks", Variant::Paper, "bks(paper)".into()));
            let st = own_error(ks_or_stancu(n, true), f, &grid);
            rows.push(Row {
                function: f.name().to_string(),
                operator: "stancu(34)".into(),
                variant: "paper",
                n,
                error: st,
                label: "Stancu–Pólya (34) (polya = 0.5, β = 0.7, γ = 0.1, p = 0)".into(),
            });
        }
    }
    rows
}

fn csv_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("accuracy.csv")
}

const CSV_HEADER: &str = "function,operator,variant,n,grid,sup_error,label";

/// The committed values: (function, operator, n) → error.
fn read_previous() -> BTreeMap<(String, String, usize), f64> {
    let mut m = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(csv_path()) else {
        return m;
    };
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && *l != CSV_HEADER)
    {
        let v: Vec<&str> = line.splitn(7, ',').collect();
        if v.len() < 6 {
            continue;
        }
        if let (Ok(n), Ok(e)) = (v[3].parse::<usize>(), v[5].parse::<f64>()) {
            m.insert((v[0].to_string(), v[1].to_string(), n), e);
        }
    }
    m
}

fn write_csv(rows: &[Row]) {
    let mut s = String::new();
    s.push_str(
        "# sup-norm errors max_g |L_n f - f| on a uniform grid of [0, 1]; written by \
         `cargo bench -p bks-benches --bench accuracy` (benches/benches/accuracy.rs)\n",
    );
    s.push_str(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{:.9e},\"{}\"",
            r.function, r.operator, r.variant, r.n, GRID, r.error, r.label
        );
    }
    if let Err(e) = std::fs::write(csv_path(), s) {
        eprintln!("accuracy: could not write {}: {e}", csv_path().display());
    }
}

/// Prints the changes against the committed CSV, then the table.
fn report(rows: &[Row]) {
    let prev = read_previous();
    let mut changes = 0;
    for r in rows {
        match prev.get(&r.key()) {
            Some(&old) => {
                let rel = (r.error - old) / old.abs().max(f64::MIN_POSITIVE);
                if rel.abs() > REL_CHANGE {
                    changes += 1;
                    let what = if rel > 0.0 {
                        "ACCURACY REGRESSION"
                    } else {
                        "accuracy improved"
                    };
                    println!(
                        "{what}: {} {} n = {}: {old:.6e} -> {:.6e} ({:+.3}%)",
                        r.function,
                        r.operator,
                        r.n,
                        r.error,
                        100.0 * rel
                    );
                }
            }
            None if !prev.is_empty() => println!(
                "accuracy: new row {} {} n = {}: {:.6e}",
                r.function, r.operator, r.n, r.error
            ),
            None => {}
        }
    }
    if prev.is_empty() {
        println!(
            "accuracy: no previous {} to compare with",
            csv_path().display()
        );
    } else if changes == 0 {
        println!(
            "accuracy: all {} errors unchanged against benches/accuracy.csv",
            rows.len()
        );
    }
    let ops: Vec<&str> = rows
        .iter()
        .take_while(|r| r.function == rows[0].function && r.n == rows[0].n)
        .map(|r| r.operator.as_str())
        .collect();
    println!("\nsup-norm error on {GRID} points (columns: n)");
    for chunk in rows.chunks(ops.len() * NS.len()) {
        println!("  {}", chunk[0].function);
        for (i, op) in ops.iter().enumerate() {
            let vals: Vec<String> = NS
                .iter()
                .enumerate()
                .map(|(j, n)| format!("n={n:<4}{:>12.4e}", chunk[j * ops.len() + i].error))
                .collect();
            println!("    {op:<24}{}", vals.join("  "));
        }
    }
    println!();
}

fn accuracy(c: &mut Criterion<SupError>) {
    let rows = compute_rows();
    report(&rows);
    write_csv(&rows);
    let mut g = c.benchmark_group("accuracy");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(5))
        .measurement_time(Duration::from_millis(10))
        .nresamples(2000);
    for r in &rows {
        let id = BenchmarkId::new(format!("{}/{}", r.function, r.operator), r.n);
        // 24 significant bits: e × iters is then exact for iters < 2²⁹ and criterion's
        // (e × iters) / iters gives back e bit for bit (no spurious 1-ulp "outliers"); the
        // CSV keeps the full value.
        let e = f64::from_bits(r.error.to_bits() & !((1u64 << 29) - 1));
        g.bench_function(id, |b| {
            // The loop only gives criterion wall time proportional to `iters` (its warm-up
            // doubles `iters` until the time budget is spent); the measured value is the error.
            b.iter_custom(|iters| {
                let mut s = 0.0;
                for _ in 0..iters {
                    s += black_box(e);
                }
                black_box(s);
                e * iters as f64
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(SupError).without_plots();
    targets = accuracy
}
criterion_main!(benches);
