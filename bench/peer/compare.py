#!/usr/bin/python3
"""seqsync against its Python peer (bench/peer/peer.py), on the same generated data, in one run.

    /usr/bin/python3 bench/peer/compare.py [--seqsync PATH] [--demos N] [--heldout N] [--repeats N]
                                          [--workdir DIR] [--sweep 5,10,20,50] [--json]

1. generates a training set (`seqsync generate --task box --demos N --rate 100 --seed 1`) and a
   held-out set (`--seed 1001`);
2. times end-to-end learning, each as a whole process (reading the files included):
   `seqsync learn --approach sync --classifier svm --threads 2` against `peer.py learn`; the peer's
   time after its imports (numpy, scikit-learn) is reported too; median of --repeats runs, the two
   programs interleaved so machine load hits both alike;
3. per-tick decision time: `seqsync replay --json --timing` (each executor step) against the peer's
   `Executor.step` (time.perf_counter_ns around each tick, both flows' decisions), per held-out
   demonstration; p50 and p99 are the medians over demonstrations of each one's p50 and p99, the mean
   is over all ticks;
4. agreement on the held-out demonstrations: the fraction of (sample, flow) where the active MP
   (from the replay's switch events) equals the demonstrated label, for each, and with each other.
"""
import argparse
import csv
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PEER = os.path.join(HERE, "peer.py")

TARGET_LEARN = 20.0     # peer time / seqsync time, whole processes, at least (issue 17; was 3)
TARGET_LEARN_AFTER_IMPORTS = 3.0  # the same after the peer's imports (informative)
TARGET_TICK = 20.0      # peer per-tick / seqsync per-tick (p50), at least


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"compare: failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r


def timed(cmd):
    t0 = time.perf_counter()
    r = run(cmd)
    return time.perf_counter() - t0, r


def generate(seqsync, out, demos, seed):
    run([seqsync, "generate", out, "--task", "box", "--demos", str(demos), "--rate", "100",
         "--seed", str(seed)])


def learn_seqsync(seqsync, data, model, threads=2):
    return timed([seqsync, "learn", data, "-o", model, "--approach", "sync", "--classifier", "svm",
                  "--threads", str(threads), "--force"])[0]


def learn_peer(python, data, model, peer_args):
    wall, r = timed([python, PEER, "learn", data, "-o", model] + peer_args)
    line = next(l for l in r.stderr.splitlines() if l.startswith("peer-timing: "))
    inner = json.loads(line[len("peer-timing: "):])
    return wall, inner


def read_labels(path):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = {h[len("label:"):]: i for i, h in enumerate(header) if h.startswith("label:")}
        ti = header.index("t")
        t, labels = [], {k: [] for k in cols}
        for row in rows:
            if not row:
                continue
            t.append(float(row[ti]))
            for k, i in cols.items():
                labels[k].append(row[i])
    return t, labels


def active_from_events(events, t):
    """The active MP at every sample time from switch events [{"mp", "start"}] (sorted by start);
    before the first event, the first event's MP (the flow's initial node)."""
    out, k = [], 0
    for ti in t:
        while k + 1 < len(events) and events[k + 1]["start"] <= ti:
            k += 1
        out.append(events[k]["mp"] if events else None)
    return out


def agreement(a, b):
    """Fraction of (sample, flow) with equal MPs; a, b: {flow: [mp per sample]}."""
    hits = total = 0
    for flow in a:
        hits += sum(x == y for x, y in zip(a[flow], b[flow]))
        total += len(a[flow])
    return hits / total


