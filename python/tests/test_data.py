"""DemoSet: loading, numpy views, building from arrays (any layout), saving, bad input."""
import json

import numpy as np
import pytest

import seqsync
from conftest import csv_rows


def test_load_gives_views_of_the_csv_values(box_dir):
    demos = seqsync.DemoSet.load(box_dir)
    assert len(demos) == 8 and demos.labelled and demos.path == str(box_dir)
    task = json.loads((box_dir / "task.json").read_text())
    assert demos.task.features == task["features"]
    assert demos.task.flow_names == [f["name"] for f in task["flows"]]
    header, rows = csv_rows(box_dir / demos[2].name)
    d = demos[2]
    assert d.F.shape == (len(rows), len(task["features"]))
    # Every value is the CSV's, column by column and row by row, read independently.
    for j, name in enumerate(task["features"]):
        col = header.index(name)
        assert d.F[:, j].tolist() == [float(r[col]) for r in rows]
    assert d.t.tolist() == [float(r[0]) for r in rows]
    assert d.labels["schunk"] == [r[header.index("label:schunk")] for r in rows]
    ids = d.label_ids["wam"]
    assert [demos.mp_names["wam"][i] for i in ids] == [r[header.index("label:wam")] for r in rows]


def test_views_are_read_only_and_outlive_the_set(box_dir):
    F = seqsync.DemoSet.load(box_dir)[0].F  # the set itself is no longer referenced
    assert not F.flags.writeable and F.base is not None
    with pytest.raises(ValueError):
        F[0, 0] = 1.0
    assert np.isfinite(F).all()


def arrays_of(demos):
    return [(d.t, d.F, d.labels) for d in demos]


def test_from_arrays_saves_the_same_files(box_dir, tmp_path):
    demos = seqsync.DemoSet.load(box_dir)
    rebuilt = seqsync.DemoSet.from_arrays(demos.task.to_dict(), arrays_of(demos))
    rebuilt.save(tmp_path / "copy")
    for d in demos:
        assert (tmp_path / "copy" / d.name).read_bytes() == (box_dir / d.name).read_bytes()
    assert json.loads((tmp_path / "copy" / "task.json").read_text()) == json.loads((box_dir / "task.json").read_text())


@pytest.mark.parametrize("layout", ["fortran", "strided", "reversed_copy"])
def test_from_arrays_reads_non_contiguous_arrays_correctly(box_dir, tmp_path, layout):
    demos = seqsync.DemoSet.load(box_dir)
    entries = []
    for d in demos:
        if layout == "fortran":
            F, t = np.asfortranarray(d.F), d.t
        elif layout == "strided":  # every other column of a wider array, every other row of a longer one
            wide = np.zeros((2 * d.F.shape[0], 2 * d.F.shape[1]))
            wide[::2, ::2] = d.F
            t_long = np.zeros(2 * len(d.t))
            t_long[::2] = d.t
            F, t = wide[::2, ::2], t_long[::2]
            assert not F.flags.c_contiguous and not t.flags.c_contiguous
        else:
            F, t = d.F[::-1][::-1], d.t[::-1][::-1]
        entries.append((t, F, [d.labels[f] for f in demos.task.flow_names]))
    seqsync.DemoSet.from_arrays(demos.task, entries).save(tmp_path / "copy")
    for d in demos:
        assert (tmp_path / "copy" / d.name).read_bytes() == (box_dir / d.name).read_bytes()


def simple_task():
    return seqsync.Task("two hands", 10.0, ["l.x", "r.x"],
                        [{"name": "left", "controls": ["l.x"]}, {"name": "right", "controls": ["r.x"]}])


def test_from_arrays_unlabelled_and_names(tmp_path):
    t = np.array([0.0, 0.1, 0.2])
    F = np.arange(6, dtype=np.float64).reshape(3, 2)
    s = seqsync.DemoSet.from_arrays(simple_task(), [(t, F), (t, F + 1)], names=["a.csv", "b.csv"])
    assert not s.labelled and s[1].name == "b.csv" and s[1].labels is None
    s.save(tmp_path / "u")
    assert (tmp_path / "u" / "a.csv").read_text() == "t,l.x,r.x\n0,0,1\n0.1,2,3\n0.2,4,5\n"


