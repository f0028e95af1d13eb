"""learn() and Model: byte-identical model files to `seqsync learn` with the same settings."""
import pytest

import seqsync

SETTINGS = [
    ([], {}),
    (["--approach", "implicit", "--classifier", "sparse-lr"], {"approach": "implicit", "classifier": "sparse-lr"}),
    (["--classifier", "progress"], {"classifier": "progress"}),
    (["--approach", "local"], {"approach": "local"}),
    (["--approach", "mixed", "--seed", 7], {"approach": "mixed", "seed": 7}),
    (["--approach", "hierarchical"], {"approach": "hierarchical"}),
    (["--approach", "combination"], {"approach": "combination"}),
    (["--no-joint-gate", "--mean-threshold", 0.3, "--var-threshold", 0.1],
     {"joint_gate": False, "mean_threshold": 0.3, "var_threshold": 0.1}),
    (["--min-support", 1, "--thresholds", "auto"], {"min_support": 1.0, "thresholds": "auto"}),
]


@pytest.mark.parametrize("args, kwargs", SETTINGS)
def test_model_file_is_byte_identical_to_the_cli(cli, box_dir, tmp_path, args, kwargs):
    cli.run("learn", box_dir, "-o", tmp_path / "cli.json", *args)
    model = seqsync.learn(seqsync.DemoSet.load(box_dir), **kwargs)
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()


def test_simple_task_and_threads(cli, simple_dir, tmp_path):
    cli.run("learn", simple_dir, "-o", tmp_path / "cli.json", "--threads", 1)
    seqsync.learn(seqsync.DemoSet.load(simple_dir), threads=2).save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()


def test_load_reads_what_the_cli_wrote(box_model_file):
    m = seqsync.Model.load(box_model_file)
    assert m.to_json() == box_model_file.read_text()
    assert (m.approach, m.classifier, m.joint_gate, m.source) == ("sync", "svm", True, str(box_model_file))
    assert m.mps["schunk"] == ["Init", "Lift", "MoveLeft", "LetGo"]
    assert [[(t.flow, t.to_mp) for t in g] for g in m.sync_groups][1] == [("wam", "MoveLeft"), ("schunk", "MoveLeft")]
    assert m.initial == {"wam": "Init", "schunk": "Init"}
    assert m.provenance["demonstrations"] == 8


def test_graph_dot_matches_the_cli(cli, box_model_file):
    assert seqsync.Model.load(box_model_file).graph_dot() == cli.run("graph", box_model_file).stdout


def test_errors_have_the_cli_message(cli, box_dir, box_model_file, tmp_path):
    one = tmp_path / "one"
    cli.run("generate", one, "--demos", 1)
    with pytest.raises(seqsync.InputError) as e:
        seqsync.learn(seqsync.DemoSet.load(one))
    assert str(e.value) == cli.error("learn", one, "-o", tmp_path / "m.json")
    with pytest.raises(seqsync.InputError) as e:
        seqsync.learn(seqsync.DemoSet.load(box_dir)).save(box_model_file)
    assert str(e.value) == cli.error("learn", box_dir, "-o", box_model_file)
    broken = tmp_path / "broken.json"
    broken.write_text(box_model_file.read_text().replace('"approach": "sync"', '"approach": "psychic"'))
    with pytest.raises(seqsync.InputError) as e:
        seqsync.Model.load(broken)
    assert str(e.value) == cli.error("graph", broken)
    with pytest.raises(ValueError, match="approach must be one of"):
        seqsync.learn(seqsync.DemoSet.load(box_dir), approach="psychic")
    with pytest.raises(ValueError, match="classifier must be 'svm', 'sparse-lr' or 'progress', got 'forest'"):
        seqsync.learn(seqsync.DemoSet.load(box_dir), classifier="forest")


def test_looped_model_file_is_byte_identical_to_the_cli(cli, tmp_path):
    saw = tmp_path / "saw"
    cli.run("generate", saw, "--task", "sawing", "--demos", 4, "--seed", 5)
    cli.run("learn", saw, "-o", tmp_path / "cli.json")
    model = seqsync.learn(seqsync.DemoSet.load(saw))
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    repeating = [t for g in model.sync_groups for t in g if t.repeats]
    assert {(t.from_mp, t.to_mp) for t in repeating} >= {("Push", "Pull")}
