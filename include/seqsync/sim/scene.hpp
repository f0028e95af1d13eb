// MuJoCo scenes as data (docs/formats.md, "Scene file"): a scene file (JSON) names the robot's
// MJCF or URDF file, the flows (arms), the objects whose poses are features, contact features, the
// MPs, the scripted teacher and the outcome rules. SceneSpec is that file, read and resolved;
// SceneModel is the loaded, validated MuJoCo model every Simulation of the scene shares. The
// built-in scenes (box, simple) are scene files in the models folder, loaded by name. This header
// does not include MuJoCo.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/goals.hpp"
#include "seqsync/sim/condition.hpp"
#include "seqsync/sim/primitive.hpp"

struct mjModel_;

namespace seqsync::sim {

// One arm of a scene: a flow of the task. Names are those of the MJCF file.
struct ArmSpec {
  std::string flow;                 // flow name
  std::vector<std::string> joints;  // hinge joints from base to hand, each with a position servo
  std::string hand_site;            // the controlled point; its position is the flow's features
  bool hold_orientation = false;    // the IK also holds hand_orientation (6-DOF arms)
  Eigen::Matrix3d hand_orientation = Eigen::Matrix3d::Identity();  // world frame, columns = hand axes
  Eigen::Vector3d start = Eigen::Vector3d::Zero();                 // hand position (world) at reset
  Eigen::VectorXd home;                // joint angles the start posture is solved from (picks the IK branch)
  std::vector<MovementPrimitive> mps;  // the flow's MPs, in the teacher's order
  // The flow's gripper (e.g. MuJoCo's <adhesion> actuator, a suction cup): "" when it has none.
  // Its command, open or closed per MP (MovementPrimitive::grip), is the control <flow>.grip.
  std::string gripper;
  double grip_open = 0.0, grip_closed = 1.0;  // the actuator's ctrl when open / closed
  bool has_gripper() const { return !gripper.empty(); }
};

// A free body of the scene whose position (and, when asked, orientation) are features.
struct ObjectSpec {
  std::string name;                                  // feature prefix and goal frame name
  std::string body;                                  // MJCF body with one free joint
  bool orientation = false;                          // also features <name>.qw, .qx, .qy, .qz
  Eigen::Vector3d jitter = Eigen::Vector3d::Zero();  // m: the teacher moves its start uniformly within +-jitter
};

// A contact feature: 1 while a geom of group `a` touches a geom of group `b`.
struct ContactSpec {
  std::string feature;  // feature name
  int flow = -1;        // the flow whose contact signal it is (-1: none)
  int a = -1, b = -1;   // indices into SceneSpec::geom_groups
};

struct GeomGroup {
  std::string name;
  std::vector<std::string> geoms;
};

// An axis-aligned region of the world (m).
struct RegionSpec {
  std::string name;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
};

// One step of a flow's script: activate MP `mp` once condition `when` has held for `wait` seconds
// (drawn uniformly in [wait_min, wait_max] per demonstration, rounded to the nearest control tick).
// A step without a condition counts its wait from the previous step.
struct TeacherStep {
  int mp = 0;     // index into the flow's mps
  int when = -1;  // index into SceneSpec::conditions; -1: always
  double wait_min = 0.0, wait_max = 0.0;
};

// One way to demonstrate the task: per flow its steps, in order (the first activates the flow's
// first MP). Demonstration m follows variant m % variants.size().
struct TeacherVariant {
  std::vector<std::vector<TeacherStep>> flows;
};

struct TeacherSpec {
  std::vector<TeacherVariant> variants;
  double max_duration = 30.0;  // s: a demonstration not finished by then fails
  double end_delay = 0.5;      // s: recording goes on this long after the outcome is decided
  // Human-like motion: each activation scatters the goal uniformly by +-goal_scatter (m) per axis
  // and draws the MP's attractor omega and max speed from these intervals (0, 0: the defaults).
  double goal_scatter = 0.0;
  double omega_min = 0.0, omega_max = 0.0;
  double max_speed_min = 0.0, max_speed_max = 0.0;
  // The human-like teacher (TeacherKind::human): every step after a flow's first fires a reaction
  // time after its condition and wait, drawn per flow and step from a log-normal distribution of
  // this mean and standard deviation (s; std 0: always the mean), capped at reaction_max. The defaults
  // follow thesis table 5.1 (AboveHead: 66 ms mean start difference, 0.003 s^2 variance).
  double reaction_mean = 0.066, reaction_std = 0.055, reaction_max = 0.3;
};

// One outcome rule: once condition `when` holds, the run is decided: success, or failure with
// `reason` (an identifier of the evaluation JSON). Rules are tried in order each control tick.
struct OutcomeRule {
  int when = -1;
  bool success = false;
  std::string reason;  // failure reason identifier ("" for success)
  std::string detail;  // human-readable explanation
};

// The judge of `eval` (thesis 3.1's error cases) evaluates the teacher's conditions with these
// tolerances: an MP has reached its goal when the hand is within reach_tolerance of it and slower
// than reach_speed (whatever stricter tolerance the teacher uses for its own switches).
struct JudgeSpec {
  double reach_tolerance = 0.02;  // m
  double reach_speed = 0.1;       // m/s
};

// A camera for pictures of the scene (MuJoCo's free camera; distance 0: automatic).
struct CameraSpec {
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();
  double distance = 0.0, azimuth = 135.0, elevation = -25.0;
  bool set = false;  // the scene file gave one
};

// A ground-truth transition: flow `flow` switches from order[flow][from] to order[flow][from + 1].
struct TruthTransition {
  int flow = 0;
  int from = 0;
};

// A scene file, read and resolved. Indices refer to the vectors here.
// A site seqsync adds to a URDF robot's body (URDF has no sites): the hand sites of its flows.
struct SiteSpec {
  std::string name, body;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  // in the body's frame
};

struct SceneSpec {
  std::string name;                       // scene name: "name", else the file's stem (its folder's name for scene.json)
  std::filesystem::path file;             // the scene file
  std::filesystem::path robot;            // its MJCF or URDF file (absolute)
  bool urdf = false;                      // the robot is a URDF: seqsync adds its servos
  std::filesystem::path environment;      // URDF robots: an optional MJCF file with the rest of the world
  double servo_kp = 0.0, servo_kv = 0.0;  // URDF robots: the position servos seqsync adds
  std::vector<std::string> passive_joints;  // joints that belong to no flow or object (allowed, unactuated)
  std::vector<SiteSpec> sites;              // URDF robots: sites added to its bodies
  std::string task_name;
  std::vector<ArmSpec> arms;  // task flow order
  std::vector<ObjectSpec> objects;
  std::vector<GeomGroup> geom_groups;
  std::vector<ContactSpec> contacts;
  std::vector<RegionSpec> regions;
  std::vector<Condition> conditions;  // every condition of the file, flattened
  TeacherSpec teacher;
  std::vector<OutcomeRule> outcome;
  double time_limit = 60.0;  // s: an undecided run fails with `timeout` then
  JudgeSpec judge;
  CameraSpec camera;

