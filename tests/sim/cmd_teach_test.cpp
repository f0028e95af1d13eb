// `seqsync teach`, run as a user would, and the acceptance check: `seqsync sync-points`
// on its output finds exactly the thesis's synchronisation points.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../file_util.hpp"
#include "sim_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using seqsync::test::cli_path;
using seqsync::test::read;

struct Result {
  int code = -1;
  std::string out, err;
};

Result run(const fs::path& scratch, const std::string& args) {
  const fs::path out = scratch / "stdout", err = scratch / "stderr";
  const std::string cmd = "'" + cli_path() + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
}

std::set<std::string> cli_sync_points(const fs::path& scratch, const fs::path& set) {
  const Result r = run(scratch, "sync-points '" + set.string() + "' --json");
  EXPECT_EQ(r.code, 0) << r.err;
  std::set<std::string> names;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& sp : j.at("sync_points"))
    names.insert(sp["a"]["to"].get<std::string>() + "-" + sp["b"]["to"].get<std::string>());
  return names;
}

TEST(TeachCommand, WritesTheDemonstrationSetDeterministically) {
  seqsync::sim::test::ScratchDir dir;
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  Result r = run(dir.path(), "teach box --demos 2 --seed 4 -o '" + a.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 2 demonstrations of the box scene"), std::string::npos) << r.err;
  r = run(dir.path(), "teach box --demos 2 --seed 4 -o '" + b.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"task.json", "demo_01.csv", "demo_02.csv"}) {
    ASSERT_TRUE(fs::is_regular_file(a / f)) << f;
    EXPECT_EQ(read(a / f), read(b / f)) << f;  // byte for byte
  }
  EXPECT_FALSE(fs::exists(a / "demo_03.csv"));
  const std::string csv = read(a / "demo_01.csv");
  EXPECT_EQ(csv.rfind("t,wam.x,wam.y,wam.z,schunk.x,schunk.y,schunk.z,box.x,box.y,box.z,wam.contact,schunk.contact,"
                      "label:wam,label:schunk\n",
                      0),
            0u)
      << csv.substr(0, 200);
  // A non-empty output folder is refused unless forced.
  r = run(dir.path(), "teach box --demos 1 --seed 4 -o '" + a.string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run(dir.path(), "teach box --demos 1 --seed 4 -o '" + a.string() + "' --force");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(a / "demo_02.csv"));
  // No MuJoCo log file in the working directory.
  EXPECT_FALSE(fs::exists(dir.path() / "MUJOCO_LOG.TXT"));
}

TEST(TeachCommand, UsageErrors) {
  seqsync::sim::test::ScratchDir dir;
  EXPECT_EQ(run(dir.path(), "teach cube -o '" + (dir.path() / "x").string() + "'").code, 2);
  EXPECT_EQ(run(dir.path(), "teach box").code, 2);
  const Result r = run(dir.path(), "teach box --demos 0 -o '" + (dir.path() / "x").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("seqsync: error:"), std::string::npos) << r.err;
}

// --teacher human: the simple task's AboveHead switches now differ by reaction times (tens of ms,
// seen in sync-points' pair statistics), where the scripted teacher's are within a tick; the
// synchronisation point is still found; the model of `learn --labels thesis` says so.
TEST(TeachCommand, HumanTeacherAndThesisLabelling) {
  seqsync::sim::test::ScratchDir dir;
  const fs::path set = dir.path() / "human";
  Result r = run(dir.path(), "teach simple --teacher human --demos 10 -o '" + set.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(human teacher)"), std::string::npos) << r.err;
  EXPECT_EQ(cli_sync_points(dir.path(), set), (std::set<std::string>{"AboveHead-AboveHead"}));
  r = run(dir.path(), "sync-points '" + set.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json sp = nlohmann::json::parse(r.out).at("sync_points").at(0);
  EXPECT_GT(std::abs(sp.at("mean").get<double>()), 0.005) << sp;
  EXPECT_LT(std::abs(sp.at("mean").get<double>()), 0.2) << sp;
  EXPECT_GT(sp.at("variance").get<double>(), 1e-5) << sp;
  r = run(dir.path(), "teach simple --teacher robot -o '" + (dir.path() / "x").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--teacher"), std::string::npos) << r.err;

  const fs::path model = dir.path() / "m.json";
  r = run(dir.path(), "learn '" + set.string() + "' -o '" + model.string() + "' --labels thesis");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read(model)).at("options").at("quiet_tolerance"), 0.0);
  r = run(dir.path(), "learn '" + set.string() + "' -o '" + model.string() + "' --labels other --force");
  EXPECT_EQ(r.code, 2);
}

TEST(TeachCommand, SyncPointsOfTenBoxDemonstrations) {
  seqsync::sim::test::ScratchDir dir;
  const fs::path set = dir.path() / "box";
  const Result r = run(dir.path(), "teach box --demos 10 -o '" + set.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(cli_sync_points(dir.path(), set), (std::set<std::string>{"Lift-Lift", "MoveLeft-MoveLeft", "LetGo-LetGo"}));
}

TEST(TeachCommand, SyncPointsOfTenSimpleDemonstrations) {
  seqsync::sim::test::ScratchDir dir;
  const fs::path set = dir.path() / "simple";
  const Result r = run(dir.path(), "teach simple --demos 10 -o '" + set.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(cli_sync_points(dir.path(), set), (std::set<std::string>{"AboveHead-AboveHead"}));
}

}  // namespace
