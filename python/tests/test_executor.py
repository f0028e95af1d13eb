"""Executor: the same replay decisions as `seqsync replay`, the C++ step's statuses, bad input."""
import numpy as np
import pytest

import seqsync


def replay(model, demo, start=None):
    """`seqsync replay --json` computed with the Python Executor."""
    starts = {f: demo.t[0] + (start or {}).get(f, 0.0) for f in model.flows}
    ex = seqsync.Executor(model, start_times=starts)
    flows = {f: [] for f in model.flows}
    events = []
    stalled = {}
    for t, x in zip(demo.t, demo.F):
        mps, statuses = ex.step(float(t), x)
        assert ex.result == "ok"
        for f, switched in ex.switched.items():
            if switched:
                flows[f].append({"mp": mps[f], "start": float(t)})
        for f, status in statuses.items():
            if status == "stalled" and f not in stalled:
                stalled[f] = {"at": float(t), "since": flows[f][-1]["start"]}
        for g in ex.fired_groups:
            events.append({"group": g, "time": float(t), "transitions": [m.to_dict() for m in model.sync_groups[g]]})
    return {"flows": flows, "sync_events": events, "stalled": stalled}


@pytest.mark.parametrize("approach", ["sync", "implicit", "hierarchical", "combination"])
def test_replay_decisions_match_the_cli(cli, box_dir, tmp_path, approach):
    model_file = tmp_path / "m.json"
    cli.run("learn", box_dir, "-o", model_file, "--approach", approach)
    model = seqsync.Model.load(model_file)
    demos = seqsync.DemoSet.load(box_dir)
    for k in (0, 5):
        for start in (None, {"schunk": 0.5}, {"wam": 1.25}):
            args = [f"--start={f}={s}" for f, s in (start or {}).items()]
            expected = cli.json("replay", model_file, box_dir / demos[k].name, *args)
            assert replay(model, demos[k], start) == expected


def test_sync_events_fire_for_the_thesis_groups(box_model_file, box_dir):
    r = replay(seqsync.Model.load(box_model_file), seqsync.DemoSet.load(box_dir)[0])
    assert [e["group"] for e in r["sync_events"]] == [0, 1, 2]
    assert [m["mp"] for m in r["flows"]["wam"]] == ["Init", "Push", "Lift", "MoveLeft", "LetGo"]


def test_step_indices_agree_with_step(box_model_file, box_dir):
    model = seqsync.Model.load(box_model_file)
    demo = seqsync.DemoSet.load(box_dir)[1]
    a, b = seqsync.Executor(model), seqsync.Executor(model)
    nodes = np.empty(2, dtype=np.int64)
    for t, x in zip(demo.t, demo.F):
        mps, _ = a.step(float(t), x)
        assert seqsync.STEP_RESULTS[b.step_indices(float(t), x, nodes)] == "ok"
        assert [model.mps[f][n] if n >= 0 else None for f, n in zip(model.flows, nodes)] == list(mps.values())


def test_non_finite_sample_is_rejected_and_the_mps_held(box_model_file, box_dir):
    model = seqsync.Model.load(box_model_file)
    demo = seqsync.DemoSet.load(box_dir)[0]
    ex, ref = seqsync.Executor(model), seqsync.Executor(model)
    for i in range(200):
        before, _ = ex.step(float(demo.t[i]), demo.F[i])
        ref.step(float(demo.t[i]), demo.F[i])
    for bad in (np.nan, np.inf, -np.inf):
        x = demo.F[200].copy()
        x[4] = bad
        mps, statuses = ex.step(float(demo.t[200]), x)
        assert ex.result == "input_rejected"
        assert mps == before and set(statuses.values()) == {"rejected"}
    mps, _ = ex.step(float("nan"), demo.F[200])
    assert ex.result == "input_rejected" and mps == before
    # After the rejected ticks the executor goes on exactly as one that never saw them.
    for i in range(200, demo.num_samples):
        assert ex.step(float(demo.t[i]), demo.F[i]) == ref.step(float(demo.t[i]), demo.F[i])


def test_time_not_increasing_changes_nothing(box_model_file, box_dir):
    ex = seqsync.Executor(seqsync.Model.load(box_model_file))
    demo = seqsync.DemoSet.load(box_dir)[0]
    first = ex.step(1.0, demo.F[0])
    assert ex.step(1.0, demo.F[1]) == first and ex.result == "time_not_increasing"
    assert ex.step(0.5, demo.F[1]) == first and ex.result == "time_not_increasing"


