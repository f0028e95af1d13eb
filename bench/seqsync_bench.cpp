// seqsync-bench [--json] [--repeats N] [--steps N] [--seed N]: the program behind `seqsync bench`.
// It is a benchmark harness (it replaces malloc to count allocations, bench/malloc_counter.hpp), so
// it is its own executable: the shipped `seqsync` keeps the system allocator and runs this program,
// found next to itself, for `seqsync bench` (app/cmd_bench.cpp).
// The headline performance figures (docs/performance.md), measured on generated data of the box
// task: the MuJoCo scene's scripted teacher when the simulation stage is built, the kinematic
// teacher otherwise.
//   executor step (both flows), RBF SVM and sparse LR: p50, p99, mean over every timed step, and
//     heap allocations per step (malloc interposed, bench/malloc_counter.hpp);
//   learning (approach sync, hyper-parameter search included, reading the files included, all
//     cores) on 20 demonstrations, median of the repeats;
//   the whole `seqsync learn` command on those files (the seqsync next to this program run as a
//     child process: process start, reading, learning, writing the model file), median of the
//     repeats;
//   segmentation of the 20 demonstrations (labels ignored), median of the repeats;
//   closed-loop simulation of the box scene with the learned SVM model, control included, on one
//     thread: simulated seconds per wall second.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <thread>

#include "../app/bench_options.hpp"
#include "../app/cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"
#ifdef SEQSYNC_WITH_SIM
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/sim/bare_physics.hpp"
#include "seqsync/sim/teacher.hpp"
#endif
// Last: it defines malloc and friends, after every header has declared them.
#include "../bench/malloc_counter.hpp"
#ifdef SEQSYNC_WITH_ROS
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/ros/topic_map.hpp"
#include "seqsync/rosnode/latency_bench.hpp"
#endif

namespace seqsync::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The targets of the performance issue (docs/performance.md).
constexpr double kTargetStepSvmUs = 20.0, kTargetStepLrUs = 2.0;
constexpr double kTargetLearnSvmS = 5.0, kTargetLearnLrS = 1.0, kTargetSegmentS = 2.0, kTargetSimFactor = 50.0;
// Closed loop against bare mj_step on the same scene (issue 17): the control layer's cost.
constexpr double kTargetSimVsBare = 0.8;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A temporary folder removed on scope exit.
struct TemporaryFolder {
  fs::path path;
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "seqsync-bench-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw MachineError("cannot create a temporary folder in " + fs::temp_directory_path().string());
    path = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
};

struct StepFigures {
  TimingSummary us;
  long allocations = 0;
};

