// Reading demonstrations (issue 17): the CSV reader in MB/s on one box demonstration in memory,
// the number reader against strtod (what it was before: strtod on a NUL-terminated copy of each
// field), and loading a 20-demonstration set from files on one and two threads.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "box_sets.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/text_fields.hpp"

namespace {

using namespace seqsync;
namespace fs = std::filesystem;

const DemoSet& box_set() {
  static const DemoSet set = bench::kinematic_box(20, 100.0);
  return set;
}

void BM_ParseDemoCsv(benchmark::State& st) {
  const DemoSet& set = box_set();
  const std::string text = demo_to_csv(set, set.demos.front());
  for (auto _ : st) benchmark::DoNotOptimize(parse_demo_csv(text, "demo.csv", set.task));
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseDemoCsv)->Unit(benchmark::kMicrosecond);

// Every number field of one demonstration, as written.
std::vector<std::string> number_fields() {
  const DemoSet& set = box_set();
  std::vector<std::string> fields;
  const Demonstration& d = set.demos.front();
  for (int i = 0; i < d.num_samples(); ++i) {
    fields.push_back(number_text(d.t[i]));
    for (Eigen::Index f = 0; f < d.F.rows(); ++f) fields.push_back(number_text(d.F(f, i)));
  }
  return fields;
}

void BM_ParseDecimal(benchmark::State& st) {
  const std::vector<std::string> fields = number_fields();
  std::int64_t bytes = 0;
  for (const auto& f : fields) bytes += static_cast<std::int64_t>(f.size());
  for (auto _ : st) {
    double sum = 0.0;
    for (const auto& f : fields) {
      double v = 0.0;
      parse_decimal(f, v);
      sum += v;
    }
    benchmark::DoNotOptimize(sum);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * bytes);
}
BENCHMARK(BM_ParseDecimal)->Unit(benchmark::kMicrosecond);

// The number reader before issue 17: strtod on a NUL-terminated stack copy of the field.
void BM_StrtodCopy(benchmark::State& st) {
  const std::vector<std::string> fields = number_fields();
  std::int64_t bytes = 0;
  for (const auto& f : fields) bytes += static_cast<std::int64_t>(f.size());
  for (auto _ : st) {
    double sum = 0.0;
    for (const auto& f : fields) {
      char buf[128];
      std::string_view(f).copy(buf, f.size());
      buf[f.size()] = '\0';
      char* end = nullptr;
      sum += std::strtod(buf, &end);
    }
    benchmark::DoNotOptimize(sum);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * bytes);
}
BENCHMARK(BM_StrtodCopy)->Unit(benchmark::kMicrosecond);

// The 20 demonstrations written once to a temporary folder, loaded with 1 and 2 threads.
void BM_LoadDemoSet(benchmark::State& st) {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("seqsync-csv-bench-" + std::to_string(::getpid()));
    save_demo_set(box_set(), d, true);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("seqsync-csv-bench-" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  std::int64_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) bytes += static_cast<std::int64_t>(entry.file_size());
  for (auto _ : st) benchmark::DoNotOptimize(load_demo_set(dir, static_cast<int>(st.range(0))));
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * bytes);
}
BENCHMARK(BM_LoadDemoSet)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
