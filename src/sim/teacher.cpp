// Scripted teachers: state machines driving the Simulation, recording labelled demonstrations.
#include "seqsync/sim/teacher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "seqsync/data/error.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

std::string check(const TeacherConfig& config) {
  if (config.demonstrations < 1 || config.demonstrations > 10000) return "demonstrations must be in [1, 10000]";
  if (!(config.control_rate_hz >= 10.0 && config.control_rate_hz <= 500.0))
    return "control rate must be in [10, 500] Hz";
  if (!(config.box_jitter >= 0.0 && config.box_jitter <= 0.03)) return "box jitter must be in [0, 0.03] m";
  if (!(config.max_duration >= 0.0 && config.max_duration <= 600.0)) return "max duration must be in [0, 600] s";
  return "";
}

namespace {

// ---- randomness: explicit and portable, so the same seed gives the same files everywhere ----

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct Random {
  std::uint64_t state;
  // One independent stream per demonstration, so demonstration m can be rerun alone.
  Random(std::uint64_t seed, int demo) : state(seed * 0x100000001B3ull + static_cast<std::uint64_t>(demo) + 1) {
    splitmix64(state);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
  }
  int pick(int n) { return static_cast<int>(splitmix64(state) % static_cast<std::uint64_t>(n)); }
};

// ---- the box script (thesis 5.2) ----

// Geometry of the scene file (models/box_picking.xml), in world coordinates (m).
constexpr double kBoxZ = 0.80;              // box centre on the table
constexpr double kPalmY = 0.238;            // schunk palm centre beside the table's far edge (y = 0.20)
constexpr double kPalmZ = 0.748;            // palm top, 2 mm below the table top
constexpr double kFenceY = kPalmY + 0.035;  // the fence's inner face
constexpr double kBoxHalfY = 0.10;
constexpr double kSqueeze = 0.010;  // the wam pushes this far past the box's face: the grip force
constexpr double kPaddleY = kFenceY - 2.0 * kBoxHalfY + kSqueeze;
constexpr double kLift = 0.20;
constexpr double kDrawerX = -0.55;

enum BoxPhase { kInitPhase, kPushPhase, kLiftPhase, kMoveLeftPhase, kLetGoPhase, kNumBoxPhases };

std::vector<std::vector<MovementPrimitive>> box_primitives() {
  auto mp = [](const char* name, Eigen::Vector3d goal, const char* frame = kWorldFrame) {
    MovementPrimitive p;
    p.name = name;
    p.goal = goal;
    p.frame = frame;
    return p;
  };
  const Eigen::Vector3d wam_carry(0.0, kPaddleY, kBoxZ + kLift), schunk_carry(0.0, kPalmY, kPalmZ + kLift);
  const Eigen::Vector3d left(kDrawerX, 0.0, 0.0);
  return {
      {mp("Init", {0.0, -(kBoxHalfY + 0.03), 0.0}, kBoxFrame),  // 3 cm before the box's near face
       mp("Push", {0.0, kPaddleY, kBoxZ}), mp("Lift", wam_carry), mp("MoveLeft", wam_carry + left),
       mp("LetGo", wam_carry + left + Eigen::Vector3d(0.0, 0.0, 0.15))},  // up
      {mp("Init", {0.0, kPalmY, kPalmZ}),                                 // beside the table, under the box's edge
       mp("Lift", schunk_carry), mp("MoveLeft", schunk_carry + left),
       mp("LetGo", schunk_carry + left + Eigen::Vector3d(0.15, 0.0, 0.0))},  // sideways
  };
}

// ---- the simple script (thesis 5.1) ----

std::vector<std::vector<MovementPrimitive>> simple_primitives() {
  std::vector<std::vector<MovementPrimitive>> out;
  for (double side : {1.0, -1.0}) {  // left (+y), right (-y): mirror images
    auto mp = [side](const char* name, double x, double y, double z) {
      MovementPrimitive p;
      p.name = name;
      p.goal = Eigen::Vector3d(x, side * y, z);
      return p;
    };
    // Goals in reach and away from the arm's singular postures (upper arm along the pitch axis).
    out.push_back({mp("Init", 0.03, 0.13, 0.19), mp("FrontOfChest", 0.14, 0.05, 0.40),
                   mp("AboveHead", 0.03, 0.05, 0.62), mp("Sideways", 0.09, 0.30, 0.38)});
  }
  return out;
}

// Recording and running one demonstration: the script decides, the simulation executes.
class Recorder {
 public:
  Recorder(Simulation& sim, DemoSet& set, std::string name) : sim_(sim), set_(set) {
    demo_.name = std::move(name);
    d_ = static_cast<int>(sim.task().features.size());
    demo_.labels.resize(sim.num_flows());
    label_.assign(sim.num_flows(), -1);
  }
  // Activates `mp` in `flow` now (labels change on this tick).
  void activate(int flow, const MovementPrimitive& mp) {
    if (sim_.set_primitive(flow, mp) != SimStatus::ok) throw std::logic_error("teacher: bad primitive " + mp.name);
    label_[flow] = set_.intern_mp(flow, mp.name);
  }
  // Records this tick's features and labels, then advances the simulation by one tick.
  void record_and_tick() {
    times_.push_back(static_cast<double>(sim_.ticks()) / sim_.config().control_rate_hz);
    const size_t at = values_.size();
    values_.resize(at + d_);
    sim_.features(values_.data() + at, d_);
    for (int c = 0; c < sim_.num_flows(); ++c) demo_.labels[c].push_back(label_[c]);
    const SimStatus s = sim_.control_tick();
    if (s != SimStatus::ok) throw std::runtime_error("demonstration " + demo_.name + ": " + sim_.error());
  }
  Demonstration finish() {
    const int n = static_cast<int>(times_.size());
    demo_.t = Eigen::Map<const Eigen::VectorXd>(times_.data(), n);
    demo_.F = Eigen::Map<const Eigen::MatrixXd>(values_.data(), d_, n);
    return std::move(demo_);
  }
  double t() const { return static_cast<double>(sim_.ticks()) / sim_.config().control_rate_hz; }

