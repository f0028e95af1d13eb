// Scripted kinematic demonstrations of the thesis's tasks and of a looped two-hand sawing task.
#include "seqsync/teach/kinematic_teacher.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace seqsync {

const std::vector<KinematicTaskInfo>& kinematic_tasks() {
  static const std::vector<KinematicTaskInfo> tasks = {
      {KinematicTask::box, "box", "box_picking_kinematic", "box picking, thesis 5.2"},
      {KinematicTask::simple, "simple", "simple_task_kinematic", "ROBOTIS-OP2 task, thesis 5.1"},
      {KinematicTask::sawing, "sawing", "sawing_kinematic", "two-hand sawing, looped strokes"}};
  return tasks;
}

const KinematicTaskInfo* find_kinematic_task(const std::string& name) {
  for (const auto& info : kinematic_tasks())
    if (name == info.name) return &info;
  return nullptr;
}

const KinematicTaskInfo& kinematic_task_info(KinematicTask task) {
  for (const auto& info : kinematic_tasks())
    if (info.task == task) return info;
  throw std::logic_error("kinematic_task_info: a KinematicTask without an entry");
}

std::string check(const KinematicTeacherConfig& config) {
  if (config.demonstrations < 1 || config.demonstrations > 10000) return "demonstrations must be in [1, 10000]";
  if (!(config.rate_hz >= 1.0 && config.rate_hz <= 10000.0)) return "rate must be in [1, 10000] Hz";
  if (!(config.noise >= 0.0 && config.noise < 1.0)) return "noise must be in [0, 1) m";
  if (!(config.regrasp_probability >= 0.0 && config.regrasp_probability <= 1.0))
    return "regrasp probability must be in [0, 1]";
  if (!(config.cut_short_probability >= 0.0 && config.cut_short_probability <= 1.0))
    return "cut-short probability must be in [0, 1]";
  if (config.variants && config.task != KinematicTask::box)
    return std::string("variants apply to the box task only, not to the ") + kinematic_task_info(config.task).name +
           " task";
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
    constexpr double kOmega = 7.0;     // rad/s: settles in about 0.8 s
    constexpr double kMaxSpeed = 0.6;  // m/s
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

// One saw stroke: Push from `push`, Pull from `pull` to `end`; over the whole stroke the cut
// deepens from `depth` by `cut` (m).
struct Stroke {
  double push, pull, end, depth, cut;
};

struct Script {
  std::vector<std::vector<Activation>> plans;  // per flow
  double duration = 0.0;
  Eigen::Vector3d start_offset = Eigen::Vector3d::Zero();  // every hand starts at rest here from its Init goal
  // Sawing: where the saw starts, each flow's grip on it (from the saw's position) and the strokes.
  Eigen::Vector3d saw_start = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> grips;
  std::vector<Stroke> strokes;
};

// The box task's optional and missing MPs in one demonstration (KinematicTeacherConfig::variants).
struct BoxVariant {
  bool regrasp = false;
  double regrasp_seconds = 0.0;
  bool cut_short = false;
  double cut_fraction = 0.0;  // in [0, 1): where the recording ends between the earliest and latest cut
};

Script box_script(std::mt19937_64& rng, const BoxVariant& variant) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const Eigen::Vector3d box0(0.05 + U(-0.02, 0.02), U(-0.03, 0.03), 0.80);
  const Eigen::Vector3d wam_init = box0 + Eigen::Vector3d(-0.12, 0.0, 0.02);
  const Eigen::Vector3d schunk_init(0.32, box0.y(), 0.77);
  const Eigen::Vector3d wam_push = wam_init + Eigen::Vector3d(0.18, 0.0, 0.0);
  const double t_push = U(2.0, 4.0);
  double t_lift = std::max(t_push + 1.6, 2.0) + U(0.4, 2.0);
  double t_move = t_lift + 1.6 + U(0.2, 1.0);
  double t_letgo = t_move + 2.0 + U(0.2, 1.0);
  const Eigen::Vector3d up(0, 0, 0.30), left(-0.60, 0, 0);
  Script s;
  std::vector<Activation> wam = {{"Init", 0.0, wam_init}, {"Push", t_push, wam_push}};
  if (variant.regrasp) {
    // Back off the box and return to it where Lift would have started; the schunk waits meanwhile.
    // The return takes 60 % of the time, so the hand is within 2 mm of the box again at Lift.
    const double t_regrasp = t_lift;
    wam.push_back({"Regrasp", t_regrasp, wam_push + Eigen::Vector3d(-0.04, 0.0, 0.02)});
    wam.push_back({"Regrasp", t_regrasp + 0.4 * variant.regrasp_seconds, wam_push});
    t_lift += variant.regrasp_seconds;
    t_move += variant.regrasp_seconds;
    t_letgo += variant.regrasp_seconds;
  }
  wam.push_back({"Lift", t_lift, wam_push + up});
  wam.push_back({"MoveLeft", t_move, wam_push + up + left});
  wam.push_back({"LetGo", t_letgo, wam_push + up + left + Eigen::Vector3d(0, 0, 0.2)});
  s.plans = {std::move(wam),
             {{"Init", 0.0, schunk_init},
              {"Lift", t_lift, schunk_init + up},
              {"MoveLeft", t_move, schunk_init + up + left},
              {"LetGo", t_letgo, schunk_init + up + left + Eigen::Vector3d(0.15, 0, 0)}}};
  s.duration = t_letgo + 2.0;
  if (variant.cut_short) {
    // The recording stops during MoveLeft: at least 0.4 s into it, at least 0.2 s before LetGo.
    const double earliest = t_move + 0.4, latest = t_letgo - 0.2;
    s.duration = earliest + variant.cut_fraction * (latest - earliest);
  }
  s.start_offset = Eigen::Vector3d(-0.1, 0.0, -0.15);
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
  s.start_offset = Eigen::Vector3d(0.0, 0.0, -0.05);
  return s;
}

