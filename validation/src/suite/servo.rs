//! Claims C4 and C5 on the two-mass servo joint of `bks_controller::servo` (SPEC §5, the
//! paper's figures 10–13), compared fairly (issue 20).
//!
//! **Runs.** Per seed, one closed-loop run of `servo::run` (the observers are passive, so every
//! observer is then replayed offline on the same recorded encoder samples and torques,
//! `servo::ObserverSpec::replay`). A seed draws the scenario: static load
//! T_L0 = T_L0,file·(0.5 + u₁) present from t = 0 (a step for the observers, which start at
//! T̂_L = 0: start-up measures convergence) and pulse amplitude A_L = A_L,file·(0.5 + u₂),
//! u₁, u₂ uniform from SplitMix64(seed); C5 adds the vibration and encoder noise seeded by the
//! seed. **Tuning seeds** ([`TUNING_SEEDS`]) are disjoint from the evaluation seeds 1..=n.
//!
//! **Observers and scoring.** The chain (44)–(48) and the steady-state Kalman filter on the
//! two-mass model estimate the load side with their model; the ESO and the \[14\] stand-in
//! estimate the motor side and T_L, and their load side is obtained **through static
//! compliance** (θ̂_l = θ̂_m − (T̂_L + b₂ω̂_m)/K_s, ω̂_l = ω̂_m).
//!
//! **Regimes** (every gain's origin is printed in the report):
//! * *matched natural frequency*: chain at the file's s; ESO ω_o and stand-in L_∞ equal to the
//!   chain's Butterworth radius ω_n = −ln(s)/T; the Kalman filter has no radius and is left out;
//! * *matched noise gain*: chain at the file's s; each baseline's knob set so that its encoder
//!   noise → T̂_L gain equals the chain's (`servo::match_noise_gain`);
//! * *each at its best*: every observer, the chain's s included, at the knob minimising the
//!   median over the tuning seeds of its whole-run T̂_L RMS error (`servo::tune_log`).
//!
//! **Rule.** Per (regime, baseline, quantity, interval), the chain's RMS error against the
//! baseline's over the evaluation seeds, by the validation-v2 rule [`IntervalRule::V2`]
//! (bootstrap stream seeded from the comparison's label).

use super::Part;
use crate::error::{Result, ValidationError};
use crate::montecarlo::{run_seeds, Progress};
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::scenario::{self, Check, Issue};
use crate::sweep::bootstrap::SplitMix64;
use crate::verdict::{
    claim_text, compare_paired_ci, ClaimResult, Comparison, IntervalRule, PairedComparison,
};
use bks_controller::servo::{
    self, match_noise_gain, noise_gain, tune_log, EstimateTrace, KalmanConfig, ObserverErrors,
    ObserverSpec, RmsErrors, ServoExperiment, ServoRun, TvgDobConfig,
};
use serde_json::json;
use std::path::Path;

/// The shipped servo scenario files.
pub const SERVO_FILES: [(&str, &str); 2] = [
    (
        "servo_c4.toml",
        include_str!("../../scenarios/servo_c4.toml"),
    ),
    (
        "servo_c5.toml",
        include_str!("../../scenarios/servo_c5.toml"),
    ),
];

/// The tuning seeds (disjoint from the evaluation seeds 1..=n, n ≤ 1000).
pub const TUNING_SEEDS: [u64; 5] = [1001, 1002, 1003, 1004, 1005];

impl Check for ServoExperiment {
    fn check(&self) -> Vec<Issue> {
        let mut v = Vec::new();
        for (key, x) in [
            ("duration", self.duration),
            ("dt", self.dt),
            ("startup_interval", self.startup_interval),
        ] {
            if !(x.is_finite() && x > 0.0) {
                v.push(Issue::new(
                    key,
                    format!("is {x}; allowed: a finite number > 0"),
                ));
            }
        }
        if v.is_empty() {
            if let Err(e) = self.validate() {
                v.push(Issue::new(field_of(&e.to_string()), e.to_string()));
            }
        }
        v
    }
}

fn field_of(msg: &str) -> String {
    // "servo parameter NAME = …" → NAME.
    msg.strip_prefix("servo parameter ")
        .and_then(|r| r.split_whitespace().next())
        .unwrap_or("(scenario)")
        .to_string()
}

fn se(what: &str, e: impl std::fmt::Display) -> ValidationError {
    ValidationError::component(&format!("controller servo {what}"), e)
}

