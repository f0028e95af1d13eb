#include "seqsync/eval/view.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::eval {
namespace {

namespace fs = std::filesystem;

// A sync model of the box task from a few demonstrations and one closed-loop run of it.
struct BoxRun {
  std::shared_ptr<const sim::SceneModel> scene = sim::load_scene("box");
  SkillModel model;
  ReproduceRun run;
  BoxRun() {
    sim::TeacherConfig tc;
    tc.scene = scene;
    tc.demonstrations = 3;
    tc.seed = 3;
    model = learn(sim::teach(tc).set, LearnerConfig{});
    sim::Simulation simulation(scene);
    ReproduceConfig rc;
    rc.start_offsets = {0.0, 0.5};
    run = reproduce(model, simulation, rc);
  }
};

const BoxRun& box_run() {
  static const BoxRun r;
  return r;
}

// The rotation of a MuJoCo quaternion (w, x, y, z).
Eigen::Matrix3d rotation(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix(); }

// MuJoCo's own renderer decides what is visible: the geoms mjv_updateScene puts into the scene
// with the default options are the ones the replay must draw.
TEST(View, ExportsTheGeomsMujocosRendererShows) {
  const auto scene = sim::load_scene("box");
  const mjModel* m = scene->mujoco_model();
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  mj_forward(m, d.get());
  mjvOption option;
  mjv_defaultOption(&option);
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 2000);
  mjv_updateScene(m, d.get(), &option, nullptr, &camera, mjCAT_ALL, &scn);
  std::set<int> shown;  // geom ids
  for (int i = 0; i < scn.ngeom; ++i)
    if (scn.geoms[i].objtype == mjOBJ_GEOM) shown.insert(scn.geoms[i].objid);
  mjv_freeScene(&scn);

  const ViewScene view = export_scene(*scene);
  std::set<int> exported;
  for (const ViewGeom& g : view.geoms) exported.insert(g.geom);
  EXPECT_EQ(exported, shown);
  EXPECT_EQ(view.geoms.size(), shown.size());
  EXPECT_GT(view.geoms.size(), 10u);  // floor, table, drawer, box, two arms
  std::set<std::string> types;
  for (const ViewGeom& g : view.geoms) types.insert(g.type);
  for (const char* t : {"plane", "box", "capsule", "cylinder", "sphere"}) EXPECT_TRUE(types.count(t)) << t;
  // The box and every arm link move; the floor's body (the world) does not.
  ASSERT_EQ(view.bodies.size(), view.moving.size());
  for (size_t b = 0; b < view.bodies.size(); ++b) {
    EXPECT_EQ(view.moving[b], m->body_weldid[view.bodies[b]] != 0) << view.body_names[b];
    if (view.body_names[b] == "box") {
      EXPECT_TRUE(view.moving[b]);
    }
  }
}

// The page places each geom at (body pose) * (geom pose in the body): with the exported numbers
// that must be where MuJoCo's forward dynamics puts the geom, at every recorded tick checked.
TEST(View, BodyPosesComposeToMujocosGeomPoses) {
  const BoxRun& r = box_run();
  const mjModel* m = r.scene->mujoco_model();
  const ViewScene view = export_scene(*r.scene);
  ASSERT_EQ(r.run.qpos.rows(), m->nq);
  ASSERT_EQ(r.run.qpos.cols(), static_cast<Eigen::Index>(r.run.t.size()));
  const Eigen::MatrixXd poses = body_poses(*r.scene, view, r.run.qpos);
  ASSERT_EQ(poses.rows(), 7 * static_cast<Eigen::Index>(view.bodies.size()));

  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  std::vector<int> ids;
  for (const ViewGeom& g : view.geoms) ids.push_back(g.geom);
  for (Eigen::Index i = 0; i < r.run.qpos.cols(); i += 97) {
    for (int k = 0; k < m->nq; ++k) d->qpos[k] = r.run.qpos(k, i);
    mj_forward(m, d.get());
    for (size_t k = 0; k < view.geoms.size(); ++k) {
      const ViewGeom& g = view.geoms[k];
      const Eigen::Vector3d body_pos = poses.block(7 * g.body, i, 3, 1);
      const Eigen::Vector4d body_quat = poses.block(7 * g.body + 3, i, 4, 1);
      const Eigen::Matrix3d body_rot = rotation(body_quat.data());
      const Eigen::Vector3d world = body_pos + body_rot * g.pos;
      const Eigen::Matrix3d world_rot = body_rot * rotation(g.quat.data());
      const Eigen::Vector3d mj_pos(d->geom_xpos + 3 * ids[k]);
      Eigen::Matrix3d mj_rot;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) mj_rot(a, b) = d->geom_xmat[9 * ids[k] + 3 * a + b];
      EXPECT_LT((world - mj_pos).norm(), 1e-9) << "geom " << ids[k] << " at tick " << i;
      EXPECT_LT((world_rot - mj_rot).norm(), 1e-9) << "geom " << ids[k] << " at tick " << i;
    }
  }
  EXPECT_THROW(body_poses(*r.scene, view, Eigen::MatrixXd::Zero(m->nq + 1, 2)), ConfigError);
}

