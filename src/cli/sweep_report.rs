//! What a `--vary` sweep holds and reports: its scenarios, and the text,
//! JSON, figures and exit status of what its grids found.

use std::path::Path;

use anyhow::{anyhow, Context};
use serde_json::Value;

use door::base::{BaseResult, PointStatus};
use door::figures::FigureSet;
use door::search::{GridSpec, GridSummary, Refined};
use door::sweep::figures::{robust_map, sweep_figure};
use door::sweep::{Robust, RobustKind, Scenario, ScenarioGrid, ScenarioJson, SweepJson, Vary};

use super::common::{num, runtime, CmdResult, Failure, Setup};

/// The nominal run, and every scenario with its own run.
pub struct Sweep {
    pub nominal: Setup,
    pub varies: Vec<Vary>,
    pub scenarios: Vec<Scenario>,
    pub setups: Vec<Setup>,
    /// The scenario that is the nominal file, if the sweep holds it.
    pub nominal_at: Option<usize>,
    /// door.inertia follows door.mass (--vary-scale-inertia).
    pub scale_inertia: bool,
}

/// The door line of a sweep: its scenarios' doors, not the base file's.
pub fn door_line(sw: &Sweep) -> String {
    let lines: std::collections::BTreeSet<String> =
        sw.setups.iter().map(Setup::describe_door).collect();
    if lines.len() == 1 {
        let only = lines.into_iter().next().unwrap_or_default();
        return format!("{only} (every scenario)");
    }
    let n = sw.setups.len();
    let free = sw
        .setups
        .iter()
        .filter(|s| s.source.file.mechanism.door_is_free())
        .count();
    let starts = match sw.nominal.options.starts {
        Some(k) => format!("{k} start(s) per solve"),
        None => format!(
            "1 start per solve for a free door, {} with a closer or friction",
            door::base::AUTO_STARTS_WITH_CLOSER
        ),
    };
    format!(
        "door: per scenario ({free} of {n} free, {} with a closer or friction; each scenario's \
         values below); {}; {starts}",
        n - free,
        sw.nominal.describe_stop()
    )
}

/// Everything a sweep grid found.
pub struct Outcome<'a> {
    pub sw: &'a Sweep,
    pub grids: &'a [ScenarioGrid],
    pub refined: &'a [Option<Refined>],
    pub robust: Option<&'a Robust>,
    pub robust_refined: Option<&'a door::sweep::RobustRefined>,
    pub spec: GridSpec,
    pub n: usize,
    pub elapsed: f64,
}

