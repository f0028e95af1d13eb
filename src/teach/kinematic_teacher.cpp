// Scripted kinematic demonstrations of the thesis's tasks.
#include "seqsync/teach/kinematic_teacher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace seqsync {

std::string check(const KinematicTeacherConfig& config) {
  if (config.demonstrations < 1 || config.demonstrations > 10000) return "demonstrations must be in [1, 10000]";
  if (!(config.rate_hz >= 1.0 && config.rate_hz <= 10000.0)) return "rate must be in [1, 10000] Hz";
  if (!(config.noise >= 0.0 && config.noise < 1.0)) return "noise must be in [0, 1) m";
  return "";
}

namespace {

// One scheduled MP activation of a flow: from `onset`, the hand is attracted to `goal`.
struct Activation {
  std::string mp;
  double onset;
  Eigen::Vector3d goal;
};

// A critically damped attractor with bounded speed (the same law the MPs follow).
struct PointAttractor {
  Eigen::Vector3d x, v = Eigen::Vector3d::Zero();
  void advance(const Eigen::Vector3d& goal, double dt) {
    constexpr double kOmega = 7.0;      // rad/s: settles in about 0.8 s
    constexpr double kMaxSpeed = 0.6;   // m/s
    const int substeps = std::max(1, static_cast<int>(std::ceil(dt / 0.002)));
    const double h = dt / substeps;
    for (int i = 0; i < substeps; ++i) {
      const Eigen::Vector3d a = kOmega * kOmega * (goal - x) - 2.0 * kOmega * v;
      v += h * a;
      const double speed = v.norm();
      if (speed > kMaxSpeed) v *= kMaxSpeed / speed;
      x += h * v;
    }
  }
};

int active_index(const std::vector<Activation>& plan, double t) {
  int k = 0;
  for (int i = 0; i < static_cast<int>(plan.size()); ++i)
    if (plan[i].onset <= t) k = i;
  return k;
}

struct Script {
  std::vector<std::vector<Activation>> plans;  // per flow
  double duration = 0.0;
};

Script box_script(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const Eigen::Vector3d box0(0.05 + U(-0.02, 0.02), U(-0.03, 0.03), 0.80);
  const Eigen::Vector3d wam_init = box0 + Eigen::Vector3d(-0.12, 0.0, 0.02);
  const Eigen::Vector3d schunk_init(0.32, box0.y(), 0.77);
  const Eigen::Vector3d wam_push = wam_init + Eigen::Vector3d(0.18, 0.0, 0.0);
  const double t_push = U(2.0, 4.0);
  const double t_lift = std::max(t_push + 1.6, 2.0) + U(0.4, 2.0);
  const double t_move = t_lift + 1.6 + U(0.2, 1.0);
  const double t_letgo = t_move + 2.0 + U(0.2, 1.0);
  const Eigen::Vector3d up(0, 0, 0.30), left(-0.60, 0, 0);
  Script s;
  s.plans = {
      {{"Init", 0.0, wam_init},
       {"Push", t_push, wam_push},
       {"Lift", t_lift, wam_push + up},
       {"MoveLeft", t_move, wam_push + up + left},
       {"LetGo", t_letgo, wam_push + up + left + Eigen::Vector3d(0, 0, 0.2)}},
      {{"Init", 0.0, schunk_init},
       {"Lift", t_lift, schunk_init + up},
       {"MoveLeft", t_move, schunk_init + up + left},
       {"LetGo", t_letgo, schunk_init + up + left + Eigen::Vector3d(0.15, 0, 0)}}};
  s.duration = t_letgo + 2.0;
  return s;
}

Script simple_script(std::mt19937_64& rng, bool left_first) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  auto side = [](double sign, double x, double y, double z) { return Eigen::Vector3d(x, sign * y, z); };
  const double t_first = U(0.8, 1.5);
  const double t_second = t_first + U(2.0, 3.5);
  const double t_above = t_second + U(1.8, 2.8);
  const double t_right_side = t_above + U(2.0, 3.0);
  const double t_left_side = t_right_side + U(1.5, 3.0);
  Script s;
  for (double sign : {1.0, -1.0}) {  // left (+y), right (-y)
    const bool is_left = sign > 0;
    const double t_chest = (is_left == left_first) ? t_first : t_second;
    s.plans.push_back({{"Init", 0.0, side(sign, 0.0, 0.12, 0.20)},
                       {"FrontOfChest", t_chest, side(sign, 0.12, 0.05, 0.42)},
                       {"AboveHead", t_above, side(sign, 0.02, 0.06, 0.68)},
                       {"Sideways", is_left ? t_left_side : t_right_side, side(sign, 0.0, 0.30, 0.45)}});
  }
  s.duration = t_left_side + 2.0;
  return s;
}

}  // namespace