// Sawing: flows right (index 0, the rear handle) and left (1, the front knob).
Script sawing_script(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  constexpr double kTarget = 0.03;   // m: the depth at which the teacher stops stroking
  constexpr double kMargin = 0.002;  // m: until the last stroke the depth stays this far below the target;
                                     // the last ends this far above it (so sensor noise does not blur which)
  constexpr int kMinStrokes = 2, kMaxStrokes = 5;
  constexpr double kStroke = 0.25;  // m: the saw's forward travel in a Push
  constexpr double kSettle = 1.5;   // s: a hand is at its handle this long after Grasp starts (0.32 m away)
  Script s;
  s.saw_start = Eigen::Vector3d(0.10 + U(-0.02, 0.02), U(-0.02, 0.02), 0.80);
  const Eigen::Vector3d saw = s.saw_start;
  s.grips = {Eigen::Vector3d(-0.22, -0.03, 0.07), Eigen::Vector3d(0.03, 0.05, 0.09)};
  const Eigen::Vector3d rest[2] = {Eigen::Vector3d(saw.x() - 0.28, -0.28, 0.68),
                                   Eigen::Vector3d(saw.x() - 0.02, 0.30, 0.70)};
  const Eigen::Vector3d away[2] = {Eigen::Vector3d(-0.05, -0.15, 0.15), Eigen::Vector3d(-0.05, 0.15, 0.15)};
  // Grasp onsets 3 s apart at most: their difference varies enough (1.5 s^2) that even 8
  // demonstrations rarely pass it as a synchronisation point (2 of 200 seeds; 0 with 20).
  const double t_grasp[2] = {U(0.5, 3.5), U(0.5, 3.5)};
  // How deep this teacher cuts per stroke: varies between demonstrations more than between strokes,
  // so the number of strokes spreads over 2..5 (about 24, 39, 20 and 17 %).
  const double rate = U(0.005, 0.017);
  double t = std::max(t_grasp[0], t_grasp[1]) + kSettle + U(0.3, 1.0);
  double depth = 0.0;
  for (int j = 1;; ++j) {
    double cut = rate * U(0.6, 1.4);
    if (j < kMinStrokes) cut = std::min(cut, kTarget - 2.0 * kMargin - depth);
    const bool last = j == kMaxStrokes || depth + cut >= kTarget - kMargin;
    if (last) cut = std::max(cut, kTarget + kMargin - depth);
    // One duration per MP for both hands: they switch Push -> Pull -> Push on the same sample.
    const double push_seconds = U(1.2, 1.8), pull_seconds = U(1.2, 1.8);
    s.strokes.push_back({t, t + push_seconds, t + push_seconds + pull_seconds, depth, cut});
    t += push_seconds + pull_seconds;
    depth += cut;
    if (last) break;
  }
  // Each hand lets go after its own wait; never together (at least 0.2 s apart).
  const double wait_right = U(0.3, 2.5);
  double wait_left = U(0.3, 2.5);
  while (std::abs(wait_left - wait_right) < 0.2) wait_left = U(0.3, 2.5);
  const double waits[2] = {wait_right, wait_left};
  for (int c = 0; c < 2; ++c) {
    const Eigen::Vector3d handle = saw + s.grips[c];
    std::vector<Activation> plan = {{"Init", 0.0, rest[c]}, {"Grasp", t_grasp[c], handle}};
    for (const Stroke& k : s.strokes) {
      plan.push_back({"Push", k.push, handle + Eigen::Vector3d(kStroke, 0.0, -(k.depth + 0.5 * k.cut))});
      plan.push_back({"Pull", k.pull, handle + Eigen::Vector3d(0.0, 0.0, -(k.depth + k.cut))});
    }
    plan.push_back({"Release", t + waits[c], handle + Eigen::Vector3d(0.0, 0.0, -depth) + away[c]});
    s.plans.push_back(std::move(plan));
  }
  s.duration = t + std::max(waits[0], waits[1]) + 2.0;
  s.start_offset = Eigen::Vector3d(0.0, 0.0, -0.05);
  return s;
}