impl Outcome<'_> {
    fn sweep_line(&self) -> String {
        let keys: Vec<String> = self
            .sw
            .varies
            .iter()
            .map(|v| {
                let vals: Vec<String> = v
                    .values
                    .iter()
                    .map(|x| door::sweep::vary::value_text(&v.key, *x))
                    .collect();
                format!("{} in {{{}}}", v.key, vals.join(", "))
            })
            .collect();
        format!(
            "sweep: {} = {} scenarios{}",
            keys.join(" x "),
            self.sw.scenarios.len(),
            if self.sw.scale_inertia {
                " (door.inertia scaled with door.mass)"
            } else {
                ""
            }
        )
    }

    pub fn text(&self) -> String {
        let mut t = String::new();
        let s = &self.sw.nominal;
        t += &format!(
            "{}\n{}\n{}\n{}\n",
            s.describe(),
            door_line(self.sw),
            s.describe_arm(),
            self.sweep_line()
        );
        let continued = self.grids.iter().filter(|g| g.continued).count();
        if continued > 0 {
            t += &format!(
                "continued: {continued} of {} scenarios start from their parent scenario's \
                 motions (a door with a closer or friction then runs the parent's, the left \
                 neighbour's, the cubic and 3 structured starts, plus --starts N if given)\n",
                self.grids.len()
            );
        }
        t += &format!(
            "grid x {}:{} y {}:{} step {}: {} points per scenario, {} solves in {:.3} s\n",
            num(self.spec.x.0),
            num(self.spec.x.1),
            num(self.spec.y.0),
            num(self.spec.y.1),
            num(self.spec.step),
            self.n,
            self.n * self.grids.len(),
            self.elapsed
        );
        for (k, (sc, g)) in self.sw.scenarios.iter().zip(self.grids).enumerate() {
            let best = match g.grid.best() {
                Some(b) => format!(
                    "best ({:.4}, {:.4}) m, J* = {:.6}",
                    b.x,
                    b.y,
                    b.cost.unwrap_or(f64::NAN)
                ),
                None => "best: none (no base works)".to_owned(),
            };
            let counts: Vec<String> = PointStatus::LABELS
                .iter()
                .filter(|l| g.grid.count(l) > 0)
                .map(|l| format!("{} {l}", g.grid.count(l)))
                .collect();
            t += &format!("  [{k}] {}: {best} ({})", sc.label(), counts.join(", "));
            if let Some(r) = &self.refined[k] {
                t += &format!("; refined ({:.6}, {:.6}) m, J = {:.6}", r.x, r.y, r.cost);
                if r.on_boundary {
                    t += " (on the boundary of the reachable set)";
                }
            }
            t += "\n";
        }
        if let Some(r) = self.robust {
            t += &self.robust_text(r);
        }
        t
    }

    fn robust_text(&self, r: &Robust) -> String {
        let mut t = String::new();
        let count = self.grids.len();
        t += &format!(
            "robust ({}: {}): {} of {} bases work in all {count} scenarios\n",
            r.kind.name(),
            r.kind.describe(),
            r.works_everywhere(),
            self.n
        );
        let Some(b) = r.best() else {
            let most = r.points.iter().map(|p| p.works).max().unwrap_or(0);
            t += &format!(
                "robust base: none (no base works in every scenario; the most any base works in is {most} of {count})\n"
            );
            return t;
        };
        t += &format!(
            "robust base: ({:.4}, {:.4}) m, score {:.6}\n",
            b.x,
            b.y,
            b.score.unwrap_or(f64::NAN)
        );
        for (k, sc) in self.sw.scenarios.iter().enumerate() {
            let (c, o) = (b.costs[k], r.optima[k]);
            if let (Some(c), Some(o)) = (c, o) {
                t += &format!(
                    "  [{k}] {}: J = {c:.6} against J* = {o:.6} (ratio {:.4})\n",
                    sc.label(),
                    c / o
                );
            }
        }
        if let Some(k) = self.sw.nominal_at {
            if let Some(nb) = self.grids[k].grid.best {
                let p = &r.points[nb];
                match p.score {
                    Some(s) => t += &format!(
                        "nominal optimum ({:.4}, {:.4}) m (scenario [{k}], the params file's own): score {s:.6}\n",
                        p.x, p.y
                    ),
                    None => t += &format!(
                        "nominal optimum ({:.4}, {:.4}) m (scenario [{k}]): not robust, works in {} of {count} scenarios\n",
                        p.x, p.y, p.works
                    ),
                }
            }
        }
        if let Some(rr) = self.robust_refined {
            t += &format!(
                "refined robust base: ({:.6}, {:.6}) m, score {:.6}{} ({} iterations, {} bases solved)\n",
                rr.x,
                rr.y,
                rr.score,
                match r.kind {
                    RobustKind::Regret => " against each scenario's refined J*",
                    _ => "",
                },
                rr.iterations,
                rr.evaluations
            );
        }
        t
    }

    pub fn json(&self, points: bool) -> Value {
        let summaries: Vec<GridSummary> = self
            .grids
            .iter()
            .map(|g| GridSummary::of(&g.grid))
            .collect();
        let point_lists: Vec<Option<Vec<Value>>> = self
            .grids
            .iter()
            .map(|g| points.then(|| g.grid.points.iter().map(BaseResult::point_json).collect()))
            .collect();
        SweepJson {
            run: self.sw.nominal.run_json(),
            varies: &self.sw.varies,
            spec: self.spec,
            n: self.n,
            scenarios: (0..self.grids.len())
                .map(|k| {
                    let (g, setup) = (&self.grids[k], &self.sw.setups[k]);
                    ScenarioJson {
                        scenario: &self.sw.scenarios[k],
                        origin: &setup.source.origin,
                        evaluator: setup.evaluator_name(),
                        resolved: setup.options.resolved_table(&setup.source),
                        summary: &summaries[k],
                        refined: self.refined[k].as_ref(),
                        singular_location: g.singular_location,
                        continued: g.continued,
                        elapsed_s: g.elapsed_s,
                        points: point_lists[k].as_deref(),
                    }
                })
                .collect(),
            robust: self.robust,
            nominal_at: self.sw.nominal_at,
            robust_refined: self.robust_refined,
            points,
            elapsed_s: self.elapsed,
        }
        .to_json()
    }

    pub fn plot(&self, dir: &Path) -> Result<(), Failure> {
        let mut set = FigureSet::default();
        let keys: Vec<&str> = self.sw.varies.iter().map(|v| v.key.as_str()).collect();
        if let Some(h) = sweep_figure(
            &format!("Best base and J* against {}", keys.join(" and ")),
            &self.sw.varies,
            &self.sw.scenarios,
            self.grids,
        ) {
            set.histories.push(("sweep".to_owned(), h));
        }
        if let Some(r) = self.robust {
            let s = self.grids.first().and_then(|g| g.singular_location);
            let title = format!(
                "Robust placement ({}) over {} scenarios",
                r.kind.name(),
                self.grids.len()
            );
            if let Some(m) = robust_map(
                &title,
                r,
                self.grids,
                s,
                Some(self.sw.nominal.figure_door()),
            ) {
                set.maps.push(("robust_map".to_owned(), m));
            }
        }
        if set.maps.is_empty() && set.histories.is_empty() {
            eprintln!("note: nothing to draw (the sweep figure needs one or two varied keys and a best base)");
            return Ok(());
        }
        let files = door::figures::draw_all(&set, dir)
            .context("drawing the sweep figures")
            .map_err(runtime)?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
        Ok(())
    }

    /// 0 when every scenario has a best base (with --robust: when there is
    /// a robust base); 1 otherwise.
    pub fn exit_status(&self) -> CmdResult {
        if let Some(r) = self.robust {
            return match r.best {
                Some(_) => Ok(()),
                None => Err(runtime(anyhow!(
                    "no base of the grid works in every scenario, so none is robust"
                ))),
            };
        }
        let missing: Vec<String> = self
            .sw
            .scenarios
            .iter()
            .zip(self.grids)
            .filter(|(_, g)| g.grid.best.is_none())
            .map(|(s, _)| s.label())
            .collect();
        match missing.is_empty() {
            true => Ok(()),
            false => Err(runtime(anyhow!(
                "no base works in {} of {} scenarios: {}",
                missing.len(),
                self.grids.len(),
                missing.join("; ")
            ))),
        }
    }
}