def tick_stats(per_demo):
    """per_demo: [{"steps", "p50_us", "p99_us", "mean_us"}] -> one summary, aggregated alike for both."""
    steps = sum(d["steps"] for d in per_demo)
    return {"steps": steps,
            "p50_us": statistics.median(d["p50_us"] for d in per_demo),
            "p99_us": statistics.median(d["p99_us"] for d in per_demo),
            "mean_us": sum(d["mean_us"] * d["steps"] for d in per_demo) / steps}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seqsync", default=os.path.join(ROOT, "build", "seqsync"))
    ap.add_argument("--python", default="/usr/bin/python3", help="interpreter for the peer (Debian's, with sklearn)")
    ap.add_argument("--demos", type=int, default=20, help="training demonstrations")
    ap.add_argument("--heldout", type=int, default=10, help="held-out demonstrations")
    ap.add_argument("--train-seed", type=int, default=1, help="seed of the training set")
    ap.add_argument("--heldout-seed", type=int, default=1001, help="seed of the held-out set")
    ap.add_argument("--repeats", type=int, default=5, help="learning runs of each; the median counts")
    ap.add_argument("--workdir", help="keep the data and models here (default: a temporary folder, removed)")
    ap.add_argument("--sweep", help="also learning times over these demonstration counts, e.g. 5,10,20,50")
    ap.add_argument("--sweep-repeats", type=int, default=1)
    ap.add_argument("--peer-args", default="", help="extra arguments for peer.py learn, e.g. '--n-jobs 2 --parallel grid'")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of the tables")
    args = ap.parse_args()
    seqsync = os.path.abspath(args.seqsync)
    if not os.access(seqsync, os.X_OK):
        sys.exit(f"compare: no seqsync executable at {seqsync} (build it, or pass --seqsync)")
    peer_args = args.peer_args.split()

    work = args.workdir or tempfile.mkdtemp(prefix="seqsync-peer-")
    os.makedirs(work, exist_ok=True)
    try:
        result = compare(seqsync, args, peer_args, work)
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print_tables(result)


