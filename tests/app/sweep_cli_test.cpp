// `seqsync sweep GRID.json` run as a user would: every cell of a 2x2 grid equals the `seqsync eval`
// of its settings, -o writes results.json and sweep.csv that agree with it, a progress line per
// cell, and bad grid files refused (exit 2) naming the file and key, before anything runs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../file_util.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seqsync::test::cli_path;
using seqsync::test::listing;
using seqsync::test::read;
using seqsync::test::write;

struct Result {
  int code = -1;
  std::string out, err;
};

class SweepCliTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("seqsync_sweep_cli_test-" + std::to_string(::getpid()) + "-" +
                                         testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs `seqsync ARGS` (ARGS as for /bin/sh), stdout and stderr to files.
  Result run(const std::string& args) const {
    const fs::path out = root_ / "stdout", err = root_ / "stderr";
    const std::string cmd = "'" + cli_path() + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
  }
  fs::path root_;
};

// Under the sanitizers (several times slower) one trial per cell.
#ifdef SEQSYNC_SANITIZED
constexpr int kTrials = 1;
#else
constexpr int kTrials = 2;
#endif

const std::string kGrid = R"({"format": "seqsync-sweep", "version": 1, "scene": "simple", "seed": 4, "trials": )" +
                          std::to_string(kTrials) + R"(, "approaches": ["sync", "local"],
  "axes": [{"parameter": "demos", "values": [2, 3]}, {"parameter": "labelling", "values": ["seqsync", "thesis"]}]})";

