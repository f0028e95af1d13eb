"""Example 1: teach a labelled box-picking set (kinematic scripted teacher), save it, and find its
synchronisation points (thesis Algorithm 2). Twin of 01_teach_and_sync_points.cpp: same output.

    01_teach_and_sync_points.py OUT_DIR
"""
import sys

import seqsync


def main(out_dir):
    demos = seqsync.generate("box", seed=1)  # 8 demonstrations at 50 Hz
    demos.save(out_dir, force=True)
    print(f"{len(demos)} demonstrations of '{demos.task.name}' in {out_dir}")

    analysis = seqsync.sync_points(demos)
    print("compared pairs (* = synchronisation point):")
    for p in analysis.pairs:
        print(f"  {p.a!r:<26} {p.b!r:<26} mean {p.mean:8.4f} s  variance {p.variance:8.4f} s^2 {'*' if p.sync else ''}")
    print("sync groups:")
    for g, members in enumerate(analysis.groups):
        print(f"  {g}:" + "".join(f" [{m!r}]" for m in members))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} OUT_DIR")
    main(sys.argv[1])
