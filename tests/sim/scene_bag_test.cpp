// A teacher's demonstration as the ROS interface's messages (what ros teach records), and back:
// the scene's topic map, the messages against MuJoCo's own kinematics (orientations converted with
// Eigen, not mju_mat2Quat), and demo_from_bag on those messages giving the demonstration exactly.
// Scenes with a gripper (handover) check the grip command's topic.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>

#include "seqsync/ros/bag_import.hpp"
#include "seqsync/ros/scene_topic_map.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync {
namespace {

sim::TeacherRun teach_one(const std::shared_ptr<const sim::SceneModel>& scene) {
  sim::TeacherConfig c;
  c.scene = scene;
  c.demonstrations = 1;
  c.seed = 3;
  c.record_qpos = true;
  return sim::teach(c);
}

BagContents contents_of(std::vector<BagMessage> messages) {
  BagContents c;
  for (const BagMessage& m : messages) c.topic_types[m.topic] = m.type;
  c.messages = std::move(messages);
  return c;
}

TEST(SceneBagTest, TheSceneMapCoversTheSceneTaskAndReadsBack) {
  const auto scene = sim::load_scene("handover");
  const TopicMap map = scene_topic_map(scene->spec(), 100.0);
  const TopicMap back = parse_topic_map(topic_map_json(map), "map.json");
  EXPECT_EQ(topic_map_json(back), topic_map_json(map));
  for (size_t f = 0; f < map.task.features.size(); ++f)
    EXPECT_GE(map.source_of(static_cast<int>(f)), 0) << map.task.features[f];
  bool grip = false;
  for (const TopicSource& s : map.sources)
    if (s.kind == SourceKind::float64) {
      grip = true;
      EXPECT_EQ(s.topic.rfind("/seqsync/", 0), 0u);
      EXPECT_NE(s.topic.find("/grip"), std::string::npos);
    }
  EXPECT_TRUE(grip) << "the handover scene's flows have grippers";
  for (size_t c = 0; c < map.task.flows.size(); ++c) EXPECT_EQ(map.labels[c], label_topic(map.task.flows[c].name));
}

TEST(SceneBagTest, MessagesFollowTheDemonstrationAndMujocoKinematics) {
  const auto scene = sim::load_scene("box");
  const sim::TeacherRun run = teach_one(scene);
  const Demonstration& demo = run.set.demos[0];
  const std::vector<BagMessage> messages = demonstration_messages(*scene, run.set, demo, run.qpos[0]);
  const mjModel* m = scene->mujoco_model();
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  std::map<std::string, int> count;
  int sample = -1;
  for (const BagMessage& msg : messages) {
    ++count[msg.topic];
    if (msg.topic == "/tf") {
      ++sample;
      ASSERT_LT(sample, demo.num_samples());
      EXPECT_EQ(msg.receive, kTeachStartNs + std::llround(demo.t[sample] * 1e9));
      for (int k = 0; k < m->nq; ++k) d->qpos[k] = run.qpos[0](k, sample);
      mj_kinematics(m, d.get());
      ASSERT_EQ(msg.transforms.size(), scene->spec().arms.size());
      for (size_t c = 0; c < msg.transforms.size(); ++c) {
        const BagTransform& tr = msg.transforms[c];
        EXPECT_EQ(tr.parent, "world");
        EXPECT_EQ(tr.child, hand_frame(scene->spec().arms[c].flow));
        const int site = scene->arms()[c].site;
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * site);
        const Eigen::Quaterniond expected((Eigen::Matrix3d(R)));
        const Eigen::Quaterniond got(tr.pose[3], tr.pose[4], tr.pose[5], tr.pose[6]);
        EXPECT_NEAR(std::abs(expected.dot(got)), 1.0, 1e-9);
        // The position is the demonstration's feature: MuJoCo's site position as the last step left
        // it (computed before that step's integration), while qpos is after it; they differ by one
        // physics step's motion: at most twice the tick's motion scaled to one physics step.
        const Eigen::Vector3d pos(tr.pose[0], tr.pose[1], tr.pose[2]);
        const int f = run.set.task.feature_index(scene->spec().arms[c].flow + ".x");
        const int j = sample + 1 < demo.num_samples() ? sample + 1 : sample - 1;
        const double tick_motion = (demo.F.block<3, 1>(f, j) - demo.F.block<3, 1>(f, sample)).norm();
        const double bound = 2.0 * tick_motion * m->opt.timestep * run.set.task.rate_hz + 1e-6;
        EXPECT_LE((pos - Eigen::Vector3d(d->site_xpos + 3 * site)).norm(), bound) << "sample " << sample;
      }
    } else if (msg.type == "sensor_msgs/JointState") {
      EXPECT_EQ(msg.stamp, kTeachStartNs + std::llround(demo.t[sample] * 1e9));
      EXPECT_EQ(msg.names.size(), msg.values.size());
    }
  }
  const int n = demo.num_samples();
  EXPECT_EQ(count["/tf"], n);
  EXPECT_EQ(count["/box/pose"], n);
  EXPECT_EQ(count["/wam/contact"], n);
  EXPECT_EQ(count["/wam/joint_states"], n);
  // One label message at the start and one per change of MP.
  for (size_t c = 0; c < run.set.task.flows.size(); ++c) {
    int changes = 1;
    for (int i = 1; i < n; ++i)
      changes += demo.labels[c][static_cast<size_t>(i)] != demo.labels[c][static_cast<size_t>(i) - 1];
    EXPECT_EQ(count[label_topic(run.set.task.flows[c].name)], changes);
  }
}

TEST(SceneBagTest, ImportingTheMessagesGivesTheDemonstrationExactly) {
  for (const char* name : {"box", "handover"}) {
    const auto scene = sim::load_scene(name);
    const sim::TeacherRun run = teach_one(scene);
    const Demonstration& demo = run.set.demos[0];
    const TopicMap map = scene_topic_map(scene->spec(), run.set.task.rate_hz);
    const ParsedDemo back =
        demo_from_bag(map, contents_of(demonstration_messages(*scene, run.set, demo, run.qpos[0])), "demo_01.bag", {});
    ASSERT_EQ(back.demo.num_samples(), demo.num_samples()) << name;
    EXPECT_EQ(back.demo.name, demo.name);
    for (int i = 0; i < demo.num_samples(); ++i) ASSERT_EQ(back.demo.t[i], demo.t[i]) << name << " " << i;
    EXPECT_EQ(back.demo.F, demo.F) << name;
    for (size_t c = 0; c < run.set.task.flows.size(); ++c)
      for (int i = 0; i < demo.num_samples(); ++i)
        ASSERT_EQ(back.mp_names[c][static_cast<size_t>(back.demo.labels[c][static_cast<size_t>(i)])],
                  run.set.mp_names[c][static_cast<size_t>(demo.labels[c][static_cast<size_t>(i)])])
            << name << " flow " << c << " sample " << i;
  }
}

}  // namespace
}  // namespace seqsync
