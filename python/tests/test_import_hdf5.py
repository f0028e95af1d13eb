"""`seqsync import hdf5` on episodes written here with h5py, in the ALOHA and robomimic layouts.

The CSVs are checked against the arrays written (the grasp signal against a separate
implementation of the documented rule), every defect against its message and exit code 2, and an
imported ALOHA set end to end: segment -> sync-points -> learn, where the two grippers closing
together must give a synchronisation point.
"""
import csv
import json
import math
import pathlib

import h5py
import numpy as np
import pytest

RATE = 50.0  # ALOHA's recording rate, the import's default


def min_jerk(t, t0, duration, a, b):
    """A minimum-jerk move from a (before t0) to b (after t0 + duration), per sample time t."""
    s = np.clip((t - t0) / duration, 0.0, 1.0)
    s = 10 * s**3 - 15 * s**4 + 6 * s**5
    return np.asarray(a)[None, :] + s[:, None] * (np.asarray(b) - np.asarray(a))[None, :]


def aloha_episode(rng, seconds=14.0, close_at=None):
    """One bimanual pick: each arm reaches on its own (unsynchronised timing), both grippers close
    together (one moment, with a robot's jitter between episodes), then each arm lifts, places and
    opens its gripper on its own. Joint positions in rad, grippers normalised
    as ALOHA records them (1 open, 0 closed, a little noise and overshoot). Returns qpos (T x 14)
    and the grippers' closing moments."""
    t = np.arange(int(seconds * RATE)) / RATE
    close = close_at if close_at is not None else 4.4 + rng.uniform(-0.3, 0.3)
    qpos = np.zeros((t.size, 14))
    closes = []
    for arm, sign in ((0, 1.0), (1, -1.0)):
        home = sign * np.array([0.0, -0.96, 1.16, 0.0, -0.3, 0.0])
        reach = home + sign * np.array([0.35, 0.45, -0.30, 0.20, 0.40, 0.25]) + rng.normal(0, 0.02, 6)
        lift = reach + np.array([0.0, -0.35, 0.30, 0.0, -0.2, 0.0])
        place = lift + sign * np.array([-0.45, 0.20, -0.10, -0.25, 0.15, -0.30]) + rng.normal(0, 0.02, 6)
        # Each arm on its own, spread over 2 s: the start times of two flows' transitions differ
        # with a variance of about 0.67 s^2 across episodes, far above the 0.3 s^2 threshold.
        reach_start = rng.uniform(0.2, 2.2)
        joints = min_jerk(t, reach_start, rng.uniform(1.0, 1.4), home, reach)
        lift_start = close + rng.uniform(0.4, 2.4)  # each arm on its own, once its gripper holds
        place_start = lift_start + 1.0 + rng.uniform(0.0, 2.0)
        joints = np.where((t >= lift_start)[:, None], min_jerk(t, lift_start, 0.9, reach, lift), joints)
        joints = np.where((t >= place_start)[:, None], min_jerk(t, place_start, 1.1, lift, place), joints)
        my_close = close + rng.uniform(-0.02, 0.02)
        open_at = place_start + 1.3 + rng.uniform(0.0, 0.6)
        grip = 1.0 - min_jerk(t, my_close, 0.3, [0.0], [1.05])[:, 0]  # squeezes to -0.05 on the object
        grip = np.where(t >= open_at, min_jerk(t, open_at, 0.3, [-0.05], [1.0])[:, 0], grip)
        qpos[:, 7 * arm : 7 * arm + 6] = joints + rng.normal(0, 2e-4, joints.shape)
        qpos[:, 7 * arm + 6] = grip + rng.normal(0, 2e-3, t.size)
        closes.append(my_close)
    return qpos, closes