// The cut's depth at time t: within a stroke a smoothstep (no jump in speed at its ends), constant
// between and after the strokes.
double cut_depth(const std::vector<Stroke>& strokes, double t) {
  double depth = 0.0;
  for (const Stroke& k : strokes) {
    if (t < k.push) break;
    const double u = std::min(1.0, (t - k.push) / (k.end - k.push));
    depth = k.depth + k.cut * u * u * (3.0 - 2.0 * u);
  }
  return depth;
}

// The box variants of every demonstration. They come from their own random stream of the seed, so
// the main stream (timing, noise) draws the same numbers as without variants.
std::vector<BoxVariant> box_variants(const KinematicTeacherConfig& config) {
  std::vector<BoxVariant> variants(config.demonstrations);
  if (!config.variants) return variants;
  std::mt19937_64 rng(config.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t m = 0; m < variants.size(); ++m) {
    variants[m].regrasp = u(rng) < config.regrasp_probability;
    variants[m].cut_short = m >= 2 && u(rng) < config.cut_short_probability;
  }
  // A set of 4 or more has demonstrations with and without Regrasp (unless the probability is 0 or 1).
  const double p = config.regrasp_probability;
  const auto regrasps = std::count_if(variants.begin(), variants.end(), [](const BoxVariant& v) { return v.regrasp; });
  if (variants.size() >= 4 && p > 0.0 && p < 1.0) {
    std::uniform_int_distribution<size_t> pick(0, variants.size() - 1);
    if (regrasps == 0) variants[pick(rng)].regrasp = true;
    if (regrasps == static_cast<std::ptrdiff_t>(variants.size())) variants[pick(rng)].regrasp = false;
  }
  for (auto& v : variants) {
    v.regrasp_seconds = 1.2 + 0.8 * u(rng);
    v.cut_fraction = u(rng);
  }
  return variants;
}

}  // namespace

