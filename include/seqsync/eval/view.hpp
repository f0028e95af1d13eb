// The 3D replay (`seqsync view`, and one per scene in the demo's report): a self-contained HTML page
// (three.js inlined, no network) that replays a reproduction with the scene's geometry exported from
// MuJoCo, the bodies' world poses per frame, play/pause, a time scrubber, a speed selector and the
// active MPs per flow as a timeline with the sync events marked. This header does not include MuJoCo.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/eval/run_folder.hpp"  // activation_rows
#include "seqsync/sim/scene.hpp"

namespace seqsync::eval {

// three.js (web/package.json's pinned version), its ES module build turned into a script body
// that defines `const THREE` (cmake/embed_three.cmake). Generated at build time.
extern const char* const kThreeJs;
// The replay player (src/eval/view_player.js): finds every <div class="seqsync-view"> of the page
// and plays the JSON it holds. Generated at build time.
extern const char* const kViewPlayerJs;

// The names of MuJoCo's qpos entries, the columns of a run folder's qpos.csv after `t`: per joint
// in the model's order, a hinge or slide joint's name, a ball joint's NAME.qw, .qx, .qy, .qz, a
// free joint's NAME.x, .y, .z, .qw, .qx, .qy, .qz (an unnamed joint is called joint<ID>).
// Size: the model's nq.
std::vector<std::string> qpos_names(const sim::SceneModel& scene);

// qpos.csv of a run folder: a header t,qpos_names(scene), then per tick its time and qpos (nq x
// t.size()), numbers as number_text writes them. Throws ConfigError on mismatched sizes.
std::string qpos_csv(const sim::SceneModel& scene, const std::vector<double>& t, const Eigen::MatrixXd& qpos);

// What scene.txt of a run folder (and of a taught demonstration set) holds for the scene `--scene`
// named: a built-in scene's name as given, a scene file's absolute path (so the folder can be
// viewed from anywhere).
std::string scene_reference(const std::string& name_or_path);

// One visible geom of a scene (MuJoCo geom groups 0-2, not fully transparent), in its body's frame.
struct ViewGeom {
  int geom = -1;                                       // MuJoCo geom id
  int body = 0;                                        // index into ViewScene::bodies
  std::string type;                                    // plane, sphere, capsule, ellipsoid, cylinder, box, mesh
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // MuJoCo's geom_size (half sizes, radii)
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       // in the body's frame (m)
  Eigen::Vector4d quat = Eigen::Vector4d(1, 0, 0, 0);  // w, x, y, z, in the body's frame
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();
  int mesh = -1;  // index into ViewScene::meshes for a mesh geom
};

// A mesh's triangles in its own frame (MuJoCo's mesh_vert and mesh_face).
struct ViewMesh {
  std::vector<float> vertices;  // 3 per vertex
  std::vector<int> faces;       // 3 vertex indices per triangle
};

// What the page draws of a scene: the bodies that carry visible geoms, their geoms and meshes.
struct ViewScene {
  std::string name;
  std::vector<int> bodies;  // MuJoCo body ids
  std::vector<std::string> body_names;
  std::vector<bool> moving;  // per body: not welded to the world (its pose changes)
  std::vector<ViewGeom> geoms;
  std::vector<ViewMesh> meshes;
};

// The scene's visible geometry, read from its MuJoCo model.
ViewScene export_scene(const sim::SceneModel& scene);

// The world pose of every body of `view` for each column of `qpos` (nq x n, MuJoCo's qpos): MuJoCo's
// forward kinematics (mj_kinematics), xpos then xquat. Returns 7 * bodies x n: rows 7b..7b+2 the
// position (m) of view.bodies[b], rows 7b+3..7b+6 its quaternion w, x, y, z. Throws ConfigError
// when qpos does not have nq rows.
Eigen::MatrixXd body_poses(const sim::SceneModel& scene, const ViewScene& view, const Eigen::MatrixXd& qpos);

// A sync event of a replay's timeline: at `time` the flows named in `flows` switched together.
struct ViewSyncEvent {
  double time = 0.0;
  int group = 0;
  std::vector<std::string> flows;
};

// Everything one replay shows.
struct Replay {
  std::string title;
  std::vector<double> t;            // s: the recorded ticks
  Eigen::MatrixXd qpos;             // nq x t.size()
  std::vector<ActivationRow> rows;  // per flow, nodes per tick (the timeline)
  std::vector<ViewSyncEvent> sync_events;
};

struct ViewConfig {
  double frame_rate = 30.0;       // Hz: the replay's frames are the recorded ticks, subsampled to this
  int width = 720, height = 420;  // pixels of the 3D view
};
// Returns "" when valid, otherwise what is wrong.
std::string check(const ViewConfig& config);

// The replay of a reproduction: its ticks, qpos, activations and the model's sync groups that fired.
Replay replay_of(const SkillModel& model, const ReproduceRun& run, const std::string& title);

// One replay as an HTML fragment: a <div class="seqsync-view" id="view-ID"> holding its data as
// JSON, played by replay_scripts() (which must follow once in the page). `id` names the replay in
// the page's element ids (letters, digits, '-'): view-ID-canvas, -play, -time, -speed, -scrub,
// -timeline, -readout. Throws ConfigError on an invalid config or id, a qpos of the wrong size.
std::string replay_html(const sim::SceneModel& scene, const Replay& replay, const std::string& id,
                        const ViewConfig& config = {});
// The page's styles and scripts for its replays: three.js and the player, once per page.
std::string replay_styles();
std::string replay_scripts();

// A whole page with one replay (what `seqsync view` writes).
std::string view_page(const sim::SceneModel& scene, const Replay& replay, const ViewConfig& config = {});

// A run folder of `seqsync reproduce` (docs/formats.md) read back for a replay: scene.txt names
// the scene (a built-in name or a scene file's path), qpos.csv the poses, activations.csv the
// active MPs, result.json the outcome and the sync events. The scene is loaded and qpos.csv's
// columns checked against it (qpos_names). Throws InputError naming the file, line and problem.
struct RunFolder {
  std::shared_ptr<const sim::SceneModel> scene;
  Replay replay;
};
RunFolder read_run_folder(const std::filesystem::path& dir);
// A demonstration of a set seqsync teach wrote, read back for a replay: the set's scene.txt, the
// demonstration's poses qpos/DEMO.csv (a run folder's qpos.csv layout) and its MP labels as the
// timeline (no sync events). Throws InputError naming the file, line and problem.
RunFolder read_demonstration(const std::filesystem::path& csv);

}  // namespace seqsync::eval
