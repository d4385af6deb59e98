"""The robot's body from Python: the geometry keys through from_dict and
from_toml, the clearance in to_dict, and a grid's clearance array that
agrees with its statuses."""

import numpy as np
import pytest

import door_opt

from conftest import ROOT


def robot():
    return door_opt.Model.from_toml(str(ROOT / "params" / "door-closer-robot.toml"))


def test_the_geometry_keys_round_trip_through_from_dict():
    m = robot()
    p = m.params
    assert p["robot"]["base_radius"] == 0.25
    assert p["arm"]["elbow"] == "best"
    again = door_opt.Model.from_dict(p)
    assert again.params == p
    bad = dict(p, arm=dict(p["arm"], hand_length=0.05))
    with pytest.raises(ValueError, match="hand_length"):
        door_opt.Model.from_dict(bad)


def test_optimize_reports_the_clearance_and_the_branch(cli_json):
    r = robot().optimize((-0.1, -0.9))
    d = r.to_dict()
    cli = cli_json("--params", str(ROOT / "params" / "door-closer-robot.toml"), "optimize", "--base=-0.1,-0.9")
    assert d["clearance"] == cli["clearance"] and d["elbow"] == cli["elbow"]
    assert d["cost"] == cli["cost"]
    assert d["status"] == "ok"
    assert d["elbow"] in ("positive", "negative")
    assert d["clearance"]["value"] > 0
    assert 0.0 <= d["clearance"]["t"] <= 2.0
    inside = robot().optimize((-0.4, -0.1)).to_dict()
    assert inside["status"] == "collides"
    assert inside["collides"]["depth"] > 0


def test_the_grid_s_clearance_array_follows_its_statuses():
    g = robot().grid(x=(-1.0, 0.0), y=(-1.0, 0.0), step=0.2)
    c, s = g.clearance, g.status
    assert c.shape == s.shape == g.cost.shape
    assert np.all(c[s == "collides"] < 0)
    assert np.all(c[s == "ok"] >= 0)
    assert np.all(np.isnan(c[s == "unreachable"]))
