#!/usr/bin/env python3
"""Writes the topic map of a demonstration set's task by the interface's topic conventions
(docs/ros.md): per flow its hand from /tf world -> <flow>_hand, per object <o>.x/.y/.z from
/<o>/pose, every contact feature from /<feature with . as />. Usage: scene_map.py TASK.json MAP.json
[--topic FEATURE_PREFIX=TOPIC]... (a test moves a source to another topic)."""
import json
import sys

task = json.load(open(sys.argv[1]))
task.pop("format", None)
task.pop("version", None)
renames = dict(a.split("=", 1) for a in sys.argv[3:] if "=" in a)
flows = {f["name"] for f in task["flows"]}
contacts = {c for f in task["flows"] for c in f["contacts"]}
sources, prefixes = [], []
for feat in task["features"]:
    if feat in contacts:
        sources.append({"features": [feat], "topic": renames.get(feat, "/" + feat.replace(".", "/")), "type": "std_msgs/Bool"})
        continue
    prefix = feat.rsplit(".", 1)[0]
    if prefix in prefixes or feat.endswith(".grip"):
        continue
    prefixes.append(prefix)
    group = [prefix + ".x", prefix + ".y", prefix + ".z"]
    if prefix in flows:
        sources.append({"features": group, "tf": {"parent": "world", "child": prefix + "_hand"}})
    else:
        sources.append({"features": group, "topic": renames.get(prefix, "/%s/pose" % prefix), "type": "geometry_msgs/PoseStamped"})
json.dump({"format": "seqsync-topic-map", "version": 1, "world_frame": "world", "task": task, "sources": sources},
          open(sys.argv[2], "w"), indent=1)
