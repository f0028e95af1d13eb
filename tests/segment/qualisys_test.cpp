// The Qualisys TSV reader, the vMCI segmentation reader and the import, on tiny inline files.
#include "seqsync/segment/qualisys.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

namespace fs = std::filesystem;

// Two markers, four frames starting mid-recording (NO_OF_FRAMES says otherwise), the column row
// ending in a tab as real exports do.
const std::string kTsv =
    "NO_OF_FRAMES\t2734\n"
    "NO_OF_MARKERS\t2\n"
    "FREQUENCY\t60\n"
    "DESCRIPTION\t--\n"
    "MARKER_NAMES\tHand top\tBox\n"
    "Frame\tTime\tHand top X\tHand top Y\tHand top Z\tBox X\tBox Y\tBox Z\t\n"
    "690\t11.50000\t100.0\t200.0\t300.0\t1.0\t2.0\t3.0\n"
    "691\t11.51667\t110.0\t200.0\t300.0\t1.0\t2.0\t3.0\n"
    "692\t11.53333\t120.0\t210.0\t300.0\t1.0\t2.0\t3.0\n"
    "693\t11.55000\t130.0\t220.0\t300.0\t1.0\t2.0\t3.0\n";

// kTsv with one field of line `line` (1-based) replaced.
std::string with_field(int line, int field, const std::string& value, std::string text = kTsv) {
  size_t begin = 0;
  for (int l = 1; l < line; ++l) begin = text.find('\n', begin) + 1;
  for (int f = 0; f < field; ++f) begin = text.find('\t', begin) + 1;
  const size_t end = text.find_first_of("\t\n", begin);
  return text.replace(begin, end - begin, value);
}