// qpos is recorded at the ticks of the features: forward kinematics of each recorded qpos puts the
// hands where the recorded features say they were. The features are those of the tick's last
// physics step's kinematics (one of five steps earlier than its integrated qpos), so the hand may be
// off by a fifth of its motion over the tick, never by half of it (the next or the previous tick).
TEST(View, RecordedQposMatchesTheRecordedFeatures) {
  const BoxRun& r = box_run();
  const mjModel* m = r.scene->mujoco_model();
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  const Task& task = r.model.task;
  int moving = 0;
  for (Eigen::Index i = 1; i + 1 < r.run.qpos.cols(); i += 7) {
    for (int k = 0; k < m->nq; ++k) d->qpos[k] = r.run.qpos(k, i);
    mj_kinematics(m, d.get());
    for (size_t c = 0; c < r.scene->arms().size(); ++c) {
      const int site = r.scene->arms()[c].site;
      const std::string flow = task.flows[c].name;
      const auto hand = [&](Eigen::Index tick) {
        Eigen::Vector3d x;
        for (int a = 0; a < 3; ++a) x[a] = r.run.features.F(task.feature_index(flow + "." + "xyz"[a]), tick);
        return x;
      };
      const Eigen::Vector3d fk(d->site_xpos + 3 * site);
      const double step = std::max((hand(i + 1) - hand(i)).norm(), (hand(i) - hand(i - 1)).norm());
      EXPECT_LE((fk - hand(i)).norm(), 0.5 * step + 1e-9) << flow << " at tick " << i;
      moving += step > 1e-4 ? 1 : 0;
    }
  }
  EXPECT_GT(moving, 20);  // the check saw the hands move
}

// Sync events are ticks on which every member flow of the group changed its MP.
TEST(View, SyncEventsAreJointSwitchesOfTheGroupsMembers) {
  const BoxRun& r = box_run();
  ASSERT_FALSE(r.model.sync_groups.empty());
  ASSERT_FALSE(r.run.sync_events.empty());
  const Replay replay = replay_of(r.model, r.run, "box");
  ASSERT_EQ(replay.sync_events.size(), r.run.sync_events.size());
  for (size_t e = 0; e < r.run.sync_events.size(); ++e) {
    const SyncEvent& event = r.run.sync_events[e];
    ASSERT_GT(event.tick, 0);
    EXPECT_DOUBLE_EQ(r.run.t[static_cast<size_t>(event.tick)], event.time);
    std::set<int> flows;
    for (const TransitionId& id : r.model.sync_groups[static_cast<size_t>(event.group)]) flows.insert(id.flow);
    EXPECT_EQ(replay.sync_events[e].flows.size(), flows.size());
    for (int c : flows) {
      const auto& nodes = r.run.nodes[static_cast<size_t>(c)];
      EXPECT_NE(nodes[static_cast<size_t>(event.tick)], nodes[static_cast<size_t>(event.tick - 1)])
          << r.model.flows[static_cast<size_t>(c)].name << " did not switch at the event of " << event.time << " s";
    }
  }
}

