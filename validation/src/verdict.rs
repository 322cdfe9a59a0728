//! Turning measured numbers into verdicts on the paper's claims C1–C8 (SPEC §5).
//!
//! # Decision rules
//! Every claim is reduced to a set of **comparisons**, each between a *candidate* (the method
//! with BKS) and a *baseline* (the same controller without BKS, or a competing method) on one
//! metric where **lower is better**, measured over the same Monte Carlo seeds (paired samples).
//! A comparison is labelled by **factors** (e.g. `case = 2`, `noise = on`,
//! `estimator = bks-smooth`).
//!
//! For one comparison with candidate samples cᵢ and baseline samples bᵢ, i = 1..n, the relative
//! improvement per seed is dᵢ = (bᵢ − cᵢ) / max(|bᵢ|, |cᵢ|, tiny) ∈ [−2, 2]. With the
//! [`DecisionRule`] (`margin` m, `tail` p):
//! * **better** ⇔ median(d) ≥ m **and** Q_p(d) > 0 — the improvement is at least m in the
//!   median and the candidate is ahead in at least a fraction 1 − p of the seeds, i.e. the win
//!   is beyond the Monte Carlo spread;
//! * **worse** ⇔ median(d) ≤ −m **and** Q_{1−p}(d) < 0 (the mirror image);
//! * **no clear difference** otherwise.
//!
//! With one seed the quantiles equal d₁, so the rule reduces to d₁ ≥ m (or ≤ −m).
//!
//! A claim then gets its verdict from its comparisons ([`verdict_from`]):
//! * **holds** ⇔ every comparison is *better*;
//! * **does not hold** ⇔ no comparison is *better*;
//! * **holds only when …** otherwise, naming the subset where it is better: the smallest cover
//!   of the winning comparisons by conditions `factor = value` (or conjunctions of two such)
//!   that contain no losing or tied comparison, e.g. `case ∈ {1, 3}` or
//!   `estimator = bks-smooth and noise = off` — or, when shorter, by what it excludes:
//!   `not (quantity = disturbance and interval = start-up)` (conjunctions of up to three
//!   factors, at most four terms); if no such cover exists, the winning labels are listed one
//!   by one;
//! * **not measured (…)** when there is no comparison at all (a component is missing).
//!
//! Verdicts are never hard-coded: they are computed here from the numbers.

use crate::error::{Result, ValidationError};
use crate::stats::{median, quantile};
use serde::Serialize;

/// A verdict on one claim.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// The claim holds in every measured condition.
    Holds,
    /// The claim holds in no measured condition.
    DoesNotHold,
    /// The claim holds only in the named subset of conditions.
    HoldsOnlyWhen(String),
    /// Not measured; the string says why (e.g. the component is missing).
    NotMeasured(String),
}

impl Verdict {
    /// A machine-friendly kind: `holds`, `does_not_hold`, `holds_only_when`, `not_measured`.
    pub fn kind(&self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does_not_hold",
            Verdict::HoldsOnlyWhen(_) => "holds_only_when",
            Verdict::NotMeasured(_) => "not_measured",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Verdict::Holds => write!(f, "holds"),
            Verdict::DoesNotHold => write!(f, "does not hold"),
            Verdict::HoldsOnlyWhen(c) => write!(f, "holds only when {c}"),
            Verdict::NotMeasured(why) => write!(f, "not measured ({why})"),
        }
    }
}

impl Serialize for Verdict {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

/// The decision rule's two numbers (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DecisionRule {
    /// Minimal median relative improvement m, in (0, 1).
    pub margin: f64,
    /// Tail probability p in [0, 0.5): the candidate must be ahead in a fraction ≥ 1 − p of seeds.
    pub tail: f64,
}

impl DecisionRule {
    /// Closed-loop metrics: 2 % median improvement, ahead in ≥ 90 % of the seeds.
    pub const CLOSED_LOOP: DecisionRule = DecisionRule {
        margin: 0.02,
        tail: 0.10,
    };
    /// Deterministic numbers (e.g. Table 1): any improvement beyond rounding (1e-9 relative).
    pub const DETERMINISTIC: DecisionRule = DecisionRule {
        margin: 1e-9,
        tail: 0.0,
    };

