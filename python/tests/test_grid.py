"""`Model.grid` is `door-opt grid`: the same points, best and JSON."""

import math

import numpy as np
import pytest

import door_opt

from conftest import ROOT


@pytest.fixture(scope="module")
def coarse():
    return door_opt.Model.paper().grid(x=(-1, 0), y=(-1, 0), step=0.05)


def without_time(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "elapsed_s"}


def test_coarse_best_is_the_papers(coarse):
    assert coarse.best["x"] == -0.9 and coarse.best["y"] == -0.9
    assert coarse.best["cost"] == np.nanmin(coarse.cost)


def test_coarse_grid_equals_the_cli_json(coarse, cli_json):
    theirs = cli_json("grid", "--x=-1:0", "--y=-1:0", "--step", "0.05")
    ours = coarse.to_dict()
    assert [p["cost"] for p in ours["points"]] == [p["cost"] for p in theirs["points"]]
    assert ours["best"] == theirs["best"]
    assert without_time(ours) == without_time(theirs)


def test_arrays_follow_the_points(coarse):
    x, y, cost, status = coarse.x, coarse.y, coarse.cost, coarse.status
    assert x.shape == (21,) and y.shape == (21,) and cost.shape == (21, 21) == status.shape
    points = coarse.to_dict()["points"]
    for k, p in enumerate(points):
        j, i = divmod(k, len(x))
        assert (p["x"], p["y"]) == (x[i], y[j])
        assert status[j, i] == p["status"]
        if p["status"] == "ok":
            assert cost[j, i] == p["cost"]
        else:
            assert math.isnan(cost[j, i])
    assert sum(coarse.counts.values()) == len(points)
    assert coarse.counts["ok"] == int(np.isfinite(cost).sum())


def test_refined_grid_with_a_force_limit_equals_the_cli(cli_json):
    ours = door_opt.Model.paper().grid(x=(-1, 0), y=(-1, 0), step=0.1, refine=True, fmax=30)
    theirs = cli_json("grid", "--x=-1:0", "--y=-1:0", "--step", "0.1", "--refine", "--fmax", "30")
    assert ours.refined is not None
    assert without_time(ours.to_dict()) == without_time(theirs)


def test_a_three_link_file_runs_the_same_path_as_the_cli(cli_json):
    # The UR5e's joints 2-4 with a rigid grasp: the arm is the params
    # file's, and the grid, its refinement and the JSON are the CLI's.
    path = str(ROOT / "params" / "ur5e-planar.toml")
    model = door_opt.Model.from_toml(path)
    ours = model.grid(x=(-1.5, 0.5), y=(-1.5, 0.0), step=0.1, refine=True, tau_max=(150, 150, 28))
    theirs = cli_json(
        "--params", path, "grid", "--x=-1.5:0.5", "--y=-1.5:0", "--step", "0.1", "--refine",
        "--tau-max", "150,150,28",
    )
    assert without_time(ours.to_dict()) == without_time(theirs)
    assert ours.counts["ok"] > 0 and ours.refined is not None
    best = model.optimize((ours.best["x"], ours.best["y"]))
    h = best.history()
    assert h["theta"].shape[1] == 3 and h["tau"].shape[1] == 3
    with pytest.raises(ValueError, match="need three positive numbers"):
        model.grid(x=(-1, 0), y=(-1, 0), step=0.5, tau_max=(1.8, 3.5))
