"""sync_points(): the same analysis as `seqsync sync-points --json`, and hand-checkable facts."""
import numpy as np
import pytest

import seqsync


@pytest.mark.parametrize("thresholds", [(), ("--mean-threshold", 0.2, "--var-threshold", 0.05), ("--mean-threshold", 3.0)])
def test_same_analysis_as_the_cli(cli, box_dir, simple_dir, thresholds):
    kwargs = {}
    for name, value in zip(thresholds[::2], thresholds[1::2]):
        kwargs[name[2:].replace("-", "_")] = value
    for d in (box_dir, simple_dir):
        expected = cli.json("sync-points", d, *thresholds)
        assert seqsync.sync_points(seqsync.DemoSet.load(d), **kwargs).to_dict() == expected


def test_box_groups_are_the_thesis_sync_points(box_dir):
    # Thesis 5.2: Lift, MoveLeft and LetGo start together in both arms.
    a = seqsync.sync_points(seqsync.DemoSet.load(box_dir))
    entered = [[(t.flow, t.to_mp) for t in g] for g in a.groups]
    assert entered == [[("wam", mp), ("schunk", mp)] for mp in ("Lift", "MoveLeft", "LetGo")]
    assert [(p.a, p.b) for p in a.pairs if p.sync] == a.sync_points
    assert a.groups[0][0] == seqsync.Transition("wam", "Push", "Lift")
    assert a.groups[0][1].from_mp == "Init" and not a.groups[0][1].is_start


def transition_times(demo, flow, mp):
    """t of the first sample labelled mp in one demonstration (computed from the labels here)."""
    labels = demo.labels[flow]
    i = next(k for k in range(1, len(labels)) if labels[k] == mp and labels[k - 1] != mp)
    return demo.t[i]


def test_pair_statistics_are_those_of_the_label_times(box_dir):
    demos = seqsync.DemoSet.load(box_dir)
    a = seqsync.sync_points(demos)
    pair = next(p for p in a.pairs if p.a.to_mp == "Push" and p.b.to_mp == "Lift")
    diffs = np.array([transition_times(d, "wam", "Push") - transition_times(d, "schunk", "Lift") for d in demos])
    assert pair.mean == pytest.approx(diffs.mean(), abs=1e-12)
    assert pair.variance == pytest.approx(diffs.var(ddof=1), abs=1e-12)
    m = a.matrix("wam", "schunk")
    r, c = m["rows"].index("Push"), m["cols"].index("Lift")
    assert m["mean"][r, c] == pair.mean and m["variance"][r, c] == pair.variance and not m["sync"][r, c]
    assert m["sync"].sum() == 3


def test_errors_have_the_cli_message(cli, box_dir, tmp_path):
    unlabelled = tmp_path / "unlabelled"
    seqsync.DemoSet.from_arrays(seqsync.DemoSet.load(box_dir).task,
                                [(d.t, d.F) for d in seqsync.DemoSet.load(box_dir)]).save(unlabelled)
    one = tmp_path / "one"
    cli.run("generate", one, "--demos", 1)
    for d in (unlabelled, one):
        with pytest.raises(seqsync.InputError) as e:
            seqsync.sync_points(seqsync.DemoSet.load(d))
        assert str(e.value) == cli.error("sync-points", d)
    with pytest.raises(seqsync.ConfigError, match="threshold"):
        seqsync.sync_points(seqsync.DemoSet.load(box_dir), mean_threshold=-1.0)
    with pytest.raises(KeyError):
        seqsync.sync_points(seqsync.DemoSet.load(box_dir)).matrix("wam", "nobody")


@pytest.mark.parametrize("options", [("--min-support", 1.0), ("--thresholds", "auto"), ("--min-support", 0.75, "--thresholds", "auto")])
def test_support_and_automatic_thresholds_as_the_cli(cli, box_dir, options):
    kwargs = {}
    for name, value in zip(options[::2], options[1::2]):
        kwargs[name[2:].replace("-", "_")] = value
    expected = cli.json("sync-points", box_dir, *options)
    a = seqsync.sync_points(seqsync.DemoSet.load(box_dir), **kwargs)
    assert a.to_dict() == expected
    assert a.thresholds == expected["thresholds"]["method"]
    assert a.min_support == expected["thresholds"]["min_support"]


def test_looped_set_has_one_transition_per_stroke_edge(cli, tmp_path):
    saw = tmp_path / "saw"
    cli.run("generate", saw, "--task", "sawing", "--demos", 6, "--seed", 4)
    a = seqsync.sync_points(seqsync.DemoSet.load(saw))
    assert a.to_dict() == cli.json("sync-points", saw)
    strokes = [(p.a, p.b) for p in a.pairs if p.sync and p.a.from_mp in ("Push", "Pull")]
    assert sorted((x.from_mp, x.to_mp) for x, _ in strokes) == [("Pull", "Push"), ("Push", "Pull")]
    for x, y in strokes:
        assert x.repeats and y.repeats and x.occurrence is None
        assert x.to_dict()["repeats"] is True and "occurrence" not in x.to_dict()
    assert all(p.support == 1.0 for p in a.pairs if p.sync)
    # Every matched switch is a label change of the set, the two flows on the same sample.
    d = a.to_dict()
    for sp in d["sync_points"]:
        assert len(sp["occurrences"]) >= 6
        assert all(o["a"] == o["b"] for o in sp["occurrences"])
    with pytest.raises(ValueError, match="min_support"):
        seqsync.sync_points(seqsync.DemoSet.load(saw), min_support=0.0)
    with pytest.raises(ValueError, match="thresholds"):
        seqsync.sync_points(seqsync.DemoSet.load(saw), thresholds="sometimes")


def test_order_constraints_are_those_of_the_label_times(box_dir, simple_dir):
    # The simple task sends the right hand sideways first: one order constraint, whose smallest lag
    # is computed here from the labels; the box task's orders all follow from its sync points.
    assert seqsync.sync_points(seqsync.DemoSet.load(box_dir)).order_constraints == []
    demos = seqsync.DemoSet.load(simple_dir)
    (oc,) = seqsync.sync_points(demos).order_constraints
    assert oc.before == seqsync.Transition("right", "AboveHead", "Sideways")
    assert oc.after == seqsync.Transition("left", "AboveHead", "Sideways")
    lags = [transition_times(d, "left", "Sideways") - transition_times(d, "right", "Sideways") for d in demos]
    assert oc.min_lag == pytest.approx(min(lags), abs=1e-12)
    assert oc.support == 1.0


def test_learned_model_holds_the_order_constraints(simple_dir):
    # learn stores the analysis's order constraints (the executor enforces them); turned off, none.
    demos = seqsync.DemoSet.load(simple_dir)
    (expected,) = seqsync.sync_points(demos).order_constraints
    (oc,) = seqsync.learn(demos).order_constraints
    assert (oc.before, oc.after) == (expected.before, expected.after)
    assert oc.min_lag == expected.min_lag
    assert seqsync.learn(demos, order_constraints=False).order_constraints == []
    assert seqsync.learn(demos, approach="implicit").order_constraints == []