// The page's data: frames at the asked rate, one pose per moving body, one timeline bar per MP
// activation, the sync events, and the element ids the controls are found by.
TEST(View, ReplayHtmlHoldsFramesTimelineAndControls) {
  const BoxRun& r = box_run();
  const Replay replay = replay_of(r.model, r.run, "sync </script> on box");
  ViewConfig config;
  config.frame_rate = 20;
  const std::string html = replay_html(*r.scene, replay, "box-1", config);
  for (const char* id : {"view-box-1-canvas", "view-box-1-play", "view-box-1-scrub", "view-box-1-speed",
                         "view-box-1-time", "view-box-1-timeline", "view-box-1-data"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  const std::string open = "<script type=\"application/json\" id=\"view-box-1-data\">";
  const size_t start = html.find(open) + open.size();
  const size_t end = html.find("</script>", start);
  ASSERT_NE(end, std::string::npos);
  const nlohmann::json data = nlohmann::json::parse(html.substr(start, end - start));  // "</" was escaped

  const double duration = r.run.t.back() - r.run.t.front();
  const auto& frames = data.at("frames");
  const size_t n = frames.at("t").size();
  EXPECT_NEAR(static_cast<double>(n), duration * 20 + 1, 2.0);
  EXPECT_DOUBLE_EQ(frames.at("t").back().get<double>(), std::round(r.run.t.back() * 1e4) / 1e4);
  const ViewScene view = export_scene(*r.scene);
  size_t moving = 0;
  for (bool b : view.moving) moving += b ? 1 : 0;
  ASSERT_EQ(frames.at("poses").size(), n);
  for (const auto& pose : frames.at("poses")) EXPECT_EQ(pose.size(), 7 * moving);
  EXPECT_EQ(data.at("geoms").size(), view.geoms.size());
  EXPECT_EQ(data.at("title"), "sync </script> on box");

  const auto& flows = data.at("timeline").at("flows");
  ASSERT_EQ(flows.size(), r.model.flows.size());
  for (size_t c = 0; c < flows.size(); ++c) {
    // Bars: the runs of equal active nodes after the flow's start.
    size_t runs = 0;
    const auto& nodes = r.run.nodes[c];
    for (size_t i = 0; i < nodes.size(); ++i) runs += nodes[i] >= 0 && (i == 0 || nodes[i] != nodes[i - 1]) ? 1 : 0;
    EXPECT_EQ(flows[c].at("bars").size(), runs) << flows[c].at("name");
  }
  EXPECT_EQ(flows[1].at("bars")[0].at("from").get<double>(), 0.5);  // the second flow started late
  EXPECT_EQ(data.at("timeline").at("events").size(), r.run.sync_events.size());

  EXPECT_THROW(replay_html(*r.scene, replay, "bad id"), ConfigError);
  config.frame_rate = 0;
  EXPECT_THROW(replay_html(*r.scene, replay, "x", config), ConfigError);
}

// A run folder written as reproduce writes it reads back to the same replay; a qpos.csv of
// another scene is refused, naming the file and its header line.
TEST(View, RunFolderRoundTripAndRefusals) {
  const BoxRun& r = box_run();
  const fs::path dir = fs::temp_directory_path() / ("seqsync_view_test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; };
  write("scene.txt", "box\n");
  write("qpos.csv", qpos_csv(*r.scene, r.run.t, r.run.qpos));
  std::string act = "t";
  for (const auto& f : r.model.flows) act += "," + f.name;
  act += "\n";
  for (size_t i = 0; i < r.run.t.size(); ++i) {
    act += std::to_string(r.run.t[i]);
    for (size_t c = 0; c < r.model.flows.size(); ++c)
      act += "," + (r.run.nodes[c][i] >= 0 ? r.model.flows[c].nodes[static_cast<size_t>(r.run.nodes[c][i])].mp : "");
    act += "\n";
  }
  write("activations.csv", act);
  write("result.json", R"({"outcome": "success", "reason": null, "sync_events": [{"group": 0, "time": 1.5,
      "transitions": [{"flow": "wam", "from": "Push", "to": "Lift", "occurrence": 1}]}]})");
  const RunFolder run = read_run_folder(dir);
  EXPECT_EQ(run.scene->name(), "box");
  EXPECT_EQ(run.replay.qpos, r.run.qpos);  // number_text: exact
  EXPECT_EQ(run.replay.t, r.run.t);
  ASSERT_EQ(run.replay.rows.size(), r.model.flows.size());
  for (size_t c = 0; c < r.model.flows.size(); ++c)
    for (size_t i = 0; i < r.run.t.size(); ++i) {
      const int node = r.run.nodes[c][i];
      const int read = run.replay.rows[c].nodes[i];
      ASSERT_EQ(node < 0, read < 0);
      if (node >= 0) {
        EXPECT_EQ(run.replay.rows[c].mps[static_cast<size_t>(read)], r.model.flows[c].nodes[node].mp);
      }
    }
  ASSERT_EQ(run.replay.sync_events.size(), 1u);
  EXPECT_EQ(run.replay.sync_events[0].flows, std::vector<std::string>{"wam"});

  write("scene.txt", "simple\n");
  try {
    read_run_folder(dir);
    ADD_FAILURE() << "a qpos.csv of another scene was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "qpos.csv").string() + ":1: the columns are not the simple scene's"),
              std::string::npos)
        << e.what();
  }
  fs::remove(dir / "scene.txt");
  EXPECT_THROW(read_run_folder(dir), InputError);
  fs::remove_all(dir);
  EXPECT_THROW(read_run_folder(dir), InputError);
}