type Quantity = (&'static str, fn(&RmsErrors) -> f64);
type Interval = (&'static str, fn(&ObserverErrors) -> RmsErrors);

const QUANTITIES: [Quantity; 3] = [
    ("position", |r| r.load_position),
    ("velocity", |r| r.load_velocity),
    ("disturbance", |r| r.load_torque),
];

const INTERVALS: [Interval; 3] = [
    ("start-up", |o| o.startup),
    ("window", |o| o.disturbance_window),
    ("whole run", |o| o.whole),
];

/// Knob search ranges of the tuning sweep and the noise-gain matching, per observer.
fn knob_range(spec: &ObserverSpec) -> (f64, f64) {
    match spec {
        ObserverSpec::Chain { .. } => (0.05, 0.98),
        ObserverSpec::Kalman(_) => (1e-6, 1e8),
        // Up to omega_o T = 100 (p = e^-100: deadbeat); the noise-free C4 optimum is near 2e4.
        ObserverSpec::Eso { .. } => (10.0, 1e5),
        ObserverSpec::TvgDob(_) => (1.0, 1e5),
    }
}

/// Grid points and golden-section steps of the tuning sweep.
const TUNE_GRID: usize = 15;
const TUNE_REFINE: usize = 20;

/// The scenario of one seed (module docs).
pub fn scenario_for_seed(base: &ServoExperiment, seed: u64) -> ServoExperiment {
    let mut rng = SplitMix64::new(seed ^ 0x5e70_c4c5);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut e = base.clone();
    e.static_load_torque = base.static_load_torque * (0.5 + u());
    e.load_torque_amplitude = base.load_torque_amplitude * (0.5 + u());
    e.torque_noise_seed = 2 * seed + 1;
    e.encoder_noise_seed = 2 * seed + 2;
    e
}

/// FNV-1a of a label: the bootstrap seed of a comparison.
fn label_seed(label: &str) -> u64 {
    label.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A comparison decided by [`IntervalRule::V2`], stored in the shared [`Comparison`] shape:
/// `median_improvement` = the relative effect −median(δ)/median(b), `improvement_low/high` =
/// the bootstrap interval of −δ relative to median(b).
fn v2_comparison(
    factors: &[(&str, &str)],
    metric: &str,
    cand: &[f64],
    base: &[f64],
) -> Result<Comparison> {
    let label = factors
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(",");
    let r = compare_paired_ci(cand, base, IntervalRule::V2, label_seed(&label))?;
    let scale = r.baseline_median.abs().max(f64::MIN_POSITIVE);
    Ok(Comparison {
        factors: factors
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        metric: metric.into(),
        result: PairedComparison {
            outcome: r.outcome,
            n: r.n,
            candidate_median: r.candidate_median,
            baseline_median: r.baseline_median,
            median_improvement: r.relative_effect,
            improvement_low: r.ci_hi.map_or(r.relative_effect, |h| -h / scale),
            improvement_high: r.ci_lo.map_or(r.relative_effect, |l| -l / scale),
            candidate_ahead: cand.iter().zip(base).filter(|(c, b)| c < b).count(),
        },
        interval: Some(r),
    })
}

/// One observer in one regime: its setting and where it came from.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Setting {
    /// Regime name.
    pub regime: &'static str,
    /// The observer with its knob.
    pub spec: ObserverSpec,
    /// Where the knob value comes from, in words.
    pub origin: String,
    /// Natural frequency, rad/s (none for the Kalman filter).
    pub natural_frequency: Option<f64>,
    /// Encoder-noise → T̂_L gain, N·m per rad.
    pub noise_gain: f64,
}

/// The regimes' settings (module docs) for scenario `base`, tuned on `tuning` runs.
fn settings(
    base: &ServoExperiment,
    tuning: &[(ServoExperiment, ServoRun)],
) -> Result<Vec<Setting>> {
    let (p, dt) = (base.plant, base.dt);
    let wn = -base.s.ln() / dt;
    let chain = ObserverSpec::Chain { s: base.s };
    let tvg = TvgDobConfig {
        s: base.s,
        ..base.tvg_dob
    };
    let kalman = ObserverSpec::Kalman(KalmanConfig {
        measurement_variance: base.encoder_noise_sigma.powi(2).max(1e-12),
        ..KalmanConfig::default()
    });
    let gain = |s: &ObserverSpec| noise_gain(s, &p, dt).map_err(|e| se("noise gain", e));
    let g_chain = gain(&chain)?;
    let mut out = Vec::new();
    let mut push = |regime, spec: ObserverSpec, origin: String| -> Result<()> {
        out.push(Setting {
            regime,
            natural_frequency: spec.natural_frequency(dt),
            noise_gain: gain(&spec)?,
            spec,
            origin,
        });
        Ok(())
    };
    let paper = format!("the scenario's s = {} (paper)", base.s);
    // Matched natural frequency.
    push("matched natural frequency", chain, paper.clone())?;
    let m = format!("= chain's -ln(s)/T = {wn:.1} rad/s");
    push(
        "matched natural frequency",
        ObserverSpec::Eso { bandwidth: wn },
        m.clone(),
    )?;
    push(
        "matched natural frequency",
        ObserverSpec::TvgDob(TvgDobConfig { l_inf: wn, ..tvg }),
        format!("{m}; its alpha-beta-gamma at s = {}", base.s),
    )?;
    // Matched noise gain.
    push("matched noise gain", chain, paper)?;
    for spec in [
        ObserverSpec::Eso { bandwidth: wn },
        ObserverSpec::TvgDob(tvg),
        kalman,
    ] {
        let (lo, hi) = knob_range(&spec);
        match match_noise_gain(&spec, &p, dt, g_chain, lo, hi) {
            Ok(v) => push(
                "matched noise gain",
                spec.with_knob(v),
                format!("bisection: noise gain = chain's {g_chain:.3e} N m/rad"),
            )?,
            Err(servo::ServoError::InvalidParameter {
                what: "noise-gain target",
                ..
            }) => {
                // Unreachable in [lo, hi] (the stand-in's gain saturates): the closest end.
                let (glo, ghi) = (gain(&spec.with_knob(lo))?, gain(&spec.with_knob(hi))?);
                let v = if (glo - g_chain).abs() < (ghi - g_chain).abs() {
                    lo
                } else {
                    hi
                };
                push(
                    "matched noise gain",
                    spec.with_knob(v),
                    format!("chain's noise gain {g_chain:.3e} N m/rad is out of reach in [{lo:e}, {hi:e}] (gains {glo:.3e} to {ghi:.3e}): the closest end"),
                )?
            }
            Err(e) => return Err(se("noise-gain matching", e)),
        }
    }
    // Each at its best: the four sweeps are independent, run in parallel.
    use rayon::prelude::*;
    let specs = [
        chain,
        kalman,
        ObserverSpec::Eso { bandwidth: wn },
        ObserverSpec::TvgDob(tvg),
    ];
    let tuned = specs
        .par_iter()
        .map(|spec| {
            let (lo, hi) = knob_range(spec);
            tune_log(lo, hi, TUNE_GRID, TUNE_REFINE, |v| {
                let sp = spec.with_knob(v);
                let costs = tuning
                    .iter()
                    .map(|(e, r)| sp.errors(r, e).map(|o| o.whole.load_torque))
                    .collect::<std::result::Result<Vec<f64>, _>>()?;
                Ok(crate::stats::median(&costs).unwrap_or(f64::INFINITY))
            })
            .map(|t| (*spec, lo, hi, t))
            .map_err(|e| se("tuning sweep", e))
        })
        .collect::<Result<Vec<_>>>()?;
    for (spec, lo, hi, t) in tuned {
        push(
            "each at its best",
            spec.with_knob(t.knob),
            format!(
                "tuned: min median whole-run T_L RMS {:.3e} N m over tuning seeds {}-{} ({} evaluations in [{lo:e}, {hi:e}]{})",
                t.cost,
                TUNING_SEEDS[0],
                TUNING_SEEDS[TUNING_SEEDS.len() - 1],
                t.evaluations,
                if t.at_edge { "; optimum AT THE RANGE EDGE" } else { "" }
            ),
        )?;
    }
    Ok(out)
}

const REGIMES: [&str; 3] = [
    "matched natural frequency",
    "matched noise gain",
    "each at its best",
];

/// RMS of the vibration component of T_L over an interval (the C5 floor of an estimator that
/// tracks the pulse and static load exactly but not the 80–200 Hz vibration).
fn vibration_floor(e: &ServoExperiment, r: &ServoRun, a: f64, b: f64) -> f64 {
    let [t0, t1] = e.disturbance_window;
    let (mut sq, mut n) = (0.0, 0usize);
    for (i, &t) in r.time.iter().enumerate() {
        if t < a || t > b {
            continue;
        }
        let smooth = e.static_load_torque
            + e.load_torque_amplitude * servo::pulse(t, t0, t1, e.disturbance_edge);
        let v = r.truth.load_torque[i] - smooth;
        sq += v * v;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        (sq / n as f64).sqrt()
    }
}

fn claim(
    id: &str,
    base: &ServoExperiment,
    tuning: &[(ServoExperiment, ServoRun)],
    eval: &[(ServoExperiment, ServoRun)],
    part: &mut Part,
) -> Result<serde_json::Value> {
    let sets = settings(base, tuning)?;
    let n = eval.len();
    let floor = base.noise.then(|| {
        let fl = |a: f64, b: f64| {
            let v: Vec<f64> = eval
                .iter()
                .map(|(e, r)| vibration_floor(e, r, a, b))
                .collect();
            crate::stats::median(&v).unwrap_or(f64::NAN)
        };
        let [t0, t1] = base.disturbance_window;
        [
            ("start-up", fl(0.0, base.startup_interval)),
            ("window", fl(t0, t1)),
            ("whole run", fl(0.0, base.duration)),
        ]
    });
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut t = Table::new(
        format!("{id}: median over {n} evaluation seeds of the RMS estimation error (load position rad, load velocity rad/s, load torque N m); ESO and [14] stand-in load side through static compliance; '-' = not in this regime"),
        &["regime", "interval", "quantity", "chain (proposed)", "kalman", "eso", "tvg-dob [14] stand-in", "vibration floor"],
    );
    let mut gt = Table::new(
        format!("{id}: every observer's gain and its origin (natural frequency rad/s; noise gain = RMS T_L estimate per RMS rad of white encoder noise)"),
        &["regime", "observer", "knob", "value", "natural frequency", "noise gain", "origin"],
    );
    for s in &sets {
        gt.row(vec![
            s.regime.into(),
            s.spec.name().into(),
            s.spec.knob_name().into(),
            format!("{:.4e}", s.spec.knob()),
            s.natural_frequency
                .map_or("-".into(), |w| format!("{w:.1}")),
            format!("{:.3e}", s.noise_gain),
            s.origin.clone(),
        ]);
    }
    for regime in REGIMES {
        let in_regime: Vec<&Setting> = sets.iter().filter(|s| s.regime == regime).collect();
        let errs: Vec<(&Setting, Vec<ObserverErrors>)> = in_regime
            .iter()
            .map(|s| {
                eval.iter()
                    .map(|(e, r)| s.spec.errors(r, e))
                    .collect::<std::result::Result<Vec<_>, _>>()
                    .map(|v| (*s, v))
                    .map_err(|e| se("replay", e))
            })
            .collect::<Result<_>>()?;
        let chain = errs
            .iter()
            .find(|(s, _)| s.spec.name() == "chain")
            .map(|(_, v)| v.clone())
            .unwrap_or_default();
        for (iname, ifn) in INTERVALS {
            for (qname, qfn) in QUANTITIES {
                let vals =
                    |v: &[ObserverErrors]| v.iter().map(|o| qfn(&ifn(o))).collect::<Vec<f64>>();
                let med = |name: &str| {
                    errs.iter()
                        .find(|(s, _)| s.spec.name() == name)
                        .and_then(|(_, v)| crate::stats::median(&vals(v)).ok())
                        .map_or("-".to_string(), |m| format!("{m:.3e}"))
                };
                t.row(vec![
                    regime.into(),
                    iname.into(),
                    qname.into(),
                    med("chain"),
                    med("kalman"),
                    med("eso"),
                    med("tvg-dob"),
                    match (&floor, qname) {
                        (Some(fl), "disturbance") => fl
                            .iter()
                            .find(|(k, _)| *k == iname)
                            .map_or("-".into(), |(_, v)| format!("{v:.3e}")),
                        _ => "-".into(),
                    },
                ]);
                let prop = vals(&chain);
                for (s, v) in errs.iter().filter(|(s, _)| s.spec.name() != "chain") {
                    let c = v2_comparison(
                        &[
                            ("regime", regime),
                            ("baseline", s.spec.name()),
                            ("quantity", qname),
                            ("interval", iname),
                        ],
                        "RMS estimation error, proposed chain vs baseline",
                        &prop,
                        &vals(v),
                    )?;
                    comps.push(c);
                }
            }
        }
    }
    let better = comps
        .iter()
        .filter(|c| c.result.outcome == crate::verdict::Outcome::Better)
        .count();
    let worse = comps
        .iter()
        .filter(|c| c.result.outcome == crate::verdict::Outcome::Worse)
        .count();
    ev.push(format!(
        "chain better in {better}, worse in {worse}, no clear difference in {} of {} comparisons",
        comps.len() - better - worse,
        comps.len()
    ));
    let mut paragraphs = vec![
        "Two-mass joint of bks_controller::servo; every observer is replayed passively on the same recorded encoder samples and torques. Scoring on what is estimated: the chain and the Kalman filter estimate the load side with the two-mass model; the ESO and the [14] stand-in estimate the motor side and T_L, and their load side is derived through static compliance (theta_l = theta_m - (T_L + b2 omega)/K_s, omega_l = omega_m).".into(),
        format!("Scenario per seed: static load T_L0 = {:.3} N m x U(0.5, 1.5) present from t = 0 (a step for the observers, which start at T_L = 0), pulse amplitude {:.3} N m x U(0.5, 1.5). Gains tuned on seeds {:?}; verdicts on the disjoint evaluation seeds 1..={n}.", base.static_load_torque, base.load_torque_amplitude, TUNING_SEEDS),
        format!("Regimes (the gains table states every knob's origin): 'matched natural frequency' = chain at the scenario's s, ESO omega_o and stand-in L_inf at the chain's Butterworth radius -ln(s)/T (the Kalman filter has no radius and is not in this regime); 'matched noise gain' = each baseline's knob bisected so that white encoder noise reaches its T_L estimate with the chain's gain; 'each at its best' = every observer, the chain's s included, at the knob minimising the median whole-run T_L RMS error over the tuning seeds ({TUNE_GRID}-point log grid + {TUNE_REFINE} golden-section steps). Verdict per (regime, baseline, quantity, interval): {}.", IntervalRule::V2.describe()),
        format!("Kalman filter: T_L a random walk of intensity q (the knob), encoder noise variance r = {:.1e} rad^2 (design values; the C4 data are noise-free).", base.encoder_noise_sigma.powi(2).max(1e-12)),
    ];
    if let Some(floor) = &floor {
        paragraphs.push(format!(
            "Vibration floor of the disturbance error (RMS of the {:.0}-{:.0} Hz vibration part of T_L: the error of an estimator that tracks static load and pulse exactly but not the vibration), median over the seeds, also in the table's last column: {}.",
            base.torque_noise_band[0],
            base.torque_noise_band[1],
            floor.iter().map(|(k, v)| format!("{k} {v:.3e} N m")).collect::<Vec<_>>().join(", ")
        ));
        ev.push(format!("vibration floor (window) {:.3e} N m", floor[1].1));
    }
    part.claims.push(ClaimResult::from_comparisons(
        id,
        claim_text(id),
        &format!("per (regime, baseline, quantity, interval): RMS estimation error of the proposed chain vs the baseline over {n} evaluation seeds; {}", IntervalRule::V2.describe()),
        format!("{}.", ev.join("; ")),
        comps,
    ));
    part.sections.push(Section {
        title: format!("Servo joint ({id})"),
        paragraphs,
        tables: vec![gt, t],
        figures: Vec::new(),
    });
    Ok(json!({ "settings": sets }))
}

fn figure(
    run: &ServoRun,
    est: &EstimateTrace,
    label: &str,
    name: &str,
    title: &str,
) -> Result<NamedFigure> {
    let t = &run.time;
    let [t0, t1] = run.summary.disturbance_window;
    let su = run.summary.startup_interval[1];
    let err = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<f64>>();
    let p1 = LineChart::new("load position estimation error", "t [s]", "rad")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_position, &run.truth.load_position),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p2 = LineChart::new("load velocity estimation error", "t [s]", "rad/s")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_velocity, &run.truth.load_velocity),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p3 = LineChart::new("load torque (disturbance) and estimate", "t [s]", "N m")
        .with(Series::new(
            "true T_L",
            t.clone(),
            run.truth.load_torque.clone(),
        ))
        .with(
            Series::new(
                format!("{label} estimate"),
                t.clone(),
                est.load_torque.clone(),
            )
            .dashed(),
        )
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p4 = LineChart::new("load torque estimation error", "t [s]", "N m")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_torque, &run.truth.load_torque),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let panels = vec![
        p1.size(620.0, 260.0),
        p2.size(620.0, 260.0),
        p3.size(620.0, 260.0),
        p4.size(620.0, 260.0),
    ];
    Ok(NamedFigure {
        name: name.into(),
        caption: title.into(),
        svg: Figure::new(title, panels, 2).render(name)?,
    })
}

