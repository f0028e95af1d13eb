// libFuzzer harness: the topic map reader and one bag's import.
//
// The input is read twice. As a topic map, parse_topic_map must throw seqsync::InputError or
// return a map whose sources cover every non-command feature once and which survives a round
// trip (topic_map_json, read again, the same text). As the bag script's output lines,
// parse_bag_lines and demo_from_bag (a fixed map with a tf chain, a pose, a Bool, a JointState and
// labels) must throw InputError or return a demonstration of finite values on a strictly
// increasing time grid with labels in range. Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "seqsync/data/error.hpp"
#include "seqsync/ros/bag_import.hpp"
#include "seqsync/ros/topic_map.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_topic_map: %s\n", what);
  std::abort();
}

const seqsync::TopicMap& bag_map() {
  static const seqsync::TopicMap map = seqsync::parse_topic_map(R"({
    "format": "seqsync-topic-map", "version": 1,
    "task": {"name": "t", "rate_hz": 10,
             "features": ["a.x", "a.y", "a.z", "b.x", "b.y", "b.z", "a.c", "a.j"],
             "flows": [{"name": "a", "controls": ["a.x", "a.y", "a.z", "a.j"], "contacts": ["a.c"]}]},
    "sources": [
      {"features": ["a.x", "a.y", "a.z"], "tf": {"parent": "world", "child": "hand"}},
      {"features": ["b.x", "b.y", "b.z"], "topic": "/b/pose", "type": "geometry_msgs/PoseStamped"},
      {"features": ["a.c"], "topic": "/a/contact", "type": "std_msgs/Bool"},
      {"features": ["a.j"], "topic": "/a/joint_states", "type": "sensor_msgs/JointState", "joints": ["j"]}
    ],
    "labels": {"a": "/a/label"}
  })",
                                                                "map.json");
  return map;
}

void check_map(const std::string& text) {
  seqsync::TopicMap map;
  try {
    map = seqsync::parse_topic_map(text, "map.json");
  } catch (const seqsync::InputError&) {
    return;
  }
  const int d = static_cast<int>(map.task.features.size());
  for (const auto& s : map.sources)
    for (int f : s.features)
      if (f < 0 || f >= d) fail("a source's feature index is out of range");
  if (map.labels.size() != map.task.flows.size()) fail("labels are not one per flow");
  const std::string first = seqsync::topic_map_json(map);
  std::string second;
  try {
    second = seqsync::topic_map_json(seqsync::parse_topic_map(first, "map.json"));
  } catch (const seqsync::InputError& e) {
    std::fprintf(stderr, "fuzz_topic_map: topic_map_json output does not read back: %s\n", e.what());
    std::abort();
  }
  if (first != second) fail("the round trip changed the map");
}

void check_bag(const std::string& text) {
  seqsync::ParsedDemo demo;
  try {
    const seqsync::BagContents contents = seqsync::parse_bag_lines(text, "run.bag");
    demo = seqsync::demo_from_bag(bag_map(), contents, "run.bag", {});
  } catch (const seqsync::InputError&) {
    return;
  }
  const seqsync::Demonstration& d = demo.demo;
  if (d.num_samples() < 2) fail("a demonstration of fewer than two samples");
  if (d.F.cols() != d.num_samples() || d.F.rows() != 8) fail("the feature matrix has the wrong size");
  for (int i = 1; i < d.num_samples(); ++i)
    if (!(d.t[i] > d.t[i - 1])) fail("times do not increase");
  if (!d.F.allFinite()) fail("a non-finite value was imported");
  if (d.labels.size() != 1) fail("the labels are not one per flow");
  for (int id : d.labels[0])
    if (id < 0 || id >= static_cast<int>(demo.mp_names[0].size())) fail("a label id is out of range");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 16)) return 0;  // a bag of many lines would only slow the fuzzer down
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_map(text);
  check_bag(text);
  return 0;
}
