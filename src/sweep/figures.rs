//! The sweep figure (the best base and J* against the varied keys) and the
//! robust map (the robust score over the base plane).

use crate::dynamics::Base;
use crate::figures::{CellStatus, CostMap, Door, Series, TimeHistory};
use crate::search::GridResult;

use super::robust::Robust;
use super::run::ScenarioGrid;
use super::vary::{Scenario, Vary};

/// The legend's name of the singular location's dashed line.
const S: &str = "S, the singular location";

/// The best base's x, y and J* against the first varied key; with two
/// keys, one curve per value of the second (a case each: with a handful
/// of values, curves read better than a map of a few cells). S is a dashed
/// line where the scenarios have one. None for more than two keys or no best.
pub fn sweep_figure(
    title: &str,
    varies: &[Vary],
    scenarios: &[Scenario],
    grids: &[ScenarioGrid],
) -> Option<TimeHistory> {
    if varies.is_empty() || varies.len() > 2 || grids.iter().all(|g| g.grid.best().is_none()) {
        return None;
    }
    let cases: Vec<Option<(String, f64)>> = match varies.get(1) {
        None => vec![None],
        Some(v) => v.values.iter().map(|&x| Some((v.key.clone(), x))).collect(),
    };
    let mut series = Vec::new();
    let mut s_series = Vec::new();
    let add = |series: &mut Vec<Series>,
               label: &str,
               axis: &str,
               unit: &str,
               tv: (Vec<f64>, Vec<f64>),
               case: Option<String>| {
        if !tv.1.is_empty() {
            series.push(Series {
                name: label.to_owned(),
                axis: axis.to_owned(),
                unit: unit.to_owned(),
                values: tv.1,
                t: Some(tv.0),
                case,
            });
        }
    };
    for case in &cases {
        // This case's scenarios, in the order of the first key's values.
        let members: Vec<(f64, &ScenarioGrid)> = scenarios
            .iter()
            .zip(grids)
            .filter(|(s, _)| case.as_ref().is_none_or(|c| s.values[1].1 == c.1))
            .map(|(s, g)| (s.values[0].1, g))
            .collect();
        let name = case.as_ref().map(|(k, v)| {
            format!(
                "{k} = {}{}",
                crate::text::num(*v),
                super::vary::unit_suffix(k)
            )
        });
        let pick = |f: &dyn Fn(&ScenarioGrid) -> Option<f64>| {
            let pts: Vec<(f64, f64)> = members
                .iter()
                .filter_map(|(t, g)| f(g).filter(|v| v.is_finite()).map(|v| (*t, v)))
                .collect();
            let t = pts.iter().map(|p| p.0).collect();
            let v = pts.iter().map(|p| p.1).collect();
            (t, v)
        };
        let best = |k: usize| move |g: &ScenarioGrid| g.grid.best().map(|b| b.base()[k]);
        let cost = |g: &ScenarioGrid| g.grid.best().and_then(|b| b.cost);
        let s_at = |k: usize| move |g: &ScenarioGrid| g.singular_location.map(|s| s[k]);
        let case_name = |what: &str| Some(name.clone().unwrap_or_else(|| what.to_owned()));
        add(
            &mut series,
            "J*",
            "J*",
            "N²·m²·s",
            pick(&cost),
            name.clone(),
        );
        add(
            &mut series,
            "x_b",
            "x_b",
            "m",
            pick(&best(0)),
            case_name("best base"),
        );
        add(
            &mut series,
            "y_b",
            "y_b",
            "m",
            pick(&best(1)),
            case_name("best base"),
        );
        // S depends on the arm and task only: drawn once, last in the legend.
        if case == &cases[0] {
            s_series.push(("x_b", pick(&s_at(0))));
            s_series.push(("y_b", pick(&s_at(1))));
        }
    }
    for (axis, tv) in s_series {
        add(&mut series, "S", axis, "m", tv, Some(S.to_owned()));
    }
    Some(TimeHistory {
        title: title.to_owned(),
        t: varies[0].values.clone(),
        series,
        hlines: Vec::new(),
        x_label: Some(super::vary::key_label(&varies[0].key)),
        markers: true,
        points_only: vec!["x_b".to_owned(), "y_b".to_owned()],
        dashed: vec![S.to_owned()],
    })
}

/// The robust score over the base plane, coloured where the base works in
/// every scenario (the feasible-for-all region); elsewhere the status all
/// scenarios share, or `infeasible` where it works in some only.
pub fn robust_map<G: AsRef<GridResult>>(
    title: &str,
    robust: &Robust,
    grids: &[G],
    s: Option<Base>,
    door: Option<Door>,
) -> Option<CostMap> {
    let grids: Vec<&GridResult> = grids.iter().map(AsRef::as_ref).collect();
    let spec = grids.first()?.spec;
    let (nx, ny) = spec.shape().ok()?;
    let best = robust.best()?;
    let mut cost = vec![vec![None; nx]; ny];
    let mut status = vec![vec![CellStatus::Failed; nx]; ny];
    for (k, p) in robust.points.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        cost[j][i] = p.score.filter(|v| v.is_finite());
        status[j][i] = match p.score {
            Some(_) => CellStatus::Ok,
            None => {
                let first = grids[0].points[k].status.label();
                if grids.iter().all(|g| g.points[k].status.label() == first) {
                    CellStatus::from_label(first)
                } else {
                    CellStatus::Infeasible
                }
            }
        };
    }
    let label = format!(
        "robust base, {} = {:.3}",
        robust.kind.name(),
        best.score.unwrap_or(f64::NAN)
    );
    Some(CostMap {
        title: title.to_owned(),
        x: (0..nx).map(|i| spec.point(i, 0)[0]).collect(),
        y: (0..ny).map(|j| spec.point(0, j)[1]).collect(),
        cost,
        status,
        optimum: [best.x, best.y],
        singular_location: s,
        cost_label: match robust.kind {
            super::RobustKind::Regret => "max J/J*".to_owned(),
            super::RobustKind::Worst => "max J".to_owned(),
            super::RobustKind::Mean => "mean J".to_owned(),
        },
        unit: match robust.kind {
            super::RobustKind::Regret => String::new(),
            _ => "N²·m²·s".to_owned(),
        },
        door,
        boundary: None,
        optimum_label: Some(label),
        other: None,
    })
}
