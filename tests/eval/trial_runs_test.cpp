// The evaluation's work items (trial_runs.hpp), as `mpirun seqsync eval|sweep` uses them: a trial's
// runs through bytes and back bit for bit, damaged bytes refused, and trials gathered in any order
// summarised into evaluate()'s own result. The MPI transport itself (app/distributed.cpp) is
// tested by tests/app/mpi_test.sh, outside the sanitizer build.
#include "seqsync/eval/trial_runs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "seqsync/data/error.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/eval/sweep.hpp"

namespace seqsync::eval {
namespace {

#ifdef SEQSYNC_SANITIZED
constexpr int kTrials = 1;  // several times slower: a trial per cell
#else
constexpr int kTrials = 2;
#endif

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Runs with every kind of field and awkward doubles: -0, infinities, NaNs with payloads, subnormals.
std::vector<TrialRun> awkward_runs(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double specials[] = {-0.0,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::bit_cast<double>(0x7ff8dead0000beefULL),
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             0.1 + 0.2};
  auto any_double = [&]() {
    return rng() % 3 == 0 ? specials[rng() % std::size(specials)] : std::bit_cast<double>(rng());
  };
  std::vector<TrialRun> runs(1 + rng() % 4);
  for (TrialRun& r : runs) {
    r.trial = static_cast<int>(rng() % 100000);
    r.approach = std::string(rng() % 20, static_cast<char>('a' + rng() % 26));
    r.start_offsets.resize(rng() % 4);
    for (double& v : r.start_offsets) v = any_double();
    r.success = rng() % 2 == 0;
    r.reason = r.success ? "" : std::string("timeout\0x", 9);  // a NUL inside, too
    r.time = any_double();
    r.error_cases = {static_cast<int>(rng() % 7), -3, std::numeric_limits<int>::max(), std::numeric_limits<int>::min(),
                     0};
    r.sync_gaps.resize(rng() % 4);
    for (auto& g : r.sync_gaps)
      if (rng() % 3 != 0) g = static_cast<long>(rng() % 1000) - 500;
    r.sync_group_violations = static_cast<int>(rng() % 5);
    r.switches = static_cast<int>(rng() % 40);
    r.stalled = rng() % 2 == 1;
  }
  return runs;
}

TEST(TrialRuns, BytesReadBackAsTheSameRunsBitForBit) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const std::vector<TrialRun> runs = awkward_runs(seed);
    const std::vector<TrialRun> back = parse_trial_runs(serialise_trial_runs(runs));
    ASSERT_EQ(back.size(), runs.size());
    for (size_t i = 0; i < runs.size(); ++i) {
      const TrialRun &a = runs[i], &b = back[i];
      EXPECT_EQ(a.trial, b.trial);
      EXPECT_EQ(a.approach, b.approach);
      ASSERT_EQ(a.start_offsets.size(), b.start_offsets.size());
      for (size_t k = 0; k < a.start_offsets.size(); ++k) EXPECT_EQ(bits(a.start_offsets[k]), bits(b.start_offsets[k]));
      EXPECT_EQ(a.success, b.success);
      EXPECT_EQ(a.reason, b.reason);
      EXPECT_EQ(bits(a.time), bits(b.time));
      EXPECT_EQ(a.error_cases.early, b.error_cases.early);
      EXPECT_EQ(a.error_cases.late, b.error_cases.late);
      EXPECT_EQ(a.error_cases.wrong_successor, b.error_cases.wrong_successor);
      EXPECT_EQ(a.error_cases.async_sync_point, b.error_cases.async_sync_point);
      EXPECT_EQ(a.error_cases.stuck, b.error_cases.stuck);
      EXPECT_EQ(a.sync_gaps, b.sync_gaps);
      EXPECT_EQ(a.sync_group_violations, b.sync_group_violations);
      EXPECT_EQ(a.switches, b.switches);
      EXPECT_EQ(a.stalled, b.stalled);
    }
  }
  EXPECT_TRUE(parse_trial_runs(serialise_trial_runs({})).empty());  // an unfinished trial
}

