#include "seqsync/sim/scene.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../file_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/sim/controller.hpp"
#include "seqsync/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace seqsync::sim {
namespace {

namespace fs = std::filesystem;
using seqsync::test::read;

const fs::path kModels = SEQSYNC_MODELS_SOURCE_DIR;

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Replaces every occurrence of `from` in `text` (which must hold it).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  EXPECT_NE(text.find(from), std::string::npos) << from;
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// A copy of a built-in scene (its scene file and robot file) in `dir`, with substrings of the
// scene file (json) or of the robot file (xml) replaced. Returns the scene file's path.
fs::path edited(const fs::path& dir, const std::string& scene, const std::string& from, const std::string& to,
                bool in_robot = false) {
  const std::string robot = scene == "box"        ? "box_picking.xml"
                            : scene == "handover" ? "handover.xml"
                                                  : "simple_task.xml";
  std::string json = read(kModels / (scene + ".json")), xml = read(kModels / robot);
  if (in_robot)
    xml = replaced(xml, from, to);
  else
    json = replaced(json, from, to);
  write_text(dir / robot, xml);
  write_text(dir / (scene + ".json"), json);
  return dir / (scene + ".json");
}

std::string load_error(const fs::path& file) {
  try {
    SceneModel::load(file.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, BoxSceneHasTheThesisArmsAndObjects) {
  const auto scene = load_scene("box");
  const SceneSpec& spec = scene->spec();
  EXPECT_EQ(scene->name(), "box");
  ASSERT_EQ(spec.arms.size(), 2u);
  EXPECT_EQ(spec.arms[0].flow, "wam");
  EXPECT_EQ(spec.arms[1].flow, "schunk");
  for (const auto& arm : scene->arms()) {
    EXPECT_GE(arm.joints.size(), 6u);
    EXPECT_EQ(arm.actuators.size(), arm.joints.size());
    for (size_t i = 0; i < arm.joints.size(); ++i) EXPECT_LT(arm.lower[i], arm.upper[i]);
  }
  ASSERT_EQ(scene->objects().size(), 1u);
  EXPECT_GE(scene->objects()[0].body, 0);
  // The drawer region (scene file) is the inner volume of the drawer's walls (MJCF).
  const mjModel* m = scene->mujoco_model();
  auto hi = [&](const char* g, int k) {
    const int id = mj_name2id(m, mjOBJ_GEOM, g);
    return m->geom_pos[3 * id + k] + m->geom_size[3 * id + k];
  };
  auto lo = [&](const char* g, int k) {
    const int id = mj_name2id(m, mjOBJ_GEOM, g);
    return m->geom_pos[3 * id + k] - m->geom_size[3 * id + k];
  };
  ASSERT_EQ(spec.regions.size(), 1u);
  const RegionSpec& drawer = spec.regions[0];
  EXPECT_NEAR(drawer.min.x(), hi("drawer_left", 0), 1e-9);
  EXPECT_NEAR(drawer.max.x(), lo("drawer_right", 0), 1e-9);
  EXPECT_NEAR(drawer.min.y(), hi("drawer_front", 1), 1e-9);
  EXPECT_NEAR(drawer.max.y(), lo("drawer_back", 1), 1e-9);
  EXPECT_NEAR(drawer.min.z(), hi("drawer_bottom", 2), 1e-9);
  EXPECT_NEAR(drawer.max.z(), hi("drawer_front", 2), 1e-9);
  EXPECT_EQ(m->opt.timestep, 0.002);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  // The teacher's order and the synchronisation points it demonstrates: Lift, MoveLeft, LetGo.
  EXPECT_EQ(spec.order[0], (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(spec.order[1], (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(spec.sync_points.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(spec.sync_points[k].first.flow, 0);
    EXPECT_EQ(spec.sync_points[k].first.from, k + 1);
    EXPECT_EQ(spec.sync_points[k].second.flow, 1);
    EXPECT_EQ(spec.sync_points[k].second.from, k);
  }
}

TEST(Scene, OnlyTheBoxCollides) {
  // Contact filtering keeps the physics cheap: no geom pair without the box can touch.
  const auto scene = load_scene("box");
  const mjModel* m = scene->mujoco_model();
  const int box = mj_name2id(m, mjOBJ_GEOM, "box");
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b) {
      const bool can_touch =
          (m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a]);
      if (a != box && b != box) {
        EXPECT_FALSE(can_touch) << mj_id2name(m, mjOBJ_GEOM, a) << " " << mj_id2name(m, mjOBJ_GEOM, b);
      }
    }
}

TEST(Scene, SimpleSceneHasTwoThreeJointArmsAndTwoVariants) {
  const auto scene = load_scene("simple");
  ASSERT_EQ(scene->arms().size(), 2u);
  EXPECT_EQ(scene->spec().arms[0].flow, "left");
  EXPECT_EQ(scene->spec().arms[1].flow, "right");
  EXPECT_EQ(scene->spec().arms[0].joints,
            (std::vector<std::string>{"left_shoulder_pitch", "left_shoulder_roll", "left_elbow"}));
  for (const auto& arm : scene->arms()) EXPECT_EQ(arm.joints.size(), 3u);
  EXPECT_TRUE(scene->objects().empty());
  EXPECT_EQ(scene->spec().teacher.variants.size(), 2u);
  // AboveHead is the one synchronisation point (Sideways follows after a long wait).
  ASSERT_EQ(scene->spec().sync_points.size(), 1u);
  EXPECT_EQ(scene->spec().sync_points[0].first.from, 1);
  EXPECT_EQ(scene->spec().sync_points[0].second.from, 1);
}

TEST(Scene, TaskFeaturesAreTheIssuesNames) {
  const Task box = scene_task(load_scene("box")->spec(), 100.0);
  EXPECT_EQ(box.name, "box_picking");
  EXPECT_EQ(box.rate_hz, 100.0);
  EXPECT_EQ(box.features, (std::vector<std::string>{"wam.x", "wam.y", "wam.z", "schunk.x", "schunk.y", "schunk.z",
                                                    "box.x", "box.y", "box.z", "wam.contact", "schunk.contact"}));
  ASSERT_EQ(box.flows.size(), 2u);
  EXPECT_EQ(box.flows[0].controls, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(box.flows[0].contacts, (std::vector<int>{9}));
  EXPECT_EQ(box.flows[1].controls, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(box.flows[1].contacts, (std::vector<int>{10}));
  const Task simple = scene_task(load_scene("simple")->spec(), 50.0);
  EXPECT_EQ(simple.features, (std::vector<std::string>{"left.x", "left.y", "left.z", "right.x", "right.y", "right.z"}));
  EXPECT_TRUE(simple.flows[0].contacts.empty());
}

TEST(Scene, ScenesAreNamedOrGivenByPath) {
  EXPECT_EQ(builtin_scenes(), (std::vector<std::string>{"box", "handover", "simple", "tray"}));
  EXPECT_EQ(resolve_scene("box"), kModels / "box.json");
  EXPECT_EQ(resolve_scene("some/where.json"), fs::path("some/where.json"));
  try {
    resolve_scene("Box");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("built-in scenes: box, handover, simple, tray"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(load_scene((kModels / "simple.json").string())->name(), "simple");
}

TEST(Scene, ModelsDirHonoursTheEnvironment) {
  test::ScratchDir dir;
  for (const char* f : {"box.json", "box_picking.xml", "simple.json", "simple_task.xml"})
    fs::copy_file(kModels / f, dir.path() / f);
  ::setenv("SEQSYNC_MODELS_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(models_dir(), dir.path());
  EXPECT_EQ(load_scene("simple")->file(), dir.path() / "simple.json");
  ::setenv("SEQSYNC_MODELS_DIR", (dir.path() / "missing").c_str(), 1);
  EXPECT_THROW(models_dir(), InputError);
  ::unsetenv("SEQSYNC_MODELS_DIR");
  // Without the override the build tree's models/ is found.
  EXPECT_TRUE(fs::exists(models_dir() / "box_picking.xml"));
}

// The human-like teacher's reaction times are the scene file's (docs/formats.md, "Teacher").
TEST(Scene, ReactionTimesAreRead) {
  test::ScratchDir dir;
  const auto scene = load_scene(edited(dir.path(), "box", "\"max_duration\": 30",
                                       "\"max_duration\": 30, \"reaction\": {\"mean\": 0.1, \"std\": 0, \"max\": 0.2}")
                                    .string());
  EXPECT_DOUBLE_EQ(scene->spec().teacher.reaction_mean, 0.1);
  EXPECT_DOUBLE_EQ(scene->spec().teacher.reaction_std, 0.0);
  EXPECT_DOUBLE_EQ(scene->spec().teacher.reaction_max, 0.2);
}

// Every error names the scene file, the field path and what is wrong.
TEST(Scene, SceneFileErrorsNameFileFieldAndProblem) {
  test::ScratchDir dir;
  auto expect_error = [&](const fs::path& scene, const std::string& what) {
    const std::string e = load_error(scene);
    EXPECT_EQ(e.rfind(scene.string() + ": ", 0), 0u) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  // A joint name not in the MJCF.
  expect_error(edited(dir.path(), "box", "\"wam_j3\"", "\"wam_elbow\""),
               "flows[0].joints[2]: no joint 'wam_elbow' in box_picking.xml");
  // A goal frame naming no object.
  expect_error(edited(dir.path(), "box", "\"frame\": \"box\"", "\"frame\": \"crate\""),
               "flows[0].mps[0].frame: goal frame 'crate' is neither \"world\" nor an object of the scene");
  // Conditions naming an unknown MP or flow.
  expect_error(edited(dir.path(), "box", "{\"started\": \"wam.Lift\"}", "{\"started\": \"wam.Lfit\"}"),
               "teacher.flows.schunk[1].when.started: flow 'wam' has no MP 'Lfit'");
  expect_error(edited(dir.path(), "box", "{\"started\": \"wam.MoveLeft\"}", "{\"started\": \"barrett.MoveLeft\"}"),
               "teacher.flows.schunk[2].when.started: no flow named 'barrett'");
  expect_error(edited(dir.path(), "box", "{\"condition\": \"both_at_Lift\"}", "{\"condition\": \"both_at_lift\"}"),
               "teacher.flows.wam[3].when.condition: no condition named 'both_at_lift'");
  // Malformed values.
  expect_error(edited(dir.path(), "box", "\"start\": [-0.05, -0.28, 0.95]", "\"start\": [-0.05, -0.28]"),
               "flows[0].start: expected 3 finite numbers [x, y, z]");
  expect_error(edited(dir.path(), "box", "\"wait\": [0.5, 2.5]", "\"wait\": [2.5, 0.5]"),
               "teacher.flows.wam[1].wait: expected an interval [lo, hi] with lo <= hi");
  expect_error(edited(dir.path(), "box", "\"max_duration\": 30", "\"max_duration\": 30, \"reaction\": {\"max\": 0.01}"),
               "teacher.reaction: \"max\" must not be below \"mean\"");
  expect_error(edited(dir.path(), "box", "\"max_duration\": 30", "\"max_duration\": 30, \"reaction\": {\"mean\": -1}"),
               "teacher.reaction.mean: expected a number in [0, 5]");
  expect_error(edited(dir.path(), "box", "\"time_limit\": 60", "\"time_limit\": \"60\""),
               "outcome.time_limit: expected a number, found a string");
  expect_error(
      edited(dir.path(), "box", "\"hand_site\": \"wam_hand\"", "\"hand_site\": \"wam_hand\", \"hand_sight\": 1"),
      "flows[0].hand_sight: unknown field");
  expect_error(edited(dir.path(), "box", "\"format\": \"seqsync-scene\"", "\"format\": \"seqsync-model\""),
               "format: is 'seqsync-model', expected 'seqsync-scene'");
  expect_error(edited(dir.path(), "box", "\"mjcf\": \"box_picking.xml\"", "\"mjcf\": \"nothing.xml\""),
               "robot.mjcf: no such file");
  expect_error(
      edited(dir.path(), "box", "\"between\": [\"wam_hand\", \"box\"]", "\"between\": [\"wam_hand\", \"crate\"]"),
      "contacts[0].between[1]: no geom group named 'crate'");
  expect_error(edited(dir.path(), "box", "\"schunk_hand\": [\"schunk_palm\", \"schunk_fence\"]",
                      "\"schunk_hand\": [\"schunk_palm\", \"schunk_fingers\"]"),
               "geom_groups.schunk_hand[1]: no geom 'schunk_fingers' in box_picking.xml");
  // A robot file that does not match: an actuator driving the wrong joint, a missing site.
  expect_error(edited(dir.path(), "box", "<general name=\"wam_j5\" joint=\"wam_j5\"",
                      "<general name=\"wam_j5\" joint=\"wam_j4\"", true),
               "flows[0].joints[4]: actuator 'wam_j5' must drive joint 'wam_j5'");
  expect_error(edited(dir.path(), "box", "<site name=\"schunk_hand\"", "<site name=\"schunk_palm_site\"", true),
               "flows[1].hand_site: no site 'schunk_hand' in box_picking.xml");
  expect_error(edited(dir.path(), "simple", "<general name=\"right_elbow\" joint=\"right_elbow\"/>", "", true),
               "flows[1].joints[2]: no actuator named 'right_elbow'");
  expect_error(edited(dir.path(), "simple", "</mujoco>", "", true), "MuJoCo cannot load");
  expect_error(dir.path() / "nothing.json", "scene file not found");
}

// A flow's gripper is one more actuator and one more control, <flow>.grip, after its hand position.
TEST(Scene, GrippersAreControlsAfterTheHandPosition) {
  const auto scene = load_scene("handover");
  const Task task = scene_task(scene->spec(), 100.0);
  EXPECT_EQ(task.features, (std::vector<std::string>{"giver.x", "giver.y", "giver.z", "giver.grip", "receiver.x",
                                                     "receiver.y", "receiver.z", "receiver.grip", "block.x", "block.y",
                                                     "block.z", "giver.contact", "receiver.contact"}));
  ASSERT_EQ(task.flows.size(), 2u);
  EXPECT_EQ(task.flows[0].controls, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(task.flows[1].controls, (std::vector<int>{4, 5, 6, 7}));
  EXPECT_EQ(task.flows[0].contacts, (std::vector<int>{11}));
  EXPECT_EQ(task.flows[1].contacts, (std::vector<int>{12}));
  // The grip is a command the flow sets, not a state it senses.
  EXPECT_EQ(task.flows[0].commands, (std::vector<int>{3}));
  EXPECT_EQ(task.flows[1].commands, (std::vector<int>{7}));
  const mjModel* m = scene->mujoco_model();
  for (size_t c = 0; c < 2; ++c) {
    const int g = scene->arms()[c].gripper;
    ASSERT_GE(g, 0);
    EXPECT_EQ(m->actuator_trntype[g], mjTRN_BODY);  // MuJoCo's adhesion
    EXPECT_EQ(mj_id2name(m, mjOBJ_ACTUATOR, g), scene->spec().arms[c].gripper);
  }
  // The MPs say whether the gripper is closed; the ground-truth goals carry it as their 4th value.
  const ArmSpec& giver = scene->spec().arms[0];
  EXPECT_FALSE(giver.mps[1].grip);  // Reach
  EXPECT_TRUE(giver.mps[2].grip);   // Grasp
  const GoalSet goals = scene_goals(scene->spec());
  EXPECT_EQ(goals.find("giver", "Grasp")->goal.size(), 4);
  EXPECT_EQ(goals.find("giver", "Grasp")->goal[3], 1.0);
  EXPECT_EQ(goals.find("giver", "Release")->goal[3], 0.0);
  // Scenes without grippers keep three controls per flow.
  const Task box = scene_task(load_scene("box")->spec(), 100.0);
  EXPECT_EQ(box.flows[1].controls, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(box.flows[1].commands.empty());
  EXPECT_EQ(load_scene("box")->arms()[0].gripper, -1);
}

TEST(Scene, GripperErrorsNameFileFieldAndProblem) {
  test::ScratchDir dir;
  auto expect_error = [&](const fs::path& scene, const std::string& what) {
    const std::string e = load_error(scene);
    EXPECT_EQ(e.rfind(scene.string() + ": ", 0), 0u) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  expect_error(edited(dir.path(), "handover", "\"actuator\": \"giver_suction\"", "\"actuator\": \"giver_vacuum\""),
               "flows[0].gripper.actuator: no actuator 'giver_vacuum' in handover.xml");
  expect_error(edited(dir.path(), "handover", "\"actuator\": \"giver_suction\"", "\"actuator\": \"giver_j6\""),
               "flows[0].gripper.actuator: actuator 'giver_j6' is the servo of a flow joint");
  expect_error(edited(dir.path(), "handover", "\"actuator\": \"giver_suction\"", "\"actuator\": \"receiver_suction\""),
               "flows[1].gripper.actuator: actuator 'receiver_suction' is already another flow's");
  expect_error(
      edited(dir.path(), "handover", "\"actuator\": \"receiver_suction\"",
             "\"actuator\": \"receiver_suction\", \"closed\": 2"),
      "flows[1].gripper: the open and closed commands must be inside the ctrlrange of 'receiver_suction' [0, 1]");
  expect_error(edited(dir.path(), "handover", "\"actuator\": \"giver_suction\"",
                      "\"actuator\": \"giver_suction\", \"force\": 1"),
               "flows[0].gripper.force: unknown field");
  // grip on an MP of a flow without a gripper.
  expect_error(edited(dir.path(), "box", "{\"name\": \"Lift\", \"goal\": [0, 0.083, 1.00]}",
                      "{\"name\": \"Lift\", \"goal\": [0, 0.083, 1.00], \"grip\": true}"),
               "flows[0].mps[2].grip: flow 'wam' has no gripper");
  // Every actuator is a flow joint's servo or a flow's gripper.
  expect_error(
      edited(dir.path(), "box", "</actuator>",
             "<adhesion name=\"suction\" body=\"wam_hand\" ctrlrange=\"0 1\" gain=\"5\"/></actuator>", true),
      "box_picking.xml has 13 actuators; expected one position servo per flow joint plus one per gripper (12 + 0)");
  expect_error(edited(dir.path(), "handover", "\"gripper\": {\"actuator\": \"receiver_suction\"},", ""),
               "flows[1].mps[2].grip: flow 'receiver' has no gripper");
}

TEST(Scene, MujocoErrorsThrowInsteadOfExiting) {
  install_mujoco_handlers();
  EXPECT_THROW(mju_error("test error"), std::runtime_error);
  mju_warning("test warning");
  EXPECT_EQ(last_mujoco_warning(), "test warning");
}

}  // namespace
}  // namespace seqsync::sim

namespace seqsync::sim {
namespace {

// A URDF robot of two 3-joint arms, its environment (floor, a free box) and a scene file naming
// hand sites (URDF has none) and a geom group by body (URDF geoms have no names).
std::string urdf_arm(const std::string& side, double y) {
  std::string s;
  const char* axes[3] = {"0 0 1", "0 1 0", "0 1 0"};
  const char* origins[3] = {"0 0 0.1", "0 0 0.1", "0 0 0.3"};
  std::string parent = "base";
  for (int j = 1; j <= 3; ++j) {
    const std::string link = side + "_link" + std::to_string(j);
    const std::string origin = j == 1 ? "0 " + std::to_string(y) + " 0.1" : origins[j - 1];
    s += "<joint name=\"" + side + "_j" + std::to_string(j) + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + link + "\"/><origin xyz=\"" + origin + "\"/><axis xyz=\"" + axes[j - 1] +
         "\"/><limit lower=\"-2.5\" upper=\"2.5\" effort=\"50\" velocity=\"5\"/></joint>\n";
    s += "<link name=\"" + link +
         "\"><inertial><origin xyz=\"0 0 0.15\"/><mass value=\"0.5\"/><inertia ixx=\"0.004\" iyy=\"0.004\" "
         "izz=\"0.001\" "
         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin xyz=\"0 0 0.15\"/><geometry><box size=\"0.04 "
         "0.04 0.3\"/></geometry></collision></link>\n";
    parent = link;
  }
  return s;
}

TEST(Scene, UrdfRobotsGetServosSitesAndBodyGeomGroups) {
  test::ScratchDir dir;
  write_text(dir.path() / "arms.urdf",
             "<robot name=\"arms\"><link name=\"base\"><inertial><mass value=\"5\"/><inertia ixx=\"0.1\" iyy=\"0.1\" "
             "izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n" +
                 urdf_arm("l", 0.3) + urdf_arm("r", -0.3) + "</robot>\n");
  write_text(dir.path() / "world.xml",
             "<mujoco><option timestep=\"0.002\"/><worldbody><geom name=\"floor\" type=\"plane\" size=\"2 2 0.1\"/>"
             "<body name=\"crate\" pos=\"0.5 0 0.05\"><freejoint/><geom name=\"crate\" type=\"box\" size=\"0.05 0.05 "
             "0.05\" mass=\"0.2\"/></body></worldbody></mujoco>\n");
  auto flow = [](const std::string& side) {
    return "{\"name\": \"" + side + "\", \"joints\": [\"" + side + "_j1\", \"" + side + "_j2\", \"" + side +
           "_j3\"], \"hand_site\": \"" + side +
           "_hand\", \"start\": [0, 0, 0], \"home\": [0, 0.4, 0.8], \"mps\": "
           "[{\"name\": \"Init\", \"goal\": [0, 0, 0]}]}";
  };
  const std::string scene =
      std::string(
          "{\"format\": \"seqsync-scene\", \"version\": 1, \"robot\": {\"urdf\": \"arms.urdf\", "
          "\"environment\": \"world.xml\", \"servo\": {\"kp\": 200, \"kv\": 10}, \"sites\": {\"l_hand\": "
          "{\"body\": \"l_link3\", \"pos\": [0, 0, 0.3]}, \"r_hand\": {\"body\": \"r_link3\", \"pos\": [0, 0, "
          "0.3]}}}, \"flows\": [") +
      flow("l") + ", " + flow("r") +
      "], \"objects\": [{\"name\": \"crate\", \"body\": \"crate\"}], \"geom_groups\": {\"l_hand\": [\"body:l_link3\"], "
      "\"crate\": [\"crate\"]}, \"contacts\": [{\"feature\": \"l.contact\", \"flow\": \"l\", \"between\": [\"l_hand\", "
      "\"crate\"]}], \"teacher\": {\"flows\": {\"l\": [{\"mp\": \"Init\"}], \"r\": [{\"mp\": \"Init\"}]}}, "
      "\"outcome\": "
      "{\"rules\": [{\"success\": true, \"when\": {\"reached\": \"l.Init\"}}]}}";
  write_text(dir.path() / "scene.json", scene);
  SceneSpec spec = read_scene_file(dir.path() / "scene.json");
  EXPECT_EQ(spec.name, dir.path().filename().string());  // a scene.json is named after its folder
  const auto first = SceneModel::load(spec);
  const mjModel* m = first->mujoco_model();
  // One position servo per flow joint, with the scene file's gains; the sites are where asked.
  ASSERT_EQ(m->nu, 6);
  for (const auto& arm : first->arms())
    for (int a : arm.actuators) {
      EXPECT_DOUBLE_EQ(m->actuator_gainprm[a * mjNGAIN], 200.0);
      EXPECT_DOUBLE_EQ(m->actuator_biasprm[a * mjNBIAS + 2], -10.0);
    }
  const int site = first->arms()[0].site;
  EXPECT_EQ(m->site_bodyid[site], mj_name2id(m, mjOBJ_BODY, "l_link3"));
  EXPECT_DOUBLE_EQ(m->site_pos[3 * site + 2], 0.3);
  // The body's geom joins the group.
  ASSERT_EQ(first->spec().geom_groups[1].name, "l_hand");  // groups are in name order
  ASSERT_EQ(first->geom_groups()[1].size(), 1u);
  EXPECT_EQ(m->geom_bodyid[first->geom_groups()[1][0]], mj_name2id(m, mjOBJ_BODY, "l_link3"));
  // The start postures: the hands where the home posture puts them; then it simulates.
  for (int c = 0; c < 2; ++c) {
    TaskSpaceController ctl(first, c);
    spec.arms[c].start = ctl.hand_position(spec.arms[c].home);
  }
  Simulation sim(SceneModel::load(spec));
  EXPECT_EQ(sim.task().features, (std::vector<std::string>{"l.x", "l.y", "l.z", "r.x", "r.y", "r.z", "crate.x",
                                                           "crate.y", "crate.z", "l.contact"}));
  for (int k = 0; k < 50; ++k) ASSERT_EQ(sim.control_tick(), SimStatus::ok) << sim.error();
  EXPECT_LT((sim.hand_position(0) - spec.arms[0].start).norm(), 0.01);
  // A site on a link the URDF lacks is an error naming the field.
  spec.sites[0].body = "l_link9";
  try {
    SceneModel::load(spec);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.sites.l_hand.body: no body (URDF link) 'l_link9'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seqsync::sim
