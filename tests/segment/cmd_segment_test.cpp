// `seqsync segment` run as a user would: the labelled copy of the set with goals.json, which
// `seqsync learn` then uses; options and errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace seqsync::test {
namespace {

TEST_F(SegmentCli, SegmentWritesTheLabelledSetWithGoals) {
  const fs::path truth = generate("box", 4, "truth");
  const fs::path out = root_ / "seg";
  const CliResult r = run("segment " + sh(truth) + " -o " + sh(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wam: 5 MPs (BIC over 1..10)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("schunk_mp3"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("seqsync: segmented 4 demonstrations; wrote"), std::string::npos) << r.err;
  // The same files, task.json byte for byte, label columns for every flow, and goals.json.
  for (const char* f : {"demo_01.csv", "demo_02.csv", "demo_03.csv", "demo_04.csv", "task.json", "goals.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(read_text(out / "task.json"), read_text(truth / "task.json"));
  const std::string csv = read_text(out / "demo_01.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",label:wam,label:schunk"), std::string::npos);
  EXPECT_NE(csv.find(",wam_mp0,schunk_mp0\n"), std::string::npos);
  const nlohmann::json goals = nlohmann::json::parse(read_text(out / "goals.json"));
  EXPECT_EQ(goals["format"], "seqsync-goals");
  EXPECT_EQ(goals["flows"]["wam"]["wam_mp1"]["frame"], "box");
  EXPECT_EQ(goals["flows"]["wam"]["wam_mp1"]["goal"].size(), 3u);

  // learn takes the goals (and frames) from goals.json.
  const fs::path model = root_ / "model.json";
  const CliResult learned = run("learn " + sh(out) + " -o " + sh(model) + " --classifier sparse-lr");
  ASSERT_EQ(learned.code, 0) << learned.err;
  const nlohmann::json m = nlohmann::json::parse(read_text(model));
  for (const auto& node : m["flows"][0]["nodes"]) {
    EXPECT_EQ(node["goal_frame"], goals["flows"]["wam"][node["mp"].get<std::string>()]["frame"]);
    EXPECT_EQ(node["goal"], goals["flows"]["wam"][node["mp"].get<std::string>()]["goal"]);
  }

  // Same input and seed: the same output, byte for byte; an existing output needs --force.
  const fs::path again = root_ / "again";
  ASSERT_EQ(run("segment " + sh(truth) + " -o " + sh(again) + " --seed 1").code, 0);
  EXPECT_EQ(read_text(again / "demo_03.csv"), read_text(out / "demo_03.csv"));
  EXPECT_EQ(read_text(again / "goals.json"), read_text(out / "goals.json"));
  const CliResult refused = run("segment " + sh(truth) + " -o " + sh(out));
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(run("segment " + sh(truth) + " -o " + sh(out) + " --force").code, 0);
}

TEST_F(SegmentCli, SegmentJsonReportsTheConsistencyOfTheNames) {
  const fs::path truth = generate("box", 4, "truth");
  const fs::path out = root_ / "seg";
  CliResult r = run("segment " + sh(truth) + " -o " + sh(out) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["flows"]["wam"]["mps"].size(), 5u);
  EXPECT_EQ(j["flows"]["wam"]["chosen_by"], "bic");
  EXPECT_EQ(j["flows"]["wam"]["goals"]["wam_mp1"]["frame"], "box");
  for (const char* key : {"segments", "segments_before_merging", "speed_scale", "rest_threshold"})
    EXPECT_TRUE(j["flows"]["schunk"].contains(key)) << key;
  EXPECT_EQ(j["sync_pass"]["enabled"], true);
  EXPECT_EQ(j["sync_pass"]["unified"], 0);  // the kinematic teacher's names are consistent already
  const nlohmann::json& c = j["consistency"];
  EXPECT_EQ(c["window"], 0.5);
  EXPECT_EQ(c["flows"]["wam"]["distinct_sequences"], 1);
  EXPECT_EQ(c["flows"]["wam"]["sequences"].size(), 4u);
  EXPECT_EQ(c["best_pair_demos"], 4);  // the box's three SPs coincide in every demonstration
  EXPECT_EQ(c["coincident_pairs"][0]["demos"].size(), 4u);
  EXPECT_EQ(c["coincident_pairs"][0]["a"]["flow"], "wam");

  // Without the second pass, and with snapping: the same JSON fields.
  r = run("segment " + sh(truth) + " -o " + sh(out) + " --force --json --no-sync-pass");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["sync_pass"]["enabled"], false);
  r = run("segment " + sh(truth) + " -o " + sh(out) + " --force --snap --snap-window 0.1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("second pass: on;"), std::string::npos) << r.out;
  r = run("segment " + sh(truth) + " -o " + sh(out) + " --force --sync-window 0.1 --snap-window 0.2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("snap window"), std::string::npos) << r.err;
}

TEST_F(SegmentCli, SegmentOptionsAndErrors) {
  const fs::path truth = generate("simple", 3, "truth");
  const fs::path out = root_ / "seg";
  CliResult r = run("segment " + sh(truth) + " -o " + sh(out) + " --num-mps left=2 --num-mps right=4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("left: 2 MPs (given)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("right: 4 MPs (given)"), std::string::npos) << r.out;
  r = run("segment " + sh(truth) + " -o " + sh(root_ / "x") + " --num-mps nope=2");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "seqsync: error: --num-mps: unknown flow 'nope' (flows: left, right)\n");
  r = run("segment " + sh(truth) + " -o " + sh(root_ / "x") + " --num-mps left=zero");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'zero' is not a number of MPs"), std::string::npos) << r.err;
  r = run("segment " + sh(truth) + " -o " + sh(root_ / "x") + " --min-mps 5 --max-mps 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("maximum number of MPs"), std::string::npos) << r.err;
  r = run("segment " + sh(root_ / "missing") + " -o " + sh(root_ / "x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such demonstration-set folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "x"));
  EXPECT_EQ(run("segment " + sh(truth)).code, 2);  // -o is required
}

}  // namespace
}  // namespace seqsync::test