    /// A rule; errors unless 0 < margin < 1 and 0 ≤ tail < 0.5.
    pub fn new(margin: f64, tail: f64) -> Result<Self> {
        if !(margin > 0.0 && margin < 1.0) {
            return Err(ValidationError::BadParameter {
                name: "margin".into(),
                value: margin,
                allowed: "0 < margin < 1".into(),
            });
        }
        if !(0.0..0.5).contains(&tail) {
            return Err(ValidationError::BadParameter {
                name: "tail".into(),
                value: tail,
                allowed: "0 <= tail < 0.5".into(),
            });
        }
        Ok(Self { margin, tail })
    }

    /// A one-line statement of the rule, for the report.
    pub fn describe(&self) -> String {
        if self.tail == 0.0 {
            format!(
                "better if the relative improvement is at least {} in every sample",
                fmt_num(self.margin)
            )
        } else {
            format!(
                "better if the median relative improvement is at least {:.0} % and the candidate is ahead in at least {:.0} % of the seeds",
                self.margin * 100.0,
                (1.0 - self.tail) * 100.0
            )
        }
    }
}

fn fmt_num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

/// The outcome of one comparison (lower is better).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The candidate is better beyond the spread.
    Better,
    /// The candidate is worse beyond the spread.
    Worse,
    /// No clear difference.
    NoClearDifference,
}

/// One paired comparison, with the numbers behind its outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedComparison {
    /// Outcome under the rule.
    pub outcome: Outcome,
    /// Number of paired samples.
    pub n: usize,
    /// Median of the candidate's samples.
    pub candidate_median: f64,
    /// Median of the baseline's samples.
    pub baseline_median: f64,
    /// Median relative improvement (positive: candidate better).
    pub median_improvement: f64,
    /// Q_p of the relative improvement.
    pub improvement_low: f64,
    /// Q_{1−p} of the relative improvement.
    pub improvement_high: f64,
    /// Number of seeds where the candidate is strictly lower.
    pub candidate_ahead: usize,
}

/// Compares paired samples (lower is better) under `rule` (module docs). Errors on empty,
/// unequal-length or non-finite input.
pub fn compare_paired(
    candidate: &[f64],
    baseline: &[f64],
    rule: DecisionRule,
) -> Result<PairedComparison> {
    if candidate.len() != baseline.len() {
        return Err(ValidationError::LengthMismatch {
            what: "candidate samples".into(),
            got: candidate.len(),
            expected: baseline.len(),
        });
    }
    let d: Vec<f64> = candidate
        .iter()
        .zip(baseline)
        .map(|(&c, &b)| {
            let scale = b.abs().max(c.abs()).max(f64::MIN_POSITIVE);
            (b - c) / scale
        })
        .collect();
    let med = median(&d)?;
    let lo = quantile(&d, rule.tail)?;
    let hi = quantile(&d, 1.0 - rule.tail)?;
    let outcome = if med >= rule.margin && lo > 0.0 {
        Outcome::Better
    } else if med <= -rule.margin && hi < 0.0 {
        Outcome::Worse
    } else {
        Outcome::NoClearDifference
    };
    Ok(PairedComparison {
        outcome,
        n: d.len(),
        candidate_median: median(candidate)?,
        baseline_median: median(baseline)?,
        median_improvement: med,
        improvement_low: lo,
        improvement_high: hi,
        candidate_ahead: candidate
            .iter()
            .zip(baseline)
            .filter(|(c, b)| c < b)
            .count(),
    })
}

/// The interval rule of validation v2 (issue 15; shared by every closed-loop claim and by the
/// servo claims of issue 20, identical for `--quick` and the full run — only n differs).
///
/// For candidate samples cᵢ and baseline samples bᵢ over the same seeds (lower is better), the
/// paired differences are δᵢ = cᵢ − bᵢ. The point value is median(δ); its interval is the
/// percentile bootstrap interval of the median at [`IntervalRule::level`]
/// ([`crate::sweep::bootstrap::paired_median_ci`], resampling stream seeded with `seed`). With
/// the relative effect r = −median(δ) / median(b):
/// * **better** ⇔ the whole interval is below 0 (ci_hi < 0) **and** r ≥ `margin`;
/// * **worse** ⇔ the whole interval is above 0 (ci_lo > 0) **and** r ≤ −`margin`;
/// * **no clear difference** otherwise (including n < `min_n`, where no interval is formed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IntervalRule {
    /// Confidence level of the bootstrap interval, in (0, 1).
    pub level: f64,
    /// Minimal relative effect |r| for a decided outcome, in [0, 1).
    pub margin: f64,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Fewest pairs for which an outcome other than "no clear difference" is possible.
    pub min_n: usize,
}

