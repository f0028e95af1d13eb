// Shared helpers of the simulation tests: trial counts that shrink under the sanitizers, and a
// scratch folder per test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace seqsync::sim::test {

// Statistical tests run `release` seeded trials in optimised builds and `sanitized` under
// ASan+UBSan (3-5x slower), keeping the same rate bounds.
inline int trials(int release, int sanitized) {
#ifdef SEQSYNC_SIM_SANITIZED
  (void)release;
  return sanitized;
#else
  (void)sanitized;
  return release;
#endif
}

// A fresh, empty folder named after the running test; removed by the destructor.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("seqsync_sim-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace seqsync::sim::test