def write_aloha(path, qpos, action=True, qvel=True, dtype=np.float32):
    with h5py.File(path, "w") as f:
        f.attrs["sim"] = False
        f["observations/qpos"] = qpos.astype(dtype)
        if qvel:
            f["observations/qvel"] = np.gradient(qpos, axis=0).astype(dtype) * RATE
        if action:
            f["action"] = qpos.astype(dtype)
        f.create_dataset("observations/images/cam_high", data=np.zeros((qpos.shape[0], 4, 4, 3), np.uint8))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def grasp_rule(opening, threshold, band):
    """The documented rule, written out: closed from below threshold - band until above threshold + band."""
    closed = opening[0] < threshold
    out = []
    for g in opening:
        if closed and g > threshold + band:
            closed = False
        elif not closed and g < threshold - band:
            closed = True
        out.append(1.0 if closed else 0.0)
    return np.array(out)


def expected_grasp(openings, hysteresis=0.1):
    """Per episode the grasp of one gripper, threshold midway between the set's extremes."""
    lo = min(o.min() for o in openings)
    hi = max(o.max() for o in openings)
    return [grasp_rule(o, 0.5 * (lo + hi), hysteresis * (hi - lo)) for o in openings]


def test_aloha_csv_holds_the_arrays(cli, tmp_path):
    rng = np.random.default_rng(1)
    episodes = [aloha_episode(rng)[0] for _ in range(3)]
    files = []
    for i, q in enumerate(episodes):
        files.append(tmp_path / f"episode_{i}.hdf5")
        write_aloha(files[-1], q)
    out = tmp_path / "set"
    r = cli.run("import", "hdf5", *files, "-o", out)
    assert "imported 3 aloha episodes (16 features, unlabelled)" in r.stderr
    task = json.loads((out / "task.json").read_text())
    joints = [f"left.j{j}" for j in range(6)]
    assert task["name"] == "aloha" and task["rate_hz"] == 50
    assert task["flows"] == [
        {"name": "left", "controls": joints + ["left.gripper"], "contacts": ["left.grasp"]},
        {"name": "right", "controls": [j.replace("left", "right") for j in joints] + ["right.gripper"],
         "contacts": ["right.grasp"]},
    ]
    qpos32 = [q.astype(np.float32).astype(np.float64) for q in episodes]
    grasps = [expected_grasp([q[:, col] for q in qpos32]) for col in (6, 13)]
    for i, q in enumerate(qpos32):
        header, data = read_csv(out / f"episode_{i}.csv")
        assert header[0] == "t" and header[-2:] == ["left.grasp", "right.grasp"]
        assert header[7] == "left.gripper" and header[14] == "right.gripper"
        np.testing.assert_array_equal(data[:, 0], np.arange(q.shape[0]) / RATE)
        np.testing.assert_array_equal(data[:, 1:15], q)  # float32 values, exactly
        np.testing.assert_array_equal(data[:, 15], grasps[0][i])
        np.testing.assert_array_equal(data[:, 16], grasps[1][i])
        # The grasp closes once per episode and opens once: noise around the threshold does not chatter.
        for g in (data[:, 15], data[:, 16]):
            assert np.count_nonzero(np.diff(g)) == 2


def test_aloha_rate_threshold_and_qpos_only(cli, tmp_path):
    q, _ = aloha_episode(np.random.default_rng(2))
    write_aloha(tmp_path / "ep.hdf5", q, action=False, qvel=False, dtype=np.float64)
    out = tmp_path / "set"
    cli.run("import", "hdf5", tmp_path / "ep.hdf5", "-o", out, "--rate", "25", "--gripper-threshold", "0.2")
    assert json.loads((out / "task.json").read_text())["rate_hz"] == 25
    _, data = read_csv(out / "ep.csv")
    np.testing.assert_array_equal(data[:, 0], np.arange(q.shape[0]) / 25.0)
    np.testing.assert_array_equal(data[:, 1:15], q)
    lo, hi = q[:, 6].min(), q[:, 6].max()
    np.testing.assert_array_equal(data[:, 15], grasp_rule(q[:, 6], 0.2, 0.1 * (hi - lo)))


