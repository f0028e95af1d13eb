"""Scene, teach(), reproduce(), evaluate(): the same results as the CLI's teach, reproduce and eval."""
import csv
import json
import pathlib

import numpy as np

import pytest

import seqsync

pytestmark = pytest.mark.skipif(not seqsync.HAS_SIMULATION, reason="built without the simulator")


@pytest.fixture(scope="module")
def taught(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("teach") / "box"
    cli.run("teach", "box", "--demos", 6, "--seed", 2, "-o", d)
    model = d.parent / "box.json"
    cli.run("learn", d, "-o", model)
    return d, model


def test_scene(taught):
    s = seqsync.Scene("box")
    assert s.name == "box" and s.file.endswith("box.json") and s.robot.endswith("box_picking.xml")
    assert s.task.features == seqsync.DemoSet.load(taught[0]).task.features
    assert seqsync.builtin_scenes() == ["box", "handover", "simple", "tray"]
    # A scene file by path (str or os.PathLike) is the same scene.
    assert seqsync.Scene(pathlib.Path(s.file)).task.features == s.task.features
    with pytest.raises(seqsync.InputError, match="built-in scenes: box, handover, simple, tray"):
        seqsync.Scene("kitchen")
    with pytest.raises(seqsync.InputError, match="scene file not found"):
        seqsync.Scene("/nonexistent/box.json")


def test_teach_matches_the_cli(taught, tmp_path):
    seqsync.teach(seqsync.Scene("box"), demos=6, seed=2).save(tmp_path / "py")
    for f in sorted(taught[0].iterdir()):
        assert (tmp_path / "py" / f.name).read_bytes() == f.read_bytes(), f.name


def test_human_teacher_matches_the_cli(cli, tmp_path):
    cli.run("teach", "simple", "--teacher", "human", "--demos", 2, "--seed", 3, "-o", tmp_path / "cli")
    seqsync.teach("simple", demos=2, seed=3, teacher="human").save(tmp_path / "py")
    for f in sorted((tmp_path / "cli").iterdir()):
        assert (tmp_path / "py" / f.name).read_bytes() == f.read_bytes(), f.name
    # Not the scripted teacher's demonstrations.
    scripted = seqsync.teach("simple", demos=2, seed=3)
    assert not np.array_equal(scripted[0].F, seqsync.DemoSet.load(tmp_path / "py")[0].F)
    with pytest.raises(seqsync.ConfigError, match="teacher must be 'scripted' or 'human'"):
        seqsync.teach("simple", demos=1, teacher="robot")


@pytest.mark.parametrize("start", [{}, {"schunk": 1.0}])
def test_reproduce_matches_the_cli(cli, taught, tmp_path, start):
    model_file = taught[1]
    args = [f"--start={f}={s}" for f, s in start.items()]
    cli.run("reproduce", model_file, "--scene", "box", "--noise", 0.002, "--seed", 3, "-o", tmp_path / "run", *args)
    r = seqsync.reproduce(seqsync.Model.load(model_file), "box", start=start, noise=0.002, seed=3)
    expected = json.loads((tmp_path / "run" / "result.json").read_text())
    assert {k: r[k] for k in expected} == expected
    with open(tmp_path / "run" / "activations.csv", newline="") as f:
        rows = list(csv.reader(f))
    flows = rows[0][1:]
    assert len(rows) - 1 == len(r["t"])
    assert np.allclose([float(row[0]) for row in rows[1:]], r["t"], atol=1e-6)
    for c, flow in enumerate(flows):
        assert [row[1 + c] or None for row in rows[1:]] == r["activations"][flow]
    assert r["features"].shape == (len(r["t"]), len(r["feature_names"]))


def test_reproduce_errors_have_the_cli_message(cli, taught, simple_dir, tmp_path):
    model = seqsync.Model.load(taught[1])
    with pytest.raises(seqsync.InputError) as e:
        seqsync.reproduce(model, "box", noise=-1.0)
    assert str(e.value) == cli.error("reproduce", taught[1], "--scene", "box", "--noise=-1", "-o", tmp_path / "x")
    with pytest.raises(seqsync.InputError) as e:
        seqsync.reproduce(model, "simple")
    assert str(e.value) == cli.error("reproduce", taught[1], "--scene", "simple", "-o", tmp_path / "x")
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.reproduce(model, "box", start={"schunk": -0.25})
    assert str(e.value) == cli.error("reproduce", taught[1], "--scene", "box", "--start=schunk=-0.25", "-o", tmp_path / "x")
    with pytest.raises(seqsync.InputError) as e:
        seqsync.reproduce(model, "box", start={"nobody": 1})
    assert str(e.value) == cli.error("reproduce", taught[1], "--scene", "box", "--start", "nobody=1", "-o", tmp_path / "x")


def test_reproduce_refuses_a_model_of_another_task(cli, box_model_file, tmp_path):
    # Issue 16: a model of the kinematic box task ran in the box scene to a timeout; the library
    # refuses it as the CLI does, unless allow_task_mismatch.
    model = seqsync.Model.load(box_model_file)
    with pytest.raises(seqsync.InputError) as e:
        seqsync.reproduce(model, "box")
    assert str(e.value) == cli.error("reproduce", box_model_file, "--scene", "box", "-o", tmp_path / "x")
    assert "task" in str(e.value)
    r = seqsync.reproduce(model, "box", allow_task_mismatch=True)
    assert r["outcome"] in ("success", "failure")


def test_start_after_the_time_limit_is_refused_as_by_the_cli(cli, taught, tmp_path):
    model = seqsync.Model.load(taught[1])
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.reproduce(model, "box", start={"schunk": 1e9})
    assert str(e.value) == cli.error("reproduce", taught[1], "--scene", "box", "--start=schunk=1e9", "-o", tmp_path / "x")


def test_evaluate_matches_the_cli(cli):
    args = ["--scene", "box", "--trials", 2, "--approaches", "sync,implicit", "--demos", 6, "--seed", 4]
    expected = cli.json("eval", *args)
    r = seqsync.evaluate("box", trials=2, approaches=["sync", "implicit"], demos=6, seed=4)
    got = {k: r[k] for k in expected}
    for a in got["approaches"].values():
        a["wilson95"] = list(a["wilson95"])
    assert got == expected
    assert [(run["trial"], run["approach"]) for run in r["runs"]] == [(0, "sync"), (0, "implicit"), (1, "sync"), (1, "implicit")]
    for name, a in r["approaches"].items():
        assert a["successes"] == sum(run["outcome"] == "success" for run in r["runs"] if run["approach"] == name)
    # The teacher and the labelling, as eval's --teacher and --labelling.
    args = ["--scene", "simple", "--trials", 1, "--approaches", "sync", "--teacher", "human", "--labelling", "thesis"]
    expected = cli.json("eval", *args)
    assert expected["teacher"] == "human" and expected["labelling"] == "thesis"
    r = seqsync.evaluate("simple", trials=1, approaches=["sync"], teacher="human", labelling="thesis")
    assert {k: r[k] for k in ["teacher", "labelling", "scene"]} == {k: expected[k] for k in ["teacher", "labelling", "scene"]}
    assert r["approaches"]["sync"]["successes"] == expected["approaches"]["sync"]["successes"]
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.evaluate("box", trials=1, approaches=["psychic"])
    # The CLI names its option and points at --help; the message is the same.
    assert cli.error("eval", "--trials", 1, "--approaches", "psychic") == "--approaches: " + str(e.value) + " (see --help)"


def test_demo_writes_what_the_cli_writes(cli, tmp_path):
    lines = []
    r = seqsync.demo(tmp_path / "py", scenes=["simple"], trials=1, demos=4, seed=3, threads=1, log=lines.append)
    cli.run("demo", "-o", tmp_path / "cli", "--scene", "simple", "--trials", 1, "--demos", 4, "--seed", 3, "--threads", 1)
    assert pathlib.Path(r["report"]) == (tmp_path / "py" / "report.html").absolute()
    assert list(r["scenes"]) == ["simple"] and r["scenes"]["simple"]["scene"] == "simple"
    assert any(line.startswith("simple: taught 4 demonstrations") for line in lines)
    for sub in ["demos", "segmented", "models"]:
        py_files = sorted(p.relative_to(tmp_path / "py") for p in (tmp_path / "py" / "simple" / sub).iterdir())
        cli_files = sorted(p.relative_to(tmp_path / "cli") for p in (tmp_path / "cli" / "simple" / sub).iterdir())
        assert py_files == cli_files and py_files
        for f in py_files:
            assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    with pytest.raises(seqsync.InputError, match="not empty|exists|--force|force"):
        seqsync.demo(tmp_path / "py", scenes=["simple"], trials=1, demos=4)
    # The human-like teacher is the default, as the CLI's; the scripted one writes other demonstrations.
    assert "human-like teacher" in (tmp_path / "py" / "report.html").read_text()
    seqsync.demo(tmp_path / "scripted", scenes=["simple"], trials=1, demos=4, seed=3, threads=1, teacher="scripted")
    assert "scripted teacher" in (tmp_path / "scripted" / "report.html").read_text()
    demo_file = pathlib.Path("simple") / "demos" / "demo_01.csv"
    assert (tmp_path / "scripted" / demo_file).read_bytes() != (tmp_path / "py" / demo_file).read_bytes()
    with pytest.raises(seqsync.ConfigError, match="teacher"):
        seqsync.demo(tmp_path / "bad", scenes=["simple"], trials=1, demos=4, teacher="robot")
