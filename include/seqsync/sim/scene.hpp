// MuJoCo scenes of the thesis's two experiments (box picking, 5.2; the simple ROBOTIS-OP2 task,
// 5.1): where their MJCF files are found, what the code expects in them, and the loaded, validated
// model that every Simulation of the scene shares. This header does not include MuJoCo.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

struct mjModel_;

namespace seqsync::sim {

enum class SceneKind { box, simple };
const char* to_string(SceneKind kind);  // "box" | "simple"
bool parse_scene_kind(const std::string& s, SceneKind& out);

// One arm of a scene: a flow of the task. Names are those of the MJCF file.
struct ArmSpec {
  std::string flow;                     // flow name, also the prefix of its MJCF names
  std::vector<std::string> joints;      // hinge joints from base to hand, each with a position servo of the same name
  std::string hand_site;                // the controlled point; its position is the flow's features
  std::vector<std::string> hand_geoms;  // geoms whose contact with the box is the flow's contact feature
  bool hold_orientation = false;        // the IK also holds hand_orientation (6-DOF arms)
  Eigen::Matrix3d hand_orientation = Eigen::Matrix3d::Identity();  // world frame, columns = hand axes
  Eigen::Vector3d start = Eigen::Vector3d::Zero();                 // hand position (world) at reset
  Eigen::VectorXd home;  // joint angles the start posture is solved from (picks the IK branch)
};

// What the code expects in a scene file, and the task its features describe.
struct SceneSpec {
  SceneKind kind = SceneKind::box;
  std::string file;  // file name inside the models folder
  std::string task_name;
  std::vector<ArmSpec> arms;  // task flow order
  bool has_box = false;       // box scene: body/geom "box", geoms table, floor, drawer_*
  double timestep = 0.002;    // s: the physics rate the scene must have (500 Hz)
};

// The specification of a scene kind (static data).
const SceneSpec& scene_spec(SceneKind kind);

// The task description (features, flows with controls and contacts) a scene's teacher writes and
// Simulation::features() fills: per flow `<flow>.x, .y, .z` (hand position, world frame, m); in the
// box scene then `box.x, box.y, box.z` and `<flow>.contact` (0/1) per flow, listed in its contacts.
Task scene_task(SceneKind kind, double rate_hz);

// The folder holding the MJCF scenes: $SEQSYNC_MODELS_DIR if set; else the source tree's models/
// when it exists (build tree); else <prefix>/share/seqsync/models next to the running executable
// (installed). Throws InputError when none holds the scene files.
std::filesystem::path models_dir();

// A loaded, validated MuJoCo model of a scene with the indices the code uses. Immutable; shared by
// all Simulations of the scene (each has its own mjData).
class SceneModel {
 public:
  // Loads `file` (default: models_dir() / spec.file) and validates it against scene_spec(kind):
  // joints, servos, sites, geoms, timestep. Throws InputError(file, 0, what is wrong).
  static std::shared_ptr<const SceneModel> load(SceneKind kind, const std::filesystem::path& file = {});
  ~SceneModel();
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  // Indices into the MuJoCo model, resolved at load.
  struct ArmIndex {
    std::vector<int> joints, qpos, dofs, actuators;  // one per ArmSpec::joints entry
    std::vector<double> lower, upper;                // joint range (rad)
    int site = -1;
    std::vector<int> hand_geoms;
  };
  struct BoxIndex {
    int body = -1, geom = -1, qpos = -1, dof = -1;
    int table = -1, floor = -1;
    std::vector<int> drawer;                 // drawer geoms
    Eigen::Vector3d drawer_min, drawer_max;  // inner volume of the drawer (world, m)
    Eigen::Vector3d half_size;               // the box's half extents (m)
    double table_top = 0.0;                  // z of the table surface
  };

  SceneKind kind() const { return spec_->kind; }
  const SceneSpec& spec() const { return *spec_; }
  const std::filesystem::path& file() const { return file_; }
  const mjModel_* mujoco_model() const { return model_; }
  const std::vector<ArmIndex>& arms() const { return arms_; }
  const BoxIndex& box() const { return box_; }

 private:
  SceneModel() = default;
  const SceneSpec* spec_ = nullptr;
  std::filesystem::path file_;
  mjModel_* model_ = nullptr;
  std::vector<ArmIndex> arms_;
  BoxIndex box_;
};

// SceneModel::load(kind) with the default file.
std::shared_ptr<const SceneModel> load_scene(SceneKind kind);

// Routes MuJoCo's warnings and errors away from its log file (MUJOCO_LOG.TXT in the working
// directory): errors throw std::runtime_error, warnings are kept in last_mujoco_warning(). Process-
// wide (MuJoCo's handlers are global); load() installs it. Idempotent.
void install_mujoco_handlers();
std::string last_mujoco_warning();

}  // namespace seqsync::sim