/// Runs C4 and C5: `seeds` evaluation seeds (the V2 rule decides from 5 on); `quick` shortens
/// the runs to 4 s with the pulse on [2, 3] s (the rule is the same).
pub fn run(quick: bool, seeds: usize, progress: Progress) -> Result<Part> {
    let mut parsed: Vec<ServoExperiment> = SERVO_FILES
        .iter()
        .map(|(n, text)| {
            scenario::parse::<ServoExperiment>(text, &Path::new("validation/scenarios").join(n))
        })
        .collect::<std::result::Result<_, _>>()?;
    if quick {
        for e in &mut parsed {
            e.duration = 4.0;
            e.disturbance_window = [2.0, 3.0];
        }
    }
    let mut part = Part::default();
    let eval_seeds = crate::montecarlo::seeds(1, seeds.max(1));
    let mut metrics = serde_json::Map::new();
    let mut first_runs = Vec::new();
    for (id, base) in [("C4", &parsed[0]), ("C5", &parsed[1])] {
        let sim = |list: &[u64], what: &str| {
            run_seeds(list, &format!("servo {id} {what}"), progress, |s| {
                let e = scenario_for_seed(base, s);
                servo::run(&e)
                    .map(|r| (e, r))
                    .map_err(|err| se(&format!("{id} run"), err))
            })
        };
        let tuning = sim(&TUNING_SEEDS, "tuning runs")?;
        let eval = sim(&eval_seeds, "evaluation runs")?;
        let m = claim(id, base, &tuning, &eval, &mut part)?;
        metrics.insert(id.to_lowercase(), m);
        first_runs.push(eval.into_iter().next().map(|(_, r)| r).unwrap_or_default());
    }
    let (run4, run5) = (&first_runs[0], &first_runs[1]);
    let figs = [
        (
            run4,
            &run4.tvg_dob,
            "[14] stand-in",
            "fig10_servo_baseline",
            "Servo joint, no noise, seed 1: estimates of the [14] stand-in (tvg-dob, shipped L_inf = 200)",
        ),
        (
            run4,
            &run4.proposed,
            "proposed",
            "fig11_servo_proposed",
            "Servo joint, no noise, seed 1: estimates of the proposed observer chain",
        ),
        (
            run5,
            &run5.tvg_dob,
            "[14] stand-in",
            "fig12_servo_baseline_noise",
            "Servo joint with vibration noise, seed 1: estimates of the [14] stand-in (tvg-dob, shipped L_inf = 200)",
        ),
        (
            run5,
            &run5.proposed,
            "proposed",
            "fig13_servo_proposed_noise",
            "Servo joint with vibration noise, seed 1: estimates of the proposed observer chain",
        ),
    ];
    let mut names = Vec::new();
    for (r, est, label, name, title) in figs {
        part.figures.push(figure(r, est, label, name, title)?);
        names.push(name.to_string());
    }
    if let Some(sec) = part.sections.iter_mut().find(|s| s.title.contains("C5")) {
        sec.figures = names[2..].to_vec();
    }
    if let Some(sec) = part.sections.iter_mut().find(|s| s.title.contains("C4")) {
        sec.figures = names[..2].to_vec();
    }
    metrics.insert("evaluation_seeds".into(), json!(eval_seeds.len()));
    metrics.insert("tuning_seeds".into(), json!(TUNING_SEEDS));
    metrics.insert("c4_first".into(), json!(run4.summary));
    part.metrics
        .insert("servo".into(), serde_json::Value::Object(metrics));
    part.components.insert(
        "controller (two-mass servo joint)".into(),
        "available".into(),
    );
    Ok(part)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_files_parse_and_bad_keys_are_located() {
        for (n, text) in SERVO_FILES {
            scenario::parse::<ServoExperiment>(text, Path::new(n)).unwrap();
        }
        let bad = SERVO_FILES[0].1.replace("s = 0.55", "s = 1.5");
        let e = scenario::parse::<ServoExperiment>(&bad, Path::new("servo_c4.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("servo_c4.toml:") && e.contains("key `s`"), "{e}");
    }

    #[test]
    fn c4_c5_are_measured_quickly() {
        let p = run(true, 2, Progress::Hidden).unwrap();
        let ids: Vec<&str> = p.claims.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids, ["C4", "C5"]);
        // 3 regimes: 2 + 3 + 3 baselines, x 3 quantities x 3 intervals.
        assert!(p.claims.iter().all(|c| c.comparisons.len() == 8 * 9));
        assert_eq!(p.figures.len(), 4);
    }
}