TEST(TrialRuns, DamagedBytesAreRefused) {
  const std::string bytes = serialise_trial_runs(awkward_runs(7));
  for (size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(parse_trial_runs(std::string_view(bytes).substr(0, n)), MachineError) << "truncated to " << n;
  EXPECT_THROW(parse_trial_runs(bytes + "x"), MachineError);
  std::string other = bytes;
  other[0] ^= 1;  // not the magic
  EXPECT_THROW(parse_trial_runs(other), MachineError);
  // A huge count does not allocate what it claims: refused against the bytes there are.
  std::string huge = serialise_trial_runs({});
  for (int k = 4; k < 12; ++k) huge[static_cast<size_t>(k)] = '\xff';
  EXPECT_THROW(parse_trial_runs(huge), MachineError);
}

EvalConfig small_config() {
  EvalConfig config;
  config.scene = "simple";
  config.trials = 3;
  config.demos = 2;
  config.approaches = {"sync", "local"};
  config.seed = 5;
  config.threads = 2;
  return config;
}

// What rank 0 does: the trials run elsewhere, arrive as bytes in another order, and are summarised.
TEST(TrialRuns, TrialsGatheredInAnyOrderGiveEvaluatesResult) {
  const EvalConfig config = small_config();
  const EvalResult direct = evaluate(config);
  const TrialRunner runner(config);
  std::vector<std::vector<TrialRun>> per_trial(static_cast<size_t>(config.trials));
  for (int t : {2, 0, 1}) per_trial[static_cast<size_t>(t)] = parse_trial_runs(serialise_trial_runs(runner.run(t)));
  const EvalResult gathered = summarise_trials(config, runner.scene_name(), std::move(per_trial));
  EXPECT_EQ(eval_json(gathered).dump(), eval_json(direct).dump());
  ASSERT_EQ(gathered.runs.size(), direct.runs.size());
  for (size_t i = 0; i < direct.runs.size(); ++i) {
    EXPECT_EQ(gathered.runs[i].trial, direct.runs[i].trial);
    EXPECT_EQ(gathered.runs[i].approach, direct.runs[i].approach);
    EXPECT_EQ(bits(gathered.runs[i].time), bits(direct.runs[i].time));
  }
  // A trial that never arrived counts as unfinished, as an interrupted evaluate() reports it.
  std::vector<std::vector<TrialRun>> partial(static_cast<size_t>(config.trials));
  partial[1] = runner.run(1);
  const EvalResult part = summarise_trials(config, runner.scene_name(), std::move(partial));
  EXPECT_TRUE(part.interrupted);
  EXPECT_EQ(part.finished_trials, 1);
  EXPECT_EQ(part.approaches.at("sync").trials, 1);
}

// A sweep's cells are evaluations of their own: each equals evaluate() of the cell's config.
TEST(Sweep, EveryCellEqualsItsOwnEvaluation) {
  const std::string grid_text = R"({"format": "seqsync-sweep", "version": 1, "scene": "simple", "trials": )" +
                                std::to_string(kTrials) +
                                R"(, "seed": 5, "approaches": ["sync", "local"], "settings": {"demos": 2},
    "axes": [{"parameter": "noise", "values": [0, 0.004]}, {"parameter": "mean_threshold", "values": [0.5, 0.05]}]})";
  const SweepGrid grid = read_sweep_grid(grid_text, "grid.json");
  const SweepResult r = sweep(grid, 2);
  ASSERT_EQ(r.cells.size(), 4u);
  const double noise[] = {0, 0, 0.004, 0.004}, mean[] = {0.5, 0.05, 0.5, 0.05};  // the first axis slowest
  for (size_t c = 0; c < 4; ++c) {
    EvalConfig expected = small_config();
    expected.trials = kTrials;
    expected.noise = noise[c];
    expected.sync.mean_threshold = mean[c];
    EXPECT_EQ(r.cells[c].config.noise, noise[c]);
    EXPECT_EQ(r.cells[c].config.sync.mean_threshold, mean[c]);
    EXPECT_EQ(eval_json(r.results[c]).dump(), eval_json(evaluate(expected)).dump()) << "cell " << c + 1;
  }
}

}  // namespace
}  // namespace seqsync::eval
