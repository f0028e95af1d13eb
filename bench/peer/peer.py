#!/usr/bin/python3
"""The peer: seqsync's sync-point pipeline written the way a careful Python user would write it.

    peer.py learn DEMO_DIR -o MODEL.pkl [--seed N] [--n-jobs N] [--parallel grid|nodes|none]
    peer.py replay MODEL.pkl DEMO.csv [DEMO.csv ...] [--json] [--samples]

`learn` ports `seqsync learn --approach sync --classifier svm` (sequence graphs, synchronisation
points, synchronised training data with the quiet-tail rule, set-wide scaling, RBF SVMs chosen by
3-fold stratified grid search) onto numpy and scikit-learn; `replay` ports the executor's per-tick
decision (each flow's current node classifier, sync-group joint gate with latching, flow starts).

Only numpy, scikit-learn (and joblib, which scikit-learn ships with) are used. Run with
/usr/bin/python3 (Debian's python3-sklearn).
"""
import time

T_SCRIPT = time.perf_counter()  # before the heavy imports: "imports" are counted from here

import argparse
import csv
import json
import os
import pickle
import sys

import numpy as np
from sklearn.model_selection import GridSearchCV, StratifiedKFold
from sklearn.svm import SVC

T_IMPORTED = time.perf_counter()

STAY = 0
MAX_SAMPLES_PER_CLASS = 300
FOLDS = 3
SVM_C = [1.0, 10.0, 100.0]
SVM_GAMMA_SCALE = [0.3, 1.0, 3.0]
EPS = 1e-3
MEAN_THRESHOLD = 0.5   # s
VAR_THRESHOLD = 0.3    # s^2
QUIET_TOLERANCE = 0.05
MIN_SCALE = 1e-12


# ---------------------------------------------------------------------------------------------
# Demonstration set: task.json + CSV files (docs/formats.md)

def load_demo_set(folder):
    with open(os.path.join(folder, "task.json")) as f:
        task = json.load(f)
    features = task["features"]
    col = {name: i for i, name in enumerate(features)}
    flows = []
    for fl in task["flows"]:
        flows.append({"name": fl["name"],
                      "controls": [col[n] for n in fl["controls"]],
                      "contacts": [col[n] for n in fl.get("contacts", [])]})
    mp_names = [[] for _ in flows]
    mp_ids = [{} for _ in flows]
    demos = []
    for name in sorted(n for n in os.listdir(folder) if n.endswith(".csv")):
        demo = read_demo_csv(os.path.join(folder, name), features, flows)
        labels = []
        for c, raw in enumerate(demo.pop("raw_labels")):
            # MP ids in order of first appearance (files in name order, then rows), as seqsync.
            uniq, first = np.unique(raw, return_index=True)
            for mp in uniq[np.argsort(first)]:
                if mp not in mp_ids[c]:
                    mp_ids[c][mp] = len(mp_names[c])
                    mp_names[c].append(str(mp))
            lookup = np.array([mp_ids[c][u] for u in uniq])
            labels.append(lookup[np.searchsorted(uniq, raw)])
        demo["labels"] = labels
        demos.append(demo)
    if len(demos) < 2:
        sys.exit(f"peer: {folder}: need at least two demonstrations")
    return {"task": task, "features": features, "flows": flows, "mp_names": mp_names, "demos": demos}


