// Files and the CLI in tests: reading and writing whole files, listing a folder, the seqsync
// binary under test.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace seqsync::test {

// The CLI under test: $SEQSYNC_CLI, else the build's (SEQSYNC_CLI, set by tests/CMakeLists.txt).
inline std::string cli_path() {
  if (const char* env = std::getenv("SEQSYNC_CLI"); env != nullptr && *env != '\0') return env;
  return SEQSYNC_CLI;
}

// Writes `text` to `path`; a failure fails the test.
inline void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// The whole file ("" when it cannot be read).
inline std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The names in a folder, without the marker of the output folders seqsync writes
// (".seqsync-output", data/atomic_output.hpp: AtomicOutputTest checks it).
inline std::set<std::string> listing(const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename() != ".seqsync-output") names.insert(e.path().filename().string());
  return names;
}

}  // namespace seqsync::test