// Feeds every demonstration through the executor, from its start, until `steps` steps are timed.
StepFigures time_steps(const SkillModel& model, const DemoSet& set, long steps) {
  ExecutorState state(model);
  std::vector<double> us;
  us.reserve(static_cast<size_t>(steps));
  test::g_allocations = 0;
  while (static_cast<long>(us.size()) < steps) {
    for (const Demonstration& d : set.demos) {
      reset(model, state, std::vector<double>(model.flows.size(), d.t[0]));
      const int rows = static_cast<int>(d.F.rows());
      test::g_counting = true;
      for (int i = 0; i < d.num_samples() && static_cast<long>(us.size()) < steps; ++i) {
        const auto t0 = Clock::now();
        const StepResult r = step(model, state, d.t[i], d.F.col(i).data(), rows);
        const auto t1 = Clock::now();
        if (r != StepResult::ok) {
          test::g_counting = false;
          throw std::runtime_error(std::string("executor rejected a generated sample: ") + to_string(r));
        }
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      test::g_counting = false;
      if (static_cast<long>(us.size()) >= steps) break;
    }
  }
  return {summarise_times(std::move(us)), test::g_allocations.load()};
}

// `seqsync learn DIR -o MODEL --approach sync --classifier svm --force`, run with the seqsync next
// to this program as a child process (output discarded): the seconds from its start to its exit,
// or a MachineError when it cannot run or fails.
double time_learn_command(const fs::path& dir, const fs::path& model) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw MachineError("cannot find the running executable (/proc/self/exe): " + ec.message());
  std::string program = (exe.parent_path() / "seqsync").string();
  std::vector<std::string> args = {program,      "learn", dir.string(),   "-o",  model.string(),
                                   "--approach", "sync",  "--classifier", "svm", "--force"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
  const auto start = Clock::now();
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &quiet, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (spawned != 0) throw MachineError("cannot run " + program + ": " + std::strerror(spawned));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw MachineError(std::string("waiting for seqsync learn: ") + std::strerror(errno));
  }
  const double seconds = seconds_since(start);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw MachineError(program + " learn failed on the generated demonstrations (exit status " +
                       std::to_string(status) + ")");
  return seconds;
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

#ifdef SEQSYNC_WITH_ROS
// The bench's malloc counter around the measured publish calls (-1: not counted here).
long count_allocations(bool start) {
  if (!SEQSYNC_COUNT_MALLOC) return -1;
  test::g_counting = start;
  return test::g_allocations.load();
}

// `seqsync ros executor` on `model` over loopback: one sensor_msgs/JointState topic carries every
// fed feature, the executor steps on each of its messages (--tick-on), the first flow's goal comes
// back (rosnode/latency_bench.hpp).
nlohmann::json ros_latency(const SkillModel& model, const DemoSet& set, const fs::path& dir) {
  TopicMap map;
  map.task = model.task;
  map.labels.assign(model.task.flows.size(), "");
  TopicSource src;
  src.kind = SourceKind::joint_state;
  src.topic = "/seqsync_bench/state";
  for (int i = 0; i < static_cast<int>(model.task.features.size()); ++i) {
    const std::string& f = model.task.features[static_cast<size_t>(i)];
    bool command = false;
    for (const FlowSpec& flow : model.task.flows) command = command || f == flow.name + ".grip";
    if (command) continue;
    src.joints.push_back(f);
    src.features.push_back(i);
  }
  map.sources.push_back(src);
  rosnode::LatencyBenchConfig config;
  config.model = (dir / "ros_model.json").string();
  config.map = (dir / "ros_map.json").string();
  std::ofstream(config.model) << model_to_json(model);
  std::ofstream(config.map) << topic_map_json(map);
  std::error_code ec;
  config.seqsync = (fs::read_symlink("/proc/self/exe", ec).parent_path() / "seqsync").string();
  config.topic = src.topic;
  config.joints = src.joints;
  config.goal_topic = "/seqsync/" + model.flows[0].name + "/goal";
  for (const Demonstration& d : set.demos) {
    config.demo_starts.push_back(static_cast<int>(config.samples.size()));
    for (int k = 0; k < d.num_samples(); ++k) {
      std::vector<double> v;
      for (int f : src.features) v.push_back(d.F(f, k));
      config.samples.push_back(std::move(v));
    }
  }
  config.ticks = 10000;
  return rosnode::ros_latency_bench(config, &count_allocations);
}
#endif

nlohmann::json timing_json(const TimingSummary& s) {
  return {{"p50", s.p50}, {"p99", s.p99}, {"mean", s.mean}, {"max", s.max}, {"steps", s.count}};
}

// Measures and prints the figures (the table, or one JSON object with --json).
void run_bench(const BenchOptions* opt) {
  const int demos = 20;
#ifdef SEQSYNC_WITH_SIM
  const auto scene = sim::load_scene(opt->scene);
  log("bench: generating " + std::to_string(demos) + " " + scene->name() + " demonstrations");
  sim::TeacherConfig teacher;
  teacher.scene = scene;
  teacher.demonstrations = demos;
  teacher.seed = opt->seed;
  const DemoSet set = sim::teach(teacher).set;
  const std::string data = scene->name() + " scene, MuJoCo scripted teacher (seqsync teach " + opt->scene + "), 100 Hz";
#else
  KinematicTeacherConfig teacher;
  teacher.demonstrations = demos;
  teacher.rate_hz = 100.0;
  teacher.seed = opt->seed;
  const DemoSet set = teach_kinematic(teacher);
  const std::string data = "box task, kinematic teacher (seqsync generate --task box), 100 Hz";
#endif
  long samples = 0;
  for (const auto& d : set.demos) samples += d.num_samples();

  // Learning reads the files, as `seqsync learn` does.
  TemporaryFolder tmp;
  const fs::path dir = tmp.path / "demos";
  save_demo_set(set, dir.string(), false);
  auto learn_from_files = [&](ClassifierType type, SkillModel* out) {
    LearnerConfig config;
    config.classifier.type = type;
    std::vector<double> seconds;
    for (int r = 0; r < opt->repeats; ++r) {
      const auto start = Clock::now();
      SkillModel m = learn(load_demo_set(dir.string()), config, dir.string());
      seconds.push_back(seconds_since(start));
      if (r == 0) *out = std::move(m);
    }
    return summarise_times(std::move(seconds)).p50;
  };
  log("bench: learning (svm, sparse-lr)");
  SkillModel svm, lr;
  const double learn_svm = learn_from_files(ClassifierType::svm, &svm);
  const double learn_lr = learn_from_files(ClassifierType::sparse_lr, &lr);

  log("bench: seqsync learn, the whole command");
  std::vector<double> command_seconds;
  for (int r = 0; r < opt->repeats; ++r) command_seconds.push_back(time_learn_command(dir, tmp.path / "model.json"));
  const double learn_command = summarise_times(std::move(command_seconds)).p50;

  log("bench: executor steps");
  const StepFigures step_svm = time_steps(svm, set, opt->steps);
  const StepFigures step_lr = time_steps(lr, set, opt->steps);
  const long steps = step_svm.us.count + step_lr.us.count;
  const nlohmann::json allocations =
      SEQSYNC_COUNT_MALLOC
          ? nlohmann::json(static_cast<double>(step_svm.allocations + step_lr.allocations) / static_cast<double>(steps))
          : nlohmann::json(nullptr);

  log("bench: segmentation");
  std::vector<double> segment_seconds;
  for (int r = 0; r < opt->repeats; ++r) {
    const auto start = Clock::now();
    const Segmentation s = segment(set, SegmenterConfig{});
    segment_seconds.push_back(seconds_since(start));
  }
  const double segment_s = summarise_times(std::move(segment_seconds)).p50;

  nlohmann::json sim_factor = nullptr, bare_factor = nullptr, sim_vs_bare = nullptr, rest_factor = nullptr;
  double simulated = 0.0, wall = 0.0, bare_wall = 0.0;
  int runs = 0, successes = 0;
#ifdef SEQSYNC_WITH_SIM
  log("bench: closed-loop simulation, then its physics alone (bare MuJoCo replaying its controls)");
  sim::Simulation simulation(scene);
  for (int r = 0; r < std::max(3, opt->repeats); ++r) {
    eval::ReproduceConfig rc;
    rc.noise = 0.002;
    rc.seed = opt->seed + static_cast<std::uint64_t>(r);
    rc.record_controls = true;
    const auto start = Clock::now();
    const eval::ReproduceRun run = eval::reproduce(svm, simulation, rc);
    const double run_wall = seconds_since(start);
    wall += run_wall;
    simulated += run.duration;
    successes += run.outcome.success() ? 1 : 0;
    ++runs;
    // The same scene file's physics alone on the same motion, in the same process.
    bare_wall += run.duration / sim::bare_physics_realtime_factor(simulation, run.controls);
  }
  sim_factor = simulated / wall;
  bare_factor = simulated / bare_wall;
  sim_vs_bare = sim_factor.get<double>() / bare_factor.get<double>();
  rest_factor = sim::bare_physics_at_rest_realtime_factor(simulation, simulated);
#endif

  nlohmann::json ros = nullptr;
#ifdef SEQSYNC_WITH_ROS
  log("bench: seqsync ros executor over loopback, 10,000 ticks (a private rosmaster)");
  try {
    ros = ros_latency(svm, set, tmp.path);
  } catch (const MachineError& e) {
    log(std::string("bench: the ROS section could not run: ") + e.what());
  }
#endif

  const unsigned cores = std::thread::hardware_concurrency();
  nlohmann::json out{
      {"executor_step_us", {{"sync_svm", timing_json(step_svm.us)}, {"sync_sparse_lr", timing_json(step_lr.us)}}},
      {"allocations_per_step", allocations},
      {"learn_seconds", {{"svm_20", learn_svm}, {"sparse_lr_20", learn_lr}}},
      {"learn_from_files_seconds", {{"svm_20", learn_command}}},
      {"segment_seconds_20", segment_s},
      {"sim_realtime_factor", sim_factor},
      {"bare_mujoco_realtime_factor", bare_factor},
      {"sim_vs_bare_mujoco", sim_vs_bare},
      {"bare_mujoco_at_rest_realtime_factor", rest_factor},
      {"data", {{"description", data}, {"demonstrations", demos}, {"samples", samples}, {"seed", opt->seed}}},
      {"repeats", opt->repeats},
      {"closed_loop",
       {{"runs", runs}, {"successes", successes}, {"simulated_seconds", simulated}, {"wall_seconds", wall}}},
      {"machine", {{"cores", cores}, {"cpu", cpu_name()}}},
      {"ros", ros},
      {"targets",
       {{"executor_step_p99_us", {{"sync_svm", kTargetStepSvmUs}, {"sync_sparse_lr", kTargetStepLrUs}}},
        {"allocations_per_step", 0},
        {"learn_seconds", {{"svm_20", kTargetLearnSvmS}, {"sparse_lr_20", kTargetLearnLrS}}},
        {"segment_seconds_20", kTargetSegmentS},
        {"sim_realtime_factor", kTargetSimFactor},
        {"sim_vs_bare_mujoco", kTargetSimVsBare}}}};
  if (opt->json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  auto verdict = [](bool ok) { return ok ? "ok" : "MISSED"; };
  std::printf("seqsync bench: %s, %d demonstrations (%ld samples), %u cores (%s)\n", data.c_str(), demos, samples,
              cores, cpu_name().c_str());
  std::printf("%-36s %12s %12s   %s\n", "figure", "value", "target", "");
  auto row = [&](const char* name, double value, const char* op, double target, bool ok, const char* unit) {
    std::printf("%-36s %12.3f %10s%g %s  %s\n", name, value, op, target, unit, verdict(ok));
  };
  std::printf("%-36s %12.3f\n", "executor step, svm, p50 (us)", step_svm.us.p50);
  row("executor step, svm, p99 (us)", step_svm.us.p99, "<= ", kTargetStepSvmUs, step_svm.us.p99 <= kTargetStepSvmUs,
      "us");
  std::printf("%-36s %12.3f\n", "executor step, sparse-lr, p50 (us)", step_lr.us.p50);
  row("executor step, sparse-lr, p99 (us)", step_lr.us.p99, "<= ", kTargetStepLrUs, step_lr.us.p99 <= kTargetStepLrUs,
      "us");
  if (allocations.is_null())
    std::printf("%-36s %12s\n", "allocations per step", "n/a (sanitizer build)");
  else
    row("allocations per step", allocations.get<double>(), "= ", 0, allocations.get<double>() == 0.0, "");
  row("learn 20 demos, svm (s)", learn_svm, "<= ", kTargetLearnSvmS, learn_svm <= kTargetLearnSvmS, "s");
  row("learn 20 demos, sparse-lr (s)", learn_lr, "<= ", kTargetLearnLrS, learn_lr <= kTargetLearnLrS, "s");
  std::printf("%-36s %12.3f\n", "seqsync learn command, svm (s)", learn_command);
  row("segment 20 demos (s)", segment_s, "<= ", kTargetSegmentS, segment_s <= kTargetSegmentS, "s");
  if (ros.is_null())
    std::printf("%-36s %12s\n", "ROS feature -> goal, p99 (us)", "n/a (built without ROS, or no rosmaster)");
  else {
    std::printf("%-36s %12.3f\n", "ROS feature -> goal, p50 (us)", ros["latency_us"]["p50"].get<double>());
    row("ROS feature -> goal, p99 (us)", ros["latency_us"]["p99"].get<double>(), "< ", 1000,
        ros["latency_us"]["p99"].get<double>() < 1000, "us");
  }
  if (sim_factor.is_null())
    std::printf("%-36s %12s\n", "closed-loop sim (sim s / wall s)", "n/a (built without the simulation stage)");
  else {
    row("closed-loop sim (sim s / wall s)", sim_factor.get<double>(), ">= ", kTargetSimFactor,
        sim_factor.get<double>() >= kTargetSimFactor, "x");
    std::printf("%-36s %12.3f\n", "bare mj_step, same motion (sim s / wall s)", bare_factor.get<double>());
    row("closed loop / bare mj_step", sim_vs_bare.get<double>(), ">= ", kTargetSimVsBare,
        sim_vs_bare.get<double>() >= kTargetSimVsBare, "");
    std::printf("%-36s %12.3f\n", "bare mj_step, at rest (sim s / wall s)", rest_factor.get<double>());
  }
}

}  // namespace

}  // namespace seqsync::cli

int main(int argc, char** argv) {
  using namespace seqsync::cli;
  seqsync::silence_libraries();
  CLI::App app{std::string(kBenchDescription) + " (the program behind `seqsync bench`)", "seqsync-bench"};
  BenchOptions opt;
  add_bench_options(&app, opt);
  if (const std::optional<int> done = parse_command_line(app, argc, argv)) return *done;
  return run_reporting_errors([&]() { run_bench(&opt); });
}
