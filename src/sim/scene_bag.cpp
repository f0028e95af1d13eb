// A teacher's demonstration as the messages of the ROS interface (what ros teach records).
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "seqsync/data/error.hpp"
#include "seqsync/ros/scene_topic_map.hpp"

namespace seqsync {

std::vector<BagMessage> demonstration_messages(const sim::SceneModel& scene, const DemoSet& set,
                                               const Demonstration& demo, const Eigen::MatrixXd& qpos,
                                               std::int64_t start, const std::string& world_frame) {
  const mjModel* m = scene.mujoco_model();
  const sim::SceneSpec& spec = scene.spec();
  const Task& task = set.task;
  const int n = demo.num_samples();
  if (qpos.rows() != m->nq || qpos.cols() != n)
    throw ConfigError("demonstration_messages: qpos must be nq x samples (" + std::to_string(m->nq) + " x " +
                      std::to_string(n) + ")");
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m), mj_deleteData);
  if (!data) throw MachineError("MuJoCo could not allocate its data for the " + scene.name() + " scene");
  mjData* d = data.get();
  auto row = [&](const std::string& feature) {
    const int f = task.feature_index(feature);
    if (f < 0) throw ConfigError("demonstration_messages: the set has no feature '" + feature + "'");
    return f;
  };
  std::vector<BagMessage> out;
  std::vector<int> last_label(task.flows.size(), -1);
  for (int i = 0; i < n; ++i) {
    const std::int64_t stamp = start + std::llround(demo.t[i] * 1e9);
    for (int k = 0; k < m->nq; ++k) d->qpos[k] = qpos(k, i);
    mj_kinematics(m, d);
    auto message = [&](const std::string& topic, const char* type, bool header) {
      BagMessage msg;
      msg.topic = topic;
      msg.type = type;
      msg.receive = stamp;
      msg.has_header = header;
      msg.stamp = header ? stamp : 0;
      msg.frame = header ? world_frame : "";
      return msg;
    };
    BagMessage tf = message("/tf", "tf2_msgs/TFMessage", false);
    for (size_t c = 0; c < spec.arms.size(); ++c) {
      const sim::ArmSpec& arm = spec.arms[c];
      BagTransform tr;
      tr.stamp = stamp;
      tr.parent = world_frame;
      tr.child = hand_frame(arm.flow);
      for (int k = 0; k < 3; ++k) tr.pose[k] = demo.F(row(arm.flow + (k == 0 ? ".x" : k == 1 ? ".y" : ".z")), i);
      double q[4];
      mju_mat2Quat(q, d->site_xmat + 9 * scene.arms()[c].site);
      for (int k = 0; k < 4; ++k) tr.pose[3 + k] = q[k];
      tf.transforms.push_back(tr);
    }
    out.push_back(std::move(tf));
    for (size_t o = 0; o < spec.objects.size(); ++o) {
      const sim::ObjectSpec& obj = spec.objects[o];
      BagMessage pose = message(object_pose_topic(obj.name), "geometry_msgs/PoseStamped", true);
      const int adr = scene.objects()[o].qpos;
      for (const char* a : {".x", ".y", ".z"}) pose.values.push_back(demo.F(row(obj.name + a), i));
      if (obj.orientation) {
        for (const char* a : {".qw", ".qx", ".qy", ".qz"}) pose.values.push_back(demo.F(row(obj.name + a), i));
      } else {
        for (int k = 0; k < 4; ++k) pose.values.push_back(qpos(adr + 3 + k, i));
      }
      out.push_back(std::move(pose));
    }
    for (const sim::ContactSpec& contact : spec.contacts) {
      BagMessage b = message(feature_topic(contact.feature), "std_msgs/Bool", false);
      b.values = {demo.F(row(contact.feature), i) != 0.0 ? 1.0 : 0.0};
      out.push_back(std::move(b));
    }
    for (size_t c = 0; c < spec.arms.size(); ++c) {
      const sim::ArmSpec& arm = spec.arms[c];
      if (arm.has_gripper()) {
        BagMessage g = message(grip_topic(arm.flow), "std_msgs/Float64", false);
        g.values = {demo.F(row(arm.flow + ".grip"), i)};
        out.push_back(std::move(g));
      }
      BagMessage js = message(joint_states_topic(arm.flow), "sensor_msgs/JointState", true);
      js.names = arm.joints;
      for (int adr : scene.arms()[c].qpos) js.values.push_back(qpos(adr, i));
      out.push_back(std::move(js));
    }
    if (demo.labelled()) {
      for (size_t c = 0; c < task.flows.size(); ++c) {
        const int id = demo.labels[c][static_cast<size_t>(i)];
        if (id == last_label[c]) continue;
        last_label[c] = id;
        BagMessage label = message(label_topic(task.flows[c].name), "std_msgs/String", false);
        label.text = set.mp_names[c][static_cast<size_t>(id)];
        out.push_back(std::move(label));
      }
    }
  }
  return out;
}

}  // namespace seqsync
