#include "seqsync/sim/scene.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "seqsync/data/error.hpp"
#include "sim_test_util.hpp"
#include "../file_util.hpp"

namespace seqsync::sim {
namespace {

namespace fs = std::filesystem;
using seqsync::test::read;

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// The source-tree scene with substrings replaced (every occurrence), written to `dir`.
fs::path edited_scene(const fs::path& dir, SceneKind kind, const std::string& from, const std::string& to) {
  std::string text = read(fs::path(SEQSYNC_MODELS_SOURCE_DIR) / scene_spec(kind).file);
  EXPECT_NE(text.find(from), std::string::npos) << from;
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  const fs::path p = dir / scene_spec(kind).file;
  write_text(p, text);
  return p;
}

std::string load_error(SceneKind kind, const fs::path& file) {
  try {
    SceneModel::load(kind, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, BoxSceneHasTheThesisArmsAndObjects) {
  const auto scene = load_scene(SceneKind::box);
  const SceneSpec& spec = scene->spec();
  ASSERT_EQ(spec.arms.size(), 2u);
  EXPECT_EQ(spec.arms[0].flow, "wam");
  EXPECT_EQ(spec.arms[1].flow, "schunk");
  for (const auto& arm : scene->arms()) {
    EXPECT_GE(arm.joints.size(), 6u);
    EXPECT_EQ(arm.actuators.size(), arm.joints.size());
    for (size_t i = 0; i < arm.joints.size(); ++i) EXPECT_LT(arm.lower[i], arm.upper[i]);
  }
  const auto& box = scene->box();
  EXPECT_GE(box.body, 0);
  EXPECT_NEAR(box.table_top, 0.75, 1e-9);
  // The drawer is to the left of the table, below it, and wide enough for the box.
  EXPECT_LT(box.drawer_max.x(), -0.25);
  EXPECT_LT(box.drawer_max.z(), box.table_top);
  for (int k = 0; k < 2; ++k) EXPECT_GT(box.drawer_max[k] - box.drawer_min[k], 2.5 * box.half_size.maxCoeff());
  EXPECT_EQ(scene->mujoco_model()->opt.timestep, 0.002);
  EXPECT_EQ(scene->mujoco_model()->opt.cone, mjCONE_ELLIPTIC);
}

TEST(Scene, OnlyTheBoxCollides) {
  // Contact filtering keeps the physics cheap: no geom pair without the box can touch.
  const auto scene = load_scene(SceneKind::box);
  const mjModel* m = scene->mujoco_model();
  const int box = scene->box().geom;
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b) {
      const bool can_touch =
          (m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a]);
      if (a != box && b != box) {
        EXPECT_FALSE(can_touch) << mj_id2name(m, mjOBJ_GEOM, a) << " " << mj_id2name(m, mjOBJ_GEOM, b);
      }
    }
}

TEST(Scene, SimpleSceneHasTwoThreeJointArms) {
  const auto scene = load_scene(SceneKind::simple);
  ASSERT_EQ(scene->arms().size(), 2u);
  EXPECT_EQ(scene->spec().arms[0].flow, "left");
  EXPECT_EQ(scene->spec().arms[1].flow, "right");
  EXPECT_EQ(scene->spec().arms[0].joints,
            (std::vector<std::string>{"left_shoulder_pitch", "left_shoulder_roll", "left_elbow"}));
  for (const auto& arm : scene->arms()) EXPECT_EQ(arm.joints.size(), 3u);
  EXPECT_FALSE(scene->spec().has_box);
}

TEST(Scene, TaskFeaturesAreTheIssuesNames) {
  const Task box = scene_task(SceneKind::box, 100.0);
  EXPECT_EQ(box.name, "box_picking");
  EXPECT_EQ(box.rate_hz, 100.0);
  EXPECT_EQ(box.features, (std::vector<std::string>{"wam.x", "wam.y", "wam.z", "schunk.x", "schunk.y", "schunk.z",
                                                    "box.x", "box.y", "box.z", "wam.contact", "schunk.contact"}));
  ASSERT_EQ(box.flows.size(), 2u);
  EXPECT_EQ(box.flows[0].controls, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(box.flows[0].contacts, (std::vector<int>{9}));
  EXPECT_EQ(box.flows[1].controls, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(box.flows[1].contacts, (std::vector<int>{10}));
  const Task simple = scene_task(SceneKind::simple, 50.0);
  EXPECT_EQ(simple.features, (std::vector<std::string>{"left.x", "left.y", "left.z", "right.x", "right.y", "right.z"}));
  EXPECT_TRUE(simple.flows[0].contacts.empty());
}

TEST(Scene, ParsesSceneNames) {
  SceneKind k = SceneKind::box;
  EXPECT_TRUE(parse_scene_kind("simple", k));
  EXPECT_EQ(k, SceneKind::simple);
  EXPECT_TRUE(parse_scene_kind("box", k));
  EXPECT_EQ(k, SceneKind::box);
  EXPECT_FALSE(parse_scene_kind("Box", k));
  EXPECT_STREQ(to_string(SceneKind::simple), "simple");
}

TEST(Scene, ModelsDirHonoursTheEnvironment) {
  test::ScratchDir dir;
  for (SceneKind k : {SceneKind::box, SceneKind::simple})
    fs::copy_file(fs::path(SEQSYNC_MODELS_SOURCE_DIR) / scene_spec(k).file, dir.path() / scene_spec(k).file);
  ::setenv("SEQSYNC_MODELS_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(models_dir(), dir.path());
  EXPECT_EQ(load_scene(SceneKind::simple)->file(), dir.path() / "simple_task.xml");
  ::setenv("SEQSYNC_MODELS_DIR", (dir.path() / "missing").c_str(), 1);
  EXPECT_THROW(models_dir(), InputError);
  ::unsetenv("SEQSYNC_MODELS_DIR");
  // Without the override the build tree's models/ is found.
  EXPECT_TRUE(fs::exists(models_dir() / "box_picking.xml"));
}

TEST(Scene, ValidationSaysWhatIsWrong) {
  test::ScratchDir dir;
  std::string e = load_error(SceneKind::box, edited_scene(dir.path(), SceneKind::box, "\"wam_j3\"", "\"wam_elbow\""));
  EXPECT_NE(e.find("joint named 'wam_j3'"), std::string::npos) << e;
  e = load_error(SceneKind::box, edited_scene(dir.path(), SceneKind::box, "timestep=\"0.002\"", "timestep=\"0.001\""));
  EXPECT_NE(e.find("timestep"), std::string::npos) << e;
  e = load_error(SceneKind::box, edited_scene(dir.path(), SceneKind::box, "<site name=\"schunk_hand\"",
                                              "<site name=\"schunk_palm_site\""));
  EXPECT_NE(e.find("site named 'schunk_hand'"), std::string::npos) << e;
  e = load_error(SceneKind::box, edited_scene(dir.path(), SceneKind::box, "<general name=\"wam_j5\" joint=\"wam_j5\"",
                                              "<general name=\"wam_j5\" joint=\"wam_j4\""));
  EXPECT_NE(e.find("actuator 'wam_j5' must drive joint 'wam_j5'"), std::string::npos) << e;
  e = load_error(SceneKind::box,
                 edited_scene(dir.path(), SceneKind::box, "<geom name=\"drawer_back\"", "<geom name=\"drawer_rear\""));
  EXPECT_NE(e.find("drawer_back"), std::string::npos) << e;
  e = load_error(SceneKind::simple, edited_scene(dir.path(), SceneKind::simple,
                                                 "<general name=\"right_elbow\" joint=\"right_elbow\"/>", ""));
  EXPECT_NE(e.find("actuator named 'right_elbow'"), std::string::npos) << e;
  e = load_error(SceneKind::simple, edited_scene(dir.path(), SceneKind::simple, "</mujoco>", ""));
  EXPECT_NE(e.find("MuJoCo cannot load the scene"), std::string::npos) << e;
  e = load_error(SceneKind::box, dir.path() / "nothing.xml");
  EXPECT_NE(e.find("scene file not found"), std::string::npos) << e;
  // The error names the file.
  EXPECT_EQ(e.rfind((dir.path() / "nothing.xml").string(), 0), 0u) << e;
}

TEST(Scene, MujocoErrorsThrowInsteadOfExiting) {
  install_mujoco_handlers();
  EXPECT_THROW(mju_error("test error"), std::runtime_error);
  mju_warning("test warning");
  EXPECT_EQ(last_mujoco_warning(), "test warning");
}

}  // namespace
}  // namespace seqsync::sim