def jitter_gaussian(n, rng):
    return 1.0 + rng.normal(0, 2e-3, n)


def jitter_quantised(n, rng):
    """A 12-bit reading that flips one step down in 2 % of the samples."""
    return 1.0 - (rng.random(n) < 0.02) / 4096.0


@pytest.mark.parametrize("jitter", [jitter_gaussian, jitter_quantised])
def test_aloha_gripper_that_never_moves_is_open(cli, tmp_path, jitter):
    q, _ = aloha_episode(np.random.default_rng(3))
    q[:, 13] = jitter(q.shape[0], np.random.default_rng(4))  # the right gripper only jitters
    write_aloha(tmp_path / "ep.hdf5", q, dtype=np.float64)
    out = tmp_path / "set"
    cli.run("import", "hdf5", tmp_path / "ep.hdf5", "-o", out)
    _, data = read_csv(out / "ep.csv")
    assert np.all(data[:, 16] == 0) and np.count_nonzero(np.diff(data[:, 15])) == 2


def test_aloha_gripper_that_steps_moves(cli, tmp_path):
    """An ideal gripper (simulation): exactly 1, then 0 from one sample to the next, then 1."""
    q, _ = aloha_episode(np.random.default_rng(8))
    q[:, 6] = 1.0
    q[150:300, 6] = 0.0
    write_aloha(tmp_path / "ep.hdf5", q, dtype=np.float64)
    cli.run("import", "hdf5", tmp_path / "ep.hdf5", "-o", tmp_path / "set")
    _, data = read_csv(tmp_path / "set" / "ep.csv")
    np.testing.assert_array_equal(data[:, 15], 1.0 - q[:, 6])


def panda_gripper(t, close, open_at):
    """robosuite's Panda gripper_qpos: two fingers at +-w/2, w from 0.08 m open to 0.02 m on the object."""
    w = 0.08 - min_jerk(t, close, 0.4, [0.0], [0.06])[:, 0]
    w = np.where(t >= open_at, min_jerk(t, open_at, 0.4, [0.02], [0.08])[:, 0], w)
    return np.stack([w / 2, -w / 2], axis=1)


def write_robomimic(path, demos, robots=2, joints=7):
    """demos: {name: T}; returns {name: [(joint_pos, gripper_qpos) per robot]} as written (float64)."""
    rng = np.random.default_rng(5)
    written = {}
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        data.attrs["total"] = sum(demos.values())
        data.attrs["env_args"] = json.dumps({"env_name": "TwoArmTransport", "env_kwargs": {"control_freq": 20}})
        for name, T in demos.items():
            g = data.create_group(name)
            g.attrs["num_samples"] = T
            t = np.arange(T) / 20.0
            g["actions"] = np.zeros((T, 7 * robots))
            arrays = []
            for r in range(robots):
                q = min_jerk(t, rng.uniform(0.2, 1.0), 1.0, np.zeros(joints), rng.normal(0, 0.5, joints))
                gq = panda_gripper(t, rng.uniform(1.5, 2.0), rng.uniform(3.0, 3.5))
                g[f"obs/robot{r}_joint_pos"] = q
                g[f"obs/robot{r}_gripper_qpos"] = gq
                g[f"obs/robot{r}_eef_pos"] = np.zeros((T, 3))
                arrays.append((q, gq))
            g["obs/object"] = np.zeros((T, 10))
            written[name] = arrays
        f.create_group("mask")["train"] = np.array([b"demo_0"])
    return written