DemoSet teach_kinematic(const KinematicTeacherConfig& config) {
  DemoSet set;
  Task& task = set.task;
  const bool box = config.task == KinematicTask::box;
  task.name = box ? "box_picking_kinematic" : "simple_task_kinematic";
  task.rate_hz = config.rate_hz;
  const std::vector<std::string> flows = box ? std::vector<std::string>{"wam", "schunk"}
                                             : std::vector<std::string>{"left", "right"};
  for (const auto& f : flows)
    for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(f + axis);
  if (box) {
    for (const char* axis : {"box.x", "box.y", "box.z", "wam.contact", "schunk.contact"}) task.features.push_back(axis);
  }
  for (size_t c = 0; c < flows.size(); ++c) {
    FlowSpec spec;
    spec.name = flows[c];
    spec.controls = {static_cast<int>(3 * c), static_cast<int>(3 * c + 1), static_cast<int>(3 * c + 2)};
    if (box) spec.contacts = {static_cast<int>(9 + c)};
    task.flows.push_back(spec);
  }
  set.mp_names.resize(flows.size());

  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double dt = 1.0 / config.rate_hz;
  for (int m = 0; m < config.demonstrations; ++m) {
    const Script script = box ? box_script(rng) : simple_script(rng, m % 2 == 0);
    const int n = static_cast<int>(std::floor(script.duration / dt)) + 1;
    Demonstration demo;
    char name[32];
    std::snprintf(name, sizeof(name), "demo_%02d.csv", m + 1);
    demo.name = name;
    demo.t.resize(n);
    demo.F.setZero(static_cast<Eigen::Index>(task.features.size()), n);
    demo.labels.assign(flows.size(), std::vector<int>(n));
    std::vector<PointAttractor> hands(flows.size());
    // Hands start at rest a little away from their Init goals.
    for (size_t c = 0; c < flows.size(); ++c)
      hands[c].x = script.plans[c][0].goal + Eigen::Vector3d(box ? -0.1 : 0.0, 0.0, box ? -0.15 : -0.05);
    const Eigen::Vector3d box_rest = script.plans[0][0].goal + Eigen::Vector3d(0.12, 0.0, -0.02);
    Eigen::Vector3d box_pos = box_rest;
    double box_vz = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = i / config.rate_hz;
      demo.t[i] = t;
      for (size_t c = 0; c < flows.size(); ++c) {
        const auto& plan = script.plans[c];
        const int k = active_index(plan, t);
        if (i > 0) hands[c].advance(plan[k].goal, dt);
        demo.labels[c][i] = set.intern_mp(static_cast<int>(c), plan[k].mp);
        for (int a = 0; a < 3; ++a) demo.F(3 * c + a, i) = hands[c].x[a] + config.noise * noise(rng);
      }
      if (box) {
        // The box: pushed by the wam hand, carried between the hands, dropped at LetGo.
        const auto& wam = script.plans[0];
        const int k = active_index(wam, t);
        const Eigen::Vector3d carried = hands[0].x + Eigen::Vector3d(0.12, 0.0, -0.02);
        double wam_contact = 0.0, schunk_contact = 0.0;
        if (wam[k].mp == "Push") {
          box_pos.x() = std::max(box_rest.x(), carried.x());
          wam_contact = 1.0;
        } else if (wam[k].mp == "Lift" || wam[k].mp == "MoveLeft") {
          box_pos = carried;
          wam_contact = schunk_contact = 1.0;
        } else if (wam[k].mp == "LetGo") {
          box_vz -= 9.81 * dt;
          box_pos.z() = std::max(0.35, box_pos.z() + box_vz * dt);
        }
        if (wam[k].mp == "Push" && t - wam[k].onset > 1.2) schunk_contact = 1.0;
        for (int a = 0; a < 3; ++a) demo.F(6 + a, i) = box_pos[a] + config.noise * noise(rng);
        demo.F(9, i) = wam_contact;
        demo.F(10, i) = schunk_contact;
      }
    }
    set.demos.push_back(std::move(demo));
  }
  return set;
}

}  // namespace seqsync
