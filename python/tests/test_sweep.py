"""`Model.sweep` is `door-opt grid --vary … --json`, and `Model.with_set` is
`--set`: the same scenarios, points, robust base and refinements."""

import numpy as np
import pytest

import door_opt
from conftest import BASE, ROOT

CLOSER = ROOT / "params" / "door-closer.toml"


def without_time(v):
    if isinstance(v, dict):
        return {k: without_time(x) for k, x in v.items() if k != "elapsed_s"}
    if isinstance(v, list):
        return [without_time(x) for x in v]
    return v


@pytest.fixture(scope="module")
def masses():
    return door_opt.Model.paper().sweep({"door.mass": np.array([5, 32.1, 45])}, step=0.1,
                                        refine=True, robust="regret")


def test_a_refined_robust_sweep_equals_the_cli(masses, cli_json):
    theirs = cli_json("grid", "--x=-1:0", "--y=-1:0", "--step", "0.1", "--vary", "door.mass=5,32.1,45",
                      "--robust", "regret", "--refine", "--points")
    assert without_time(masses.to_dict()) == without_time(theirs)
    assert masses.robust["refined"] is not None and masses.robust["nominal"]["scenario"] == 1


def test_sweep_arrays_follow_the_scenarios(masses):
    assert masses.scenarios == [{"door.mass": 5.0}, {"door.mass": 32.1}, {"door.mass": 45.0}]
    assert masses.cost.shape == (3, 11, 11) == masses.status.shape
    d = masses.to_dict()
    for s, sc in enumerate(d["scenarios"]):
        costs = [p["cost"] if p["status"] == "ok" else np.nan for p in sc["points"]]
        assert np.array_equal(masses.cost[s].ravel(), costs, equal_nan=True)
        assert list(masses.status[s].ravel()) == [p["status"] for p in sc["points"]]
        assert masses.best[s] == sc["best"] and np.nanmin(masses.cost[s]) == sc["best"]["cost"]
    score = masses.score
    assert score.shape == (11, 11)
    assert np.nanmin(score) == masses.robust["base"]["score"]
    assert masses.x.shape == (11,) and masses.y[0] == -1.0


def test_a_closer_sweep_from_a_file_equals_the_cli(cli_json):
    m = door_opt.Model.from_toml(CLOSER)
    ours = m.sweep({"door.closer.preload": "9:13:4"}, x=(-0.6, -0.4), y=(-0.9, -0.7), step=0.1,
                   robust="worst")
    theirs = cli_json("--params", str(CLOSER), "grid", "--x=-0.6:-0.4", "--y=-0.9:-0.7", "--step", "0.1",
                      "--vary", "door.closer.preload=9:13:4", "--robust", "worst", "--points")
    assert without_time(ours.to_dict()) == without_time(theirs)
    assert ours.refined == [None, None]


def test_with_set_is_the_cli_set(cli_json):
    m = door_opt.Model.from_toml(CLOSER).with_set({"door.closer.preload": 9, "arm.torque_max": (20, 9)})
    assert m.origin == f"{CLOSER} with door.closer.preload = 9, arm.torque_max = [20, 9]"
    assert m.params["door"]["closer"]["preload"] == 9.0 and m.params["arm"]["torque_max"] == [20.0, 9.0]
    sets = ["--params", str(CLOSER), "--set", "door.closer.preload=9", "--set", "arm.torque_max=20,9"]
    assert m.optimize((-0.46, -0.02)).to_dict() == cli_json(*sets, "optimize", "--base=-0.46,-0.02")
    g = m.grid(x=(-0.6, -0.4), y=(-0.2, 0.0), step=0.1)
    theirs = cli_json(*sets, "grid", "--x=-0.6:-0.4", "--y=-0.2:0", "--step", "0.1")
    assert without_time(g.to_dict()) == without_time(theirs)
    # A set over a set: the last value wins, and a sweep keeps both.
    again = m.with_set({"door.closer.preload": 13})
    assert again.params["door"]["closer"]["preload"] == 13.0
    assert again.origin.count("door.closer.preload") == 1
    # The model itself is unchanged.
    assert door_opt.Model.from_toml(CLOSER).params["door"]["closer"]["preload"] == 13.0


@pytest.mark.parametrize(
    "call, says",
    [
        (lambda m: m.with_set({"door.mass": -1}), "with_set: params/paper.toml: `door.mass` = -1"),
        (lambda m: m.with_set({"door.colour": 1}), "unknown key `door.colour`"),
        (lambda m: m.with_set({"door.mass": "heavy"}), "with_set: door.mass='heavy': need a finite number"),
        (lambda m: m.sweep({"door.colour": [1, 2]}, step=0.5), "vary scenario door.colour = 1"),
        (lambda m: m.sweep({"door.mass": []}, step=0.5), "vary['door.mass']=[]: need 1 to 1000 finite numbers"),
        (lambda m: m.sweep({"door.mass": "5:1:1"}, step=0.5), "MIN 5 is greater than MAX 1"),
        (lambda m: m.sweep({"door.mass": [5, 10]}, step=0.5, robust="best"),
         'robust="best": expected worst, regret or mean'),
        (lambda m: m.sweep({"door.com": [0.2]}, step=0.5, scale_inertia=True),
         "scale_inertia=True needs vary door.mass"),
        (lambda m: m.sweep(5, step=0.5), "vary=5: need a dict"),
        (lambda m: m.plan(step=0.5, robust="worst"), "robust= and scale_inertia= need vary="),
        (lambda m: m.sweep({"door.mass": np.linspace(1, 50, 1000)}, step=0.01),
         "more than the 1000000 allowed without yes=True"),
    ],
)
def test_bad_sweeps_and_sets_are_refused_naming_what(call, says):
    with pytest.raises(ValueError) as e:
        call(door_opt.Model.paper())
    assert says in str(e.value)
    assert "--" not in str(e.value).replace("--vary", "")


def test_one_value_and_cli_strings_are_sweeps_too():
    m = door_opt.Model.paper()
    one = m.sweep({"door.mass": 32.1}, step=0.5)
    strings = m.sweep(["door.mass=32.1"], step=0.5)
    assert without_time(one.to_dict()) == without_time(strings.to_dict())
    assert one.best[0] == m.grid(step=0.5).best
    assert m.optimize(BASE).cost == m.with_set({"door.mass": 32.1}).optimize(BASE).cost