def test_robomimic_two_robots(cli, tmp_path):
    written = write_robomimic(tmp_path / "transport.hdf5", {"demo_0": 90, "demo_1": 80, "demo_10": 85})
    out = tmp_path / "set"
    r = cli.run("import", "hdf5", "--layout", "robomimic", tmp_path / "transport.hdf5", "-o", out)
    assert "imported 3 robomimic episodes" in r.stderr and "2 flows at 20 Hz" in r.stderr
    task = json.loads((out / "task.json").read_text())
    assert task["name"] == "robomimic" and task["rate_hz"] == 20
    assert [f["name"] for f in task["flows"]] == ["robot0", "robot1"]
    assert task["flows"][1] == {
        "name": "robot1",
        "controls": [f"robot1.j{j}" for j in range(7)] + ["robot1.gripper0", "robot1.gripper1"],
        "contacts": ["robot1.grasp"],
    }
    assert task["features"][:9] == [f"robot0.j{j}" for j in range(7)] + ["robot0.gripper0", "robot0.gripper1"]
    assert task["features"][-2:] == ["robot0.grasp", "robot1.grasp"]
    names = sorted(written)
    openings = [[np.abs(written[n][r][1]).mean(axis=1) for n in names] for r in range(2)]
    grasps = [expected_grasp(o) for o in openings]
    for i, name in enumerate(names):
        header, data = read_csv(out / f"transport_{name}.csv")
        assert header[1:] == task["features"]
        T = written[name][0][0].shape[0]
        np.testing.assert_array_equal(data[:, 0], np.arange(T) / 20.0)
        expected = np.hstack([a for robot in written[name] for a in robot])
        np.testing.assert_array_equal(data[:, 1:19], expected)
        for r in range(2):
            np.testing.assert_array_equal(data[:, 19 + r], grasps[r][i])
            assert np.count_nonzero(np.diff(data[:, 19 + r])) == 2


def test_robomimic_single_arm_is_one_flow(cli, tmp_path):
    write_robomimic(tmp_path / "lift.hdf5", {"demo_0": 70, "demo_1": 75}, robots=1)
    out = tmp_path / "set"
    r = cli.run("import", "hdf5", "--layout", "robomimic", tmp_path / "lift.hdf5", "-o", out)
    assert "one robot: no synchronisation points between flows" in r.stderr
    task = json.loads((out / "task.json").read_text())
    assert [f["name"] for f in task["flows"]] == ["robot0"]
    assert sorted(p.name for p in out.glob("*.csv")) == ["lift_demo_0.csv", "lift_demo_1.csv"]


def good_qpos():
    return aloha_episode(np.random.default_rng(6), seconds=2.0)[0]


def write_h5(path, datasets):
    with h5py.File(path, "w") as f:
        for k, v in datasets.items():
            f[k] = v