def test_strided_features_give_the_same_decisions(box_model_file, box_dir):
    model = seqsync.Model.load(box_model_file)
    demo = seqsync.DemoSet.load(box_dir)[3]
    fortran = np.asfortranarray(demo.F)  # each row is now strided
    wide = np.zeros((demo.F.shape[0], 2 * demo.F.shape[1]))
    wide[:, 1::2] = demo.F
    a, b, c = seqsync.Executor(model), seqsync.Executor(model), seqsync.Executor(model)
    for i, t in enumerate(demo.t):
        assert not fortran[i].flags.c_contiguous
        r = a.step(float(t), demo.F[i])
        assert b.step(float(t), fortran[i]) == r
        assert c.step(float(t), wide[i, 1::2]) == r


@pytest.mark.parametrize(
    "features, error, message",
    [
        (np.zeros(10), ValueError, "features must have shape (11,) (the model's features), got (10,)"),
        (np.zeros((1, 11)), ValueError, "got (1, 11)"),
        (np.zeros(11, dtype=np.float16), TypeError, "float64 or float32 array, got dtype float16"),
        (np.zeros(11, dtype=np.int64), TypeError, "got dtype int64"),
        (np.zeros(11, dtype=np.complex128), TypeError, "got dtype complex128"),
        ([0.0] * 11, TypeError, "got list"),
        (None, TypeError, "got NoneType"),
        (np.float64(0.0), TypeError, "got float64"),
    ],
)
def test_wrong_shape_or_dtype_raises(box_model_file, features, error, message):
    ex = seqsync.Executor(seqsync.Model.load(box_model_file))
    with pytest.raises(error) as e:
        ex.step(0.0, features)
    assert message in str(e.value)
    with pytest.raises(error):
        ex.step_indices(0.0, features, np.zeros(2, dtype=np.int64))
    ex.step(0.0, np.zeros(11))  # nothing was stepped by the failed calls
    assert ex.result == "ok"


def test_bad_step_indices_output_and_start_times(box_model_file):
    model = seqsync.Model.load(box_model_file)
    ex = seqsync.Executor(model)
    with pytest.raises(TypeError, match="int64"):
        ex.step_indices(0.0, np.zeros(11), np.zeros(2, dtype=np.int32))
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        ex.step_indices(0.0, np.zeros(11), np.zeros(3, dtype=np.int64))
    frozen = np.zeros(2, dtype=np.int64)
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        ex.step_indices(0.0, np.zeros(11), frozen)
    with pytest.raises(seqsync.InputError) as e:
        ex.reset({"nobody": 1.0})
    assert str(e.value) == "start_times: unknown flow 'nobody' (flows: wam, schunk)"
    with pytest.raises(seqsync.InputError, match="not a finite number"):
        ex.reset([0.0, float("nan")])
    with pytest.raises(seqsync.InputError) as e:
        ex.reset([0.0, 1.0, 2.0])
    assert str(e.value) == ("start_times: 3 values for 2 flows (wam, schunk): give one per flow, "
                            "or a dict flow -> seconds")


def test_start_times_are_one_non_negative_time_per_flow(box_model_file):
    # Issue 16: [0.0] for two flows was padded with a silent 0 (three values raised), and
    # {"schunk": -1.0} was accepted where the CLI's --start refuses it.
    model = seqsync.Model.load(box_model_file)
    with pytest.raises(seqsync.InputError) as e:
        seqsync.Executor(model, start_times=[0.0])
    assert str(e.value) == ("start_times: 1 value for 2 flows (wam, schunk): give one per flow, "
                            "or a dict flow -> seconds")
    with pytest.raises(seqsync.ConfigError) as e:
        seqsync.Executor(model, start_times={"schunk": -1.0})
    assert str(e.value) == "start_times: flow 'schunk': '-1' is not a non-negative number of seconds"
    ex = seqsync.Executor(model, start_times={"schunk": 0.5})  # a dict names only the flows it delays
    _, statuses = ex.step(0.0, np.zeros(len(model.task.features)))
    assert statuses == {"wam": "running", "schunk": "not_started"}


def test_a_mistyped_keyword_argument_is_named(box_model_file):
    # Issue 16: a mistyped keyword dumped pybind11's whole list of signatures.
    model = seqsync.Model.load(box_model_file)
    with pytest.raises(TypeError) as e:
        seqsync.Executor(model, start_time=[0.0, 0.5])
    assert str(e.value) == ("Executor(): no keyword argument 'start_time' (did you mean 'start_times'?); "
                            "its arguments: model, start_times")
    with pytest.raises(TypeError) as e:
        seqsync.Model.load(box_model_file, pth="x")
    assert "no keyword argument 'pth'" in str(e.value) and "incompatible" not in str(e.value)
    with pytest.raises(TypeError, match="incompatible constructor arguments"):  # a wrong type: pybind11's own
        seqsync.Executor("not a model")


