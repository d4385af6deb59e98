"""Models from the built-in files, a TOML file or a dict; every bad input
is a ValueError naming the field, as the CLI's message does."""

import pytest

import door_opt
from conftest import BASE, ROOT


def test_built_in_models_use_their_folded_evaluators():
    for make, module in [(door_opt.Model.paper, "paper"), (door_opt.Model.light_door, "light_door"),
                         (door_opt.Model.door_closer, "door_closer")]:
        m = make()
        assert m.evaluator == "folded"
        assert m.evaluator_name == f"generated::{module} (folded)"
    assert door_opt.Model.paper("generic").evaluator == "generic"


def test_params_round_trip_through_a_dict():
    for m in [door_opt.Model.paper(), door_opt.Model.door_closer()]:
        back = door_opt.Model.from_dict(m.params)
        assert back.params == m.params
        assert back.evaluator == "folded"
        assert back.optimize(BASE).cost == m.optimize(BASE).cost


def test_a_changed_parameter_runs_the_generic_evaluator():
    p = door_opt.Model.paper().params
    p["door"]["mass"] = 20.0
    m = door_opt.Model.from_dict(p)
    assert m.evaluator == "generic" and m.params["door"]["mass"] == 20.0


def test_from_toml_equals_the_built_in_file():
    m = door_opt.Model.from_toml(ROOT / "params" / "light-door.toml")
    assert m.params == door_opt.Model.light_door().params
    assert m.origin.endswith("light-door.toml")


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda p: p["arm"].update(l1=-1.0), "`arm.l1` = -1: must be positive"),
        (lambda p: p["door"].pop("mass"), "missing key `door.mass`"),
        (lambda p: p["arm"].update(l3=0.5), "unknown key `arm.l3`"),
        (lambda p: p["task"].update(segments="four"), "`task.segments` has the wrong type"),
        (lambda p: p["arm"].update(c1=0.9), "arm.c1"),
    ],
)
def test_bad_parameters_raise_value_error_naming_the_field(change, field):
    p = door_opt.Model.paper().params
    change(p)
    with pytest.raises(ValueError, match="Model.from_dict: ") as e:
        door_opt.Model.from_dict(p)
    assert field in str(e.value)


def test_a_bad_file_gives_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    text = (ROOT / "params" / "paper.toml").read_text().replace("m2 = 1.55", "m2 = -1.55")
    bad.write_text(text)
    with pytest.raises(ValueError) as e:
        door_opt.Model.from_toml(bad)
    assert "`arm.m2` = -1.55" in str(e.value)
    p = cli("--params", str(bad), "optimize", "--base=-0.9,-0.9", check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {e.value}"
    missing = tmp_path / "missing.toml"
    with pytest.raises(FileNotFoundError) as e:
        door_opt.Model.from_toml(missing)
    assert e.value.filename == str(missing) and str(missing) in str(e.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(fmax=-1.0), "fmax=-1.0: the force limit must be a positive number of newtons"),
        (dict(spline="septic"), 'spline="septic"'),
        (dict(tau_max=(1.0,)), "tau_max=(1.0,): need two positive numbers (A, B) [N m]"),
        (dict(heading="north"), "heading='north'"),
        (dict(starts=0), "starts=0: need a whole number from 1 to 64"),
        (dict(samples=1), "samples=1: need a whole number, at least 2"),
        # The CLI's rules (door::base::choices), not looser ones of Python's own.
        (dict(fmax=1e300), "fmax=1e+300: the force limit must be a positive number of newtons, at most"),
        (dict(tau_max=(1e300, 1.0)), "tau1 = 1e300 N m"),
        (dict(heading=1e300), "heading=1e+300:"),
    ],
)
def test_bad_options_raise_value_error_naming_the_keyword(kwargs, message):
    with pytest.raises(ValueError) as e:
        door_opt.Model.paper().optimize(BASE, **kwargs)
    assert message in str(e.value)


def test_bad_grids_raise_value_error():
    m = door_opt.Model.paper()
    with pytest.raises(ValueError, match="grid step"):
        m.grid(step=0.0)
    with pytest.raises(ValueError, match="x range"):
        m.grid(x=(0, -1))
    with pytest.raises(ValueError, match="yes=True"):
        m.grid(x=(-1, 0), y=(-1, 0), step=0.0005)
    with pytest.raises(ValueError, match="evaluator"):
        door_opt.Model.paper("fast")


def test_the_stub_names_every_public_method_and_nothing_else():
    import ast

    tree = ast.parse((ROOT / "python" / "door_opt.pyi").read_text())
    stub = {c.name: {n.name if isinstance(n, ast.FunctionDef) else n.target.id
                     for n in c.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
            for c in tree.body if isinstance(c, ast.ClassDef)}
    for name, names in stub.items():
        cls = getattr(door_opt, name)
        public = {a for a in dir(cls) if not a.startswith("_")}
        assert names == public, (name, names ^ public)
    assert set(stub) == {n for n in dir(door_opt) if isinstance(getattr(door_opt, n), type)}
