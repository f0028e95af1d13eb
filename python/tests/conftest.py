"""Shared fixtures of the seqsync Python tests.

The module is imported from $SEQSYNC_PYTHON_DIR (default: build/python of the source tree) and
the CLI it is compared with is $SEQSYNC_CLI (default: build/seqsync). Every parity test runs the
CLI and the module on the same files and compares their outputs.
"""
import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PYTHON_DIR = pathlib.Path(os.environ.get("SEQSYNC_PYTHON_DIR", ROOT / "build" / "python")).resolve()
CLI = pathlib.Path(os.environ.get("SEQSYNC_CLI", ROOT / "build" / "seqsync")).resolve()
EXAMPLES_DIR = pathlib.Path(os.environ.get("SEQSYNC_EXAMPLES_DIR", CLI.parent / "examples")).resolve()
sys.path.insert(0, str(PYTHON_DIR))

import seqsync  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line("markers", "soak: the 60 s soak test (ctest Python.SoakTenThousandStepsPerSecond runs it)")


class Cli:
    """Runs the seqsync CLI."""

    path = CLI

    def run(self, *args, check=True):
        r = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"seqsync {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
        return r

    def json(self, *args):
        return json.loads(self.run(*args, "--json").stdout)

    def error(self, *args):
        """The CLI's error message without 'seqsync: error: ' (and asserts the exit code 2 of bad input)."""
        r = self.run(*args, check=False)
        assert r.returncode == 2, (r.returncode, r.stderr)
        line = r.stderr.strip().splitlines()[-1]
        prefix = "seqsync: error: "
        assert line.startswith(prefix), line
        return line[len(prefix):]


@pytest.fixture(scope="session")
def cli():
    if not CLI.exists():
        pytest.fail(f"the seqsync CLI is not at {CLI}; build it or set SEQSYNC_CLI")
    return Cli()


@pytest.fixture(scope="session")
def box_dir(cli, tmp_path_factory):
    """A labelled box set written by the CLI's kinematic teacher."""
    d = tmp_path_factory.mktemp("sets") / "box"
    cli.run("generate", d, "--task", "box", "--demos", 8, "--seed", 3)
    return d


@pytest.fixture(scope="session")
def simple_dir(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("sets") / "simple"
    cli.run("generate", d, "--task", "simple", "--demos", 6, "--seed", 2)
    return d


@pytest.fixture(scope="session")
def box_model_file(cli, box_dir, tmp_path_factory):
    """The CLI's model of box_dir (sync, svm)."""
    f = tmp_path_factory.mktemp("models") / "box.json"
    cli.run("learn", box_dir, "-o", f)
    return f


def csv_rows(path):
    """A demonstration CSV read with Python's csv module: header, times, features (floats), labels."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]
