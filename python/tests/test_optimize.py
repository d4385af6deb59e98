"""`Model.optimize` is `door-opt optimize`: the same J, Φ and JSON."""

import numpy as np
import pytest

import door_opt
from conftest import BASE


@pytest.fixture(scope="module")
def paper_result():
    return door_opt.Model.paper().optimize(BASE)


def test_cost_equals_the_cli_to_1e_12(paper_result, cli_json):
    ours = paper_result
    theirs = cli_json("optimize", "--base=-0.911,-0.911")
    assert ours.status == theirs["status"] == "ok"
    diff = abs(ours.cost - theirs["cost"])
    print(f"J = {ours.cost!r}, CLI J = {theirs['cost']!r}, |difference| = {diff:.3e}")
    assert diff <= 1e-12
    assert ours.cost == pytest.approx(6.5545, abs=1e-4)
    assert ours.phi == theirs["phi"]
    assert ours.iterations == theirs["iterations"]
    assert ours.peak_force == theirs["peak_force_norm"]


def test_to_dict_is_the_cli_json(paper_result, cli_json):
    assert paper_result.to_dict() == cli_json("optimize", "--base=-0.911,-0.911")


def test_limits_match_the_cli(cli_json):
    m = door_opt.Model.paper()
    ours = m.optimize((-0.91, -0.909), fmax=20.0)
    theirs = cli_json("optimize", "--base=-0.91,-0.909", "--fmax", "20")
    assert ours.to_dict() == theirs
    assert ours.min_fmax == theirs["min_fmax"]
    ours = m.optimize(BASE, spline="cubic", tau_max=(3.0, 6.0))
    theirs = cli_json("--spline", "cubic", "optimize", "--base=-0.911,-0.911", "--tau-max", "3,6")
    assert ours.to_dict() == theirs


def test_history_is_the_cli_csv(paper_result, cli, tmp_path):
    csv = tmp_path / "h.csv"
    cli("optimize", "--base=-0.911,-0.911", "--csv", str(csv), "--samples", "301")
    table = np.genfromtxt(csv, delimiter=",", names=True)
    h = door_opt.Model.paper().optimize(BASE, samples=301).history()
    assert h["t"].shape == (301,) and h["theta"].shape == (301, 2)
    # The CSV keeps 13 significant digits.
    for ours, col in [(h["t"], "t"), (h["phi"], "phi"), (h["phi_d"], "phi_d"),
                      (h["phi_dd"], "phi_dd"), (h["tau"][:, 0], "tau1"),
                      (h["tau"][:, 1], "tau2"), (h["F"][:, 0], "F1"), (h["F"][:, 1], "F2")]:
        np.testing.assert_allclose(ours, table[col], rtol=1e-12, atol=1e-12, err_msg=col)
    assert h["t"][0] == 0.0 and h["t"][-1] == 2.0
    np.testing.assert_allclose(h["phi"][[0, -1]], [0.0, np.pi / 2], atol=1e-15)


def test_phi_knots_are_the_first_entries_of_phi(paper_result):
    assert paper_result.phi_knots == paper_result.phi[:3]
    assert 0 < paper_result.phi_knots[0] < paper_result.phi_knots[1] < paper_result.phi_knots[2] < np.pi / 2


def test_an_unreachable_base_is_a_status_not_an_exception():
    r = door_opt.Model.paper().optimize((-2.0, -2.0))
    assert r.status == "unreachable" and r.cost is None and "farther than l1 + l2" in r.reason
    with pytest.raises(ValueError, match="no solved motion"):
        r.history()


def test_joint_speed_limits_hold_on_the_history():
    # The paper's arm at the Sec. V optimum peaks at 2.41 rad/s on joint 2.
    free = door_opt.Model.paper().optimize(BASE)
    r = door_opt.Model.paper().optimize(BASE, joint_speed_max=(3.0, 2.0), samples=4001)
    assert r.status == "ok" and r.cost > free.cost
    rates = r.to_dict()["limits"][0]
    assert rates["name"] == "joint_speed" and abs(rates["peak"] - 1.0) < 1e-6
    with pytest.raises(ValueError, match="need 2 numbers, one per joint"):
        door_opt.Model.paper().optimize(BASE, joint_speed_max=(3.0, 2.0, 1.0))
    with pytest.raises(TypeError, match="unexpected keyword argument"):
        door_opt.Model.paper().optimize(BASE, joint_spede_max=(3.0, 2.0))
