"""Past one machine (issue 23): a plan split into shards by row index,
solved apart (pickled, in other processes, with Dask), merges into exactly
the single-machine result, bit for bit."""

import pickle

import numpy as np
import pytest

import door_opt
from conftest import ROOT


def same(a, b):
    """Bit for bit: every array (NaN where NaN) and every JSON value but the
    run's timings."""
    def strip(v):
        if isinstance(v, dict):
            return {k: strip(x) for k, x in v.items() if k != "elapsed_s"}
        if isinstance(v, list):
            return [strip(x) for x in v]
        return v

    assert type(a) is type(b)
    assert strip(a.to_dict()) == strip(b.to_dict())
    for name in ["x", "y", "cost", "status"]:
        ours, theirs = getattr(a, name), getattr(b, name)
        assert ours.shape == theirs.shape and ours.dtype == theirs.dtype, name
        if ours.dtype.kind == "f":
            assert np.array_equal(ours.view(np.uint64), theirs.view(np.uint64)), name
        else:
            assert np.array_equal(ours, theirs), name
    return True


GRID = dict(step=0.05, refine=True)
SWEEP = dict(vary={"door.mass": [5, 32.1, 45]}, step=0.1, refine=True, robust="regret")


@pytest.fixture(scope="module")
def model():
    return door_opt.Model.paper()


@pytest.fixture(scope="module")
def whole_grid(model):
    return model.grid(**GRID)


@pytest.fixture(scope="module")
def whole_sweep(model):
    return model.sweep(**SWEEP)


def test_row_shards_of_a_grid_merge_into_the_whole_grid(model, whole_grid):
    plan = model.plan(**GRID)
    assert plan.rows == 21 and plan.columns == 21 and plan.scenarios == 1
    assert plan.shards(4) == [(0, 5), (5, 10), (10, 15), (15, 21)]
    assert plan.shards(100) == [(j, j + 1) for j in range(21)]
    shards = [pickle.loads(pickle.dumps(plan.solve(r))) for r in plan.shards(4)]
    merged = pickle.loads(pickle.dumps(plan)).merge(shards[::-1])
    assert whole_grid.refined is not None
    assert same(merged, whole_grid)
    assert same(plan.run(), whole_grid)
    # Uneven shards, a range, and an empty shard.
    parts = [plan.solve(range(0, 1)), plan.solve((1, 1)), plan.solve((1, 20)), plan.solve([20, 21])]
    assert same(plan.merge(parts), whole_grid)


def test_row_shards_of_a_sweep_merge_into_the_whole_sweep(model, whole_sweep):
    plan = model.plan(**SWEEP)
    assert plan.scenarios == 3
    shards = [pickle.loads(pickle.dumps(plan.solve(r))) for r in plan.shards(5)]
    merged = plan.merge(shards)
    assert whole_sweep.robust["refined"] is not None
    assert same(merged, whole_sweep)
    assert np.array_equal(merged.score, whole_sweep.score, equal_nan=True)


def test_results_models_and_plans_pickle(model, whole_grid, whole_sweep):
    for r in [whole_grid, whole_sweep]:
        assert same(pickle.loads(pickle.dumps(r)), r)
    m = door_opt.Model.from_toml(ROOT / "params" / "door-closer.toml", "generic").with_set({"door.mass": 20})
    back = pickle.loads(pickle.dumps(m))
    assert back.params == m.params and back.origin == m.origin and back.evaluator == "generic"
    plan = m.plan(x=(-0.6, -0.5), y=(-0.9, -0.8), step=0.1, tau_max=(30, 20))
    assert repr(pickle.loads(pickle.dumps(plan))) == repr(plan)


def test_a_merge_needs_every_row_once_from_its_own_plan(model):
    plan = model.plan(step=0.25)
    a, b, c = (plan.solve(r) for r in [(0, 2), (2, 4), (4, 5)])
    with pytest.raises(ValueError, match=r"no shard holds rows 2\.\.4"):
        plan.merge([a, c])
    with pytest.raises(ValueError, match=r"no shard holds rows 4\.\.5 \(the grid has 5 rows\)"):
        plan.merge([a, b])
    with pytest.raises(ValueError, match=r"rows 1\.\.3 overlap"):
        plan.merge([a, b, c, plan.solve((1, 3))])
    other = model.plan(step=0.25, fmax=25).solve((4, 5))
    with pytest.raises(ValueError, match="belongs to another plan"):
        plan.merge([a, b, other])
    with pytest.raises(ValueError, match=r"rows=\(3, 9\): need \(start, end\)"):
        plan.solve((3, 9))
    with pytest.raises(ValueError, match="is not a Shard"):
        plan.merge([a, b, "c"])
    assert plan.merge([c, b, a]).best == model.grid(step=0.25).best


def test_dask_maps_the_shards_and_the_merge_is_the_whole_run(model, whole_grid, whole_sweep, tmp_path):
    from dask.distributed import Client, LocalCluster

    # Workers load only the parameters: the params file is gone before they run.
    params = tmp_path / "paper.toml"
    params.write_text((ROOT / "params" / "paper.toml").read_text())
    from_file = door_opt.Model.from_toml(params)
    file_plan = from_file.plan(step=0.1)
    expected = from_file.grid(step=0.1)
    params.unlink()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        results = []
        for plan in [model.plan(**GRID), model.plan(**SWEEP), file_plan]:
            futures = client.map(plan.solve, plan.shards(4))
            results.append(plan.merge(client.gather(futures)))
        workers = {w for w in client.run(lambda: 1)}
    assert len(workers) == 2
    assert same(results[0], whole_grid)
    assert same(results[1], whole_sweep)
    assert same(results[2], expected)
