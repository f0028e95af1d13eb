"""The numbered examples run, and each C++ example and its Python twin give the same results."""
import pathlib
import subprocess
import sys

import pytest

import seqsync
from conftest import EXAMPLES_DIR, PYTHON_DIR, ROOT

SOURCES = ROOT / "examples"


def run_pair(name, args, tmp_path):
    """Runs examples/<name> (C++, from the build) and examples/<name>.py, each in its own folder with
    the same relative arguments; returns both folders and outputs."""
    exe = EXAMPLES_DIR / name
    if not exe.exists():
        pytest.fail(f"{exe} is not built (SEQSYNC_BUILD_EXAMPLES=ON; or set SEQSYNC_EXAMPLES_DIR)")
    out = {}
    for lang, cmd in (("cpp", [str(exe)]), ("py", [sys.executable, str(SOURCES / f"{name}.py")])):
        cwd = tmp_path / lang
        cwd.mkdir()
        r = subprocess.run(cmd + args(cwd), cwd=cwd, capture_output=True, text=True,
                           env={"PYTHONPATH": str(PYTHON_DIR), "PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg"})
        assert r.returncode == 0, r.stderr
        out[lang] = (cwd, r.stdout)
    return out


def test_every_example_has_a_twin():
    cpp = {p.stem for p in SOURCES.glob("[0-9][0-9]_*.cpp")}
    py = {p.stem for p in SOURCES.glob("[0-9][0-9]_*.py")}
    assert cpp == py and len(cpp) >= 3


def test_01_teach_and_sync_points(tmp_path):
    out = run_pair("01_teach_and_sync_points", lambda cwd: ["set"], tmp_path)
    assert out["cpp"][1] == out["py"][1]
    assert out["cpp"][1].count("*\n") == 3 and "sync groups:\n  0: [wam: Push -> Lift] [schunk: Init -> Lift]" in out["py"][1]
    for f in sorted((out["cpp"][0] / "set").iterdir()):
        assert (out["py"][0] / "set" / f.name).read_bytes() == f.read_bytes()


def test_02_learn_and_replay(tmp_path, box_dir):
    out = run_pair("02_learn_and_replay", lambda cwd: [str(box_dir), "model.json"], tmp_path)
    assert out["cpp"][1] == out["py"][1]
    assert (out["cpp"][0] / "model.json").read_bytes() == (out["py"][0] / "model.json").read_bytes()
    lines = out["py"][1].splitlines()
    assert [line.split()[-1] for line in lines if "switched together" in line] == ["together"] * 3
    assert lines[1].split() == ["0.00", "s", "wam", "->", "Init"]


@pytest.mark.skipif(not seqsync.HAS_SIMULATION, reason="built without the simulator")
def test_03_plot_activations(tmp_path):
    pytest.importorskip("matplotlib")
    out = run_pair("03_plot_activations", lambda cwd: ["run"], tmp_path)
    assert out["cpp"][1] == out["py"][1]
    cpp_csv = (out["cpp"][0] / "run" / "activations.csv").read_text()
    assert cpp_csv == (out["py"][0] / "run" / "activations.csv").read_text()
    assert cpp_csv.splitlines()[0] == "t,wam,schunk" and ",LetGo,LetGo" in cpp_csv
    assert out["py"][1].startswith("success after ")
    png = (out["py"][0] / "run" / "activations.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