def test_float32_features_step_as_their_float64_values(box_model_file, box_dir):
    # Issue 16: float32 arrays (ROS, torch) raised TypeError. Widening is exact, so a float32 run
    # decides exactly as the float64 run of the same (float32-representable) values.
    model = seqsync.Model.load(box_model_file)
    demo = seqsync.DemoSet.load(box_dir).demos[0]
    F32 = np.asarray(demo.F, dtype=np.float32)
    a, b = seqsync.Executor(model), seqsync.Executor(model)
    for i, t in enumerate(demo.t):
        assert a.step(float(t), F32[i]) == b.step(float(t), F32[i].astype(np.float64))
        assert a.result == b.result
    with pytest.raises(TypeError, match="astype"):
        a.step(1e6, np.zeros(len(model.task.features), dtype=np.int64))


def test_reset_delays_a_flow(box_model_file, box_dir):
    ex = seqsync.Executor(seqsync.Model.load(box_model_file))
    ex.reset([0.0, 0.5])
    demo = seqsync.DemoSet.load(box_dir)[0]
    statuses = [ex.step(float(t), x)[1]["schunk"] for t, x in zip(demo.t[:30], demo.F[:30])]
    first_running = statuses.index("running")
    assert set(statuses[:first_running]) == {"not_started"} and demo.t[first_running] >= 0.5 > demo.t[first_running - 1]


def test_steps_keep_no_memory(box_model_file, box_dir):
    # tracemalloc sees every allocation of Python objects; a reference leaked by the bindings (an
    # MP name, a status, a dict) would show as memory kept after the loop, growing with its length.
    # (The C++ step allocates nothing: its own test. step's dicts and tuple come from CPython's free
    # lists, so the peak does not show them either.)
    import gc
    import tracemalloc

    model = seqsync.Model.load(box_model_file)
    demos = seqsync.DemoSet.load(box_dir)
    ex = seqsync.Executor(model, start_times=[0.0, 0.5])
    nodes = np.empty(2, dtype=np.int64)
    ts = [float(t) for d in demos for t in d.t - d.t[0]]
    rows = [d.F[i] for d in demos for i in range(d.num_samples)]
    resets = {k for k, t in enumerate(ts) if t == 0.0}

    def kept(form):
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        for k, (t, x) in enumerate(zip(ts, rows)):
            if k in resets:
                ex.reset([0.0, 0.5])
            if form == "step":
                ex.step(t, x)
            else:
                ex.step_indices(t, x, nodes)
        current, peak = tracemalloc.get_traced_memory()
        return current - before, peak - before

    gc.disable()
    tracemalloc.start()
    try:
        kept("step")  # warm up
        for form in ("step", "step_indices"):
            assert kept(form)[0] <= 64, form  # the loop's last index (an int object) stays alive
            assert kept(form)[1] < 2048, form
    finally:
        tracemalloc.stop()
        gc.enable()