 private:
  Simulation& sim_;
  DemoSet& set_;
  Demonstration demo_;
  int d_ = 0;
  std::vector<int> label_;
  std::vector<double> times_, values_;
};

// The box teacher's state machine for one demonstration.
void run_box(Simulation& sim, Recorder& rec, Random& rng, const BoxPerturbation& perturbation, double max_duration) {
  const auto plan = box_primitives();
  // The flows' MP index per phase (-1: the flow keeps its MP).
  const int mp_of[kNumBoxPhases][2] = {{0, 0}, {1, -1}, {2, 1}, {3, 2}, {4, 3}};
  const char* names[kNumBoxPhases] = {"Init", "Push", "Lift", "MoveLeft", "LetGo"};
  // Random waits before the transitions (s): Push needs no synchronisation and gets the widest.
  const double delay[kNumBoxPhases] = {0.0, rng.uniform(0.5, 2.5), rng.uniform(0.3, 1.5), rng.uniform(0.2, 1.0),
                                       rng.uniform(0.2, 1.0)};
  int phase = kInitPhase;
  rec.activate(0, plan[0][0]);
  rec.activate(1, plan[1][0]);
  double ready_at = -1.0;  // when the current phase's end condition first held
  double late_at = -1.0;   // perturbation: when the late flow switches
  int late_flow = -1, late_mp = -1;
  double done_at = -1.0;
  while (true) {
    const double t = rec.t();
    if (late_flow >= 0 && t >= late_at - 1e-9) {
      rec.activate(late_flow, plan[late_flow][late_mp]);
      late_flow = -1;
    }
    if (phase < kLetGoPhase && late_flow < 0) {
      bool done = false;
      switch (phase) {
        case kInitPhase:
          done = sim.settled(0) && sim.settled(1);
          break;
        case kPushPhase:
          // The reference has arrived (its goal is inside the box: the hand presses) and the box
          // rests against the schunk hand.
          done = sim.reference(0).converged(sim.goal(0), 0.003) && sim.hand_touches_box(1) &&
                 sim.box_velocity().norm() < 0.01;
          break;
        default:
          done = sim.settled(0, 0.003, 0.02) && sim.settled(1, 0.003, 0.02);
          break;
      }
      if (!done) {
        ready_at = -1.0;
      } else if (ready_at < 0.0) {
        ready_at = t;
      }
      if (ready_at >= 0.0 && t >= ready_at + delay[phase + 1] - 1e-9) {
        ++phase;
        ready_at = -1.0;
        const bool perturbed = perturbation.lag_mp == names[phase] && perturbation.lead > 0.0;
        for (int c = 0; c < 2; ++c) {
          const int k = mp_of[phase][c];
          if (k < 0) continue;
          if (perturbed && c != perturbation.early_flow) {
            late_flow = c;
            late_mp = k;
            late_at = t + perturbation.lead;
          } else {
            rec.activate(c, plan[c][k]);
          }
        }
      }
    }
    if (sim.outcome().decided() && done_at < 0.0) done_at = t;
    if (done_at >= 0.0 && t >= done_at + 0.5) return;
    if (t >= max_duration) return;
    rec.record_and_tick();
  }
}

// The simple teacher: a human-like demonstration of the thesis's two variations.
void run_simple(Simulation& sim, Recorder& rec, Random& rng, bool left_first, double max_duration) {
  const auto plan = simple_primitives();
  // Human-like movements: each MP with its own speed and a few millimetres of goal scatter.
  auto human = [&rng](MovementPrimitive mp) {
    for (int k = 0; k < 3; ++k) mp.goal[k] += rng.uniform(-0.004, 0.004);
    mp.omega = rng.uniform(3.5, 6.0);
    mp.max_speed = rng.uniform(0.25, 0.45);
    return mp;
  };
  enum { kLeft = 0, kRight = 1 };
  const int first = left_first ? kLeft : kRight, second = 1 - first;
  const double t_first = rng.uniform(0.8, 1.6);
  const double wait_second = rng.uniform(0.5, 1.5);
  const double wait_above = rng.uniform(0.6, 1.4);
  const int above_skew = rng.pick(3) - 1;  // the right hand starts AboveHead -1, 0 or +1 tick after the left
  const double wait_right_side = rng.uniform(0.5, 1.5);
  const double wait_left_side = rng.uniform(1.5, 3.0);
  rec.activate(kLeft, human(plan[kLeft][0]));
  rec.activate(kRight, human(plan[kRight][0]));
  int stage = 0;
  double ready_at = -1.0, mark = -1.0, done_at = -1.0;
  const double tick = 1.0 / sim.config().control_rate_hz;
  auto wait = [&](bool cond, double t, double delay) {
    if (!cond) {
      ready_at = -1.0;
      return false;
    }
    if (ready_at < 0.0) ready_at = t;
    if (t >= ready_at + delay - 1e-9) {
      ready_at = -1.0;
      return true;
    }
    return false;
  };
  while (true) {
    const double t = rec.t();
    switch (stage) {
      case 0:  // the first hand goes to the chest
        if (t >= t_first - 1e-9) {
          rec.activate(first, human(plan[first][1]));
          ++stage;
        }
        break;
      case 1:  // ... the second follows once the first is there
        if (wait(sim.settled(first, 0.004, 0.03), t, wait_second)) {
          rec.activate(second, human(plan[second][1]));
          ++stage;
        }
        break;
      case 2:  // both above the head, together
        if (wait(sim.settled(first, 0.004, 0.03) && sim.settled(second, 0.004, 0.03), t, wait_above)) {
          mark = t;
          if (above_skew <= 0) rec.activate(kRight, human(plan[kRight][2]));
          if (above_skew >= 0) rec.activate(kLeft, human(plan[kLeft][2]));
          stage = above_skew == 0 ? 4 : 3;
        }
        break;
      case 3:  // the other hand, one tick later
        if (t >= mark + tick - 1e-9) {
          rec.activate(above_skew < 0 ? kLeft : kRight, human(plan[above_skew < 0 ? kLeft : kRight][2]));
          ++stage;
        }
        break;
      case 4:  // the right hand goes sideways first
        if (wait(sim.settled(kLeft, 0.004, 0.03) && sim.settled(kRight, 0.004, 0.03), t, wait_right_side)) {
          rec.activate(kRight, human(plan[kRight][3]));
          mark = t;
          ++stage;
        }
        break;
      case 5:  // ... then the left
        if (t >= mark + wait_left_side - 1e-9) {
          rec.activate(kLeft, human(plan[kLeft][3]));
          ++stage;
        }
        break;
      default:
        break;
    }
    if (sim.outcome().decided() && done_at < 0.0) done_at = t;
    if (done_at >= 0.0 && t >= done_at + 0.5) return;
    if (t >= max_duration) return;
    rec.record_and_tick();
  }
}

std::string demo_name(int m, int count) {
  int width = 3;
  for (int n = count - 1; n >= 1000; n /= 10) ++width;
  char buf[48];
  std::snprintf(buf, sizeof(buf), "demo_%0*d.csv", width, m);
  return buf;
}

struct Trial {
  Demonstration demo;
  Outcome outcome;
};

Trial run_trial(const std::shared_ptr<const SceneModel>& scene, const TeacherConfig& config, int m, int count,
                DemoSet& set, const BoxPerturbation& perturbation) {
  Random rng(config.seed, m);
  SimConfig sc;
  sc.control_rate_hz = config.control_rate_hz;
  const bool box = config.scene == SceneKind::box;
  const double max_duration = config.max_duration > 0.0 ? config.max_duration : (box ? 30.0 : 20.0);
  sc.timeout = max_duration;
  if (box)
    sc.box_offset =
        Eigen::Vector3d(rng.uniform(-1.0, 1.0) * config.box_jitter, rng.uniform(-1.0, 1.0) * config.box_jitter, 0.0);
  Simulation sim(scene, sc);
  Recorder rec(sim, set, demo_name(m, count));
  if (box) {
    run_box(sim, rec, rng, perturbation, max_duration);
  } else {
    run_simple(sim, rec, rng, m % 2 == 0, max_duration);
  }
  Outcome outcome = sim.outcome();
  if (!outcome.decided()) {
    outcome.status = OutcomeStatus::failure;
    outcome.reason = FailureReason::timeout;
    outcome.time = sim.time();
    outcome.detail = "not finished within " + std::to_string(max_duration) + " s";
  }
  return {rec.finish(), outcome};
}

DemoSet empty_set(const TeacherConfig& config) {
  DemoSet set;
  set.task = scene_task(config.scene, config.control_rate_hz);
  set.mp_names.resize(set.task.flows.size());
  // MP ids in script order, whatever happens first in the recordings.
  const auto plan = scripted_primitives(config.scene);
  for (int c = 0; c < static_cast<int>(plan.size()); ++c)
    for (const auto& mp : plan[c]) set.intern_mp(c, mp.name);
  return set;
}

}  // namespace

