//! Cells: (factor combination, controller, seed), their order, ids, shards, and running one.
//!
//! Order: cell k = (combo · C + c) · S + s for combination `combo` (row-major over the factors
//! sorted by key, the last varying fastest), controller c (plan order) and seed s (plan order);
//! id `g{combo}:{controller}:s{seed}`. Both depend only on the plan.
//!
//! Shard I/N (1 ≤ I ≤ N) holds the cells with k mod N = I − 1 (round-robin, so every shard gets
//! a share of every factor level and the shards' run times stay close).

use super::plan::{apply_seed, reference_table, scenario_of, Plan, PlanSpec};
use crate::error::{Result, ValidationError};
use serde_json::{json, Value as Json};

/// One cell of the grid.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// Position in the plan's cell order (module docs).
    pub index: usize,
    /// Factor combination index.
    pub combo: usize,
    /// Controller index in `spec.controllers`.
    pub controller: usize,
    /// Seed index in `spec.seeds`.
    pub seed: usize,
}

impl Cell {
    /// The cell at position `index` of `spec`'s order.
    pub fn at(spec: &PlanSpec, index: usize) -> Cell {
        let (nc, ns) = (spec.controllers.len(), spec.seeds.len());
        Cell {
            index,
            combo: index / (nc * ns),
            controller: (index / ns) % nc,
            seed: index % ns,
        }
    }

    /// The stable id `g{combo}:{controller}:s{seed}`.
    pub fn id(&self, spec: &PlanSpec) -> String {
        format!(
            "g{}:{}:s{}",
            self.combo, spec.controllers[self.controller], spec.seeds[self.seed]
        )
    }
}

/// `--shard I/N`: this process runs the cells with index mod N = I − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number I.
    pub index: usize,
    /// Shard count N.
    pub count: usize,
}

