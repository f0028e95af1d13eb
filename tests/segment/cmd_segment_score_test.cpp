// `seqsync segment-score` run as a user would: the JSON contract and the text report.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace seqsync::test {
namespace {

TEST_F(SegmentCli, ScoreAgainstGroundTruth) {
  const fs::path truth = generate("box", 3, "truth");
  const fs::path out = root_ / "seg";
  ASSERT_EQ(run("segment " + sh(truth) + " -o " + sh(out)).code, 0);
  CliResult r = run("segment-score " + sh(out) + " " + sh(truth) + " --tolerance 0.1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // Exactly these keys.
  EXPECT_EQ(j.size(), 2u);
  EXPECT_DOUBLE_EQ(j["tolerance"].get<double>(), 0.1);
  ASSERT_EQ(j["flows"].size(), 2u);
  for (const char* flow : {"wam", "schunk"}) {
    const nlohmann::json& f = j["flows"][flow];
    EXPECT_EQ(f.size(), 7u) << f.dump();
    EXPECT_EQ(f["boundaries"].size(), 3u);
    EXPECT_LE(f["boundaries"]["matched"].get<int>(), f["boundaries"]["found"].get<int>());
    EXPECT_GE(f["accuracy"].get<double>(), 0.98);
    EXPECT_EQ(f["timing"].size(), 3u);
    EXPECT_LE(f["timing"]["median"].get<double>(), 0.04);
    EXPECT_LE(f["timing"]["mean"].get<double>(), f["timing"]["max"].get<double>());
    for (const char* k : {"precision", "recall", "f1"}) EXPECT_GE(f[k].get<double>(), 0.9) << k;
  }
  const nlohmann::json scored = j;
  r = run("segment-score " + sh(out) + " " + sh(truth));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wam: accuracy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wam_mp1 -> Push"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boundary tolerance 0.25 s"), std::string::npos) << r.out;
  // --json has the matching the text shows, line for line.
  for (const char* flow : {"wam", "schunk"}) {
    ASSERT_FALSE(scored["flows"][flow]["matching"].empty());
    for (const auto& [found, name] : scored["flows"][flow]["matching"].items())
      EXPECT_NE(r.out.find("  " + found + " -> " + (name.is_null() ? "(unmatched)" : name.get<std::string>()) + "\n"),
                std::string::npos)
          << found;
  }
  // -o applies it: scored again, the renamed set matches every MP to its own name, as accurately.
  const fs::path named = root_ / "named";
  r = run("segment-score " + sh(out) + " " + sh(truth) + " --json -o " + sh(named));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("segment-score " + sh(named) + " " + sh(truth) + " --tolerance 0.1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json renamed = nlohmann::json::parse(r.out);
  for (const char* flow : {"wam", "schunk"}) {
    EXPECT_DOUBLE_EQ(renamed["flows"][flow]["accuracy"].get<double>(), scored["flows"][flow]["accuracy"].get<double>());
    int matched = 0;
    for (const auto& [mp, name] : renamed["flows"][flow]["matching"].items()) {
      if (name.is_null()) continue;
      EXPECT_EQ(name.get<std::string>(), mp);
      ++matched;
    }
    EXPECT_GE(matched, 4) << flow;
  }
  EXPECT_NE(read_text(named / "demo_01.csv").find("Push"), std::string::npos);
  EXPECT_EQ(run("segment-score " + sh(out) + " " + sh(truth) + " -o " + sh(named)).code, 2);  // not empty: --force
}

TEST_F(SegmentCli, ScoreRefusesOtherDemonstrations) {
  const fs::path a = generate("box", 2, "a");
  const fs::path b = generate("simple", 2, "b");
  CliResult r = run("segment-score " + sh(a) + " " + sh(b));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("seqsync: error: "), std::string::npos);
  r = run("segment-score " + sh(a) + " " + sh(a) + " --tolerance -1");
  EXPECT_EQ(r.code, 2);
  const fs::path unlabelled = root_ / "u";
  fs::create_directories(unlabelled);
  write_text(unlabelled / "task.json", read_text(a / "task.json"));
  const std::string csv = read_text(a / "demo_01.csv");
  std::string stripped;
  // Drop the two label columns.
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);)
    stripped += line.substr(0, line.rfind(',', line.rfind(',') - 1)) + "\n";
  write_text(unlabelled / "demo_01.csv", stripped);
  r = run("segment-score " + sh(unlabelled) + " " + sh(a));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("segment the set first"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace seqsync::test