QPOS = "/observations/qpos"
ERRORS = [
    ("missing dataset", lambda p: write_h5(p, {"observations/qvel": good_qpos()}), [],
     f"{QPOS}: missing: the aloha layout needs the joint positions, a T x 14 dataset (/observations has 'qvel')"),
    ("wrong shape", lambda p: write_h5(p, {QPOS: good_qpos()[:, :12]}), [],
     f"{QPOS}: expected shape T x 14 (left arm joints 0-5, left gripper 6, right arm joints 7-12, right gripper 13), "
     "found 100 x 12"),
    ("one dimension", lambda p: write_h5(p, {QPOS: np.zeros(14)}), [], f"{QPOS}: expected shape T x 14"),
    ("wrong dtype", lambda p: write_h5(p, {QPOS: good_qpos().astype(np.int64)}), [],
     f"{QPOS}: expected 32- or 64-bit floating-point values, found 64-bit integer values"),
    ("strings", lambda p: write_h5(p, {QPOS: np.array([[b"a"] * 14] * 3)}), [],
     f"{QPOS}: expected 32- or 64-bit floating-point values, found 8-bit string values"),
    ("non-finite", lambda p: write_h5(p, {QPOS: np.where(np.arange(14) == 3, np.nan, good_qpos())}), [],
     f"{QPOS}: row 0, column 3 is nan: values must be finite and within +-1e100"),
    ("one sample", lambda p: write_h5(p, {QPOS: good_qpos()[:1]}), [],
     f"{QPOS}: expected shape T x 14 (left arm joints 0-5, left gripper 6, right arm joints 7-12, right gripper 13) "
     "with at least 2 samples, found 1 x 14"),
    ("action length", lambda p: write_h5(p, {QPOS: good_qpos(), "action": good_qpos()[:99]}), [],
     f"/action: expected shape T = 100 x 14 as {QPOS}, found 99 x 14"),
    ("qvel columns", lambda p: write_h5(p, {QPOS: good_qpos(), "observations/qvel": good_qpos()[:, :7]}), [],
     f"/observations/qvel: expected shape T = 100 x 14 as {QPOS}, found 100 x 7"),
    ("a group", lambda p: write_h5(p, {"observations/qpos/x": good_qpos()}), [],
     f"{QPOS}: expected a T x 14 dataset, found a group"),
    ("never written", lambda p: h5py.File(p, "w").create_dataset(QPOS, shape=(10**6, 14), chunks=(1000, 14)), [],
     f"{QPOS}: 1000000 x 14 values declared, none stored (the dataset was never written)"),
    ("larger than the limit", lambda p: h5py.File(p, "w").create_dataset(QPOS, shape=(10**9, 14), chunks=(1000, 14)),
     [], f"{QPOS}: 1000000000 x 14 values, more than the limit of 134217728 (1 GiB of doubles) for a dataset"),
    ("empty file", lambda p: p.write_bytes(b""), [], "is empty, expected an HDF5 file"),
    ("not HDF5", lambda p: p.write_text("t,a\n0,1\n"), [], "not an HDF5 file (no HDF5 signature)"),
    ("truncated HDF5", lambda p: (write_h5(p, {QPOS: good_qpos()}), p.write_bytes(p.read_bytes()[:900])), [],
     "cannot"),
    ("robomimic layout of an ALOHA file", lambda p: write_h5(p, {QPOS: good_qpos()}), ["--layout", "robomimic"],
     "/data: missing: the robomimic layout needs the group of demonstrations, data/demo_0, data/demo_1, ... "
     "(the file's root has 'observations')"),
    ("robomimic without gripper",
     lambda p: write_h5(p, {"data/demo_0/obs/robot0_joint_pos": np.zeros((5, 7))}), ["--layout", "robomimic"],
     "/data/demo_0/obs/robot0_gripper_qpos: missing: the robomimic layout needs each robot's gripper joint "
     "positions, T x G (/data/demo_0/obs has 'robot0_joint_pos')"),
    ("robomimic joints differ",
     lambda p: write_h5(p, {"data/demo_0/obs/robot0_joint_pos": np.zeros((5, 7)),
                            "data/demo_0/obs/robot0_gripper_qpos": np.zeros((5, 2)),
                            "data/demo_1/obs/robot0_joint_pos": np.zeros((5, 6)),
                            "data/demo_1/obs/robot0_gripper_qpos": np.zeros((5, 2))}), ["--layout", "robomimic"],
     "/data/demo_1/obs/robot0_joint_pos: expected shape T x 7 (as "),
    ("robomimic no demos", lambda p: write_h5(p, {"data/x": np.zeros(3)}), ["--layout", "robomimic"],
     "/data: no demonstrations (groups demo_0, demo_1, ...)"),
]


@pytest.mark.parametrize("name,make,options,message", ERRORS, ids=[e[0] for e in ERRORS])
def test_errors_name_file_and_dataset(cli, tmp_path, name, make, options, message):
    path = tmp_path / "episode_3.hdf5"
    make(path)
    out = tmp_path / "set"
    error = cli.error("import", "hdf5", path, "-o", out, *options)
    assert error.startswith(f"{path}: {message}"), error
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["episode_3.hdf5"]  # no temporary left behind


