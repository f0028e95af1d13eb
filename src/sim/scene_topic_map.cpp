// The topic map of a simulated scene (the ROS interface's topic conventions).
#include "seqsync/ros/scene_topic_map.hpp"

namespace seqsync {

std::string hand_frame(const std::string& flow) { return flow + "_hand"; }
std::string object_pose_topic(const std::string& object) { return "/" + object + "/pose"; }
std::string joint_states_topic(const std::string& flow) { return "/" + flow + "/joint_states"; }
std::string label_topic(const std::string& flow) { return "/seqsync/" + flow + "/label"; }
std::string grip_topic(const std::string& flow) { return "/seqsync/" + flow + "/grip"; }

TopicMap scene_topic_map(const sim::SceneSpec& spec, double rate_hz, const std::string& world_frame) {
  TopicMap map;
  map.world_frame = world_frame;
  map.task = sim::scene_task(spec, rate_hz);
  const Task& task = map.task;
  auto features = [&](const std::string& prefix, std::initializer_list<const char*> axes) {
    std::vector<int> out;
    for (const char* a : axes) out.push_back(task.feature_index(prefix + a));
    return out;
  };
  for (const sim::ArmSpec& arm : spec.arms) {
    TopicSource hand;
    hand.kind = SourceKind::tf;
    hand.parent = world_frame;
    hand.child = hand_frame(arm.flow);
    hand.features = features(arm.flow, {".x", ".y", ".z"});
    map.sources.push_back(hand);
    if (arm.has_gripper()) {
      TopicSource grip;
      grip.kind = SourceKind::float64;
      grip.topic = grip_topic(arm.flow);
      grip.features = {task.feature_index(arm.flow + ".grip")};
      map.sources.push_back(grip);
    }
  }
  for (const sim::ObjectSpec& o : spec.objects) {
    TopicSource pose;
    pose.kind = SourceKind::pose;
    pose.topic = object_pose_topic(o.name);
    pose.features = o.orientation ? features(o.name, {".x", ".y", ".z", ".qw", ".qx", ".qy", ".qz"})
                                  : features(o.name, {".x", ".y", ".z"});
    map.sources.push_back(pose);
  }
  for (const sim::ContactSpec& c : spec.contacts) {
    TopicSource contact;
    contact.kind = SourceKind::boolean;
    contact.topic = feature_topic(c.feature);
    contact.features = {task.feature_index(c.feature)};
    map.sources.push_back(contact);
  }
  for (const sim::ArmSpec& arm : spec.arms) map.labels.push_back(label_topic(arm.flow));
  return map;
}

}  // namespace seqsync