impl IntervalRule {
    /// The validation-v2 rule: 95 % interval, 2 % relative effect, 2000 resamples, n ≥ 5.
    pub const V2: IntervalRule = IntervalRule {
        level: 0.95,
        margin: 0.02,
        resamples: 2000,
        min_n: 5,
    };

    /// A one-line statement of the rule, for the report.
    pub fn describe(&self) -> String {
        format!(
            "better if the {:.0} % bootstrap interval of the median paired difference (candidate − baseline, {} resamples) lies below 0 and the median effect is at least {:.0} % of the baseline's median; worse in the mirror case; n ≥ {} pairs",
            self.level * 100.0,
            self.resamples,
            self.margin * 100.0,
            self.min_n
        )
    }
}

/// One comparison under the [`IntervalRule`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntervalComparison {
    /// Outcome under the rule.
    pub outcome: Outcome,
    /// Number of pairs.
    pub n: usize,
    /// Median of the paired differences candidate − baseline.
    pub median_diff: f64,
    /// Lower end of its bootstrap interval (`None` for n < 2).
    pub ci_lo: Option<f64>,
    /// Upper end of its bootstrap interval.
    pub ci_hi: Option<f64>,
    /// Median of the candidate's samples.
    pub candidate_median: f64,
    /// Median of the baseline's samples.
    pub baseline_median: f64,
    /// Relative effect −median(δ)/median(b) (positive: candidate better).
    pub relative_effect: f64,
}

/// Compares paired samples (lower is better) under `rule` (see [`IntervalRule`]); `seed` fixes
/// the bootstrap stream so a verdict is a pure function of its inputs.
///
/// # Errors
/// Empty, unequal-length or non-finite input; a bad `rule`.
pub fn compare_paired_ci(
    candidate: &[f64],
    baseline: &[f64],
    rule: IntervalRule,
    seed: u64,
) -> Result<IntervalComparison> {
    if candidate.len() != baseline.len() {
        return Err(ValidationError::LengthMismatch {
            what: "candidate samples".into(),
            got: candidate.len(),
            expected: baseline.len(),
        });
    }
    if !(0.0..1.0).contains(&rule.margin) {
        return Err(ValidationError::BadParameter {
            name: "interval rule margin".into(),
            value: rule.margin,
            allowed: "0 <= margin < 1".into(),
        });
    }
    let d: Vec<f64> = candidate.iter().zip(baseline).map(|(c, b)| c - b).collect();
    let cmed = median(candidate)?;
    let bmed = median(baseline)?;
    let ci = crate::sweep::bootstrap::paired_median_ci(&d, rule.level, rule.resamples, seed)?
        .ok_or_else(|| ValidationError::EmptySignal {
            what: "paired samples".into(),
        })?;
    let scale = bmed.abs().max(f64::MIN_POSITIVE);
    let rel = -ci.mean_diff / scale;
    let outcome = match (ci.ci_lo, ci.ci_hi) {
        (Some(lo), Some(hi)) if d.len() >= rule.min_n => {
            if hi < 0.0 && rel >= rule.margin {
                Outcome::Better
            } else if lo > 0.0 && rel <= -rule.margin {
                Outcome::Worse
            } else {
                Outcome::NoClearDifference
            }
        }
        _ => Outcome::NoClearDifference,
    };
    Ok(IntervalComparison {
        outcome,
        n: d.len(),
        median_diff: ci.mean_diff,
        ci_lo: ci.ci_lo,
        ci_hi: ci.ci_hi,
        candidate_median: cmed,
        baseline_median: bmed,
        relative_effect: rel,
    })
}

/// A labelled comparison: the conditions it was measured in and its result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Conditions, e.g. `[("case", "2"), ("noise", "off")]`.
    pub factors: Vec<(String, String)>,
    /// What was compared, e.g. `window RMS error, bks-smooth vs raw`.
    pub metric: String,
    /// The result. For a comparison built with [`Comparison::with_interval`], `result.outcome`
    /// is the [`IntervalRule`]'s outcome (the one that decides) and the other fields are the
    /// descriptive relative-improvement numbers of [`compare_paired`].
    pub result: PairedComparison,
    /// The validation-v2 interval result (median paired difference, its bootstrap interval, n)
    /// when the comparison was decided by an [`IntervalRule`]; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interval: Option<IntervalComparison>,
}

