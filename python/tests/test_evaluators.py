"""The evaluators over arrays: the batched kernel equals the scalar call,
broadcasts like numpy, and agrees with the CLI's histories."""

import numpy as np
import pytest

import door_opt
from conftest import BASE


@pytest.fixture(scope="module")
def model():
    return door_opt.Model.paper()


def states(n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.05, 1.5, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)


def test_array_call_equals_a_loop_of_scalar_calls(model):
    phi, phi_d, phi_dd = states(1000)
    tau, force = model.torque_force(phi, phi_d, phi_dd, BASE)
    assert tau.shape == (1000, 2) and force.shape == (1000, 2)
    for k in range(1000):
        t, f = model.torque_force(phi[k], phi_d[k], phi_dd[k], BASE)
        assert t.shape == (2,) and f.shape == (2,)
        # Bit for bit: every lane runs the scalar code.
        assert np.array_equal(t, tau[k]) and np.array_equal(f, force[k])


def test_torque_force_matches_the_cli_csv(model, cli, tmp_path):
    csv = tmp_path / "h.csv"
    cli("optimize", "--base=-0.911,-0.911", "--csv", str(csv), "--samples", "1000")
    t = np.genfromtxt(csv, delimiter=",", names=True)
    assert t.shape == (1000,)
    tau, force = model.torque_force(t["phi"], t["phi_d"], t["phi_dd"], BASE)
    # Interior instants (the ends are one-sided limits in the CLI); the
    # CSV's states are rounded to 13 digits.
    inner = slice(1, -1)
    np.testing.assert_allclose(tau[inner, 0], t["tau1"][inner], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(tau[inner, 1], t["tau2"][inner], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(force[inner, 0], t["F1"][inner], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(force[inner, 1], t["F2"][inner], rtol=1e-9, atol=1e-9)


def test_parallel_blocks_equal_the_serial_path(model):
    phi, phi_d, phi_dd = states(50_001, seed=2)
    tau, force = model.torque_force(phi, phi_d, phi_dd, BASE)
    for lo in range(0, 50_001, 5000):
        t, f = model.torque_force(phi[lo:lo + 1000], phi_d[lo:lo + 1000], phi_dd[lo:lo + 1000], BASE)
        assert np.array_equal(t, tau[lo:lo + 1000]) and np.array_equal(f, force[lo:lo + 1000])


def test_inputs_broadcast_like_numpy(model):
    phi = np.linspace(0.1, 1.4, 12).reshape(3, 4)
    tau, force = model.torque_force(phi, 0.5, [[0.1], [0.2], [0.3]], BASE)
    assert tau.shape == (3, 4, 2) and force.shape == (3, 4, 2)
    full_d = np.broadcast_to([[0.1], [0.2], [0.3]], (3, 4))
    t2, f2 = model.torque_force(phi.ravel(), np.full(12, 0.5), full_d.ravel(), BASE)
    assert np.array_equal(tau.reshape(12, 2), t2) and np.array_equal(force.reshape(12, 2), f2)
    # Non-contiguous and integer inputs too.
    t3, _ = model.torque_force(phi.T, 0, 1, BASE)
    assert t3.shape == (4, 3, 2)


def test_shapes_that_do_not_broadcast_are_refused(model):
    with pytest.raises(ValueError, match=r"phi \(3,\), phi_d \(4,\).*do not broadcast"):
        model.torque_force(np.zeros(3), np.zeros(4), 0.0, BASE)
    with pytest.raises(ValueError, match=r"theta has shape \(3,\); need \(\.\.\., 2\)"):
        model.mass_matrix(np.zeros(3))
    with pytest.raises(ValueError, match="base"):
        model.torque_force(0.1, 0.0, 0.0, (1.0, 2.0, 3.0))


def test_torque_grad_matches_finite_differences(model):
    phi, phi_d, phi_dd = states(20, seed=3)
    tau, d_tau, force, d_force = model.torque_grad(phi, phi_d, phi_dd, BASE)
    assert d_tau.shape == (20, 2, 5) and d_force.shape == (20, 2, 5)
    t0, f0 = model.torque_force(phi, phi_d, phi_dd, BASE)
    np.testing.assert_allclose(tau, t0, rtol=1e-12)
    np.testing.assert_allclose(force, f0, rtol=1e-12)
    h = 1e-6
    x = [phi, phi_d, phi_dd]
    for j in range(3):
        up = [v + h * (k == j) for k, v in enumerate(x)]
        dn = [v - h * (k == j) for k, v in enumerate(x)]
        fd = (model.torque_force(*up, BASE)[0] - model.torque_force(*dn, BASE)[0]) / (2 * h)
        np.testing.assert_allclose(d_tau[:, :, j], fd, rtol=1e-5, atol=1e-6)
    for j, e in [(3, (h, 0)), (4, (0, h))]:
        up = (BASE[0] + e[0], BASE[1] + e[1])
        dn = (BASE[0] - e[0], BASE[1] - e[1])
        fd = (model.torque_force(*x, up)[1] - model.torque_force(*x, dn)[1]) / (2 * h)
        np.testing.assert_allclose(d_force[:, :, j], fd, rtol=1e-5, atol=1e-5)


def test_every_evaluator_gives_the_same_dynamics():
    phi, phi_d, phi_dd = states(64, seed=4)
    ref = door_opt.Model.paper("handwritten")
    assert ref.evaluator == "handwritten"
    for m in [door_opt.Model.paper(), door_opt.Model.paper("generic")]:
        for ours, theirs in zip(m.torque_force(phi, phi_d, phi_dd, BASE),
                                ref.torque_force(phi, phi_d, phi_dd, BASE)):
            np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9)
        theta = np.stack([phi, phi_d], axis=-1)
        np.testing.assert_allclose(m.mass_matrix(theta), ref.mass_matrix(theta), rtol=1e-12)
        np.testing.assert_allclose(m.bias(theta, theta[::-1]), ref.bias(theta, theta[::-1]),
                                   rtol=1e-10, atol=1e-12)
        g = m.null_vector(theta, phi_dd)
        np.testing.assert_allclose(g, ref.null_vector(theta, phi_dd), rtol=1e-10, atol=1e-12)
    m = door_opt.Model.paper()
    assert m.mass_matrix([0.3, 0.7]).shape == (2, 2)
    M = m.mass_matrix(np.array([[0.3, 0.7]]))[0]
    assert np.allclose(M, M.T) and np.linalg.eigvalsh(M).min() > 0


def test_singular_location_and_reach_match_the_cli(model, cli_json):
    s = model.singular_location()
    assert list(s) == cli_json("singular")["location"]
    assert model.reach(BASE)["verdict"] == "usable"
    assert model.reach((-2.0, -2.0))["verdict"] == "unreachable"
    assert model.reach(s)["verdict"] == "singular"