TEST_F(SweepCliTest, EveryCellOfA2x2GridEqualsItsEval) {
  write(root_ / "grid.json", kGrid);
  const Result r =
      run("sweep '" + (root_ / "grid.json").string() + "' --json --threads 2 -o '" + (root_ / "out").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(json::parse(read(root_ / "out" / "results.json")), j);
  ASSERT_EQ(j.at("cells").size(), 4u);
  // The first axis varies slowest; each cell is `seqsync eval` with its values.
  const int demos[] = {2, 2, 3, 3};
  const char* labelling[] = {"seqsync", "thesis", "seqsync", "thesis"};
  std::ostringstream expected_csv;
  expected_csv << "cell,demos,labelling,approach,successes,trials,rate,wilson95_low,wilson95_high,p_vs_sync,early,"
                  "late,wrong_successor,async_sync_point,stuck\n";
  for (int c = 0; c < 4; ++c) {
    const json& cell = j["cells"][static_cast<size_t>(c)];
    EXPECT_EQ(cell["values"], json({{"demos", demos[c]}, {"labelling", labelling[c]}}));
    const Result e = run("eval --scene simple --trials " + std::to_string(kTrials) +
                         " --seed 4 --approaches sync,local --threads 1 --demos " + std::to_string(demos[c]) +
                         " --labelling " + labelling[c] + " --json");
    ASSERT_EQ(e.code, 0) << e.err;
    EXPECT_EQ(cell["result"].dump(), json::parse(e.out).dump()) << "cell " << c + 1;
    // sweep.csv's rows from the eval's own JSON.
    const json ev = json::parse(e.out);
    for (const char* a : {"sync", "local"}) {
      const json& s = ev["approaches"][a];
      expected_csv << c + 1 << "," << demos[c] << "," << labelling[c] << "," << a << "," << s["successes"] << ","
                   << s["trials"] << ",";
      expected_csv << "|";  // the numbers are compared below as numbers
      expected_csv << s["error_cases"]["early"] << "," << s["error_cases"]["late"] << ","
                   << s["error_cases"]["wrong_successor"] << "," << s["error_cases"]["async_sync_point"] << ","
                   << s["error_cases"]["stuck"] << "\n";
    }
  }
  // sweep.csv: the same counts as the JSON, a row per cell and approach; rate and the Wilson bounds
  // read back as the JSON's numbers.
  std::istringstream csv(read(root_ / "out" / "sweep.csv")), want(expected_csv.str());
  std::string got_line, want_line;
  std::getline(csv, got_line);
  std::getline(want, want_line);
  EXPECT_EQ(got_line, want_line);
  for (int row = 0; row < 8; ++row) {
    ASSERT_TRUE(std::getline(csv, got_line));
    ASSERT_TRUE(std::getline(want, want_line));
    std::vector<std::string> f;
    std::stringstream ss(got_line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 15u) << got_line;
    const std::string head = want_line.substr(0, want_line.find('|')), tail = want_line.substr(want_line.find('|') + 1);
    EXPECT_EQ(got_line.substr(0, head.size()), head);
    EXPECT_EQ(got_line.substr(got_line.size() - tail.size()), tail);
    const json& s = j["cells"][static_cast<size_t>(row / 2)]["result"]["approaches"][row % 2 == 0 ? "sync" : "local"];
    EXPECT_EQ(std::stod(f[6]), s["rate"].get<double>());
    EXPECT_EQ(std::stod(f[7]), s["wilson95"][0].get<double>());
    EXPECT_EQ(std::stod(f[8]), s["wilson95"][1].get<double>());
    const json& cell_result = j["cells"][static_cast<size_t>(row / 2)]["result"];
    if (row % 2 == 1)
      EXPECT_EQ(std::stod(f[9]), cell_result["versus_sync"]["local"].get<double>());
    else
      EXPECT_EQ(f[9], "");
  }
  EXPECT_FALSE(std::getline(csv, got_line));
  // A progress line per finished cell.
  for (int c = 1; c <= 4; ++c)
    EXPECT_NE(r.err.find("cells done: cell " + std::to_string(c) + " ("), std::string::npos) << r.err;
}

TEST_F(SweepCliTest, TheTableHasARowPerCellAndApproach) {
  write(root_ / "grid.json", R"({"format": "seqsync-sweep", "version": 1, "scene": "simple", "trials": 1,
    "approaches": ["sync"], "settings": {"demos": 2}, "axes": [{"parameter": "noise", "values": [0, 0.001]}]})");
  const Result r = run("sweep '" + (root_ / "grid.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0].rfind("cell noise", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1    0      sync", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("2    0.001  sync", 0), 0u) << rows[2];
}

struct BadGrid {
  const char* name;
  const char* text;
  const char* message;  // after "seqsync: error: <file>: "
};

const BadGrid kBadGrids[] = {
    {"syntax", R"({"format": "seqsync-sweep", "version": 1,)", ":1:"},
    {"format", R"({"format": "seqsync-scene", "version": 1, "trials": 1, "axes": []})", "format"},
    {"no_trials", R"({"format": "seqsync-sweep", "version": 1, "axes": [{"parameter": "noise", "values": [0]}]})",
     "trials"},
    {"unknown_key", R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "axis": []})", "axis"},
    {"no_axes", R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "axes": []})",
     "axes: expected at least one axis"},
    {"unknown_parameter",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "axes": [{"parameter": "nois", "values": [0]}]})",
     "axes[0].parameter: unknown parameter 'nois' (parameters: demos, noise,"},
    {"bad_value",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1,
         "axes": [{"parameter": "noise", "values": [0, -1]}]})",
     "axes[0].values[1]:"},
    {"bad_name",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1,
         "axes": [{"parameter": "classifier", "values": ["svm", "forest"]}]})",
     "axes[0].values[1]: 'forest' is none of"},
    {"repeated_value",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "axes": [{"parameter": "demos", "values": [2, 2]}]})",
     "axes[0].values[1]: repeats values[0]"},
    {"repeated_axis",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "axes": [{"parameter": "demos", "values": [2]},
         {"parameter": "demos", "values": [3]}]})",
     "axes[1].parameter: 'demos' is already axes[0]"},
    {"fixed_and_swept",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "settings": {"C": 1},
         "axes": [{"parameter": "C", "values": [2]}]})",
     "axes[0].parameter: 'C' is also fixed in settings"},
    {"unknown_setting",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "settings": {"Cee": 1},
         "axes": [{"parameter": "C", "values": [2]}]})",
     "settings.Cee: unknown parameter 'Cee'"},
    {"unknown_approach",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 1, "approaches": ["sync", "synk"],
         "axes": [{"parameter": "C", "values": [2]}]})",
     "approaches[1]: unknown approach 'synk'"},
    {"too_many_items",
     R"({"format": "seqsync-sweep", "version": 1, "trials": 100000,
         "axes": [{"parameter": "noise", "values": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}]})",
     "trials: cells x trials is 1100000, more than 1000000"},
};

TEST_F(SweepCliTest, BadGridFilesAreRefusedNamingFileAndKey) {
  for (const BadGrid& g : kBadGrids) {
    const fs::path file = root_ / (std::string(g.name) + ".json");
    write(file, g.text);
    const Result r = run("sweep '" + file.string() + "' -o '" + (root_ / "out").string() + "'");
    EXPECT_EQ(r.code, 2) << g.name << ": " << r.err;
    const std::string prefix = "seqsync: error: " + file.string();
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << g.name << ": " << r.err;
    EXPECT_NE(r.err.find(g.message), std::string::npos) << g.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << g.name << ": one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << g.name;
    EXPECT_FALSE(fs::exists(root_ / "out")) << g.name << ": nothing written";
  }
  const Result missing = run("sweep '" + (root_ / "none.json").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

}  // namespace
