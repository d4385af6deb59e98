//! Row shards (issue 23, past one machine): any split of a grid or a sweep
//! into ranges of rows, solved apart, gives exactly the whole run's points,
//! and the shards' summaries merge into exactly the whole grid's.

use std::sync::atomic::AtomicBool;

use door::base::{BaseSolver, Options};
use door::dynamics::generated::GeneratedModel;
use door::params::Source;
use door::search::{
    solve_grid, solve_row_range, solve_rows_watched, GridError, GridOptions, GridSpec, GridSummary,
    Watch,
};
use door::sweep::{load_scenarios, scenario_solvers, sweep_grid, sweep_rows, Vary};

const COARSE: GridSpec = GridSpec {
    x: (-1.0, 0.0),
    y: (-1.0, 0.0),
    step: 0.1,
};

/// Splits of 0..ny into consecutive ranges, uneven on purpose.
fn splits(ny: usize) -> Vec<Vec<std::ops::Range<usize>>> {
    vec![
        vec![0..ny],
        vec![0..1, 1..ny],
        vec![0..3, 3..4, 4..4, 4..9, 9..ny],
        (0..ny).map(|j| j..j + 1).collect(),
    ]
}

#[test]
fn row_shards_of_a_grid_are_the_whole_grid_bit_for_bit() {
    let src = Source::paper();
    let d = GeneratedModel::for_mechanism(&src.file.mechanism);
    let opt = BaseSolver::new(&d, &src.file.mechanism, &src.file.task, Options::default());
    let whole = solve_grid(&opt, &COARSE, &GridOptions::default(), None).unwrap();
    let summary = GridSummary::of(&whole);
    assert!(summary.best.is_some() && summary.count("unreachable") > 0);
    let (nx, ny) = COARSE.shape().unwrap();
    for split in splits(ny) {
        let mut points = Vec::new();
        let mut merged = GridSummary::default();
        for rows in &split {
            let part = solve_row_range(&opt, &COARSE, rows.clone(), None, Watch::default());
            let part = part.unwrap();
            assert_eq!(part.len(), rows.len() * nx);
            let mut s = GridSummary::default();
            for (k, p) in part.iter().enumerate() {
                s.add(rows.start * nx + k, p);
            }
            // Through serde, as a shard's summary travels.
            let s: GridSummary = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
            merged.merge(&s);
            points.extend(part);
        }
        // Every field of every point, the solver's reports included.
        assert!(points == whole.points, "split {split:?}");
        assert_eq!(merged, summary, "split {split:?}");
        assert_eq!(merged.best.unwrap().index, whole.best.unwrap());
    }
    // The streaming path, on a range of rows, gives the same rows.
    let mut streamed = Vec::new();
    solve_rows_watched(
        &opt,
        &COARSE,
        4..7,
        &GridOptions::default(),
        Watch::default(),
        |j, row| {
            streamed.push(j);
            assert!(row[..] == whole.points[j * nx..(j + 1) * nx]);
        },
    )
    .unwrap();
    assert_eq!(streamed, vec![4, 5, 6]);
}

#[test]
fn row_shards_of_a_sweep_are_the_whole_sweep_bit_for_bit() {
    let spec = GridSpec {
        x: (-0.7, -0.4),
        y: (-0.9, -0.6),
        step: 0.1,
    };
    let varies: Vec<Vary> = ["door.mass=15,32.1", "door.closer.preload=0,5"]
        .iter()
        .map(|v| Vary::parse(v).unwrap())
        .collect();
    let (_, loaded) = load_scenarios(None, &[], &varies, false).unwrap();
    let models: Vec<GeneratedModel> = loaded
        .iter()
        .map(|(_, s)| GeneratedModel::for_mechanism(&s.file.mechanism))
        .collect();
    let solvers = scenario_solvers(&models, &loaded, Options::default());
    let scen: Vec<_> = loaded.iter().map(|(s, _)| s.clone()).collect();
    let whole = sweep_grid(&solvers, &scen, &spec, None).unwrap();
    assert!(whole.iter().filter(|g| g.continued).count() == 3);
    let (nx, ny) = spec.shape().unwrap();
    let mut parts = Vec::new();
    for rows in [0..1, 1..ny] {
        let part = sweep_rows(&solvers, &scen, &spec, rows, None, Watch::default()).unwrap();
        parts.push(part);
    }
    for (k, g) in whole.iter().enumerate() {
        let joined: Vec<_> = parts
            .iter()
            .flat_map(|p| p[k].as_ref().unwrap().points.clone())
            .collect();
        assert!(joined == g.grid.points, "scenario {k}");
    }
    // One row for the last scenario alone: its ancestors are solved with
    // it (the continuation chain), the others are not.
    let mut want = vec![false; scen.len()];
    want[3] = true;
    let row = sweep_rows(&solvers, &scen, &spec, 2..3, Some(&want), Watch::default()).unwrap();
    let chain: Vec<bool> = row.iter().map(Option::is_some).collect();
    assert_eq!(
        chain,
        vec![true, false, true, true],
        "3 continues from 2, 2 from 0"
    );
    assert!(row[3].as_ref().unwrap().points[..] == whole[3].grid.points[2 * nx..3 * nx]);
}

#[test]
fn a_stopped_grid_is_interrupted_and_bad_rows_are_refused() {
    let src = Source::paper();
    let d = GeneratedModel::for_mechanism(&src.file.mechanism);
    let opt = BaseSolver::new(&d, &src.file.mechanism, &src.file.task, Options::default());
    let stop = AtomicBool::new(true);
    let watch = Watch {
        tick: None,
        stop: Some(&stop),
    };
    let e = solve_row_range(&opt, &COARSE, 0..11, None, watch).unwrap_err();
    assert_eq!(e, GridError::Interrupted);
    let e = solve_rows_watched(
        &opt,
        &COARSE,
        0..11,
        &GridOptions::default(),
        watch,
        |_, _| panic!("no row once stopped"),
    );
    assert_eq!(e.unwrap_err(), GridError::Interrupted);
    let e = solve_row_range(&opt, &COARSE, 5..12, None, Watch::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "rows 5..12 are not a range of the grid's 11 rows (0..11)"
    );
}
