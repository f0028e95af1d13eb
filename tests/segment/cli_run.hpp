// Running the seqsync binary from the Segmenter's command tests: a scratch folder, shell quoting,
// and the exit code with both output streams.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace seqsync::test {

namespace fs = std::filesystem;

inline std::string cli_path() {
  if (const char* env = std::getenv("SEQSYNC_CLI"); env != nullptr && *env != '\0') return env;
  return SEQSYNC_CLI;
}

// Single-quoted for /bin/sh.
inline std::string sh(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
inline std::string sh(const fs::path& p) { return sh(p.string()); }

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

// A fresh folder per test, removed afterwards.
class SegmentCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("seqsync_segment_cli-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "io");
    ASSERT_TRUE(fs::is_regular_file(cli_path())) << cli_path();
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs `seqsync ARGS` (ARGS already quoted for the shell).
  CliResult run(const std::string& args) {
    const fs::path out = root_ / "io" / "stdout", err = root_ / "io" / "stderr";
    const std::string command = sh(cli_path()) + " " + args + " >" + sh(out) + " 2>" + sh(err);
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
  }

  // A labelled kinematic box set (ground truth) at root_/NAME.
  fs::path generate(const std::string& task, int demos, const std::string& name) {
    const fs::path dir = root_ / name;
    const CliResult r = run("generate " + sh(dir) + " --task " + task + " --demos " + std::to_string(demos));
    EXPECT_EQ(r.code, 0) << r.err;
    return dir;
  }

  fs::path root_;
};

}  // namespace seqsync::test
