"""What the tests share: the repository's examples and its command line, to compare with."""

import json
import os
import pathlib
import subprocess
import tomllib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def two_axes(path):
    """Whether the problem file at `path` has two axes (a value written [x, y])."""
    with open(path, "rb") as f:
        tables = tomllib.load(f)
    return any(
        isinstance(value, list)
        for table in ("start", "target", "limits")
        for value in tables.get(table, {}).values()
    )


ALL_EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
# The package plans one axis; two-axis files are refused (test_craneplan.py checks it).
EXAMPLES = [p for p in ALL_EXAMPLES if not two_axes(p)]
TWO_AXIS_EXAMPLES = [p for p in ALL_EXAMPLES if two_axes(p)]


@pytest.fixture(scope="session")
def cli():
    """Runs the command line of this checkout (built here when it is not yet), returning
    its exit code, standard output and standard error."""
    binary = os.environ.get("CRANEPLAN_CLI")
    if binary is None:
        subprocess.run(
            ["cargo", "build", "--release", "--locked", "--bin", "craneplan"],
            cwd=ROOT,
            check=True,
        )
        binary = str(ROOT / "target" / "release" / "craneplan")

    def run(*args):
        done = subprocess.run([binary, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        return done.returncode, done.stdout, done.stderr

    return run


def without_timing(document):
    """The report without what the clock decides, at every depth: ``solve_time_ms``, and
    the order of ``solves``, which lists the LPs as they end (the last two run on two
    threads, so either may end first)."""
    if isinstance(document, dict):
        return {
            k: sorted(map(json.dumps, v)) if k == "solves" else without_timing(v)
            for k, v in document.items()
            if k != "solve_time_ms"
        }
    if isinstance(document, list):
        return [without_timing(v) for v in document]
    return document


def cli_json(cli, *args):
    code, out, err = cli(*args, "--format", "json")
    assert out, f"no output from craneplan {args}: {err}"
    return code, json.loads(out)
