// The topic map reader and writer: the interface's example, a round trip, and each error the
// format names (field path and what is wrong).
#include "seqsync/ros/topic_map.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

// The box task with a gripper command and a JointState source (the interface's example, extended).
nlohmann::json example() {
  return nlohmann::json::parse(R"({
    "format": "seqsync-topic-map", "version": 1, "world_frame": "world",
    "task": {"name": "box_picking", "rate_hz": 100,
             "features": ["wam.x", "wam.y", "wam.z", "wam.grip", "box.x", "box.y", "box.z",
                          "wam.contact", "left.j0", "left.j1"],
             "flows": [{"name": "wam", "controls": ["wam.x", "wam.y", "wam.z", "wam.grip"],
                        "contacts": ["wam.contact"], "commands": ["wam.grip"]},
                       {"name": "left", "controls": ["left.j0", "left.j1"]}]},
    "sources": [
      {"features": ["wam.x", "wam.y", "wam.z"], "tf": {"parent": "world", "child": "wam_hand"}},
      {"features": ["box.x", "box.y", "box.z"], "topic": "/box/pose", "type": "geometry_msgs/PoseStamped"},
      {"features": ["wam.contact"], "topic": "/wam/contact", "type": "std_msgs/Bool"},
      {"features": ["left.j0", "left.j1"], "topic": "/left/joint_states", "type": "sensor_msgs/JointState",
       "joints": ["waist", "shoulder"]}
    ],
    "labels": {"wam": "/seqsync/wam/label"}
  })");
}