def compare(seqsync, args, peer_args, work):
    def path(*p):
        return os.path.join(work, *p)

    for sub in ("train", "heldout"):
        if os.path.exists(path(sub)):
            shutil.rmtree(path(sub))
    generate(seqsync, path("train"), args.demos, args.train_seed)
    generate(seqsync, path("heldout"), args.heldout, args.heldout_seed)

    # Learning: whole processes, interleaved.
    s_times, s1_times, p_times, p_inner = [], [], [], []
    for _ in range(args.repeats):
        s_times.append(learn_seqsync(seqsync, path("train"), path("seqsync.json")))
        s1_times.append(learn_seqsync(seqsync, path("train"), path("seqsync-1.json"), threads=1))
        wall, inner = learn_peer(args.python, path("train"), path("peer.pkl"), peer_args)
        p_times.append(wall)
        p_inner.append(inner)
    bare = [timed([args.python, "-c", "pass"])[0] for _ in range(3)]
    learn = {
        "seqsync_s": statistics.median(s_times),
        "seqsync_1thread_s": statistics.median(s1_times),
        "peer_s": statistics.median(p_times),
        "peer_after_imports_s": statistics.median(i["after_imports_s"] for i in p_inner),
        "peer_imports_s": statistics.median(i["imports_s"] for i in p_inner),
        "peer_load_s": statistics.median(i["load_s"] for i in p_inner),
        "peer_train_s": statistics.median(i["learn_s"] for i in p_inner),
        "python_startup_s": statistics.median(bare),
        "runs": {"seqsync": s_times, "seqsync_1thread": s1_times, "peer": p_times},
    }
    learn["ratio"] = learn["peer_s"] / learn["seqsync_s"]
    learn["ratio_after_imports"] = learn["peer_after_imports_s"] / learn["seqsync_s"]

    # Replays of the held-out set.
    csvs = sorted(os.path.join(path("heldout"), f) for f in os.listdir(path("heldout")) if f.endswith(".csv"))
    s_tick, s_active = [], []
    for c in csvs:
        out = json.loads(run([seqsync, "replay", path("seqsync.json"), c, "--json", "--timing"]).stdout)
        s_active.append(out["flows"])
        if "timing" in out:
            s_tick.append(out["timing"])
    p_out = json.loads(run([args.python, PEER, "replay", path("peer.pkl"), *csvs, "--json", "--samples"]).stdout)
    p_tick = [r["timing"] for r in p_out["replays"]]

    per_demo = []
    for c, s_events, p_rep in zip(csvs, s_active, p_out["replays"]):
        t, labels = read_labels(c)
        s_act = {f: active_from_events(s_events[f], t) for f in labels}
        p_act = {f: active_from_events(p_rep["flows"][f], t) for f in labels}
        assert p_act == {f: p_rep["active"][f] for f in labels}, "peer events and per-sample MPs differ"
        per_demo.append({"csv": os.path.basename(c), "samples": len(t),
                         "seqsync": agreement(s_act, labels), "peer": agreement(p_act, labels),
                         "mutual": agreement(s_act, p_act),
                         "seqsync_by_flow": {f: agreement({f: s_act[f]}, {f: labels[f]}) for f in labels},
                         "peer_by_flow": {f: agreement({f: p_act[f]}, {f: labels[f]}) for f in labels}})
    agree = {k: statistics.mean(d[k] for d in per_demo) for k in ("seqsync", "peer", "mutual")}
    agree["min_seqsync"] = min(d["seqsync"] for d in per_demo)
    agree["min_peer"] = min(d["peer"] for d in per_demo)
    agree["difference"] = agree["seqsync"] - agree["peer"]
    agree["per_demo"] = per_demo

    tick = {"peer": tick_stats(p_tick), "peer_pooled": p_out["timing"]}
    if s_tick:
        tick["seqsync"] = tick_stats(s_tick)
        for k in ("p50_us", "p99_us", "mean_us"):
            tick["ratio_" + k[:-3]] = tick["peer"][k] / tick["seqsync"][k]
    else:
        tick["seqsync"] = None  # this seqsync has no `replay --timing`

    targets = {
        "learn": {"target": f">= {TARGET_LEARN:g}x", "value": learn["ratio"], "pass": learn["ratio"] >= TARGET_LEARN},
        "learn_after_imports": {"target": f">= {TARGET_LEARN_AFTER_IMPORTS:g}x (informative)",
                                "value": learn["ratio_after_imports"],
                                "pass": learn["ratio_after_imports"] >= TARGET_LEARN_AFTER_IMPORTS},
        "tick_p50": {"target": f">= {TARGET_TICK:g}x", "value": tick.get("ratio_p50"),
                     "pass": tick.get("ratio_p50") is not None and tick["ratio_p50"] >= TARGET_TICK},
        "agreement": {"target": ">= peer", "value": agree["difference"], "pass": agree["difference"] >= 0.0},
    }

    sweep = []
    if args.sweep:
        for n in [int(x) for x in args.sweep.split(",")]:
            d = path(f"sweep-{n}")
            if os.path.exists(d):
                shutil.rmtree(d)
            generate(seqsync, d, n, args.train_seed)
            st, pt, pi = [], [], []
            for _ in range(args.sweep_repeats):
                st.append(learn_seqsync(seqsync, d, path("sweep.json")))
                w, inner = learn_peer(args.python, d, path("sweep.pkl"), peer_args)
                pt.append(w)
                pi.append(inner["after_imports_s"])
            row = {"demos": n, "seqsync_s": statistics.median(st), "peer_s": statistics.median(pt),
                   "peer_after_imports_s": statistics.median(pi)}
            row["ratio"] = row["peer_s"] / row["seqsync_s"]
            row["ratio_after_imports"] = row["peer_after_imports_s"] / row["seqsync_s"]
            sweep.append(row)

    import numpy
    import sklearn  # versions, for the record (compare.py runs under Debian's python too)
    env = {"seqsync": seqsync, "seqsync_version": run([seqsync, "--version"]).stdout.strip(),
           "python": args.python, "sklearn": sklearn.__version__, "numpy": numpy.__version__,
           "cpus": os.cpu_count(), "load_average": os.getloadavg(), "machine": platform.machine(),
           "demos": args.demos, "heldout": args.heldout,
           "train_seed": args.train_seed, "heldout_seed": args.heldout_seed, "repeats": args.repeats, "peer_args": peer_args}
    return {"environment": env, "learn": learn, "tick": tick, "agreement": agree, "targets": targets,
            "sweep": sweep}


