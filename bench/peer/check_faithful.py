#!/usr/bin/python3
"""Checks that the peer builds the same training data as seqsync.

    /usr/bin/python3 bench/peer/check_faithful.py DEMO_DIR SEQSYNC_MODEL.json

For every node of a seqsync model (learned from DEMO_DIR with --approach sync --classifier svm), the
peer builds its training data (graphs, sync groups, replacement, quiet tail, dropping, subsampling,
set scaling) and fits scikit-learn's SVC with the C and gamma seqsync chose. Same data and same
hyper-parameters give the same libsvm problem, so the support-vector counts, rho and the standardisation
must match seqsync's model file; only the grid search's fold assignment (and so, possibly, the chosen
C and gamma) differs between the two.
"""
import json
import sys

import numpy as np
from sklearn.svm import SVC

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import peer  # noqa: E402


def main():
    demo_dir, model_path = sys.argv[1:3]
    ds = peer.load_demo_set(demo_dir)
    with open(model_path) as f:
        model = json.load(f)
    graphs = peer.build_sequence_graphs(ds)
    groups = peer.find_sync_groups(graphs, len(ds["demos"]))
    group_of = {tid: g for g in groups for tid in g}
    allF = np.concatenate([d["F"] for d in ds["demos"]])
    mean, scale = peer.set_scaling(ds, allF)
    feats = list(range(len(ds["features"])))
    ok = True
    n_groups = len(model["sync_groups"])
    print(f"sync groups: seqsync {n_groups}, peer {len(groups)}")
    ok &= n_groups == len(groups)
    for c, flow in enumerate(model["flows"]):
        for node in flow["nodes"]:
            clf = node["classifier"]
            mp = ds["mp_names"][c].index(node["mp"])
            if clf["kind"] == "terminal":
                same = not graphs[c]["nodes"][mp]["successors"]
                print(f"{flow['name']:8s} {node['mp']:10s} terminal            {'ok' if same else 'DIFFERENT'}")
                ok &= same
                continue
            ranges, classes = peer.node_training_data(graphs, c, mp, group_of)
            X, y = peer.node_samples(ds, ranges, classes, feats, scale, noise=peer.noise_levels(ds))
            if clf["kind"] == "constant":
                same = len(np.unique(y)) == 1 and int(y[0]) == clf["class"]
                print(f"{flow['name']:8s} {node['mp']:10s} constant            {'ok' if same else 'DIFFERENT'}")
                ok &= same
                continue
            kept = peer.subsample(y)
            Z = (X[kept] - mean) / scale
            svc = SVC(kernel="rbf", C=clf["C"], gamma=clf["gamma"], tol=peer.EPS).fit(Z, y[kept])
            # libsvm orders classes by first appearance, scikit-learn sorts them: compare per label.
            s_nsv = dict(zip(clf["labels"], clf["n_sv"]))
            p_nsv = dict(zip(svc.classes_.tolist(), svc.n_support_.tolist()))
            sign = 1.0 if clf["labels"][0] == svc.classes_[0] else -1.0
            d_rho = abs(clf["rho"][0] - sign * svc.intercept_[0]) if len(clf["rho"]) == 1 else float("nan")
            d_coef = np.max(np.abs(np.sort(np.abs(clf["sv_coef"][0])) - np.sort(np.abs(svc.dual_coef_[0]))))
            same = (s_nsv == p_nsv and d_coef < 1e-6 and np.allclose(clf["mean"], mean) and np.allclose(clf["scale"], scale)
                    and (np.isnan(d_rho) or d_rho < 1e-6))
            ok &= same
            print(f"{flow['name']:8s} {node['mp']:10s} svm  n={len(kept):4d}  n_sv seqsync {s_nsv} peer {p_nsv}  "
                  f"|d rho| {d_rho:.1e}  |d coef| {d_coef:.1e}  {'ok' if same else 'DIFFERENT'}")
    print("same training data as seqsync" if ok else "DIFFERENCES FOUND")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