  // Derived from the teacher (scene_file.cpp):
  std::vector<std::vector<int>> order;  // per flow: MP indices in execution order (every variant's)
  // Per flow and order position k >= 1: the condition under which the teacher leaves order[k - 1]
  // for order[k] (any variant; another flow's `started` expanded into that flow's own condition),
  // for the judge; -1: always.
  std::vector<std::vector<int>> switch_conditions;
  // Per flow and order position k >= 1: the longest wait (s) the teacher takes once that condition
  // holds (any variant), so the judge does not count the teacher's own patience as late.
  std::vector<std::vector<double>> switch_waits;
  // Steps that follow another flow's start within 0.1 s: the demonstrated synchronisation points.
  std::vector<std::pair<TruthTransition, TruthTransition>> sync_points;

  int flow_index(const std::string& flow) const;        // -1 if none
  int mp_index(int flow, const std::string& mp) const;  // -1 if none
  int object_index(const std::string& name) const;      // -1 if none
};

// The largest scene file read (docs/formats.md, "Limits").
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t{16} << 20;
// Reads and resolves a scene file. Throws InputError naming the scene file and the field path
// ("box.json: teacher.flows.wam[2].when.reached: unknown MP 'Lfit' of flow 'wam'").
SceneSpec read_scene_file(const std::filesystem::path& file);
// The same on the file's text (relative paths resolve against `file`'s folder).
SceneSpec parse_scene_text(const std::string& text, const std::filesystem::path& file);

// The task description (features, flows with controls and contacts) the scene's teacher writes
// and Simulation::features() fills: per flow `<flow>.x, .y, .z` (hand position, world frame, m)
// and, for a flow with a gripper, `<flow>.grip` (the command: 0 open, 1 closed), its controls;
// per object `<name>.x, .y, .z` (and `.qw, .qx, .qy, .qz` when asked); then the contact features
// (0/1), each listed in its flow's contacts.
Task scene_task(const SceneSpec& spec, double rate_hz);

// The scene's MPs as a goal set (goals[flow][mp], frames "world" or an object; one value per
// control: the hand position, then the grip command 0/1 for a flow with a gripper), to compare
// learned goals with the ground truth.
GoalSet scene_goals(const SceneSpec& spec);

// The folder holding the built-in scenes: $SEQSYNC_MODELS_DIR if set; else <prefix>/share/seqsync/
// models next to the running executable (installed); else the source tree's models/. Throws
// InputError when none holds them.
std::filesystem::path models_dir();

// The built-in scenes' names (the scene files in models_dir()), sorted.
std::vector<std::string> builtin_scenes();

// A scene named by the user: a path (it contains '/' or ends in .json) or a built-in name.
// Throws InputError listing the built-in names when the name is unknown.
std::filesystem::path resolve_scene(const std::string& name_or_path);

// A loaded, validated MuJoCo model of a scene with the indices the code uses. Immutable; shared by
// all Simulations of the scene (each has its own mjData).
class SceneModel {
 public:
  // Loads the scene file (a path or a built-in name, see resolve_scene) and its robot, and
  // validates the robot against the scene file: joints, servos, sites, geoms, bodies. Throws
  // InputError(file, 0, what is wrong).
  static std::shared_ptr<const SceneModel> load(const std::string& name_or_path);
  static std::shared_ptr<const SceneModel> load(SceneSpec spec);
  ~SceneModel();
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  // Indices into the MuJoCo model, resolved at load.
  struct ArmIndex {
    std::vector<int> joints, qpos, dofs, actuators;  // one per ArmSpec::joints entry
    std::vector<double> lower, upper;                // joint range (rad)
    int site = -1;
    int gripper = -1;  // the gripper's actuator (-1: none)
  };
  struct ObjectIndex {
    int body = -1, qpos = -1, dof = -1;
  };