def test_file_that_crashes_libhdf5_is_bad_input(cli, tmp_path):
    """libhdf5 1.10.8 reads NULL inside H5Gget_info on this file (found by fuzz_import_hdf5): the
    import reads every file in a child process, so it is exit 2 naming the file, not a crash."""
    malformed = pathlib.Path(__file__).resolve().parents[2] / "tests/segment/hdf5/malformed_group_btree.hdf5"
    out = tmp_path / "set"
    error = cli.error("import", "hdf5", "--layout", "robomimic", malformed, "-o", out)
    assert error.startswith(f"{malformed}: "), error
    assert not out.exists()


def test_error_in_one_file_writes_nothing(cli, tmp_path):
    write_aloha(tmp_path / "episode_0.hdf5", good_qpos())
    write_h5(tmp_path / "episode_1.hdf5", {QPOS: good_qpos()[:, :13]})
    out = tmp_path / "set"
    error = cli.error("import", "hdf5", tmp_path / "episode_0.hdf5", tmp_path / "episode_1.hdf5", "-o", out)
    assert error.startswith(f"{tmp_path / 'episode_1.hdf5'}: {QPOS}: expected shape T x 14")
    assert not out.exists()


def test_fifo_and_folder_are_refused(cli, tmp_path):
    import os

    os.mkfifo(tmp_path / "pipe.hdf5")
    assert cli.error("import", "hdf5", tmp_path / "pipe.hdf5", "-o", tmp_path / "a") == (
        f"{tmp_path / 'pipe.hdf5'}: is a FIFO, expected a regular file")
    (tmp_path / "dir.hdf5").mkdir()
    assert cli.error("import", "hdf5", tmp_path / "dir.hdf5", "-o", tmp_path / "a") == (
        f"{tmp_path / 'dir.hdf5'}: is a folder, expected a file")


def test_aloha_grippers_closing_together_are_a_synchronisation_point(cli, tmp_path):
    """The issue's "done when": six ALOHA episodes (the arms reach and place on their own, the two
    grippers close together, with jitter between episodes) -> import -> segment -> sync-points:
    a synchronisation point pairs a left and a right transition at the grippers' closing in every
    episode; learn accepts the set."""
    rng = np.random.default_rng(7)
    closes = {}
    files = []
    for i in range(6):
        q, c = aloha_episode(rng)
        files.append(tmp_path / f"episode_{i}.hdf5")
        write_aloha(files[-1], q)
        closes[f"episode_{i}.csv"] = c
    imported, segmented = tmp_path / "imported", tmp_path / "segmented"
    cli.run("import", "hdf5", *files, "-o", imported)
    cli.run("segment", imported, "-o", segmented)
    sp = cli.json("sync-points", segmented)
    assert sp["flows"] == ["left", "right"] and sp["demonstrations"] == 6

    def at_closing(point):
        """Both transitions of every occurrence at the grippers' closing: the Segmenter cuts at the
        onset of the gripper's own movement (it is one of the flow's controls), the arm still; its
        smoothed speed finds the onset of a minimum-jerk closing up to 0.15 s early."""
        if {point["a"]["flow"], point["b"]["flow"]} != {"left", "right"} or len(point["occurrences"]) != 6:
            return False
        for occ in point["occurrences"]:
            c = closes[occ["demo"]]
            if not all(min(c) - 0.2 <= occ[k] <= max(c) + 0.15 for k in ("a", "b")):
                return False
        return True

    # The closing is the one synchronisation point: the reaches, lifts, places and openings, each
    # arm on its own timing, are none.
    assert len(sp["sync_points"]) == 1 and at_closing(sp["sync_points"][0]), json.dumps(sp["sync_points"], indent=1)
    model = tmp_path / "model.json"
    cli.run("learn", segmented, "-o", model)
    m = json.loads(model.read_text())
    assert m["sync_groups"], "the learned model has no sync group"
    assert math.isfinite(m["flows"][0]["transitions"][0]["mean_time"])