def read_demo_csv(path, features, flows):
    """t, the features (any order) and label:<flow> columns, into task feature order."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    where = {name: i for i, name in enumerate(header)}
    numeric = [where["t"]] + [where[n] for n in features]
    values = np.loadtxt(path, delimiter=",", skiprows=1, usecols=numeric, ndmin=2)
    label_cols = [where.get("label:" + fl["name"]) for fl in flows]
    raw_labels = []
    if all(c is not None for c in label_cols):
        lab = np.loadtxt(path, delimiter=",", skiprows=1, usecols=label_cols, dtype=str, ndmin=2)
        raw_labels = [lab[:, k] for k in range(len(flows))]
    return {"name": os.path.basename(path), "t": values[:, 0], "F": values[:, 1:], "raw_labels": raw_labels}


# ---------------------------------------------------------------------------------------------
# Algorithm 1: sequence graphs. A transition id is (flow, from MP or -1, to MP, occurrence).

def build_sequence_graphs(ds):
    graphs = []
    for c, _ in enumerate(ds["flows"]):
        nodes = [{"initial_count": 0, "successors": [], "segments": []} for _ in ds["mp_names"][c]]
        index, transitions = {}, []
        for m, demo in enumerate(ds["demos"]):
            L = demo["labels"][c]
            n = len(L)
            bounds = [0, *(np.flatnonzero(L[1:] != L[:-1]) + 1).tolist(), n]
            nodes[L[0]]["initial_count"] += 1
            seen = {}
            prev_mp, prev_begin = -1, 0
            for b, e in zip(bounds[:-1], bounds[1:]):
                mp = int(L[b])
                nodes[mp]["segments"].append((m, b, e))
                seen[(prev_mp, mp)] = seen.get((prev_mp, mp), 0) + 1
                key = (c, prev_mp, mp, seen[(prev_mp, mp)])
                if key not in index:
                    index[key] = len(transitions)
                    transitions.append({"id": key, "occ": {}})
                transitions[index[key]]["occ"][m] = {
                    "time": float(demo["t"][b]), "sample": b,
                    "before": (m, 0, 0) if prev_mp < 0 else (m, prev_begin, b), "after": (m, b, e)}
                if prev_mp >= 0 and mp not in nodes[prev_mp]["successors"]:
                    nodes[prev_mp]["successors"].append(mp)
                prev_mp, prev_begin = mp, b
        for t in transitions:
            t["mean_time"] = sum(o["time"] for o in t["occ"].values()) / len(t["occ"])
        transitions.sort(key=lambda t: (t["mean_time"], t["id"]))
        graphs.append({"flow": c, "nodes": nodes, "transitions": transitions,
                       "by_id": {t["id"]: t for t in transitions}})
    return graphs


# ---------------------------------------------------------------------------------------------
# Algorithm 2: synchronisation points, chained into sync groups.

def find_sync_groups(graphs, M, mean_threshold=MEAN_THRESHOLD, var_threshold=VAR_THRESHOLD):
    complete = [t for g in graphs for t in g["transitions"] if len(t["occ"]) == M]
    times = np.array([[t["occ"][m]["time"] for m in range(M)] for t in complete]).reshape(len(complete), M)
    parent = list(range(len(complete)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    in_sp = set()
    for i, a in enumerate(complete):
        for j, b in enumerate(complete):
            if a["id"][0] >= b["id"][0]:
                continue
            d = times[i] - times[j]
            both_starts = a["id"][1] < 0 and b["id"][1] < 0
            if not both_starts and abs(d.mean()) < mean_threshold and d.var(ddof=1) < var_threshold:
                in_sp.update((i, j))
                ri, rj = root(i), root(j)
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
    members = {}
    for i in sorted(in_sp):
        members.setdefault(root(i), []).append(complete[i]["id"])
    groups = []
    for r in sorted(members):  # by the component's earliest transition
        g = sorted(members[r])
        flows = [tid[0] for tid in g]
        if len(set(flows)) == len(flows):  # two transitions of one flow cannot switch as one
            groups.append(g)
    return groups


# ---------------------------------------------------------------------------------------------
# Algorithm 3: training data per node, with the sync replacement and the quiet-tail rule.

def node_training_data(graphs, c, mp, group_of):
    g = graphs[c]
    node = g["nodes"][mp]
    ranges, classes = [], []
    for seg in node["segments"]:
        m = seg[0]
        leaving = None
        for t in g["transitions"]:
            if t["id"][1] == mp and m in t["occ"] and t["occ"][m]["before"] == seg:
                leaving = t
                break
        if leaving is None:  # the demonstration ends in this MP
            ranges.append(seg)
            classes.append(STAY)
            continue
        occ = leaving["occ"][m]
        k = 1 + node["successors"].index(leaving["id"][2])
        before, after = occ["before"], occ["after"]
        group = group_of.get(leaving["id"])
        if group is not None:
            # The member that switches last gives every member its data; the stay data reach back
            # to the earliest start of any member's pre-MP.
            latest, earliest = None, before[1]
            for member in group:
                o = graphs[member[0]]["by_id"][member]["occ"].get(m)
                if o is None or member[1] < 0:
                    continue
                if latest is None or o["time"] > latest["time"]:
                    latest = o
                earliest = min(earliest, o["before"][1])
            if latest is not None:
                before = (m, earliest, latest["before"][2])
                after = latest["after"]
        ranges += [before, after]
        classes += [STAY, k]
    return ranges, classes


def noise_levels(ds):
    """Per feature: the median absolute difference of successive samples, as a standard deviation
    (seqsync's noise_levels: the quiet tolerance is never below six times it)."""
    diffs = np.concatenate([np.abs(np.diff(d["F"], axis=0)) for d in ds["demos"] if len(d["F"]) > 1])
    return np.median(diffs, axis=0) * 1.4826 / np.sqrt(2.0)


def node_samples(ds, ranges, classes, feats, spread, tol=QUIET_TOLERANCE, noise=None):
    sizes = np.array([e - b for _, b, e in ranges])
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    X = np.concatenate([ds["demos"][m]["F"][b:e] for m, b, e in ranges])
    y = np.repeat(np.array(classes), sizes)
    owner = np.repeat(np.arange(len(ranges)), sizes)
    tol_f = tol * spread[feats]
    if noise is not None and tol > 0:
        tol_f = np.maximum(tol_f, 6.0 * noise[feats])
    for r, (m, b, e) in enumerate(ranges):
        nxt = ranges[r + 1] if r + 1 < len(ranges) else None
        if not (nxt and classes[r] == STAY and classes[r + 1] != STAY and nxt[0] == m and nxt[1] == e):
            continue
        F = ds["demos"][m]["F"]
        quiet = np.all(np.abs(F[b + 1:e][:, feats] - F[e, feats]) <= tol_f, axis=1)
        loud = np.flatnonzero(~quiet)
        first = loud[-1] + 1 if len(loud) else 0  # the quiet run at the end
        y[offsets[r] + 1 + first:offsets[r + 1]] = classes[r + 1]
    # Stay samples indistinguishable from a quiet switch state of another range are dropped.
    quiet_switch = np.flatnonzero((y != STAY) & (np.array(classes)[owner] == STAY))
    if len(quiet_switch) == 0:
        return X, y
    refs = quiet_switch[::max(1, len(quiet_switch) // 200)]
    Xr = X[refs][:, feats]
    stay = np.flatnonzero(y == STAY)
    drop = np.zeros(len(y), dtype=bool)
    for s in range(0, len(stay), 1024):  # chunks bound the memory of the broadcast
        idx = stay[s:s + 1024]
        close = np.all(np.abs(X[idx][:, feats][:, None, :] - Xr[None, :, :]) <= tol_f, axis=2)
        close &= owner[idx][:, None] != owner[refs][None, :]
        drop[idx] = close.any(axis=1)
    return X[~drop], y[~drop]


def subsample(y, k=MAX_SAMPLES_PER_CLASS):
    """Per class at most k samples, evenly spaced in time order (as seqsync)."""
    kept = []
    for cls in np.unique(y):
        members = np.flatnonzero(y == cls)
        n = len(members)
        kept.append(members if n <= k else members[(np.arange(k) * n) // k])
    return np.sort(np.concatenate(kept))


def node_seed(seed, flow, node):
    """seqsync's splitmix64 per-node seed, folded to 32 bits for scikit-learn's random_state."""
    mask = (1 << 64) - 1
    z = (seed + 0x9E3779B97F4A7C15 * (1 + (flow + 1) * 1000003 + node)) & mask
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    return (z ^ (z >> 31)) & 0xFFFFFFFF


def train_classifier(X, y, feats, mean, scale, seed, n_jobs):
    kept = subsample(y)
    clf = {"kind": "svm", "features": np.asarray(feats), "mean": mean[feats], "scale": scale[feats]}
    classes = np.unique(y)
    if len(classes) == 1:
        return {"kind": "constant", "class": int(classes[0])}
    Z = (X[kept][:, feats] - clf["mean"]) / clf["scale"]
    p = len(feats)
    search = GridSearchCV(
        SVC(kernel="rbf", tol=EPS, cache_size=100),
        {"C": SVM_C, "gamma": [s / p for s in SVM_GAMMA_SCALE]},
        cv=StratifiedKFold(n_splits=FOLDS, shuffle=True, random_state=seed),
        scoring="accuracy", n_jobs=n_jobs)
    search.fit(Z, y[kept])
    clf["estimator"] = search.best_estimator_
    clf["C"], clf["gamma"] = search.best_params_["C"], search.best_params_["gamma"]
    clf["cv_accuracy"] = search.best_score_
    return clf


def set_scaling(ds, allF):
    """seqsync's "metric" set scaling: each feature's mean and standard deviation over the set,
    the positions (names ending in .x/.y/.z, not contacts) sharing the root mean square of theirs."""
    mean = allF.mean(axis=0)
    scale = allF.std(axis=0)
    scale[scale < MIN_SCALE] = 1.0
    contacts = {c for f in ds["flows"] for c in f.get("contacts", [])}
    positions = [i for i, n in enumerate(ds["features"])
                 if len(n) > 2 and n[-2] == "." and n[-1] in "xyz" and i not in contacts]
    if positions:
        scale[positions] = np.sqrt(np.mean(scale[positions] ** 2))
    return mean, scale


def learn(ds, seed=1, n_jobs=1, parallel="grid"):
    graphs = build_sequence_graphs(ds)
    groups = find_sync_groups(graphs, len(ds["demos"]))
    group_of = {tid: groups[g] for g in range(len(groups)) for tid in groups[g]}
    group_index = {tid: g for g in range(len(groups)) for tid in groups[g]}
    allF = np.concatenate([d["F"] for d in ds["demos"]])
    mean, scale = set_scaling(ds, allF)
    feats = list(range(len(ds["features"])))  # approach sync: the global state

    flows, jobs = [], []
    for g in graphs:
        c = g["flow"]
        nodes = []
        for mp, n in enumerate(g["nodes"]):
            nodes.append({"mp": ds["mp_names"][c][mp], "successors": n["successors"],
                          "classifier": {"kind": "terminal"}})
            if not n["successors"]:
                continue
            # Nodes leaving through one group train with the group's seed, as seqsync.
            group = next((group_index[t["id"]] for t in g["transitions"]
                          if t["id"][1] == mp and t["id"] in group_index), None)
            s = node_seed(seed, -1, group) if group is not None else node_seed(seed, c, mp)
            jobs.append((c, mp, s))
        initial = max(range(len(g["nodes"])), key=lambda k: (g["nodes"][k]["initial_count"], -k))
        flows.append({"name": ds["flows"][c]["name"], "initial": initial, "nodes": nodes})

    noise = noise_levels(ds)

    def job(c, mp, s, grid_jobs):
        ranges, classes = node_training_data(graphs, c, mp, group_of)
        X, y = node_samples(ds, ranges, classes, feats, scale, noise=noise)
        return train_classifier(X, y, feats, mean, scale, s, grid_jobs)

    if parallel == "nodes" and n_jobs != 1:
        from joblib import Parallel, delayed
        results = Parallel(n_jobs=n_jobs)(delayed(job)(c, mp, s, 1) for c, mp, s in jobs)
    else:
        results = [job(c, mp, s, n_jobs if parallel == "grid" else 1) for c, mp, s in jobs]
    for (c, mp, _), clf in zip(jobs, results):
        flows[c]["nodes"][mp]["classifier"] = clf

    gates = [(tid, g) for g, members in enumerate(groups) for tid in members if tid[1] >= 0]
    return {"format": "seqsync-peer-model", "features": ds["features"], "flows": flows,
            "sync_groups": groups, "gates": gates}


# ---------------------------------------------------------------------------------------------
# Executor: one decision per tick for every flow, the joint gate of sync groups, flow starts.

class Executor:
    def __init__(self, model, start_times=None):
        self.model = model
        self.flows = model["flows"]
        self.gates = model["gates"]
        self.num_groups = len(model["sync_groups"])
        self.gated = [any(g == k for _, g in self.gates) for k in range(self.num_groups)]
        self.reset(start_times)

    def reset(self, start_times=None):
        n = len(self.flows)
        start_times = list(start_times or []) + [0.0] * n
        self.state = [{"node": -1, "pending": -1, "decided": STAY, "start": start_times[c],
                       "switched": False} for c in range(n)]
        self.counts = [{} for _ in range(n)]
        self.fired = []

    @staticmethod
    def decide(clf, x):
        kind = clf["kind"]
        if kind == "terminal":
            return STAY
        if kind == "constant":
            return clf["class"]
        z = (x[clf["features"]] - clf["mean"]) / clf["scale"]
        return int(clf["estimator"].predict(z.reshape(1, -1))[0])

    def gate_of(self, c, frm, to):
        occurrence = self.counts[c].get((frm, to), 0) + 1
        for tid, g in self.gates:
            if tid == (c, frm, to, occurrence):
                return g
        return None

    def take_edge(self, c, to):
        s = self.state[c]
        self.counts[c][(s["node"], to)] = self.counts[c].get((s["node"], to), 0) + 1
        s.update(node=to, pending=-1, switched=True)

    def step(self, t, x):
        self.fired = []
        for s in self.state:
            s["switched"] = False
        # 1. every running flow decides on the same sample
        for c, s in enumerate(self.state):
            if s["node"] >= 0:
                s["decided"] = self.decide(self.flows[c]["nodes"][s["node"]]["classifier"], x)
        # 2. free transitions switch now; gated ones latch and wait
        for c, s in enumerate(self.state):
            if s["node"] < 0 or s["pending"] >= 0 or s["decided"] == STAY:
                continue
            chosen = self.flows[c]["nodes"][s["node"]]["successors"][s["decided"] - 1]
            if self.gate_of(c, s["node"], chosen) is None:
                self.take_edge(c, chosen)
            else:
                s["pending"] = chosen
        # 3. a group fires when every member is latched on its transition and votes for it now
        votes = list(self.gated)
        for (c, frm, to, occ), g in self.gates:
            s = self.state[c]
            ready = (s["node"] == frm and s["pending"] == to and self.counts[c].get((frm, to), 0) + 1 == occ
                     and s["decided"] != STAY
                     and self.flows[c]["nodes"][s["node"]]["successors"][s["decided"] - 1] == to)
            if not ready:
                votes[g] = False
        for g, vote in enumerate(votes):
            if vote:
                for (c, _, to, _), gg in self.gates:
                    if gg == g:
                        self.take_edge(c, to)
                self.fired.append(g)
        # 4. flows whose start time has come start in their initial MP
        for c, s in enumerate(self.state):
            if s["node"] < 0 and t >= s["start"]:
                s.update(node=self.flows[c]["initial"], pending=-1, switched=True)


def replay(model, demo, start_offsets=None):
    """Feeds a demonstration through the executor. Returns switch events, sync events, the active
    MP of each flow at each sample and the time of every tick (ns)."""
    t0 = demo["t"][0]
    ex = Executor(model, [t0 + o for o in (start_offsets or [])] or None)
    flows = model["flows"]
    events = {f["name"]: [] for f in flows}
    sync_events = []
    active = np.full((len(demo["t"]), len(flows)), -1, dtype=int)
    tick_ns = np.empty(len(demo["t"]), dtype=np.int64)
    F, T = demo["F"], demo["t"]
    for i in range(len(T)):
        x = F[i]
        a = time.perf_counter_ns()
        ex.step(T[i], x)
        tick_ns[i] = time.perf_counter_ns() - a
        for c, s in enumerate(ex.state):
            if s["switched"]:
                events[flows[c]["name"]].append({"mp": flows[c]["nodes"][s["node"]]["mp"], "start": float(T[i])})
            active[i, c] = s["node"]
        for g in ex.fired:
            sync_events.append({"group": g, "time": float(T[i])})
    return events, sync_events, active, tick_ns


def timing_summary(ns):
    us = np.asarray(ns) / 1000.0
    return {"steps": int(len(us)), "p50_us": float(np.percentile(us, 50)),
            "p99_us": float(np.percentile(us, 99)), "mean_us": float(us.mean())}


# ---------------------------------------------------------------------------------------------
# CLI

def cmd_learn(args):
    t_begin = time.perf_counter()
    ds = load_demo_set(args.demo_dir)
    t_loaded = time.perf_counter()
    model = learn(ds, seed=args.seed, n_jobs=args.n_jobs, parallel=args.parallel)
    t_learned = time.perf_counter()
    with open(args.output, "wb") as f:
        pickle.dump(model, f, protocol=pickle.HIGHEST_PROTOCOL)
    t_end = time.perf_counter()
    n_clf = sum(n["classifier"]["kind"] != "terminal" for fl in model["flows"] for n in fl["nodes"])
    timing = {"imports_s": T_IMPORTED - T_SCRIPT, "load_s": t_loaded - t_begin,
              "learn_s": t_learned - t_loaded, "write_s": t_end - t_learned,
              "after_imports_s": t_end - T_IMPORTED}
    print(f"peer: learned {n_clf} classifiers, {len(model['sync_groups'])} sync groups from "
          f"{len(ds['demos'])} demonstrations in {timing['after_imports_s']:.2f} s "
          f"(+{timing['imports_s']:.2f} s imports) -> {args.output}", file=sys.stderr)
    print("peer-timing: " + json.dumps(timing), file=sys.stderr)


def cmd_replay(args):
    with open(args.model, "rb") as f:
        model = pickle.load(f)
    features = model["features"]
    flow_specs = [{"name": fl["name"]} for fl in model["flows"]]
    offsets = [0.0] * len(flow_specs)
    for spec in args.start or []:
        name, sec = spec.split("=")
        offsets[[f["name"] for f in flow_specs].index(name)] = float(sec)
    out, all_ns = [], []
    for path in args.csv:
        demo = read_demo_csv(path, features, flow_specs)
        events, sync_events, active, tick_ns = replay(model, demo, offsets)
        all_ns.append(tick_ns)
        entry = {"csv": path, "flows": events, "sync_events": sync_events, "timing": timing_summary(tick_ns)}
        if args.samples:
            entry["active"] = {fl["name"]: [fl["nodes"][k]["mp"] if k >= 0 else None for k in active[:, c]]
                               for c, fl in enumerate(model["flows"])}
        out.append((entry, demo, active))
    total = timing_summary(np.concatenate(all_ns))
    if args.json:
        print(json.dumps({"replays": [e for e, _, _ in out], "timing": total}))
        return
    for entry, demo, active in out:
        print(f"# {entry['csv']}")
        print("t," + ",".join(fl["name"] for fl in model["flows"]))
        for i, t in enumerate(demo["t"]):
            print(f"{t:g}," + ",".join(fl["nodes"][k]["mp"] if k >= 0 else "" for fl, k in zip(model["flows"], active[i])))
        tm = entry["timing"]
        print(f"# per tick: {tm['steps']} ticks, p50 {tm['p50_us']:.1f} us, p99 {tm['p99_us']:.1f} us, "
              f"mean {tm['mean_us']:.1f} us")
    if len(out) > 1:
        print(f"# all: {total['steps']} ticks, p50 {total['p50_us']:.1f} us, p99 {total['p99_us']:.1f} us, "
              f"mean {total['mean_us']:.1f} us")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    lp = sub.add_parser("learn", help="learn a model (approach sync, RBF SVM)")
    lp.add_argument("demo_dir")
    lp.add_argument("-o", "--output", required=True)
    lp.add_argument("--seed", type=int, default=1)
    lp.add_argument("--n-jobs", type=int, default=1,
                    help="processes (joblib); default 1: on this task's small grid searches, n_jobs=2 "
                         "measured slower (worker start-up exceeds the work)")
    lp.add_argument("--parallel", choices=["grid", "nodes", "none"], default="grid",
                    help="where the n_jobs go: GridSearchCV(n_jobs) per node, or joblib over nodes")
    rp = sub.add_parser("replay", help="feed demonstrations through the executor, open loop")
    rp.add_argument("model")
    rp.add_argument("csv", nargs="+")
    rp.add_argument("--start", action="append", help="FLOW=SECONDS after the CSV's first t")
    rp.add_argument("--json", action="store_true")
    rp.add_argument("--samples", action="store_true", help="with --json: the active MP at every sample")
    args = ap.parse_args(argv)
    (cmd_learn if args.cmd == "learn" else cmd_replay)(args)


if __name__ == "__main__":
    main()