// The teacher's recorded qpos (teach --poses) sits at its samples' features, as the reproduction's,
// and a set written with it replays its demonstration's labels as the timeline.
TEST(View, TaughtDemonstrationPosesAndTheirReplay) {
  sim::TeacherConfig tc;
  tc.scene = sim::load_scene("simple");
  tc.demonstrations = 1;
  tc.record_qpos = true;
  const sim::TeacherRun taught = sim::teach(tc);
  ASSERT_EQ(taught.qpos.size(), 1u);
  const Demonstration& demo = taught.set.demos[0];
  const mjModel* m = tc.scene->mujoco_model();
  ASSERT_EQ(taught.qpos[0].rows(), m->nq);
  ASSERT_EQ(taught.qpos[0].cols(), demo.num_samples());
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  for (int i = 1; i + 1 < demo.num_samples(); i += 11) {
    for (int k = 0; k < m->nq; ++k) d->qpos[k] = taught.qpos[0](k, i);
    mj_kinematics(m, d.get());
    for (size_t c = 0; c < tc.scene->arms().size(); ++c) {
      const std::string flow = taught.set.task.flows[c].name;
      Eigen::Vector3d x[3];
      for (int s = -1; s <= 1; ++s)
        for (int a = 0; a < 3; ++a) x[s + 1][a] = demo.F(taught.set.task.feature_index(flow + "." + "xyz"[a]), i + s);
      const Eigen::Vector3d fk(d->site_xpos + 3 * tc.scene->arms()[c].site);
      EXPECT_LE((fk - x[1]).norm(), 0.5 * std::max((x[2] - x[1]).norm(), (x[1] - x[0]).norm()) + 1e-9) << flow << i;
    }
  }
  sim::TeacherConfig without = tc;
  without.record_qpos = false;
  EXPECT_TRUE(sim::teach(without).qpos.empty());

  const fs::path dir = fs::temp_directory_path() / ("seqsync_view_demo_test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  save_demo_set(taught.set, dir, false);
  fs::create_directory(dir / "qpos");
  const std::vector<double> t(demo.t.data(), demo.t.data() + demo.t.size());
  std::ofstream(dir / "qpos" / demo.name) << qpos_csv(*tc.scene, t, taught.qpos[0]);
  EXPECT_THROW(read_demonstration(dir / demo.name), InputError);  // no scene.txt yet
  std::ofstream(dir / "scene.txt") << scene_reference("simple") << "\n";
  const RunFolder run = read_demonstration(dir / demo.name);
  EXPECT_EQ(run.replay.qpos, taught.qpos[0]);
  ASSERT_EQ(run.replay.rows.size(), taught.set.task.flows.size());
  for (size_t c = 0; c < run.replay.rows.size(); ++c) {
    EXPECT_EQ(run.replay.rows[c].nodes, demo.labels[c]);
    EXPECT_EQ(run.replay.rows[c].mps, taught.set.mp_names[c]);
  }
  EXPECT_TRUE(run.replay.sync_events.empty());
  EXPECT_NE(replay_html(*run.scene, run.replay, "demo").find("view-demo-canvas"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seqsync::eval