// The message of parsing `j` as map.json (the test fails when it parses).
std::string error_of(const nlohmann::json& j) {
  try {
    parse_topic_map(j.dump(), "map.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << j.dump();
  return "";
}

TEST(TopicMapTest, ReadsTheInterfaceExample) {
  const TopicMap map = parse_topic_map(example().dump(), "map.json");
  EXPECT_EQ(map.world_frame, "world");
  EXPECT_EQ(map.task.name, "box_picking");
  ASSERT_EQ(map.sources.size(), 4u);
  EXPECT_EQ(map.sources[0].kind, SourceKind::tf);
  EXPECT_EQ(map.sources[0].parent, "world");
  EXPECT_EQ(map.sources[0].child, "wam_hand");
  EXPECT_EQ(map.sources[0].features, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(map.sources[1].kind, SourceKind::pose);
  EXPECT_EQ(map.sources[1].topic, "/box/pose");
  EXPECT_EQ(map.sources[1].features, (std::vector<int>{4, 5, 6}));
  EXPECT_FALSE(map.sources[1].orientation());
  EXPECT_EQ(map.sources[2].kind, SourceKind::boolean);
  EXPECT_EQ(map.sources[3].kind, SourceKind::joint_state);
  EXPECT_EQ(map.sources[3].joints, (std::vector<std::string>{"waist", "shoulder"}));
  EXPECT_EQ(map.sources[3].features, (std::vector<int>{8, 9}));
  EXPECT_EQ(map.labels, (std::vector<std::string>{"/seqsync/wam/label", ""}));
  // The command wam.grip has no source, which is allowed; every other feature has one.
  EXPECT_EQ(map.source_of(3), -1);
  EXPECT_EQ(map.source_of(7), 2);
}

TEST(TopicMapTest, WrittenMapReadsBackTheSame) {
  const TopicMap map = parse_topic_map(example().dump(), "map.json");
  const std::string text = topic_map_json(map);
  const TopicMap back = parse_topic_map(text, "back.json");
  EXPECT_EQ(topic_map_json(back), text);
  EXPECT_EQ(back.task.features, map.task.features);
  ASSERT_EQ(back.sources.size(), map.sources.size());
  for (size_t s = 0; s < map.sources.size(); ++s) {
    EXPECT_EQ(back.sources[s].kind, map.sources[s].kind);
    EXPECT_EQ(back.sources[s].topic, map.sources[s].topic);
    EXPECT_EQ(back.sources[s].features, map.sources[s].features);
    EXPECT_EQ(back.sources[s].joints, map.sources[s].joints);
  }
  EXPECT_EQ(back.labels, map.labels);
  // world_frame defaults to "world".
  nlohmann::json j = example();
  j.erase("world_frame");
  EXPECT_EQ(parse_topic_map(j.dump(), "map.json").world_frame, "world");
}

TEST(TopicMapTest, SevenFeaturesReadTheOrientation) {
  nlohmann::json j = example();
  for (const char* q : {"box.qw", "box.qx", "box.qy", "box.qz"}) j["task"]["features"].push_back(q);
  j["sources"][1]["features"] = {"box.x", "box.y", "box.z", "box.qw", "box.qx", "box.qy", "box.qz"};
  EXPECT_TRUE(parse_topic_map(j.dump(), "map.json").sources[1].orientation());
  j["sources"][1]["features"] = {"box.x", "box.y", "box.z", "box.qw"};
  EXPECT_NE(error_of(j).find("map.json: sources[1].features: a geometry_msgs/PoseStamped source gives 3 features"),
            std::string::npos);
}

TEST(TopicMapTest, MalformedMapsNameTheFieldAndTheProblem) {
  EXPECT_NE(error_of(nlohmann::json::array()).find("map.json: expected a JSON object"), std::string::npos);
  try {
    parse_topic_map("{\"format\": ", "map.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "map.json");
  }
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["version"] = 2; }, "map.json: version"},
      {[](nlohmann::json& j) { j["format"] = "seqsync-demoset"; }, "map.json: format"},
      {[](nlohmann::json& j) { j["extra"] = 1; }, "map.json: extra: unknown field"},
      {[](nlohmann::json& j) { j["sources"][0]["frame"] = "x"; }, "map.json: sources[0].frame: unknown field"},
      {[](nlohmann::json& j) { j["sources"][2]["type"] = "std_msgs/Int8"; },
       "map.json: sources[2].type: unknown message type 'std_msgs/Int8' (types: geometry_msgs/PoseStamped, "
       "geometry_msgs/PointStamped, sensor_msgs/JointState, std_msgs/Bool, std_msgs/Float64)"},
      {[](nlohmann::json& j) { j["sources"][2]["features"] = {"wam.contct"}; },
       "map.json: sources[2].features[0]: unknown feature 'wam.contct' (not in task.features)"},
      // A feature with no source, and one with two.
      {[](nlohmann::json& j) { j["sources"].erase(2); }, "map.json: sources: feature 'wam.contact' has no source"},
      {[](nlohmann::json& j) {
         j["sources"].push_back({{"features", {"wam.contact"}}, {"topic", "/c"}, {"type", "std_msgs/Float64"}});
       },
       "map.json: sources[4].features[0]: feature 'wam.contact' already has a source (sources[2])"},
      {[](nlohmann::json& j) { j["sources"][3]["joints"] = {"waist"}; },
       "map.json: sources[3].joints: 1 joints for 2 features"},
      {[](nlohmann::json& j) { j["sources"][3].erase("joints"); }, "map.json: sources[3]: missing \"joints\""},
      {[](nlohmann::json& j) { j["sources"][1]["topic"] = "box/pose"; }, "map.json: sources[1].topic: invalid topic"},
      {[](nlohmann::json& j) { j["sources"][0]["topic"] = "/tf"; }, "map.json: sources[0]: a source has either"},
      {[](nlohmann::json& j) { j["sources"][0]["tf"]["child"] = "world"; },
       "map.json: sources[0].tf.child: is the parent frame itself"},
      {[](nlohmann::json& j) {
         j["sources"][3]["features"] = {"left.j0", "box.x"};
       },
       "map.json: sources[3].features[1]: feature 'box.x' already has a source (sources[1])"},
      {[](nlohmann::json& j) { j["labels"]["arm"] = "/a"; }, "map.json: labels.arm: unknown flow 'arm'"},
      {[](nlohmann::json& j) { j["task"]["features"][3] = 4; }, "map.json: task.features[3]"},
      {[](nlohmann::json& j) { j["task"]["flows"][0]["controls"][0] = "wam.q"; },
       "map.json: task.flows[0].controls[0]: unknown feature 'wam.q'"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = example();
    c.edit(j);
    const std::string message = error_of(j);
    EXPECT_NE(message.find(c.message), std::string::npos) << message << "\nexpected: " << c.message;
  }
}

TEST(TopicMapTest, FeatureTopicFollowsTheConvention) {
  EXPECT_EQ(feature_topic("wam.contact"), "/wam/contact");
  EXPECT_EQ(feature_topic("box"), "/box");
  EXPECT_EQ(feature_topic("left hand.contact-1"), "/left_hand/contact_1");  // what a topic cannot hold
}

}  // namespace
}  // namespace seqsync