@pytest.mark.parametrize(
    "entry, error, message",
    [
        ((np.array([0.0, 0.1]), np.array([[0.0, 1.0], [np.nan, 1.0]])), seqsync.InputError,
         "demos[0] (demo_01.csv): sample 1: column 'l.x': nan is not a finite number"),
        ((np.array([0.0, 0.1]), np.array([[0.0, np.inf], [0.0, 1.0]])), seqsync.InputError,
         "demos[0] (demo_01.csv): sample 0: column 'r.x': inf is not a finite number"),
        ((np.array([0.0, 0.1]), np.array([[0.0, 1.0], [0.0, -1e308]])), seqsync.InputError,
         "demos[0] (demo_01.csv): sample 1: column 'r.x': -1e+308 is out of range: values must be within +-1e100 "
         "(the learner's statistics would overflow)"),
        ((np.array([0.0, 0.0]), np.zeros((2, 2))), seqsync.InputError,
         "demos[0] (demo_01.csv): sample 1: t is not strictly increasing (0 after 0)"),
        ((np.array([0.0, np.nan]), np.zeros((2, 2))), seqsync.InputError, "demos[0] (demo_01.csv): sample 1: t: nan is not a finite number"),
        ((np.zeros(0), np.zeros((0, 2))), seqsync.InputError, "demos[0] (demo_01.csv): no samples"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2)), {"left": ["A", "A"]}), seqsync.InputError,
         "demos[0] (demo_01.csv): labels for some flows but not others: missing flow 'right'"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2)), {"left": ["A", "A"], "right": ["B", "no way"]}), seqsync.InputError,
         "demos[0] (demo_01.csv): sample 1: label 'no way' for flow 'right' is not a valid MP name ([A-Za-z0-9_-]+)"),
        ((np.array([0.0, 0.1]), np.zeros((2, 3))), ValueError, "F must have shape (n, d) = (2, 2)"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2, 1))), ValueError, "F must be 2-dimensional, got shape (2, 2, 1)"),
        ((np.array([0, 1]), np.zeros((2, 2))), TypeError,
         "t must be a numpy float array (float64, float32 or float16), got dtype int64 (convert with .astype(numpy.float64))"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2), dtype=complex)), TypeError, "F must be a numpy float array"),
        (([0.0, 0.1], np.zeros((2, 2))), TypeError, "t must be a numpy float array, got list"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2)), {"left": ["A", 3], "right": ["B", "B"]}), TypeError, "must be str, got int"),
        ((np.array([0.0, 0.1]), np.zeros((2, 2)), [["A", "A"]]), ValueError, "one entry per flow (2), got 1"),
    ],
)
def test_from_arrays_rejects_bad_input(entry, error, message):
    with pytest.raises(error) as e:
        seqsync.DemoSet.from_arrays(simple_task(), [entry])
    assert message in str(e.value)
    if error is seqsync.InputError:
        assert str(e.value) == message


def test_float32_arrays_give_the_set_of_their_float64_values(tmp_path):
    # Issue 16: float32 arrays (ROS and torch data) raised TypeError; widening is exact.
    t = np.array([0.0, 0.1, 0.2], dtype=np.float32)
    F = np.array([[0.1, 1.5], [0.2, 2.5], [0.3, 3.25]], dtype=np.float32)
    a = seqsync.DemoSet.from_arrays(simple_task(), [(t, F)])
    b = seqsync.DemoSet.from_arrays(simple_task(), [(t.astype(np.float64), F.astype(np.float64))])
    assert np.array_equal(a.demos[0].F, F.astype(np.float64)) and np.array_equal(a.demos[0].t, t.astype(np.float64))
    a.save(tmp_path / "a")
    b.save(tmp_path / "b")
    assert (tmp_path / "a" / "demo_01.csv").read_bytes() == (tmp_path / "b" / "demo_01.csv").read_bytes()


