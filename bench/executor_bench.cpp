// Executor decision step (both flows) on a box-task model: RBF SVM and sparse logistic regression.
// Google Benchmark reports the mean; the p50/p99 counters come from timing every step separately.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "box_sets.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/learner.hpp"

namespace {

using namespace seqsync;

const DemoSet& box_demos() {
  static const DemoSet set = bench::kinematic_box(20, 100.0);
  return set;
}

const SkillModel& model(ClassifierType type) {
  static const auto make = [](ClassifierType t) {
    LearnerConfig c;
    c.classifier.type = t;
    return learn(box_demos(), c);
  };
  static const SkillModel svm = make(ClassifierType::svm);
  static const SkillModel lr = make(ClassifierType::sparse_lr);
  return type == ClassifierType::svm ? svm : lr;
}

void BM_ExecutorStep(benchmark::State& st, ClassifierType type) {
  const SkillModel& m = model(type);
  const Demonstration& d = box_demos().demos[0];
  ExecutorState s(m);
  std::vector<double> ns;
  ns.reserve(1 << 20);
  int i = 0;
  double t = 0.0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    step(m, s, t, d.F.col(i).data(), static_cast<int>(d.F.rows()));
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    t += 0.01;
    if (++i == d.num_samples()) {
      i = 0;
      reset(m, s);
      t = 0.0;
    }
  }
  std::sort(ns.begin(), ns.end());
  if (!ns.empty()) {
    st.counters["p50_us"] = ns[ns.size() / 2] / 1000.0;
    st.counters["p99_us"] = ns[ns.size() * 99 / 100] / 1000.0;
  }
}

BENCHMARK_CAPTURE(BM_ExecutorStep, sync_svm, ClassifierType::svm);
BENCHMARK_CAPTURE(BM_ExecutorStep, sync_sparse_lr, ClassifierType::sparse_lr);

}  // namespace

BENCHMARK_MAIN();