/// FNV-1a (64 bit) of `text`: the bootstrap seed of a comparison, derived from its label so
/// that `summary.json` is a pure function of the inputs (no run-order or platform dependence).
pub fn label_seed(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Comparison {
    /// Builds a comparison from paired samples.
    pub fn new(
        factors: &[(&str, &str)],
        metric: &str,
        candidate: &[f64],
        baseline: &[f64],
        rule: DecisionRule,
    ) -> Result<Self> {
        Ok(Self {
            factors: factors
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
            metric: metric.into(),
            result: compare_paired(candidate, baseline, rule)?,
            interval: None,
        })
    }

    /// Builds a comparison decided by the interval rule `rule` ([`compare_paired_ci`]), the
    /// bootstrap seeded with [`label_seed`] of `label | metric`.
    ///
    /// # Errors
    /// As [`compare_paired_ci`].
    pub fn with_interval(
        factors: &[(&str, &str)],
        metric: &str,
        candidate: &[f64],
        baseline: &[f64],
        rule: IntervalRule,
    ) -> Result<Self> {
        let mut c = Self::new(
            factors,
            metric,
            candidate,
            baseline,
            DecisionRule::CLOSED_LOOP,
        )?;
        let iv = compare_paired_ci(
            candidate,
            baseline,
            rule,
            label_seed(&format!("{} | {metric}", c.label())),
        )?;
        c.result.outcome = iv.outcome;
        c.interval = Some(iv);
        Ok(c)
    }

    /// `k1 = v1, k2 = v2`.
    pub fn label(&self) -> String {
        self.factors
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A condition: a conjunction of `factor = value` terms.
type Term = Vec<(String, String)>;

fn matches(c: &Comparison, term: &Term) -> bool {
    term.iter().all(|kv| c.factors.contains(kv))
}

/// The verdict of a claim from its comparisons (module docs). `missing` is the reason used when
/// there is no comparison.
pub fn verdict_from(comparisons: &[Comparison], missing: &str) -> Verdict {
    if comparisons.is_empty() {
        return Verdict::NotMeasured(missing.into());
    }
    let win: Vec<bool> = comparisons
        .iter()
        .map(|c| c.result.outcome == Outcome::Better)
        .collect();
    if win.iter().all(|w| *w) {
        return Verdict::Holds;
    }
    if !win.iter().any(|w| *w) {
        return Verdict::DoesNotHold;
    }
    Verdict::HoldsOnlyWhen(describe_subset(comparisons, &win))
}

/// All conjunctions of 1..=3 distinct-factor terms occurring in `cs`.
fn candidate_terms(cs: &[Comparison]) -> Vec<Term> {
    let mut singles: Vec<(String, String)> = Vec::new();
    for c in cs {
        for kv in &c.factors {
            if !singles.contains(kv) {
                singles.push(kv.clone());
            }
        }
    }
    let mut terms: Vec<Term> = singles.iter().map(|kv| vec![kv.clone()]).collect();
    for (i, a) in singles.iter().enumerate() {
        for (j, b) in singles.iter().enumerate().skip(i + 1) {
            if a.0 == b.0 {
                continue;
            }
            terms.push(vec![a.clone(), b.clone()]);
            for c in &singles[j + 1..] {
                if c.0 != a.0 && c.0 != b.0 {
                    terms.push(vec![a.clone(), b.clone(), c.clone()]);
                }
            }
        }
    }
    terms
}

/// Greedy cover of the comparisons flagged in `target` by terms that match only flagged
/// comparisons (most new matches first, then fewer factors), in order of first appearance;
/// `None` if no complete cover with at most 4 terms exists.
fn cover(cs: &[Comparison], target: &[bool], terms: &[Term]) -> Option<Vec<Term>> {
    let pure: Vec<(&Term, Vec<usize>)> = terms
        .iter()
        .filter_map(|t| {
            let idx: Vec<usize> = (0..cs.len()).filter(|&i| matches(&cs[i], t)).collect();
            (!idx.is_empty() && idx.iter().all(|&i| target[i])).then_some((t, idx))
        })
        .collect();
    let mut covered = vec![false; cs.len()];
    let mut chosen: Vec<Term> = Vec::new();
    while (0..cs.len()).any(|i| target[i] && !covered[i]) {
        let best = pure
            .iter()
            .map(|(t, idx)| (t, idx, idx.iter().filter(|&&i| !covered[i]).count()))
            .filter(|(_, _, n)| *n > 0)
            .max_by(|a, b| a.2.cmp(&b.2).then(b.0.len().cmp(&a.0.len())));
        let (t, idx, _) = best?;
        for &i in idx {
            covered[i] = true;
        }
        chosen.push((*t).clone());
        if chosen.len() > 4 {
            return None;
        }
    }
    chosen.sort_by_key(|t| (0..cs.len()).find(|&i| matches(&cs[i], t)));
    // Factors inside a term in the order the comparisons list them.
    for t in &mut chosen {
        t.sort_by_key(|(k, _)| {
            cs.iter()
                .find_map(|c| c.factors.iter().position(|(ck, _)| ck == k))
                .unwrap_or(usize::MAX)
        });
    }
    Some(chosen)
}

fn describe_subset(cs: &[Comparison], win: &[bool]) -> String {
    let terms = candidate_terms(cs);
    let lose: Vec<bool> = win.iter().map(|w| !w).collect();
    match (cover(cs, win, &terms), cover(cs, &lose, &terms)) {
        (Some(w), Some(l)) if l.len() < w.len() => render_negated(&l),
        (Some(w), _) => render_terms(&w),
        (None, Some(l)) => render_negated(&l),
        (None, None) => (0..cs.len())
            .filter(|&i| win[i])
            .map(|i| format!("({})", cs[i].label()))
            .collect::<Vec<_>>()
            .join(" or "),
    }
}

/// `not (a = 1 and b = 2), and not (c = 3)`: the subset described by what it excludes.
fn render_negated(terms: &[Term]) -> String {
    terms
        .iter()
        .map(|t| {
            format!(
                "not ({})",
                t.iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            )
        })
        .collect::<Vec<_>>()
        .join(", and ")
}

fn render_terms(terms: &[Term]) -> String {
    // Merge single-factor terms on the same factor: `case ∈ {1, 3}`.
    let mut out: Vec<String> = Vec::new();
    let mut merged: Vec<(String, Vec<String>)> = Vec::new();
    for t in terms {
        if t.len() == 1 {
            let (k, v) = &t[0];
            match merged.iter_mut().find(|(mk, _)| mk == k) {
                Some((_, vs)) => vs.push(v.clone()),
                None => merged.push((k.clone(), vec![v.clone()])),
            }
        }
    }
    for (k, vs) in merged {
        if vs.len() == 1 {
            out.push(format!("{k} = {}", vs[0]));
        } else {
            out.push(format!("{k} ∈ {{{}}}", vs.join(", ")));
        }
    }
    for t in terms.iter().filter(|t| t.len() > 1) {
        out.push(
            t.iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(" and "),
        );
    }
    out.join(", or ")
}

/// The verdict on one claim with everything behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimResult {
    /// `C1` … `C8`.
    pub id: String,
    /// The claim as SPEC §5 states it.
    pub claim: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The verdict kind (`holds`, `does_not_hold`, `holds_only_when`, `not_measured`).
    pub verdict_kind: String,
    /// The decision rule applied, in words.
    pub rule: String,
    /// Key numbers, in words (one paragraph).
    pub evidence: String,
    /// Every comparison behind the verdict.
    pub comparisons: Vec<Comparison>,
}

impl ClaimResult {
    /// A claim decided by [`verdict_from`] over `comparisons`.
    pub fn from_comparisons(
        id: &str,
        claim: &str,
        rule: &str,
        evidence: String,
        comparisons: Vec<Comparison>,
    ) -> Self {
        let verdict = verdict_from(&comparisons, "component missing");
        Self::with_verdict(id, claim, rule, evidence, verdict, comparisons)
    }

    /// A claim with a verdict computed elsewhere (e.g. a direct numerical check).
    pub fn with_verdict(
        id: &str,
        claim: &str,
        rule: &str,
        evidence: String,
        verdict: Verdict,
        comparisons: Vec<Comparison>,
    ) -> Self {
        Self {
            id: id.into(),
            claim: claim.into(),
            verdict_kind: verdict.kind().into(),
            verdict,
            rule: rule.into(),
            evidence,
            comparisons,
        }
    }

    /// A claim that could not be measured because `component` is missing.
    pub fn not_measured(id: &str, claim: &str, component: &str) -> Self {
        Self::with_verdict(
            id,
            claim,
            "—",
            format!("{component} is not available in this build, so nothing was measured."),
            Verdict::NotMeasured(format!("component missing: {component}")),
            Vec::new(),
        )
    }
}

/// The claims of SPEC §5, verbatim.
pub const CLAIMS: [(&str, &str); 8] = [
    ("C1", "Table 1: BKS has the smallest approximation error of the five operators."),
    ("C2", "Figures 5-8: with BKS the disturbance-window tracking error is lower in all four cases."),
    ("C3", "Start-up settles faster with BKS."),
    ("C4", "Figures 10-11: the proposed observer estimates position, velocity and disturbance better than [14], above all at start-up."),
    ("C5", "Figures 12-13: the same holds with vibration noise."),
    ("C6", "s in (0,1) <=> the observer is stable; G_theta(1) = 1."),
    ("C7", "D_k -> 0 as n grows."),
    ("C8", "The method costs more computation (measure how much)."),
];

/// The statement of claim `id` (empty if unknown).
pub fn claim_text(id: &str) -> &'static str {
    CLAIMS
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, t)| *t)
        .unwrap_or("")
}

