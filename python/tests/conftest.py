"""Shared fixtures: the `door-opt` binary of this checkout, to compare
the package with the CLI it wraps."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BASE = (-0.911, -0.911)


@pytest.fixture(scope="session")
def door_opt_bin() -> str:
    """$DOOR_OPT_BIN, else this workspace's release `door-opt`, built
    first. `--workspace` resolves features as `cargo test --workspace`
    does, so after .ci/run's tests the build is already up to date."""
    given = os.environ.get("DOOR_OPT_BIN")
    if given:
        return given
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    exe = target / "release" / "door-opt"
    cargo = shutil.which("cargo")
    if cargo and (ROOT / "Cargo.toml").exists():
        subprocess.run(
            [cargo, "build", "--release", "--workspace", "--bin", "door-opt", "--quiet"],
            cwd=ROOT,
            check=True,
        )
    if not exe.exists():
        pytest.skip("no door-opt binary: install cargo or set DOOR_OPT_BIN")
    return str(exe)


@pytest.fixture(scope="session")
def cli(door_opt_bin):
    """Runs `door-opt ARGS...`; returns the CompletedProcess (text)."""

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
        p = subprocess.run([door_opt_bin, *args], capture_output=True, text=True, cwd=ROOT)
        if check and p.returncode != 0:
            raise AssertionError(f"door-opt {' '.join(args)}: exit {p.returncode}: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs `door-opt ARGS... --json`; returns the parsed object."""

    def run(*args: str) -> dict:
        return json.loads(cli(*args, "--json").stdout)

    return run