  const SceneSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  const std::filesystem::path& file() const { return spec_.file; }
  const mjModel_* mujoco_model() const { return model_; }
  const std::vector<ArmIndex>& arms() const { return arms_; }
  const std::vector<ObjectIndex>& objects() const { return objects_; }
  // Per geom group: its geom ids, sorted.
  const std::vector<std::vector<int>>& geom_groups() const { return groups_; }
  // Per geom id: bit g set when the geom is in group g (at most 64 groups).
  const std::vector<std::uint64_t>& geom_membership() const { return membership_; }

 private:
  SceneModel() = default;
  SceneSpec spec_;
  mjModel_* model_ = nullptr;
  std::vector<ArmIndex> arms_;
  std::vector<ObjectIndex> objects_;
  std::vector<std::vector<int>> groups_;
  std::vector<std::uint64_t> membership_;
};

// SceneModel::load(name_or_path).
std::shared_ptr<const SceneModel> load_scene(const std::string& name_or_path);

// Routes MuJoCo's warnings and errors away from its log file (MUJOCO_LOG.TXT in the working
// directory): errors throw std::runtime_error, warnings are kept in last_mujoco_warning(). Process-
// wide (MuJoCo's handlers are global); load() installs it. Idempotent.
void install_mujoco_handlers();
std::string last_mujoco_warning();

}  // namespace seqsync::sim