#[cfg(test)]
mod tests {
    use super::*;

    const RULE: DecisionRule = DecisionRule::CLOSED_LOOP;

    fn cases(bks: [f64; 4], raw: [f64; 4], spread: f64) -> Vec<Comparison> {
        // 20 seeds per case, multiplicative seed-to-seed spread.
        (0..4)
            .map(|c| {
                let seeds = 20;
                let jitter = |i: usize| 1.0 + spread * ((i as f64 * 0.37).sin());
                let cand: Vec<f64> = (0..seeds).map(|i| bks[c] * jitter(i)).collect();
                let base: Vec<f64> = (0..seeds).map(|i| raw[c] * jitter(i + 7)).collect();
                let case = (c + 1).to_string();
                Comparison::new(&[("case", &case)], "window RMS", &cand, &base, RULE).unwrap()
            })
            .collect()
    }

    #[test]
    fn bks_clearly_better_everywhere_holds() {
        let cs = cases([1.0; 4], [2.0; 4], 0.05);
        assert!(cs.iter().all(|c| c.result.outcome == Outcome::Better));
        assert_eq!(verdict_from(&cs, "x"), Verdict::Holds);
    }

    #[test]
    fn bks_clearly_worse_everywhere_does_not_hold() {
        let cs = cases([2.0; 4], [1.0; 4], 0.05);
        assert!(cs.iter().all(|c| c.result.outcome == Outcome::Worse));
        assert_eq!(verdict_from(&cs, "x"), Verdict::DoesNotHold);
    }

