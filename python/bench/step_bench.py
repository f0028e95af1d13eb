"""Executor.step from Python: per-step time percentiles, next to the C++ step's.

The model is bench/executor_bench.cpp's: the kinematic box teacher's 20 demonstrations at 100 Hz,
learned with the default settings (sync, RBF SVM) and with sparse logistic regression. Every
step is timed on its own (time.perf_counter_ns around the call), as the C++ benchmark times
each step with steady_clock; the 'timer' row is the cost of the timing itself.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/step_bench.py [--steps N] [--json]
"""
import argparse
import json
import time

import numpy as np

import seqsync


def percentiles(ns):
    ns = np.sort(np.asarray(ns, dtype=np.float64))
    return {"p50_us": ns[len(ns) // 2] / 1e3, "p99_us": ns[len(ns) * 99 // 100] / 1e3, "mean_us": ns.mean() / 1e3}


def bench(model, demo, steps, form):
    ex = seqsync.Executor(model)
    nodes = np.empty(ex.num_flows, dtype=np.int64)
    F, n = demo.F, demo.num_samples  # rows of F are views: the features are not copied
    rows = [F[i] for i in range(n)]
    clock = time.perf_counter_ns
    ns = [0] * steps
    i, t = 0, 0.0
    step, step_indices = ex.step, ex.step_indices
    for k in range(steps):
        x = rows[i]
        if form == "step":
            t0 = clock()
            step(t, x)
            t1 = clock()
        elif form == "step_indices":
            t0 = clock()
            step_indices(t, x, nodes)
            t1 = clock()
        else:  # the timer alone
            t0 = clock()
            t1 = clock()
        ns[k] = t1 - t0
        t += 0.01
        i += 1
        if i == n:
            i, t = 0, 0.0
            ex.reset()
    return percentiles(ns)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    demos = seqsync.generate("box", demos=20, rate=100)
    results = {}
    for classifier in ("svm", "sparse-lr"):
        model = seqsync.learn(demos, classifier=classifier)
        for form in ("step", "step_indices", "timer"):
            results[f"{classifier}/{form}"] = bench(model, demos[0], args.steps, form)
    if args.json:
        print(json.dumps(results, indent=2))
        return
    print(f"{'model/form':<24} {'p50 us':>8} {'p99 us':>8} {'mean us':>8}   ({args.steps} steps each)")
    for name, r in results.items():
        print(f"{name:<24} {r['p50_us']:8.3f} {r['p99_us']:8.3f} {r['mean_us']:8.3f}")


if __name__ == "__main__":
    main()
