// `seqsync import qualisys` run as a user would, on tiny TSV exports written here.
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace seqsync::test {
namespace {

const std::string kTsv =
    "NO_OF_FRAMES\t9999\n"
    "FREQUENCY\t60\n"
    "MARKER_NAMES\tHand top\tBox\n"
    "Frame\tTime\tHand top X\tHand top Y\tHand top Z\tBox X\tBox Y\tBox Z\t\n"
    "10\t0.16667\t100\t200\t300\t1\t2\t3\n"
    "11\t0.18333\t110\t200\t300\t1\t2\t3\n"
    "12\t0.20000\t120\t200\t300\t1\t2\t3\n";

TEST_F(SegmentCli, ImportQualisysWithSegmentation) {
  write_text(root_ / "run1.tsv", kTsv);
  write_text(
      root_ / "run1_manually_segmented.json",
      R"([{"start index": 11, "end index": 13, "label": "reach"}, {"start index": 11, "end index": 12, "label": "reach_part"}])");
  const fs::path out = root_ / "set";
  const CliResult r = run("import qualisys " + sh(root_ / "run1.tsv") + " -o " + sh(out) +
                          " --flow 'hand=Hand top,Box' --segmentation");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("imported 1 recording (9 features, labelled"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out / "run1.csv"),
            "t,Hand top.x,Hand top.y,Hand top.z,Box.x,Box.y,Box.z,hand.x,hand.y,hand.z,label:hand\n"
            "0.16667,0.1,0.2,0.3,0.001,0.002,0.003,0.0505,0.101,0.1515,rest\n"
            "0.18333,0.11,0.2,0.3,0.001,0.002,0.003,0.0555,0.101,0.1515,reach\n"
            "0.2,0.12,0.2,0.3,0.001,0.002,0.003,0.0605,0.101,0.1515,reach\n");
  // The imported set is a demonstration set the other commands read.
  const CliResult seg = run("segment " + sh(out) + " -o " + sh(root_ / "seg"));
  EXPECT_EQ(seg.code, 0) << seg.err;
}

TEST_F(SegmentCli, ImportQualisysErrors) {
  std::string gap = kTsv;
  gap.replace(gap.find("110\t200"), 3, "nan");
  write_text(root_ / "gap.tsv", gap);
  const fs::path out = root_ / "set";
  CliResult r = run("import qualisys " + sh(root_ / "gap.tsv") + " -o " + sh(out) + " --flow hand=Box");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(
      r.err,
      "seqsync: error: " + (root_ / "gap.tsv").string() +
          ":6: marker 'Hand top' is missing at frame 11 (empty or nan field); --fill-gaps interpolates such gaps\n");
  EXPECT_FALSE(fs::exists(out));
  r = run("import qualisys " + sh(root_ / "gap.tsv") + " -o " + sh(out) + " --flow hand=Box --fill-gaps");
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string csv = read_text(out / "gap.csv");
  const size_t row = csv.find("\n0.18333,");
  ASSERT_NE(row, std::string::npos) << csv;
  EXPECT_NEAR(std::stod(csv.substr(row + 9)), 0.110, 1e-5);                        // halfway between 100 and 120 mm
  r = run("import qualisys " + sh(root_ / "gap.tsv") + " -o " + sh(root_ / "x"));  // --flow is required
  EXPECT_EQ(r.code, 2);
  r = run("import qualisys " + sh(root_ / "gap.tsv") + " -o " + sh(root_ / "x") + " --flow 'Hand top'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not NAME=MARKER"), std::string::npos) << r.err;
  r = run("import qualisys " + sh(root_ / "nothere.tsv") + " -o " + sh(root_ / "x") + " --flow h=Box");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nothere.tsv: cannot open"), std::string::npos) << r.err;
  EXPECT_EQ(run("import").code, 2);
  EXPECT_EQ(run("import vicon " + sh(root_ / "gap.tsv")).code, 2);
}

}  // namespace
}  // namespace seqsync::test
