"""What numpy users pass (issue 21, item 9): numpy numbers and arrays are
taken wherever Python numbers and sequences are, and every refusal is a
ValueError that names the keyword and the value as Python shows it."""

import inspect

import numpy as np
import pytest

import door_opt
from conftest import BASE


@pytest.fixture(scope="module")
def model():
    return door_opt.Model.paper()


def test_numpy_numbers_and_arrays_give_what_python_ones_give(model):
    plain = model.optimize(BASE, fmax=30.0, tau_max=(3.0, 6.0), starts=2, samples=11)
    numpy = model.optimize(np.array(BASE), fmax=np.float64(30), tau_max=np.array([3.0, 6.0]),
                           starts=np.int64(2), samples=np.int32(11))
    assert plain.to_dict() == numpy.to_dict()
    assert plain.status == "ok" and plain.history()["t"].shape == (11,)
    # A list, a 0-d array for a number, float32 where a float is wanted.
    other = model.optimize(list(BASE), fmax=np.array(30.0), tau_max=[np.float32(3), 6], starts=2)
    assert other.cost == plain.cost
    g = model.grid(x=np.array([-1.0, 0.0]), y=[np.float64(-1), np.int64(0)], step=np.float64(0.1))
    assert g.to_dict()["points"] == model.grid(x=(-1, 0), y=(-1, 0), step=0.1).to_dict()["points"]
    h = model.optimize(BASE, heading=np.float64(0.0))
    assert h.cost == model.optimize(BASE).cost


def test_numpy_values_in_a_params_dict(model):
    p = model.params
    p["task"]["segments"] = np.int64(4)
    p["door"]["mass"] = np.float64(32.1)
    p["arm"]["torque_max"] = np.array([1.8, 3.5])
    m = door_opt.Model.from_dict(p)
    assert m.params["task"]["segments"] == 4
    assert m.params["arm"]["torque_max"] == [1.8, 3.5]
    assert m.evaluator == "folded"


@pytest.mark.parametrize(
    "call, says",
    [
        (lambda m: m.optimize(BASE, tau_max=1.8),
         "tau_max=1.8: need two positive numbers (A, B) [N m], e.g. tau_max=(1.8, 3.5); got a single number"),
        (lambda m: m.optimize(BASE, tau_max=np.float64(1.8)), "got a single number"),
        (lambda m: m.optimize(BASE, tau_max=np.array([1.8, 3.5, 1.0])), "got 3 numbers"),
        (lambda m: m.optimize(BASE, tau_max="1.8,3.5"), "tau_max='1.8,3.5'"),
        (lambda m: m.optimize(BASE, tau_max=(1.8, "x")), "item 1 is 'x', not a number"),
        (lambda m: m.optimize(BASE, tau_max=(1.8, -1)), "tau_max=(1.8, -1): need two positive numbers"),
        (lambda m: m.optimize("here"), "base='here': need (x_b, y_b), two finite numbers [m]"),
        (lambda m: m.optimize(-0.9), "base=-0.9: need (x_b, y_b)"),
        (lambda m: m.optimize({"x": 1}), "base={'x': 1}: need (x_b, y_b)"),
        (lambda m: m.optimize((np.nan, 0.0)), "base=(nan, 0.0): need (x_b, y_b), two finite numbers"),
        (lambda m: m.optimize(BASE, starts=8.0), "starts=8.0: need a whole number from 1 to 64"),
        (lambda m: m.optimize(BASE, starts=True), "starts=True"),
        (lambda m: m.optimize(BASE, fmax="20"), "fmax='20': the force limit must be a positive number"),
        (lambda m: m.optimize(BASE, samples=2.5), "samples=2.5: need a whole number, at least 2"),
        (lambda m: m.grid(x=-1.0), "x=-1.0: need (min, max), two numbers [m], e.g. x=(-1, 0)"),
        (lambda m: m.grid(step="fine"), "step='fine': need the grid step"),
        (lambda m: m.reach([1, 2, 3]), "base=[1, 2, 3]: need (x_b, y_b)"),
        (lambda m: m.torque_force(0.1, 0.0, 0.0, "base"), "base='base'"),
        (lambda m: door_opt.Model.from_dict([1, 2]), "Model.from_dict: need a dict"),
        (lambda m: m.with_set("door.mass=5"), "with_set('door.mass=5'): need a dict"),
    ],
)
def test_refusals_name_the_keyword_and_the_value(model, call, says):
    with pytest.raises(ValueError) as e:
        call(model)
    message = str(e.value)
    assert says in message
    for internal in ["Vec", "extract", "Rust", "PyAny", "f64", "Sequence"]:
        assert internal not in message, message


def test_non_finite_array_inputs_are_refused_naming_them(model):
    with pytest.raises(ValueError, match=r"torque_force: phi is NaN at index \(1,\); need finite numbers"):
        model.torque_force([0.1, np.nan], 0.0, 0.0, BASE)
    with pytest.raises(ValueError, match=r"torque_force: phi_dd is inf at index \(0, 2\)"):
        model.torque_force(0.5, 0.0, np.array([[0.0, 1.0, np.inf]]), BASE)
    with pytest.raises(ValueError, match=r"torque_grad: phi_d is -inf at index \(\)"):
        model.torque_grad(0.5, -np.inf, 0.0, BASE)
    with pytest.raises(ValueError, match=r"mass_matrix: theta is NaN at index \(0, 1\)"):
        model.mass_matrix(np.array([[0.3, np.nan]]))
    tau, force = model.torque_force(np.linspace(0, 1.5, 7), 0.1, 0.0, BASE)
    assert np.isfinite(tau).all() and np.isfinite(force).all()


def test_a_missing_file_is_file_not_found_naming_the_path():
    with pytest.raises(FileNotFoundError) as e:
        door_opt.Model.from_toml("nope.toml")
    assert e.value.filename == "nope.toml" and "nope.toml" in str(e.value)
    assert isinstance(e.value, OSError)
    doc = door_opt.Model.from_toml.__doc__
    assert "FileNotFoundError" in doc and "OSError" in doc and "ValueError" in doc


def test_signatures_show_their_defaults():
    for f in [door_opt.Model.grid, door_opt.Model.sweep, door_opt.Model.plan, door_opt.Model.optimize]:
        text = str(inspect.signature(f))
        assert "Ellipsis" not in text and "..." not in text, text
    grid = inspect.signature(door_opt.Model.grid).parameters
    assert grid["x"].default == (-1.0, 0.0) and grid["step"].default == 0.05
    assert inspect.signature(door_opt.Model.optimize).parameters["samples"].default == 201
    # None means the default, as the signature shows.
    m = door_opt.Model.paper()
    assert m.grid(x=None, step=0.5).to_dict()["grid"]["x"] == [-1.0, 0.0]