def test_errors_of_an_in_memory_set_name_the_demonstration_not_a_file():
    # Issue 16: "demo_02.csv: ..." named a file that does not exist.
    t, F = np.array([0.0, 0.1]), np.zeros((2, 2))
    bad = np.array([[0.0, 0.0], [np.nan, 0.0]])
    with pytest.raises(seqsync.InputError) as e:
        seqsync.DemoSet.from_arrays(simple_task(), [(t, F), (t, bad)])
    assert str(e.value) == "demos[1] (demo_02.csv): sample 1: column 'l.x': nan is not a finite number"
    with pytest.raises(seqsync.InputError) as e:
        seqsync.DemoSet.from_arrays(simple_task(), [(t, bad)], names=["left.csv"])
    assert str(e.value).startswith("demos[0] (left.csv): ")


def test_mixed_labelling_is_refused():
    t, F = np.array([0.0, 0.1]), np.zeros((2, 2))
    with pytest.raises(seqsync.InputError, match="labels for some demonstrations but not others"):
        seqsync.DemoSet.from_arrays(simple_task(), [(t, F, [["A", "A"], ["B", "B"]]), (t, F)])


def test_bad_task_has_the_task_readers_message():
    with pytest.raises(seqsync.InputError) as e:
        seqsync.Task("x", 10.0, ["a", "a"], [{"name": "f", "controls": ["a"]}])
    assert str(e.value).startswith("task: ") and "'a'" in str(e.value)
    with pytest.raises(seqsync.InputError):
        seqsync.Task("x", 10.0, ["a"], [{"name": "f", "controls": ["missing"]}])


def test_bad_files_raise_the_cli_message(cli, box_dir, tmp_path):
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "task.json").write_bytes((box_dir / "task.json").read_bytes())
    lines = (box_dir / "demo_01.csv").read_text().splitlines(keepends=True)
    (bad / "demo_01.csv").write_text("".join(lines[:5] + [lines[5].replace(",", ",nan,", 1).replace(",nan,", ",nan", 1)] + lines[6:]))
    cases = [bad, tmp_path / "missing", box_dir / "demo_01.csv"]
    for path in cases:
        expected = cli.error("sync-points", path)
        with pytest.raises(seqsync.InputError) as e:
            seqsync.DemoSet.load(path)
        assert str(e.value) == expected


def test_save_refuses_a_non_empty_folder_like_the_cli(cli, box_dir, tmp_path):
    out = tmp_path / "out"
    cli.run("generate", out, "--demos", 2)
    expected = cli.error("generate", out, "--demos", 2)
    with pytest.raises(seqsync.InputError) as e:
        seqsync.DemoSet.load(box_dir).save(out)
    assert str(e.value) == expected
    seqsync.DemoSet.load(box_dir).save(out, force=True)
    assert len(seqsync.DemoSet.load(out)) == 8


def test_generate_matches_the_cli(cli, tmp_path):
    cli.run("generate", tmp_path / "cli", "--task", "simple", "--demos", 3, "--seed", 5, "--rate", 20)
    seqsync.generate("simple", demos=3, seed=5, rate=20).save(tmp_path / "py")
    for f in sorted((tmp_path / "cli").iterdir()):
        assert (tmp_path / "py" / f.name).read_bytes() == f.read_bytes()
    assert cli.error("generate", tmp_path / "x", "--demos", 0) == str(pytest.raises(seqsync.ConfigError, seqsync.generate, demos=0).value)


