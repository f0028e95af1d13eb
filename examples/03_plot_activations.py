"""Example 3: the whole loop in MuJoCo. Teach box-picking demonstrations with the scripted teacher,
learn, reproduce in closed loop with the schunk arm starting 1 s late and 2 mm of sensor noise, write which MP each flow ran
at every tick (activations.csv, as 03_plot_activations.cpp does) and plot it like thesis figure 5.3
(activations.png: one row per flow, a bar per MP).

    03_plot_activations.py OUT_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import seqsync  # noqa: E402


def main(out_dir):
    demos = seqsync.teach("box", demos=8)  # 100 Hz
    model = seqsync.learn(demos)
    run = seqsync.reproduce(model, seqsync.Scene("box"), start={"schunk": 1.0}, noise=0.002)  # as the evaluation
    print(f"{run['outcome']} after {run['time']:.2f} s, {len(run['switches'])} switches")

    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "activations.csv"), "w") as f:
        f.write(",".join(["t", *model.flows]) + "\n")
        for i, t in enumerate(run["t"]):
            f.write(f"{t:.2f}," + ",".join(run["activations"][flow][i] or "" for flow in model.flows) + "\n")

    t, dt = run["t"], 1.0 / model.task.rate_hz
    fig, ax = plt.subplots(figsize=(9, 1 + 0.6 * len(model.flows)))
    names = sorted({mp for flow in model.flows for mp in model.mps[flow]})
    colour = {mp: plt.get_cmap("tab10")(k % 10) for k, mp in enumerate(names)}  # one colour per MP name
    for row, flow in enumerate(model.flows):
        nodes = run["nodes"][flow]
        start = 0
        for i in range(1, len(nodes) + 1):  # one bar per stretch of ticks in one MP
            if i == len(nodes) or nodes[i] != nodes[start]:
                if nodes[start] >= 0:
                    ax.broken_barh([(t[start], t[i - 1] - t[start] + dt)], (row - 0.4, 0.8), color=colour[model.mps[flow][nodes[start]]])
                    ax.text(t[start], row, " " + model.mps[flow][nodes[start]], va="center", fontsize=8)
                start = i
    ax.set_yticks(range(len(model.flows)), model.flows)
    ax.set_xlabel("t (s)")
    ax.set_title(f"{model.approach}: {run['outcome']}")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "activations.png"), dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} OUT_DIR")
    main(sys.argv[1])
