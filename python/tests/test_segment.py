"""segment(): the same labels and goals as `seqsync segment`."""
import json

import pytest

import seqsync


@pytest.mark.parametrize("args, kwargs", [([], {}), (["--seed", 4, "--num-mps", "wam=5", "--restarts", 2],
                                                      {"seed": 4, "num_mps": {"wam": 5}, "restarts": 2})])
def test_same_segmentation_as_the_cli(cli, box_dir, tmp_path, args, kwargs):
    cli.run("segment", box_dir, "-o", tmp_path / "cli", *args)
    seg = seqsync.segment(seqsync.DemoSet.load(box_dir), **kwargs)
    seg.save(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "py").iterdir())
    for name in names:
        if name != "task.json":  # the CLI copies the input's task.json byte for byte
            assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    goals = json.loads((tmp_path / "cli" / "goals.json").read_text())["flows"]
    assert {f: sorted(g) for f, g in seg.goals.items()} == {f: sorted(g) for f, g in goals.items()}
    for flow, mps in goals.items():
        for mp, g in mps.items():
            assert seg.goals[flow][mp]["frame"] == g["frame"] and seg.goals[flow][mp]["goal"].tolist() == g["goal"]
    if "num_mps" in kwargs:
        assert len(seg.mp_names["wam"]) == 5


def test_bad_settings_have_the_cli_message(cli, box_dir, tmp_path):
    demos = seqsync.DemoSet.load(box_dir)
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.segment(demos, num_mps={"nobody": 2})
    assert str(e.value) == cli.error("segment", box_dir, "-o", tmp_path / "x", "--num-mps", "nobody=2").replace("--num-mps", "num_mps")
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.segment(demos, min_mps=5, max_mps=2)
    assert str(e.value) == cli.error("segment", box_dir, "-o", tmp_path / "x", "--min-mps", 5, "--max-mps", 2)