def test_generate_sawing_and_box_variants_match_the_cli(cli, tmp_path):
    cli.run("generate", tmp_path / "saw-cli", "--task", "sawing", "--demos", 3, "--seed", 4, "--rate", 20)
    seqsync.generate("sawing", demos=3, seed=4, rate=20).save(tmp_path / "saw-py")
    cli.run("generate", tmp_path / "var-cli", "--variants", "--regrasp-probability", 0.5, "--demos", 5, "--rate", 20)
    seqsync.generate("box", demos=5, rate=20, variants=True, regrasp_probability=0.5).save(tmp_path / "var-py")
    for name in ("saw", "var"):
        for f in sorted((tmp_path / f"{name}-cli").iterdir()):
            assert (tmp_path / f"{name}-py" / f.name).read_bytes() == f.read_bytes()
    assert "box task only" in str(pytest.raises(seqsync.ConfigError, seqsync.generate, "simple", variants=True).value)
    with pytest.raises(ValueError, match="'sawing'"):
        seqsync.generate("bogus")


def test_error_kinds_are_their_own_exceptions(cli, tmp_path):
    # Bad data, bad settings and a failing machine: three exceptions, with the CLI's messages.
    assert issubclass(seqsync.InputError, ValueError)
    assert issubclass(seqsync.ConfigError, ValueError)
    assert issubclass(seqsync.MachineError, OSError)
    assert not issubclass(seqsync.ConfigError, seqsync.InputError)
    with pytest.raises(seqsync.InputError):
        seqsync.DemoSet.load(tmp_path / "nowhere")
    with pytest.raises(seqsync.ConfigError):
        seqsync.generate(demos=0)
    # /proc takes no new entries, even from root: the write fails, not the input.
    with pytest.raises(seqsync.MachineError) as e:
        seqsync.generate("simple", demos=2, rate=20).save("/proc/seqsync-python-test")
    r = cli.run("generate", "/proc/seqsync-python-test", "--task", "simple", "--demos", 2, "--rate", 20, check=False)
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1] == "seqsync: machine error: " + str(e.value)


def test_hostile_arrays_raise_only_documented_errors(tmp_path):
    # Issue 15: DemoSet.from_arrays fed seeded random hostile input (shapes, dtypes, non-finite and
    # huge values, unsorted times, odd labels and file names) raises only the documented errors;
    # what it accepts saves and loads back the same.
    rng = np.random.default_rng(15)
    pool = ["A", "B", "Lift", "no way", "", "x" * 300, "é", None, 3]
    names_pool = ["a.csv", "b.csv", ".hidden.csv", "a\\b.csv", "../x.csv", "c.txt", "d.csv"]
    accepted = 0
    for trial in range(400):
        n = int(rng.integers(0, 6))
        d = 2 if rng.random() < 0.8 else int(rng.integers(0, 4))
        dtype = rng.choice(["float64"] * 6 + ["float32", "int64"])
        t = np.sort(rng.uniform(0, 10, n)) if rng.random() < 0.8 else rng.uniform(0, 10, n)
        F = rng.normal(0, 1, (n, d)).astype(dtype)
        if F.size and rng.random() < 0.3:
            bad = [np.nan, np.inf, -1e300, 1e101] if dtype == "float64" else [np.nan, np.inf] if dtype == "float32" else [0]
            F.flat[int(rng.integers(0, F.size))] = bad[int(rng.integers(0, len(bad)))]
        entry = [t, F]
        if rng.random() < 0.6:
            entry.append({"left": [pool[int(rng.integers(0, 4 if rng.random() < 0.8 else len(pool)))] for _ in range(n)],
                          "right": [pool[int(rng.integers(0, 3))] for _ in range(n)]})
        names = None if rng.random() < 0.7 else [names_pool[int(rng.integers(0, len(names_pool)))]]
        try:
            demos = seqsync.DemoSet.from_arrays(simple_task(), [tuple(entry)], names=names)
        except (seqsync.InputError, seqsync.ConfigError, TypeError, ValueError):
            continue
        accepted += 1
        out = tmp_path / f"set{trial}"
        try:
            demos.save(out)
        except seqsync.InputError:
            continue  # a name the folder writer refuses (it names it)
        again = seqsync.DemoSet.load(out)
        assert len(again) == len(demos)
        for a, b in zip(demos, again):
            assert a.name == b.name and np.array_equal(a.t, b.t) and np.array_equal(a.F, b.F) and a.labels == b.labels
    assert accepted > 20  # the generator also makes good input
