"""Example 2: learn a skill model from a demonstration set (synchronisation points + RBF SVMs),
save it, and replay the first demonstration through the Executor with the schunk arm starting
0.5 s late. Twin of 02_learn_and_replay.cpp: same model file, same output.

    02_learn_and_replay.py DEMO_DIR MODEL_OUT
"""
import sys

import seqsync


def main(demo_dir, model_out):
    demos = seqsync.DemoSet.load(demo_dir)
    model = seqsync.learn(demos)
    model.save(model_out, force=True)
    print(f"model: {model.approach}, {len(model.sync_groups)} sync groups -> {model_out}")

    demo = demos[0]
    executor = seqsync.Executor(model, start_times={"wam": demo.t[0], "schunk": demo.t[0] + 0.5})
    for t, features in zip(demo.t, demo.F):  # F rows are views: nothing is copied
        mps, _ = executor.step(float(t), features)
        for flow, switched in executor.switched.items():
            if switched:
                print(f"{t:7.2f} s  {flow:<6} -> {mps[flow]}")
        for g in executor.fired_groups:
            print(f"{t:7.2f} s  sync group {g} switched together")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} DEMO_DIR MODEL_OUT")
    main(sys.argv[1], sys.argv[2])
