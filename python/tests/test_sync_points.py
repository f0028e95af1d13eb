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
    with pytest.raises(seqsync.InputError, match="threshold"):
        seqsync.sync_points(seqsync.DemoSet.load(box_dir), mean_threshold=-1.0)
    with pytest.raises(KeyError):
        seqsync.sync_points(seqsync.DemoSet.load(box_dir)).matrix("wam", "nobody")
