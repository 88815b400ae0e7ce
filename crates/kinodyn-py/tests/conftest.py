"""Shared fixtures: the kinodyn command line, whose --json output the package must
reproduce, and the built-in models.

The binary is $KINODYN_CLI when set (then it must exist: CI sets it), else
target/debug/kinodyn or target/release/kinodyn of the repository, else `kinodyn`
on PATH; without one, the tests that compare with it are skipped.
"""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import kinodyn

ROOT = pathlib.Path(__file__).resolve().parents[3]
MODELS = ROOT / "models"


def _cli_path():
    given = os.environ.get("KINODYN_CLI")
    if given:
        if not pathlib.Path(given).is_file():
            raise RuntimeError(f"KINODYN_CLI={given} is not a file")
        return given
    for p in (ROOT / "target" / "debug" / "kinodyn", ROOT / "target" / "release" / "kinodyn"):
        if p.is_file():
            return str(p)
    return shutil.which("kinodyn")


@pytest.fixture(scope="session")
def cli():
    """run(*args) -> the parsed JSON that `kinodyn *args` prints (exit 0 required)."""
    path = _cli_path()
    if path is None:
        pytest.skip("no kinodyn binary: `cargo build -p kinodyn-cli`, or set KINODYN_CLI")

    def run(*args):
        r = subprocess.run([path, *args], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, f"kinodyn {' '.join(args)}: {r.stderr}"
        return json.loads(r.stdout)

    return run


BUILTINS = sorted(kinodyn.builtin_models())


def short(values):
    """Values rounded to 4 decimals: the command line reads a decimal as the exact
    fraction p/q and divides, so short decimals (p and q exact doubles) reach it as
    the same doubles Python has."""
    return [round(float(v), 4) for v in values]


def csv(values):
    """Values as a --flag argument, each printed so that it reads back exactly."""
    return ",".join(repr(float(v)) for v in values)