    #[test]
    fn a_win_inside_the_monte_carlo_spread_is_not_a_win() {
        // 1 % better in the median but the seed spread is 30 %: no clear difference.
        let cs = cases([0.99; 4], [1.0; 4], 0.3);
        assert!(cs.iter().all(|c| c.result.outcome != Outcome::Better));
        assert_eq!(verdict_from(&cs, "x"), Verdict::DoesNotHold);
    }

    #[test]
    fn mixed_case_names_the_subset() {
        let cs = cases([1.0, 3.0, 1.0, 2.0], [2.0, 2.0, 2.0, 2.0], 0.05);
        let v = verdict_from(&cs, "x");
        assert_eq!(v, Verdict::HoldsOnlyWhen("case ∈ {1, 3}".into()));
        assert_eq!(v.to_string(), "holds only when case ∈ {1, 3}");
    }

    #[test]
    fn subset_with_two_factors_is_a_conjunction() {
        let rule = DecisionRule::DETERMINISTIC;
        let mut cs = Vec::new();
        for est in ["smooth", "adaptive"] {
            for noise in ["off", "on"] {
                for case in ["1", "2"] {
                    let win = est == "smooth" && noise == "off";
                    let (c, b) = if win { (1.0, 2.0) } else { (2.0, 1.0) };
                    cs.push(
                        Comparison::new(
                            &[("estimator", est), ("noise", noise), ("case", case)],
                            "m",
                            &[c],
                            &[b],
                            rule,
                        )
                        .unwrap(),
                    );
                }
            }
        }
        assert_eq!(
            verdict_from(&cs, "x"),
            Verdict::HoldsOnlyWhen("estimator = smooth and noise = off".into())
        );
    }