def print_tables(r):
    e, L, T, A = r["environment"], r["learn"], r["tick"], r["agreement"]
    print(f"seqsync vs Python peer: {e['demos']} training / {e['heldout']} held-out box demonstrations, "
          f"{e['cpus']} CPUs, load {e['load_average'][0]:.2f}; scikit-learn {e['sklearn']}, numpy {e['numpy']}; "
          f"{e['seqsync_version']}")
    print()
    print(f"learning (whole process, median of {e['repeats']})      seconds")
    print(f"  seqsync learn --threads 2                    {L['seqsync_s']:8.3f}")
    print(f"  seqsync learn --threads 1 (informative)      {L['seqsync_1thread_s']:8.3f}")
    print(f"  peer.py learn                                {L['peer_s']:8.3f}   ratio {L['ratio']:.1f}x")
    print(f"    of which after imports                     {L['peer_after_imports_s']:8.3f}   ratio "
          f"{L['ratio_after_imports']:.1f}x")
    print(f"      reading the CSVs                         {L['peer_load_s']:8.3f}")
    print(f"      graphs, SPs, data, grid search           {L['peer_train_s']:8.3f}")
    print(f"    imports (numpy, scikit-learn)              {L['peer_imports_s']:8.3f}")
    print(f"    bare interpreter start-up (python -c pass) {L['python_startup_s']:8.3f}")
    print()
    print("per-tick decision (us)          p50       p99      mean    ticks")
    for name, key in (("seqsync executor step", "seqsync"), ("peer Executor.step", "peer")):
        s = T[key]
        if s is None:
            print(f"  {name:24s}   (no replay --timing in this seqsync)")
        else:
            print(f"  {name:24s} {s['p50_us']:8.3f}  {s['p99_us']:8.3f}  {s['mean_us']:8.3f}  {s['steps']:7d}")
    if T.get("ratio_p50"):
        print(f"  ratio (peer / seqsync)   {T['ratio_p50']:8.1f}x {T['ratio_p99']:8.1f}x {T['ratio_mean']:8.1f}x")
    print()
    print("agreement with the demonstrated labels (held-out)   seqsync    peer   seqsync~peer")
    for d in A["per_demo"]:
        print(f"  {d['csv']:20s} {d['samples']:6d} samples           {d['seqsync']:.4f}  {d['peer']:.4f}   {d['mutual']:.4f}")
    print(f"  mean                                             {A['seqsync']:.4f}  {A['peer']:.4f}   {A['mutual']:.4f}")
    print(f"  difference seqsync - peer: {A['difference']:+.4f}")
    if r["sweep"]:
        print()
        print("learning time over the number of demonstrations (s)")
        print("  demos   seqsync      peer  ratio   peer after imports  ratio")
        for s in r["sweep"]:
            print(f"  {s['demos']:5d}  {s['seqsync_s']:8.3f}  {s['peer_s']:8.3f}  {s['ratio']:5.1f}x  "
                  f"{s['peer_after_imports_s']:8.3f}            {s['ratio_after_imports']:5.1f}x")
    print()
    print("targets")
    for name, t in r["targets"].items():
        v = t["value"]
        vs = "n/a" if v is None else (f"{v:+.4f}" if name == "agreement" else f"{v:.1f}x")
        print(f"  {name:22s} {t['target']:28s} {vs:>9s}  {'PASS' if t['pass'] else 'FAIL'}")


if __name__ == "__main__":
    main()