std::string error_of(const std::string& text, bool fill_gaps = false) {
  try {
    parse_qualisys_tsv(text, "rec.tsv", fill_gaps);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Qualisys, ReadsAnExport) {
  const QualisysRecording r = parse_qualisys_tsv(kTsv, "rec.tsv", false);
  EXPECT_DOUBLE_EQ(r.frequency, 60.0);
  EXPECT_EQ(r.markers, (std::vector<std::string>{"Hand top", "Box"}));
  EXPECT_EQ(r.frames, (std::vector<int>{690, 691, 692, 693}));
  EXPECT_DOUBLE_EQ(r.time[1], 11.51667);
  EXPECT_EQ(r.positions.rows(), 6);
  EXPECT_DOUBLE_EQ(r.positions(0, 1), 0.11);  // millimetres to metres
  EXPECT_DOUBLE_EQ(r.positions(5, 3), 0.003);
  EXPECT_EQ(r.lines[0], 7);
  // CRLF line endings and no final newline read the same.
  std::string crlf;
  for (char c : kTsv) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  crlf.resize(crlf.size() - 2);
  EXPECT_EQ(parse_qualisys_tsv(crlf, "rec.tsv", false).positions, r.positions);
}

TEST(Qualisys, MissingSamplesNameFileLineAndMarker) {
  EXPECT_EQ(error_of(with_field(8, 6, "")),
            "rec.tsv:8: marker 'Box' is missing at frame 691 (empty or nan field); --fill-gaps interpolates such gaps");
  EXPECT_NE(error_of(with_field(9, 3, "nan")).find("rec.tsv:9: marker 'Hand top' is missing"), std::string::npos);
  const std::string zeros = with_field(8, 2, "0", with_field(8, 3, "0.000", with_field(8, 4, "0")));
  EXPECT_NE(error_of(zeros).find("rec.tsv:8: marker 'Hand top' is missing at frame 691 (0 0 0, an occlusion)"),
            std::string::npos);
  // A single zero coordinate is a position, not a gap.
  EXPECT_EQ(error_of(with_field(8, 2, "0")), "");
}

TEST(Qualisys, FillGapsInterpolatesInTime) {
  // Hand top missing at frames 691 and 692: linear between 690 (100 mm) and 693 (130 mm).
  const std::string text = with_field(8, 2, "", with_field(9, 2, "nan"));
  const QualisysRecording r = parse_qualisys_tsv(text, "rec.tsv", true);
  EXPECT_NEAR(r.positions(0, 1), 0.110, 1e-5);  // (the Time column is rounded to 1e-5 s)
  EXPECT_NEAR(r.positions(0, 2), 0.120, 1e-5);
  EXPECT_NEAR(r.positions(1, 1), 0.20667, 1e-5);  // Y interpolated too (not the 200 written)
  // Gaps at the ends hold the nearest sample.
  const QualisysRecording e = parse_qualisys_tsv(with_field(7, 5, "nan"), "rec.tsv", true);
  EXPECT_DOUBLE_EQ(e.positions(3, 0), 0.001);
  // A marker never seen cannot be filled.
  std::string never = kTsv;
  for (int line = 7; line <= 10; ++line) never = with_field(line, 5, "", never);
  EXPECT_NE(error_of(never, true).find("marker 'Box' has no valid sample"), std::string::npos);
}

TEST(Qualisys, MalformedFilesAreRefused) {
  EXPECT_EQ(error_of(""), "rec.tsv: no 'Frame<TAB>Time<TAB>...' column row: not a Qualisys TSV export");
  EXPECT_EQ(error_of(with_field(3, 1, "-60")), "rec.tsv:3: FREQUENCY must be one positive number");
  EXPECT_EQ(error_of(with_field(2, 1, "3")), "rec.tsv:2: NO_OF_MARKERS is 3 but there are 2 marker columns");
  EXPECT_EQ(error_of(with_field(5, 2, "Bax")), "rec.tsv:5: MARKER_NAMES does not match the marker columns of line 6");
  EXPECT_EQ(error_of(with_field(6, 6, "Box W")), "rec.tsv:6: columns 7-8: expected 'Box Y' and 'Box Z'");
  EXPECT_EQ(error_of(with_field(6, 1, "Tim")), "rec.tsv:6: the column row must start with 'Frame<TAB>Time'");
  EXPECT_EQ(error_of(with_field(9, 0, "691")), "rec.tsv:9: Frame 691 does not increase (after 691)");
  EXPECT_EQ(error_of(with_field(9, 1, "11.5")), "rec.tsv:9: Time 11.5 does not increase");
  EXPECT_EQ(error_of(with_field(9, 4, "1e999")), "rec.tsv:9: marker 'Hand top' Z: '1e999' is not a finite number");
  EXPECT_EQ(error_of(with_field(9, 0, "x")), "rec.tsv:9: Frame 'x' is not an integer");
  EXPECT_EQ(error_of(with_field(9, 3, "2e100")),
            "rec.tsv:9: marker 'Hand top' Y: '2e100' is out of range: values must be within +-1e100 (the learner's "
            "statistics would overflow)");
  // Issue 15, finding 3: a marker name that is not UTF-8 ended in a JSON library exception at import.
  const std::string latin1 = with_field(
      6, 5, "Box\xe9 X", with_field(6, 6, "Box\xe9 Y", with_field(6, 7, "Box\xe9 Z", with_field(5, 2, "Box\xe9"))));
  EXPECT_EQ(error_of(latin1),
            "rec.tsv:6: marker name 'Box\xe9' cannot be a feature name (UTF-8, no comma, double quote or newline)");
  EXPECT_EQ(error_of(kTsv + "694\t11.6\t1\n"), "rec.tsv:11: expected 8 fields, found 3");
  EXPECT_EQ(error_of(kTsv + "\n694\t11.6\t1\t2\t3\t4\t5\t6\n"), "rec.tsv:11: empty line");
  EXPECT_EQ(error_of(kTsv.substr(0, kTsv.find("690\t"))), "rec.tsv:7: no frames after the column row");
  EXPECT_EQ(error_of("FREQUENCY\n"), "rec.tsv:1: expected a header line KEY<TAB>value, found 'FREQUENCY'");
  EXPECT_EQ(error_of(std::string("FREQUENCY\t60\n\0", 14)), "rec.tsv: file contains a NUL byte");
  EXPECT_EQ(error_of(kTsv + "\n"), "");  // one empty line at the end is fine
}

TEST(Qualisys, ManualSegmentations) {
  const std::string json = R"([{"start index": 690, "end index": 692, "label": "reach"},
    {"start index": 690, "end index": 691, "label": "reach_part"},
    {"start index": 693, "end index": 700, "label": "place"}])";
  const auto all = parse_vmci_segmentation(json, "seg.json");
  ASSERT_EQ(all.size(), 3u);
  const auto movement = movement_segments(all, "seg.json");
  ASSERT_EQ(movement.size(), 2u);
  EXPECT_EQ(segment_labels(movement, {689, 690, 691, 692, 693}),
            (std::vector<std::string>{"rest", "reach", "reach", "rest", "place"}));
  auto error = [](const std::string& text) {
    try {
      movement_segments(parse_vmci_segmentation(text, "seg.json"), "seg.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("{}"), "seg.json: expected a JSON list of {\"start index\", \"end index\", \"label\"}");
  EXPECT_EQ(error("[{\"start index\": 5, \"end index\": 5, \"label\": \"a\"}]"),
            "seg.json: [0]: segment 'a': start index 5 is not before end index 5");
  EXPECT_EQ(error("[{\"start index\": 1.5, \"end index\": 5, \"label\": \"a\"}]"),
            "seg.json: [0].start index: must be an integer frame number");
  EXPECT_EQ(error("[{\"start index\": 1, \"end index\": 5}]"), "seg.json: [0]: missing \"label\"");
  EXPECT_EQ(error("[{\"start index\": 1, \"end index\": 5, \"label\": 3}]"),
            "seg.json: [0].label: expected a string, found a number");
  EXPECT_EQ(error("[{\"start index\": 1, \"end index\": 5, \"label\": \"a\"}, {\"start index\": 6}]"),
            "seg.json: [1]: missing \"end index\"");
  EXPECT_EQ(error("[{\"start index\": 1, \"end index\": 5, \"label\": \"a b\"}]"),
            "seg.json: [0].label: 'a b' is not a valid MP name ([A-Za-z0-9_-]+)");
  EXPECT_EQ(error("[{\"start index\": 1, \"end index\": 5, \"label\": \"a\"}, {\"start index\": 4, \"end index\": 8, "
                  "\"label\": \"b\"}]"),
            "seg.json: segments 'a' [1, 5) and 'b' [4, 8) overlap");
  EXPECT_EQ(error("[1,").rfind("seg.json:1: invalid JSON", 0), 0u);
}

class QualisysImport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seqsync_qualisys_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(QualisysImport, OneDemonstrationPerFileWithFlowsAndLabels) {
  // The second file lists its markers in another order.
  std::string swapped =
      "FREQUENCY\t60\n"
      "Frame\tTime\tBox X\tBox Y\tBox Z\tHand top X\tHand top Y\tHand top Z\n"
      "5\t0.1\t1\t2\t3\t10\t20\t30\n"
      "6\t0.2\t1\t2\t3\t11\t20\t30\n";
  const fs::path b = write("b_run.tsv", swapped);
  const fs::path a = write("a_run.tsv", kTsv);
  write("a_run_manually_segmented.json", R"([{"start index": 691, "end index": 693, "label": "reach"}])");
  write("b_run_manually_segmented.json", R"([{"start index": 5, "end index": 6, "label": "reach"}])");
  QualisysImportConfig config;
  config.flows = {{"hand", {"Hand top", "Box"}}};
  config.segmentation = true;
  const DemoSet set = import_qualisys({b, a}, config);
  ASSERT_EQ(set.demos.size(), 2u);
  EXPECT_EQ(set.demos[0].name, "a_run.csv");
  EXPECT_EQ(set.task.features, (std::vector<std::string>{"Hand top.x", "Hand top.y", "Hand top.z", "Box.x", "Box.y",
                                                         "Box.z", "hand.x", "hand.y", "hand.z"}));
  ASSERT_EQ(set.task.flows.size(), 1u);
  EXPECT_EQ(set.task.flows[0].controls, (std::vector<int>{6, 7, 8}));
  EXPECT_DOUBLE_EQ(set.task.rate_hz, 60.0);
  const Demonstration& d = set.demos[1];
  EXPECT_DOUBLE_EQ(d.F(0, 1), 0.011);                  // Hand top.x, reordered
  EXPECT_DOUBLE_EQ(d.F(6, 1), (0.011 + 0.001) / 2.0);  // hand.x: the mean of its markers
  EXPECT_DOUBLE_EQ(d.t[0], 0.1);
  ASSERT_TRUE(set.labelled());
  auto names = [&](const Demonstration& demo) {
    std::vector<std::string> out;
    for (int id : demo.labels[0]) out.push_back(set.mp_names[0][id]);
    return out;
  };
  EXPECT_EQ(names(set.demos[0]), (std::vector<std::string>{"rest", "reach", "reach", "rest"}));
  EXPECT_EQ(names(set.demos[1]), (std::vector<std::string>{"reach", "rest"}));
}

TEST_F(QualisysImport, InconsistentFilesAndFlowsAreRefused) {
  const fs::path a = write("a.tsv", kTsv);
  const fs::path other = write(
      "c.tsv",
      "FREQUENCY\t100\nFrame\tTime\tHand top X\tHand top Y\tHand top Z\tBox X\tBox Y\tBox Z\n1\t0\t1\t1\t1\t1\t1\t1\n");
  const fs::path fewer =
      write("d.tsv", "FREQUENCY\t60\nFrame\tTime\tHand top X\tHand top Y\tHand top Z\n1\t0\t1\t1\t1\n");
  QualisysImportConfig config;
  config.flows = {{"hand", {"Hand top"}}};
  auto error = [&](const std::vector<fs::path>& files, const QualisysImportConfig& c) {
    try {
      import_qualisys(files, c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({a}, config), "");
  EXPECT_NE(error({a, other}, config).find("c.tsv: FREQUENCY 100 differs from 60 of"), std::string::npos);
  EXPECT_NE(error({a, fewer}, config).find("1 markers, but"), std::string::npos);
  QualisysImportConfig unknown = config;
  unknown.flows = {{"hand", {"Elbow"}}};
  EXPECT_NE(error({a}, unknown).find("flow 'hand': no marker 'Elbow' (markers: Hand top, Box)"), std::string::npos);
  QualisysImportConfig clash = config;
  clash.flows = {{"Box", {"Hand top"}}};
  EXPECT_NE(error({a}, clash).find("which a marker already has"), std::string::npos);
  QualisysImportConfig none;
  EXPECT_NE(check(none), "");
  QualisysImportConfig segmented = config;
  segmented.segmentation = true;  // a_manually_segmented.json does not exist
  EXPECT_NE(error({a}, segmented).find("a_manually_segmented.json: cannot open"), std::string::npos);
  // Found by fuzz_import: a file name with control characters or invalid UTF-8 gave a demonstration
  // name the set's writer refuses. Refused first, naming the file.
  for (const std::string& stem : {std::string("g\x04x"), std::string("run\xff"), std::string(".hidden")}) {
    const fs::path odd = write(stem + ".tsv", kTsv);
    const std::string e = error({a, odd}, config);
    EXPECT_EQ(e.rfind(odd.string() + ": its demonstration would be named ", 0), 0u) << e;
    EXPECT_NE(e.find("rename the file"), std::string::npos) << e;
  }
}

// A file's markers are matched with the first file's by name through a hash map: an import of
// 4x the markers takes about 4x the time (a quadratic lookup: 16x; before this test, 10.6x from
// the reader's duplicate check and the import's matching).
TEST_F(QualisysImport, ManyMarkersAreMatchedInLinearTime) {
  const auto seconds_for = [&](int markers) {
    std::string header = "FREQUENCY\t60\nFrame\tTime", row1 = "1\t0", row2 = "2\t0.1";
    // The second file lists the markers in reverse order: every lookup is by name.
    std::string header_reversed = header;
    for (int j = 0; j < markers; ++j) {
      for (const char* axis : {" X", " Y", " Z"}) header += "\tm" + std::to_string(j) + axis;
      for (const char* axis : {" X", " Y", " Z"}) header_reversed += "\tm" + std::to_string(markers - 1 - j) + axis;
      row1 += "\t1\t2\t3";
      row2 += "\t4\t5\t6";
    }
    const fs::path a = write("a.tsv", header + "\n" + row1 + "\n" + row2 + "\n");
    const fs::path b = write("b.tsv", header_reversed + "\n" + row1 + "\n" + row2 + "\n");
    QualisysImportConfig config;
    config.flows = {{"hand", {"m0", "m1"}}};
    double best = 1e9;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const DemoSet set = import_qualisys({a, b}, config);
      EXPECT_EQ(set.task.features.size(), static_cast<size_t>(3 * markers + 3));
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
  };
  const double small = seconds_for(5000), large = seconds_for(20000);
  EXPECT_LT(large / small, 9.0) << "5,000 markers: " << small << " s, 20,000: " << large << " s";
}

// --flow entries: their forms, and errors that quote at most 80 bytes of a huge entry.
TEST(QualisysFlowOption, ParsesNameAndMarkersAndQuotesShortly) {
  const QualisysFlow flow = parse_qualisys_flow("hand=Hand top,Box");
  EXPECT_EQ(flow.name, "hand");
  EXPECT_EQ(flow.markers, (std::vector<std::string>{"Hand top", "Box"}));
  const auto error = [](const std::string& entry) {
    try {
      parse_qualisys_flow(entry);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("hand"), "--flow: 'hand' is not NAME=MARKER[,MARKER]...");
  EXPECT_EQ(error("=Box"), "--flow: '=Box' is not NAME=MARKER[,MARKER]...");
  EXPECT_EQ(error("hand=Box,"), "--flow: 'hand=Box,': empty marker name");
  EXPECT_EQ(error("hand=,Box"), "--flow: 'hand=,Box': empty marker name");
  EXPECT_EQ(error("hand="), "--flow: 'hand=': empty marker name");
  const std::string huge(1 << 20, 'x');
  for (const std::string& entry : {huge, "h=" + huge + ",,"}) {
    const std::string e = error(entry);
    EXPECT_LT(e.size(), 200u) << e.substr(0, 200);
    EXPECT_NE(e.find("(1048"), std::string::npos) << e.substr(0, 200);  // the entry's size in bytes
  }
  QualisysImportConfig config;
  config.flows = {{huge, {"Box"}}};
  EXPECT_LT(check(config).size(), 200u);
}

// A flow naming a marker no file has: the message lists at most ten markers, each cut at 80 bytes.
TEST_F(QualisysImport, UnknownMarkerMessagesStayShort) {
  std::string header = "FREQUENCY\t60\nFrame\tTime", row = "1\t0";
  const std::string long_name(1000, 'L');
  for (int j = 0; j < 50; ++j) {
    for (const char* axis : {" X", " Y", " Z"}) header += "\t" + long_name + std::to_string(j) + axis;
    row += "\t1\t2\t3";
  }
  const fs::path a = write("a.tsv", header + "\n" + row + "\n");
  QualisysImportConfig config;
  config.flows = {{"hand", {"Elbow"}}};
  try {
    import_qualisys({a}, config);
    FAIL() << "an unknown marker was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 1200u) << what.substr(0, 1200);
    EXPECT_NE(what.find("no marker 'Elbow'"), std::string::npos) << what.substr(0, 300);
    EXPECT_NE(what.find("... (50 in all)"), std::string::npos) << what.substr(0, 1200);
  }
}

}  // namespace
}  // namespace seqsync