    #[test]
    fn mostly_winning_subset_is_described_by_its_exception() {
        let rule = DecisionRule::DETERMINISTIC;
        let mut cs = Vec::new();
        for q in ["position", "velocity", "disturbance"] {
            for i in ["start-up", "window", "whole"] {
                let lose = q == "disturbance" && i == "start-up";
                let (c, b) = if lose { (2.0, 1.0) } else { (1.0, 2.0) };
                cs.push(
                    Comparison::new(&[("quantity", q), ("interval", i)], "m", &[c], &[b], rule)
                        .unwrap(),
                );
            }
        }
        assert_eq!(
            verdict_from(&cs, "x"),
            Verdict::HoldsOnlyWhen("not (quantity = disturbance and interval = start-up)".into())
        );
    }

    #[test]
    fn no_comparisons_is_not_measured() {
        let v = verdict_from(&[], "component missing: controller");
        assert_eq!(v.kind(), "not_measured");
        assert_eq!(
            v.to_string(),
            "not measured (component missing: controller)"
        );
    }

    #[test]
    fn single_seed_reduces_to_the_margin() {
        let r = compare_paired(&[0.97], &[1.0], RULE).unwrap();
        assert_eq!(r.outcome, Outcome::Better);
        let r = compare_paired(&[0.99], &[1.0], RULE).unwrap();
        assert_eq!(r.outcome, Outcome::NoClearDifference);
        let r = compare_paired(&[0.0], &[0.0], RULE).unwrap();
        assert_eq!(r.outcome, Outcome::NoClearDifference);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(compare_paired(&[1.0], &[1.0, 2.0], RULE).is_err());
        assert!(compare_paired(&[], &[], RULE).is_err());
        assert!(compare_paired(&[f64::NAN], &[1.0], RULE).is_err());
        assert!(DecisionRule::new(0.0, 0.1).is_err());
        assert!(DecisionRule::new(0.1, 0.5).is_err());
    }

    #[test]
    fn verdict_serialises_as_text() {
        let c = ClaimResult::not_measured("C4", claim_text("C4"), "servo joint");
        let j = serde_json::to_value(&c).unwrap();
        assert_eq!(
            j["verdict"],
            "not measured (component missing: servo joint)"
        );
        assert_eq!(j["verdict_kind"], "not_measured");
        assert_eq!(j["id"], "C4");
    }

    #[test]
    fn interval_rule_decides_on_the_interval() {
        let base: Vec<f64> = (0..20).map(|i| 10.0 + (i as f64 * 1.7).sin()).collect();
        // Candidate 1.0 lower on every seed, with seed-to-seed scatter of ±0.3: better.
        let win: Vec<f64> = base
            .iter()
            .enumerate()
            .map(|(i, b)| b - 1.0 + 0.3 * (i as f64 * 0.9).cos())
            .collect();
        let r = compare_paired_ci(&win, &base, IntervalRule::V2, 7).unwrap();
        assert_eq!(r.outcome, Outcome::Better);
        assert!(r.ci_hi.unwrap() < 0.0 && r.relative_effect > 0.05);
        // The mirror: worse.
        let r = compare_paired_ci(&base, &win, IntervalRule::V2, 7).unwrap();
        assert_eq!(r.outcome, Outcome::Worse);
        // Differences that straddle 0 (alternating ±1): no clear difference.
        let mixed: Vec<f64> = base
            .iter()
            .enumerate()
            .map(|(i, b)| b + if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let r = compare_paired_ci(&mixed, &base, IntervalRule::V2, 7).unwrap();
        assert_eq!(r.outcome, Outcome::NoClearDifference);
        // A consistent but tiny effect (0.1 % of the baseline) is below the margin.
        let tiny: Vec<f64> = base.iter().map(|b| b - 0.01).collect();
        let r = compare_paired_ci(&tiny, &base, IntervalRule::V2, 7).unwrap();
        assert_eq!(r.outcome, Outcome::NoClearDifference);
        assert!(r.ci_hi.unwrap() < 0.0);
        // Fewer than min_n pairs never decide.
        let r = compare_paired_ci(&win[..4], &base[..4], IntervalRule::V2, 7).unwrap();
        assert_eq!(r.outcome, Outcome::NoClearDifference);
        assert!(compare_paired_ci(&win[..3], &base, IntervalRule::V2, 7).is_err());
        assert!(compare_paired_ci(&[f64::NAN; 5], &base[..5], IntervalRule::V2, 7).is_err());
    }
}