std::vector<std::vector<MovementPrimitive>> scripted_primitives(SceneKind kind) {
  return kind == SceneKind::box ? box_primitives() : simple_primitives();
}

GoalSet scripted_goals(SceneKind kind) {
  GoalSet goals;
  const SceneSpec& spec = scene_spec(kind);
  const auto plan = scripted_primitives(kind);
  for (size_t c = 0; c < plan.size(); ++c)
    for (const auto& mp : plan[c]) goals.flows[spec.arms[c].flow][mp.name] = MpGoal{mp.frame, mp.goal};
  return goals;
}

TeacherRun teach(const TeacherConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw InputError("", 0, s);
  const auto scene = load_scene(config.scene);
  TeacherRun run;
  run.set = empty_set(config);
  for (int m = 0; m < config.demonstrations; ++m) {
    Trial trial = run_trial(scene, config, m, config.demonstrations, run.set, {});
    run.set.demos.push_back(std::move(trial.demo));
    run.outcomes.push_back(trial.outcome);
  }
  return run;
}

Outcome run_box_trial(const TeacherConfig& config, int index, const BoxPerturbation& perturbation) {
  if (const std::string s = check(config); !s.empty()) throw InputError("", 0, s);
  if (config.scene != SceneKind::box) throw InputError("", 0, "run_box_trial needs the box scene");
  if (!perturbation.lag_mp.empty() && perturbation.lag_mp != "Lift" && perturbation.lag_mp != "MoveLeft" &&
      perturbation.lag_mp != "LetGo")
    throw InputError("", 0, "a perturbation delays Lift, MoveLeft or LetGo");
  if (perturbation.early_flow < 0 || perturbation.early_flow > 1 || !(perturbation.lead >= 0.0))
    throw InputError("", 0, "a perturbation needs early_flow 0 or 1 and a non-negative lead");
  const auto scene = load_scene(SceneKind::box);
  DemoSet set = empty_set(config);
  return run_trial(scene, config, index, config.demonstrations, set, perturbation).outcome;
}

}  // namespace seqsync::sim