@pytest.mark.soak
def test_soak_ten_thousand_steps_per_second(box_model_file, box_dir):
    # Issue 15: 10,000 steps per second, paced, for SEQSYNC_SOAK_SECONDS (default 60) of wall time,
    # with random finite, NaN, infinite and out-of-range inputs, times that do not increase and
    # resets: Python objects kept and resident memory stay flat, every result is a documented one.
    import os
    import time
    import tracemalloc

    seconds = float(os.environ.get("SEQSYNC_SOAK_SECONDS", "60"))
    model = seqsync.Model.load(box_model_file)
    demo = seqsync.DemoSet.load(box_dir)[0]
    ex = seqsync.Executor(model, start_times=[0.0, 0.5])
    nodes = np.empty(2, dtype=np.int64)
    rng = np.random.default_rng(15)
    n, d = demo.F.shape
    rows = demo.F[np.arange(10000) % n] + rng.normal(0.0, 0.005, (10000, d))
    u = rng.random(10000)
    cols = rng.integers(0, d, 10000)
    rows[u < 0.05, cols[u < 0.05]] = np.nan
    rows[(u >= 0.05) & (u < 0.08), cols[(u >= 0.05) & (u < 0.08)]] = np.inf
    far = (u >= 0.08) & (u < 0.15)
    rows[far, cols[far]] = rng.uniform(-1e6, 1e6, far.sum())
    batch = [rows[k] for k in range(10000)]  # made once: the loop creates no arrays
    stale = u > 0.99

    def rss_kib():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGESIZE") // 1024

    counts = {name: 0 for name in seqsync.STEP_RESULTS}
    start = time.monotonic()
    t = 0.0
    kept_start = rss_start = None
    for second in range(int(np.ceil(seconds))):
        if second == 1:
            tracemalloc.start()
            kept_start, rss_start = tracemalloc.get_traced_memory()[0], rss_kib()
        for k in range(10000):
            if k % n == 0 and u[k] > 0.5:
                ex.reset([0.0, 0.5])
                t = 0.0
            when = t if stale[k] else t + 0.02
            result = seqsync.STEP_RESULTS[ex.step_indices(when, batch[k], nodes)]
            counts[result] += 1
            if result != "time_not_increasing":
                t = when
        time.sleep(max(0.0, start + second + 1 - time.monotonic()))
    kept = tracemalloc.get_traced_memory()[0] - kept_start
    tracemalloc.stop()
    assert kept < 64 * 1024, f"{kept} bytes of Python objects kept"
    assert rss_kib() - rss_start < 2048, "resident memory grew by more than 2 MiB"
    assert counts["ok"] > 0 and counts["input_rejected"] > 0 and counts["time_not_increasing"] > 0
    assert counts["wrong_size"] == 0
    assert sum(counts.values()) == 10000 * int(np.ceil(seconds))
    assert time.monotonic() - start < np.ceil(seconds) + 5.0, "fewer than 10,000 steps per second"


def test_hostile_steps_raise_only_documented_errors(box_model_file):
    # Issue 15: the Executor fed seeded random hostile input (start times of every form, feature
    # arrays of wrong shapes and dtypes, non-finite and huge values, times going back) raises only
    # TypeError or ValueError, and every step it takes returns a documented result and statuses.
    rng = np.random.default_rng(15)
    model = seqsync.Model.load(box_model_file)
    d = len(model.task.features)
    starts_pool = [None, [0.0, 0.5], [0.0], [0.0, 0.5, 1.0], {"schunk": 1.0}, {"schunk": -1.0}, {"nobody": 1.0}, {"wam": -1.0},
                   {"wam": float("nan")}, [float("inf"), 0.0], "0.5", [0.0, "x"]]
    for trial in range(60):
        try:
            ex = seqsync.Executor(model, start_times=starts_pool[int(rng.integers(0, len(starts_pool)))])
        except (seqsync.InputError, seqsync.ConfigError, TypeError, ValueError):
            continue
        t = 0.0
        for k in range(200):
            shapes = [(d + 1,), (d, 1), (0,)]
            shape = (d,) if rng.random() < 0.9 else shapes[int(rng.integers(0, 3))]
            dtype = "float64" if rng.random() < 0.9 else ["float32", "int64"][int(rng.integers(0, 2))]
            x = rng.normal(0.3, 0.3, shape).astype(dtype)
            if dtype == "float64" and x.size and rng.random() < 0.2:
                x.flat[int(rng.integers(0, x.size))] = rng.choice([np.nan, np.inf, -np.inf, 1e300])
            t += float(rng.choice([0.02, 0.02, 0.02, 0.0, -0.05, np.nan]))
            try:
                mps, statuses = ex.step(t, x)
            except (TypeError, ValueError):
                continue
            assert ex.result in seqsync.STEP_RESULTS
            assert set(statuses.values()) <= set(seqsync.FLOW_STATUSES)
            for f, mp in mps.items():
                assert mp is None or mp in model.mps[f]


def test_start_times_of_the_wrong_type_are_type_errors(box_model_file):
    # Found by the hostile-steps test: a string was read as a sequence of characters ("more values
    # (3) than flows"), a non-number entry ended in pybind11's "Unable to cast" RuntimeError.
    model = seqsync.Model.load(box_model_file)
    for bad, message in [("0.5", "expected a dict flow -> seconds or a sequence of seconds per flow, got str"),
                         ([0.0, "x"], "flow 'schunk': expected a number of seconds, got str"),
                         ({"wam": None}, "flow 'wam': expected a number of seconds, got NoneType"),
                         ({1: 0.5}, "flow names must be str, got int")]:
        with pytest.raises(TypeError) as e:
            seqsync.Executor(model, start_times=bad)
        assert str(e.value) == "start_times: " + message
