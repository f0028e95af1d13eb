// A running simulation of a scene (thesis 4.1: the learner activates MPs, the control layer turns
// them into joint targets, the simulator executes them). Each control tick: every flow's MP
// attractor advances its reference, the task-space controller turns it into joint targets, and the
// physics runs one control period at 500 Hz with the scene's position servos (plus gravity
// compensation, as on the real arms). features() gives the state in the task's feature order, for
// recording demonstrations or for the Executor.
//
// Like the Executor, the real-time calls (set_primitive, control_tick, features) never throw and
// return a status (a fatal MuJoCo error, too, becomes physics_warning); they allocate nothing
// after construction (except once, when the outcome is decided, for its detail text).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/sim/condition.hpp"
#include "seqsync/sim/controller.hpp"
#include "seqsync/sim/outcome.hpp"
#include "seqsync/sim/primitive.hpp"
#include "seqsync/sim/scene.hpp"

struct mjModel_;
struct mjData_;

namespace seqsync::sim {

struct SimConfig {
  double control_rate_hz = 100.0;  // executor, MPs and IK; must divide the physics rate
  AttractorConfig attractor;
  IkConfig ik;
  bool gravity_compensation = true;  // the arms' servos get their own gravity (and Coriolis) torques
  // m: per object of the scene, its start relative to the robot file's (missing: none).
  std::vector<Eigen::Vector3d> object_offsets;
  double timeout = 0.0;  // s: an undecided run fails with `timeout` at this time (0: the scene's time limit)
};

// Returns "" when valid, otherwise what is wrong (for the given scene's physics timestep).
std::string check(const SimConfig& config, double physics_timestep = 0.002);

enum class SimStatus : std::uint8_t {
  ok,
  bad_flow,         // no such flow
  bad_primitive,    // non-finite goal or settings, or unknown frame: the flow keeps its MP
  bad_target,       // the controller produced (or was given) non-finite joint targets: stopped
  physics_warning,  // MuJoCo flagged the state (NaN/unstable qpos, qvel, qacc, ctrl; full contact
                    // buffer): the simulation stopped; error() says which
  stopped,          // an earlier tick stopped the simulation; reset() to go on
};
const char* to_string(SimStatus s);

class Simulation {
 public:
  // Throws InputError when the config is invalid for the scene.
  explicit Simulation(std::shared_ptr<const SceneModel> scene, const SimConfig& config = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Back to time 0: the arms at rest with the hands at their start positions (scene spec), the
  // objects at their starts (plus config.object_offsets), every flow without an MP (holding its
  // hand still).
  void reset();
  void reset(const SimConfig& config);  // with a new config (throws InputError when invalid)

  const SceneModel& scene() const { return *scene_; }
  const std::shared_ptr<const SceneModel>& scene_ptr() const { return scene_; }
  const SimConfig& config() const { return config_; }
  const Task& task() const { return task_; }
  int num_flows() const { return static_cast<int>(flows_.size()); }
  double time() const;  // s, simulated
  double control_period() const { return 1.0 / config_.control_rate_hz; }
  long ticks() const { return ticks_; }

  // The state in task().features order: `size` must be task().features.size(). The values are
  // those of the latest physics step.
  bool features(double* out, int size) const;  // false (nothing written) on a wrong size
  Eigen::VectorXd features() const;            // allocating convenience

  // Activates `mp` in `flow`: from the next tick the flow's reference is attracted to its goal
  // (resolved to the world frame now, relative to the frame object's current position).
  SimStatus set_primitive(int flow, const MovementPrimitive& mp);
  // Holds the flow's arm still (its reference stops where it is) or releases it: a blocked arm
  // (reproduce --fault block). MPs activated meanwhile count as usual (the MP order, `reached`
  // against their goals); the arm follows the active MP once released. reset() releases it.
  SimStatus set_held(int flow, bool held);
  // Bypasses the MP layer: holds these joint targets (num_joints values, rad) until the next
  // set_primitive; the reference follows the hand.
  SimStatus command_joints(int flow, const Eigen::Ref<const Eigen::VectorXd>& q);
  // One control period: MPs -> references -> IK -> joint targets -> physics steps, then the outcome
  // rules. After a non-ok status the simulation is stopped (error() says why).
  SimStatus control_tick();
  // The physics of one control period alone: MuJoCo's steps with the controls as they are (and the
  // arms' gravity compensation), without MPs, IK, features or the outcome rules: control_tick's
  // physics, and what `seqsync bench` times as bare MuJoCo (sim/bare_physics.hpp). Does not count
  // as a tick. After a non-ok status the simulation is stopped.
  SimStatus physics_tick();

  const Outcome& outcome() const { return outcome_; }
  const std::string& error() const { return error_; }
  double timeout() const { return config_.timeout > 0.0 ? config_.timeout : scene_->spec().time_limit; }

  // ---- what conditions look at ----
  // The scene MP index of the flow's active MP (-1: none yet, or an MP the scene does not have).
  int active_mp(int flow) const { return flows_[flow].mp_index; }
  // started_times()[flow * max_mps() + mp]: when the flow first activated the scene MP (s; < 0: not).
  const double* started_times() const { return started_.data(); }
  int max_mps() const { return max_mps_; }
  // Whether the flow has left the teacher's MP order (skipped or gone back to an MP).
  bool order_broken(int flow) const { return order_broken_[flow] != 0; }
  // Inputs for evaluating the scene's conditions on this simulation's own MPs and start times.
  ConditionInputs condition_inputs() const;
  // Whether a geom of group a touches a geom of group b (indices into the scene's geom_groups).
  bool touching(int a, int b) const;
  Eigen::Vector3d object_position(int object) const;
  Eigen::Vector3d object_velocity(int object) const;          // linear, m/s
  Eigen::Vector3d object_angular_velocity(int object) const;  // rad/s
  Eigen::Vector3d object_start(int object) const { return object_start_[object]; }
  double tracking_error(int flow) const { return (commanded_hand(flow) - hand_position(flow)).norm(); }

  // ---- inspection (world frame, m) ----
  const MovementPrimitive* active_primitive(int flow) const;  // nullptr before the first
  Eigen::Vector3d goal(int flow) const;                       // world goal of the active MP (hand if none)
  Eigen::Vector3d hand_position(int flow) const;              // measured
  Eigen::Vector3d hand_velocity(int flow) const;
  Eigen::Vector3d commanded_hand(int flow) const;  // forward kinematics of the joint targets
  const Attractor& reference(int flow) const { return flows_[flow].attractor; }
  bool grip(int flow) const { return flows_[flow].grip; }  // the gripper is commanded closed
  Eigen::VectorXd joint_positions(int flow) const;         // measured (rad)
  const Eigen::VectorXd& joint_targets(int flow) const { return flows_[flow].q_target; }
  // Whether the flow's reference has converged on its goal (within tol) and the hand is slow.
  bool settled(int flow, double tol = 0.003, double hand_speed = 0.03) const;

  // The raw MuJoCo model and data (for tests, viewers and extensions).
  const mjModel_* mujoco_model() const;
  mjData_* mujoco_data() { return data_; }
  const mjData_* mujoco_data() const { return data_; }

 private:
  struct Flow {
    TaskSpaceController controller;
    Attractor attractor;
    Eigen::VectorXd q_target;
    MovementPrimitive mp;
    int mp_index = -1;   // mp among the scene's MPs of the flow
    int order_pos = -1;  // position in the teacher's MP order reached so far
    bool has_mp = false;
    bool joint_mode = false;
    bool held = false;                               // set_held: the reference does not move
    bool grip = false;                               // the gripper is commanded closed (the active MP's grip)
    Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // world
  };
  SimStatus stop(SimStatus s, const std::string& why);
  bool physics_step();
  void observe();

  std::shared_ptr<const SceneModel> scene_;
  SimConfig config_;
  Task task_;
  mjData_* data_ = nullptr;
  std::vector<Flow> flows_;
  int steps_per_tick_ = 5;
  long ticks_ = 0;
  bool stopped_ = false;
  std::vector<int> warning_counts_;
  std::vector<Eigen::VectorXd> start_postures_;  // solved once per IK config
  std::string error_;
  Outcome outcome_;
  ConditionState outcome_state_;
  std::vector<int> active_;  // per flow: mp_index (for ConditionInputs)
  std::vector<double> started_;
  std::vector<char> order_broken_;  // per flow
  int max_mps_ = 1;
  std::vector<Eigen::Vector3d> object_start_;
};

}  // namespace seqsync::sim