DemoSet teach_kinematic(const KinematicTeacherConfig& config) {
  DemoSet set;
  Task& task = set.task;
  const bool box = config.task == KinematicTask::box;
  const bool sawing = config.task == KinematicTask::sawing;
  task.name = kinematic_task_info(config.task).set_name;
  task.rate_hz = config.rate_hz;
  const std::vector<std::string> flows = box      ? std::vector<std::string>{"wam", "schunk"}
                                         : sawing ? std::vector<std::string>{"right", "left"}
                                                  : std::vector<std::string>{"left", "right"};
  // Features: every hand's x/y/z, then the object's, then every hand's contact.
  for (const auto& f : flows)
    for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(f + axis);
  if (box)
    for (const char* name : {"box.x", "box.y", "box.z"}) task.features.push_back(name);
  if (sawing)
    for (const char* name : {"saw.x", "saw.y", "saw.z", "saw.depth"}) task.features.push_back(name);
  const int first_contact = static_cast<int>(task.features.size());
  if (box || sawing)
    for (const auto& f : flows) task.features.push_back(f + ".contact");
  for (size_t c = 0; c < flows.size(); ++c) {
    FlowSpec spec;
    spec.name = flows[c];
    spec.controls = {static_cast<int>(3 * c), static_cast<int>(3 * c + 1), static_cast<int>(3 * c + 2)};
    if (box || sawing) spec.contacts = {first_contact + static_cast<int>(c)};
    task.flows.push_back(spec);
  }
  set.mp_names.resize(flows.size());

  const std::vector<BoxVariant> variants = box_variants(config);
  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double dt = 1.0 / config.rate_hz;
  for (int m = 0; m < config.demonstrations; ++m) {
    const Script script = box      ? box_script(rng, variants[m])
                          : sawing ? sawing_script(rng)
                                   : simple_script(rng, m % 2 == 0);
    const int n = static_cast<int>(std::floor(script.duration / dt)) + 1;
    Demonstration demo;
    demo.name = demo_file_name(m, config.demonstrations);
    demo.t.resize(n);
    demo.F.setZero(static_cast<Eigen::Index>(task.features.size()), n);
    demo.labels.assign(flows.size(), std::vector<int>(n));
    std::vector<PointAttractor> hands(flows.size());
    // Hands start at rest a little away from their Init goals.
    for (size_t c = 0; c < flows.size(); ++c) hands[c].x = script.plans[c][0].goal + script.start_offset;
    const Eigen::Vector3d box_rest = script.plans[0][0].goal + Eigen::Vector3d(0.12, 0.0, -0.02);
    Eigen::Vector3d box_pos = box_rest;
    double box_vz = 0.0;
    Eigen::Vector3d saw_pos = script.saw_start;
    std::vector<bool> held(flows.size(), false);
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
        // The box: pushed by the wam hand, carried between the hands, dropped at LetGo. During a
        // Regrasp it stays where the Push left it, against the schunk.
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
        } else if (wam[k].mp == "Regrasp") {
          schunk_contact = 1.0;
        }
        if (wam[k].mp == "Push" && t - wam[k].onset > 1.2) schunk_contact = 1.0;
        for (int a = 0; a < 3; ++a) demo.F(6 + a, i) = box_pos[a] + config.noise * noise(rng);
        demo.F(9, i) = wam_contact;
        demo.F(10, i) = schunk_contact;
      }
      if (sawing) {
        // The saw: a hand holds it from reaching its handle in Grasp until Release. It moves with
        // the hands while both stroke and rests on the cut otherwise.
        bool stroking = true;
        for (size_t c = 0; c < flows.size(); ++c) {
          const Activation& a = script.plans[c][active_index(script.plans[c], t)];
          const bool in_stroke = a.mp == "Push" || a.mp == "Pull";
          if (in_stroke || (a.mp == "Grasp" && (hands[c].x - a.goal).norm() < 0.005)) held[c] = true;
          if (a.mp == "Release") held[c] = false;
          stroking = stroking && in_stroke;
        }
        if (stroking) saw_pos = 0.5 * (hands[0].x - script.grips[0] + hands[1].x - script.grips[1]);
        for (int a = 0; a < 3; ++a) demo.F(6 + a, i) = saw_pos[a] + config.noise * noise(rng);
        demo.F(9, i) = cut_depth(script.strokes, t) + config.noise * noise(rng);
        for (size_t c = 0; c < flows.size(); ++c) demo.F(first_contact + c, i) = held[c] ? 1.0 : 0.0;
      }
    }
    set.demos.push_back(std::move(demo));
  }
  return set;
}

}  // namespace seqsync