impl Shard {
    /// The whole plan (1/1).
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N`; errors name the flag and the allowed range.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |why: &str| ValidationError::Sweep {
            what: format!("--shard {text}"),
            message: format!("{why}; allowed: I/N with integers 1 <= I <= N"),
        };
        let (i, n) = text.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let i: usize = i.trim().parse().map_err(|_| bad("I is not an integer"))?;
        let n: usize = n.trim().parse().map_err(|_| bad("N is not an integer"))?;
        if n == 0 {
            return Err(bad("N = 0"));
        }
        if i == 0 || i > n {
            return Err(bad("I out of range"));
        }
        Ok(Shard { index: i, count: n })
    }

    /// Whether cell `index` belongs to this shard.
    pub fn holds(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }

    /// The cells of this shard, in order.
    pub fn cells(&self, spec: &PlanSpec) -> Vec<Cell> {
        (self.index - 1..spec.cell_count())
            .step_by(self.count)
            .map(|k| Cell::at(spec, k))
            .collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Runs one cell and returns its `cells.jsonl` line (without the newline): index, id, factor
/// values, controller, seed, and either `metrics` (the `bks simulate` metrics, one value per
/// joint) or `error` (e.g. a diverged simulation; a result of the cell, not a failure of the
/// sweep). A pure function of the plan and the cell.
pub fn run_cell(plan: &Plan, cell: &Cell) -> String {
    let spec = &plan.spec;
    let controller = &spec.controllers[cell.controller];
    let outcome = (|| -> std::result::Result<Json, String> {
        let mut t = plan.combo_table(cell.combo)?;
        apply_seed(&mut t, spec.seeds[cell.seed])?;
        let scn = scenario_of(&t)?;
        let window = plan.windows[cell.combo];
        let rec =
            bks_controller::control::run_named(&scn, controller).map_err(|e| e.to_string())?;
        let mut m = crate::cli::simulate::metrics_json(&rec, window, scn.duration)
            .map_err(|e| format!("{e:#}"))?;
        if spec.attributable {
            let rscn = scenario_of(&reference_table(&t)?)?;
            let rrec = bks_controller::control::run_named(&rscn, controller)
                .map_err(|e| format!("reference run (disturbance off): {e}"))?;
            let rm = crate::cli::simulate::metrics_json(&rrec, window, rscn.duration)
                .map_err(|e| format!("reference run (disturbance off): {e:#}"))?;
            let (case, reference) = (&m["window_rms_error"], &rm["window_rms_error"]);
            let diff: Vec<Json> = case
                .as_array()
                .into_iter()
                .flatten()
                .zip(reference.as_array().into_iter().flatten())
                .map(|(c, r)| match (c.as_f64(), r.as_f64()) {
                    (Some(c), Some(r)) => json!(c - r),
                    _ => Json::Null,
                })
                .collect();
            m["reference_window_rms_error"] = reference.clone();
            m["attributable_window_rms_error"] = Json::Array(diff);
        }
        Ok(m)
    })();
    let (metrics, error) = match outcome {
        Ok(m) => (m, Json::Null),
        Err(e) => (Json::Null, Json::String(e)),
    };
    json!({
        "index": cell.index,
        "id": cell.id(spec),
        "factors": spec.combo_json(cell.combo),
        "controller": controller,
        "seed": spec.seeds[cell.seed],
        "metrics": metrics,
        "error": error,
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::plan::{Factor, JointSel};

    fn spec(levels: &[usize], nc: usize, ns: usize) -> PlanSpec {
        PlanSpec {
            base: "b.toml".into(),
            controllers: (0..nc).map(|i| format!("c{i}")).collect(),
            baseline: "c0".into(),
            seeds: (1..=ns as u64).collect(),
            decisive: "rms_error".into(),
            decisive_joint: JointSel::Max,
            attributable: false,
            factors: levels
                .iter()
                .enumerate()
                .map(|(i, &n)| Factor {
                    key: format!("k{i}"),
                    values: (0..n).map(|v| json!(v)).collect(),
                })
                .collect(),
        }
    }

    #[test]
    fn cell_order_is_combo_controller_seed_and_ids_are_unique() {
        let s = spec(&[2, 3], 2, 4);
        assert_eq!(s.cell_count(), 48);
        let cells: Vec<Cell> = (0..48).map(|k| Cell::at(&s, k)).collect();
        assert_eq!(
            cells[0],
            Cell {
                index: 0,
                combo: 0,
                controller: 0,
                seed: 0
            }
        );
        assert_eq!(
            cells[5],
            Cell {
                index: 5,
                combo: 0,
                controller: 1,
                seed: 1
            }
        );
        assert_eq!(
            cells[47],
            Cell {
                index: 47,
                combo: 5,
                controller: 1,
                seed: 3
            }
        );
        let mut ids: Vec<String> = cells.iter().map(|c| c.id(&s)).collect();
        assert_eq!(ids[13], "g1:c1:s2");
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), 48);
        // Last factor fastest.
        assert_eq!(s.combo_digits(4), vec![1, 1]);
        assert_eq!(s.combo_json(5), json!({"k0": 1, "k1": 2}));
    }

    fn plan_text(extra: &str) -> String {
        format!(
            "[sweep]\nbase = \"small-base.toml\"\ncontrollers = [\"raw\", \"bks-smooth\"]\nbaseline = \"raw\"\nseeds = [4]\n{extra}\n[factors]\n\"disturbance.case\" = [0, 2]\n"
        )
    }

    fn sweeps_dir() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/plan-under-test.toml")
    }

    #[test]
    fn attributable_cells_subtract_the_same_seeds_reference_run() {
        let plan = Plan::parse(
            &plan_text("attributable = true\ndecisive = \"attributable_window_rms_error\""),
            &sweeps_dir(),
        )
        .unwrap();
        assert!(plan.spec.attributable);
        for controller in 0..2 {
            // Combination 0 has no disturbance: the cell *is* its reference, so with the same
            // seed and noise realisation the attributable error is exactly 0 on every joint.
            let line: Json = serde_json::from_str(&run_cell(
                &plan,
                &Cell {
                    index: 0,
                    combo: 0,
                    controller,
                    seed: 0,
                },
            ))
            .unwrap();
            let m = &line["metrics"];
            assert!(line["error"].is_null(), "{line}");
            let a = m["attributable_window_rms_error"].as_array().unwrap();
            assert_eq!(a.len(), 6);
            assert!(a.iter().all(|v| v.as_f64() == Some(0.0)), "{a:?}");
            assert_eq!(m["reference_window_rms_error"], m["window_rms_error"]);
            // Combination 1 (case 2): case − reference, joint by joint, and the pulse adds error.
            let line: Json = serde_json::from_str(&run_cell(
                &plan,
                &Cell {
                    index: 2 + controller,
                    combo: 1,
                    controller,
                    seed: 0,
                },
            ))
            .unwrap();
            let m = &line["metrics"];
            let (w, r, a) = (
                m["window_rms_error"].as_array().unwrap(),
                m["reference_window_rms_error"].as_array().unwrap(),
                m["attributable_window_rms_error"].as_array().unwrap(),
            );
            for j in 0..6 {
                let (w, r, a) = (
                    w[j].as_f64().unwrap(),
                    r[j].as_f64().unwrap(),
                    a[j].as_f64().unwrap(),
                );
                assert_eq!(a, w - r, "joint {}", j + 1);
            }
            assert!(
                a[0].as_f64().unwrap() > 0.0,
                "the pulse adds error on joint 1: {a:?}"
            );
        }
    }

    #[test]
    fn attributable_metrics_need_the_plan_option() {
        let e = Plan::parse(
            &plan_text("decisive = \"attributable_window_rms_error\""),
            &sweeps_dir(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("sweep.decisive") && e.contains("need `attributable = true`"),
            "{e}"
        );
        let plain = Plan::parse(&plan_text(""), &sweeps_dir()).unwrap();
        assert!(!plain.spec.attributable);
        assert!(!plain
            .spec
            .metrics()
            .contains(&"attributable_window_rms_error"));
        // Without the option the manifest (and so the plan hash) has no `attributable` key.
        assert!(serde_json::to_value(&plain.spec)
            .unwrap()
            .get("attributable")
            .is_none());
    }

    #[test]
    fn shards_partition_the_cells() {
        let s = spec(&[3], 2, 5); // 30 cells
        for n in [1, 3, 7, 30, 31] {
            let mut all: Vec<usize> = (1..=n)
                .flat_map(|i| Shard { index: i, count: n }.cells(&s))
                .map(|c| c.index)
                .collect();
            all.sort();
            assert_eq!(all, (0..30).collect::<Vec<_>>(), "N = {n}");
        }
    }

    #[test]
    fn shard_parsing_rejects_out_of_range() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        for bad in ["0/0", "3/2", "0/3", "1/0", "a/2", "1", "-1/2", "1/2/3"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--shard {bad}")), "{e}");
        }
    }
}
