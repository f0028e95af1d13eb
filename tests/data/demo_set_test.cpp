// Demonstration-set folders: loading (file order, what is ignored, errors naming the file),
// require_labelled, the save/load round trip and the content hash.
#include "seqsync/data/demo_set.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "../file_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {
namespace {

namespace fs = std::filesystem;
using seqsync::test::listing;
using seqsync::test::write;

constexpr const char* kTask =
    R"({"name": "two", "rate_hz": 10, "features": ["l x", "r.x"],
        "flows": [{"name": "l", "controls": ["l x"]}, {"name": "r", "controls": ["r.x"]}]})";
constexpr const char* kHeader = "t,l x,r.x,label:l,label:r\n";

// A fresh folder per test, removed afterwards.
class DemoSetTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("seqsync_demo_set_test-" + std::to_string(::getpid()) + "-" +
                                         testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "set");
    dir_ = root_ / "set";
  }
  void TearDown() override { fs::remove_all(root_); }

  // The InputError loading dir_ throws, or nullopt with a test failure.
  std::optional<InputError> load_error() {
    try {
      load_demo_set(dir_);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "loaded " << dir_;
    return std::nullopt;
  }

  fs::path root_, dir_;
};

TEST_F(DemoSetTest, LoadsInByteWiseOrderAndIgnoresOtherFiles) {
  write(dir_ / "task.json", kTask);
  // Byte-wise: 'B' (0x42) < '_' (0x5f) < 'a' (0x61); a locale-aware order would differ.
  write(dir_ / "a.csv", std::string(kHeader) + "0,0,0,A,P\n0.1,1,1,C,P\n");
  write(dir_ / "B.csv", std::string(kHeader) + "0,0,0,B,Q\n0.1,1,1,A,P\n");
  write(dir_ / "_m.csv", std::string(kHeader) + "0,0,0,A,Q\n");
  // Not demonstrations: other extensions, ".csv" not at the end, upper case, a folder.
  write(dir_ / "notes.txt", "not a csv");
  write(dir_ / "old.csv.bak", "garbage");
  write(dir_ / "X.CSV", "garbage");
  fs::create_directory(dir_ / "sub.csv");

  const DemoSet set = load_demo_set(dir_);
  ASSERT_EQ(set.demos.size(), 3u);
  EXPECT_EQ(set.demos[0].name, "B.csv");
  EXPECT_EQ(set.demos[1].name, "_m.csv");
  EXPECT_EQ(set.demos[2].name, "a.csv");
  EXPECT_TRUE(set.labelled());
  EXPECT_EQ(set.task.name, "two");
  // MP ids in order of first appearance over the files, in file order.
  ASSERT_EQ(set.mp_names.size(), 2u);
  EXPECT_EQ(set.mp_names[0], (std::vector<std::string>{"B", "A", "C"}));
  EXPECT_EQ(set.mp_names[1], (std::vector<std::string>{"Q", "P"}));
  EXPECT_EQ(set.demos[2].labels[0], (std::vector<int>{1, 2}));
  EXPECT_EQ(set.demos[2].labels[1], (std::vector<int>{1, 1}));
  EXPECT_EQ(set.demos[2].F(1, 1), 1.0);
}

TEST_F(DemoSetTest, UnlabelledSet) {
  write(dir_ / "task.json", kTask);
  write(dir_ / "d1.csv", "t,r.x,l x\n0,5,6\n");
  write(dir_ / "d2.csv", "t,l x,r.x\n0,1,2\n");
  const DemoSet set = load_demo_set(dir_);
  ASSERT_EQ(set.demos.size(), 2u);
  EXPECT_FALSE(set.labelled());
  EXPECT_EQ(set.demos[0].F(0, 0), 6.0);
  EXPECT_EQ(set.demos[0].F(1, 0), 5.0);
}

TEST_F(DemoSetTest, CsvErrorNamesFilePathAndLine) {
  write(dir_ / "task.json", kTask);
  write(dir_ / "a.csv", std::string(kHeader) + "0,0,0,A,P\n");
  write(dir_ / "b.csv", std::string(kHeader) + "0,0,0,A,P\n0.1,0,x,A,P\n");
  const auto e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), (dir_ / "b.csv").string());
  EXPECT_EQ(e->line(), 3);
  EXPECT_NE(e->message().find("column 'r.x': 'x' is not a finite number"), std::string::npos) << e->message();
}

TEST_F(DemoSetTest, MixedLabelledAndUnlabelledNamesTheFile) {
  write(dir_ / "task.json", kTask);
  write(dir_ / "a.csv", std::string(kHeader) + "0,0,0,A,P\n");
  write(dir_ / "b.csv", "t,l x,r.x\n0,0,0\n");
  auto e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), (dir_ / "b.csv").string());
  EXPECT_EQ(e->line(), 1);
  EXPECT_NE(e->message().find("labels for some demonstrations but not others"), std::string::npos) << e->message();

  // The other way round: the labelled file is the odd one.
  write(dir_ / "0.csv", "t,l x,r.x\n0,0,0\n");
  fs::remove(dir_ / "b.csv");
  e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), (dir_ / "a.csv").string());
  EXPECT_EQ(e->line(), 1);
  EXPECT_NE(e->message().find("labels for some demonstrations but not others"), std::string::npos) << e->message();
}

TEST_F(DemoSetTest, TaskErrorsNameTaskJson) {
  write(dir_ / "a.csv", std::string(kHeader) + "0,0,0,A,P\n");
  const std::string task_path = (dir_ / "task.json").string();

  auto e = load_error();  // no task.json at all
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), task_path);
  EXPECT_EQ(e->line(), 0);
  EXPECT_NE(e->message().find("missing task.json"), std::string::npos) << e->message();

  write(dir_ / "task.json", R"({"format": "seqsync-demoset", "version": 2, "name": "two", "rate_hz": 10,
    "features": ["l x", "r.x"], "flows": [{"name": "l", "controls": ["l x"]}]})");
  e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), task_path);
  EXPECT_EQ(e->line(), 0);
  EXPECT_NE(e->message().find("unsupported version 2"), std::string::npos) << e->message();

  write(dir_ / "task.json", R"({"name": "two", "rate_hz": 10, "features": ["l x", "r.x"],
    "flows": [{"name": "l", "controls": ["l x"], "contacts": ["grip"]}]})");
  e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), task_path);
  EXPECT_NE(e->message().find("flows[0].contacts[0]: unknown feature 'grip'"), std::string::npos) << e->message();
}

TEST_F(DemoSetTest, FolderErrors) {
  fs::remove_all(dir_);
  auto e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), dir_.string());
  EXPECT_EQ(e->line(), 0);

  write(dir_, "a file");
  e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), dir_.string());
  EXPECT_NE(e->message().find("not a folder"), std::string::npos) << e->message();

  fs::remove(dir_);
  fs::create_directory(dir_);
  write(dir_ / "task.json", kTask);
  write(dir_ / "readme.txt", "no demonstrations here");
  e = load_error();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), dir_.string());
  EXPECT_NE(e->message().find("no demonstrations"), std::string::npos) << e->message();
}

TEST_F(DemoSetTest, RequireLabelled) {
  write(dir_ / "task.json", kTask);
  write(dir_ / "a.csv", std::string(kHeader) + "0,0,0,A,P\n");
  DemoSet set = load_demo_set(dir_);
  try {
    require_labelled(set, "where", 2);
    ADD_FAILURE() << "one demonstration accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "where");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.message().find("needs at least 2 demonstrations"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("found 1"), std::string::npos) << e.message();
  }
  EXPECT_NO_THROW(require_labelled(set, "where", 1));

  write(dir_ / "b.csv", std::string(kHeader) + "0,0,0,A,P\n");
  set = load_demo_set(dir_);
  EXPECT_NO_THROW(require_labelled(set, "where", 2));

  // Unlabelled demonstrations are refused, naming the demonstration.
  fs::remove(dir_ / "a.csv");
  fs::remove(dir_ / "b.csv");
  write(dir_ / "u1.csv", "t,l x,r.x\n0,0,0\n");
  write(dir_ / "u2.csv", "t,l x,r.x\n0,0,0\n");
  set = load_demo_set(dir_);
  try {
    require_labelled(set, "where", 2);
    ADD_FAILURE() << "unlabelled set accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "where/u1.csv");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(e.message().find("no label columns"), std::string::npos) << e.message();
  }
}

// A set with awkward doubles, spaces in a feature name and labels in non-alphabetical order.
DemoSet awkward_set() {
  DemoSet set;
  set.task.name = "awkward task";
  set.task.rate_hz = 1.0 / 3.0;
  set.task.features = {"arm x", "arm.y", "grip"};
  set.task.flows = {{"arm", {0, 1}, {2}}, {"hand", {2}, {}}};
  set.mp_names.resize(2);
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -0.0,
                           5e-324,
                           -std::nextafter(kMaxValueMagnitude, 0.0),  // the largest a set may hold, 17 digits
                           -std::numeric_limits<double>::min(),
                           3.141592653589793,
                           1e21,
                           123456789.123456789};
  for (int m = 0; m < 2; ++m) {
    Demonstration d;
    d.name = m == 0 ? "a first.csv" : "b second.csv";
    const int n = 4;
    d.t.resize(n);
    d.F.resize(3, n);
    d.labels.resize(2);
    for (int i = 0; i < n; ++i) {
      d.t[i] = -0.7 + 0.1 * i + m;  // 0.1 steps that are not exact in binary
      for (int f = 0; f < 3; ++f) d.F(f, i) = values[(m * 5 + i * 3 + f) % 9] * (f == 1 ? -1.0 : 1.0);
      d.labels[0].push_back(set.intern_mp(0, i < 2 ? "Zed" : "Alpha-1"));
      d.labels[1].push_back(set.intern_mp(1, "only_one"));
    }
    set.demos.push_back(std::move(d));
  }
  return set;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST_F(DemoSetTest, SaveLoadRoundTripIsExact) {
  const DemoSet set = awkward_set();
  const fs::path out = root_ / "out";
  save_demo_set(set, out, false);
  EXPECT_EQ(listing(out), (std::set<std::string>{"task.json", "a first.csv", "b second.csv"}));
  const DemoSet back = load_demo_set(out);

  EXPECT_EQ(back.task.name, set.task.name);
  EXPECT_TRUE(same_bits(back.task.rate_hz, set.task.rate_hz));
  EXPECT_EQ(back.task.features, set.task.features);
  ASSERT_EQ(back.task.flows.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(back.task.flows[c].name, set.task.flows[c].name);
    EXPECT_EQ(back.task.flows[c].controls, set.task.flows[c].controls);
    EXPECT_EQ(back.task.flows[c].contacts, set.task.flows[c].contacts);
  }
  EXPECT_EQ(back.mp_names, set.mp_names);
  ASSERT_EQ(back.demos.size(), 2u);
  for (int m = 0; m < 2; ++m) {
    const Demonstration& a = set.demos[m];
    const Demonstration& b = back.demos[m];
    EXPECT_EQ(b.name, a.name);
    ASSERT_EQ(b.num_samples(), a.num_samples());
    ASSERT_EQ(b.F.rows(), a.F.rows());
    for (int i = 0; i < a.num_samples(); ++i) {
      EXPECT_TRUE(same_bits(b.t[i], a.t[i])) << a.name << " t[" << i << "]";
      for (int f = 0; f < 3; ++f)
        EXPECT_TRUE(same_bits(b.F(f, i), a.F(f, i))) << a.name << " F(" << f << "," << i << ") " << a.F(f, i);
    }
    ASSERT_EQ(b.labels.size(), 2u);
    for (size_t c = 0; c < 2; ++c)
      for (int i = 0; i < a.num_samples(); ++i)
        EXPECT_EQ(back.mp_names[c][b.labels[c][i]], set.mp_names[c][a.labels[c][i]]);
  }
  EXPECT_EQ(content_hash(back), content_hash(set));
}

TEST_F(DemoSetTest, SaveRefusesNonEmptyFolderUnlessForced) {
  const DemoSet set = awkward_set();
  const fs::path out = root_ / "out";
  fs::create_directory(out);
  write(out / "keep.txt", "old");
  EXPECT_THROW(save_demo_set(set, out, false), InputError);
  EXPECT_EQ(listing(out), (std::set<std::string>{"keep.txt"}));
  // Forced: only over a folder seqsync wrote (its marker), never over the user's own.
  EXPECT_THROW(save_demo_set(set, out, true), InputError);
  EXPECT_EQ(listing(out), (std::set<std::string>{"keep.txt"}));
  write(out / ".seqsync-output", "written by seqsync\n");
  save_demo_set(set, out, true);
  EXPECT_EQ(listing(out), (std::set<std::string>{"task.json", "a first.csv", "b second.csv"}));
  // No temporaries beside the output.
  EXPECT_EQ(listing(root_), (std::set<std::string>{"out", "set"}));
}

// Random labelled files: MP names from a pool in a different order in every file (so the set's ids
// depend on the file order), values in the spellings seqsync and other tools write, a few that
// the reader's fast path leaves to strtod ("+.5e1", 130 digits) and CRLF endings in some files.
void write_random_set(const fs::path& dir, int files, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<std::string> pool = {"Reach", "Grasp", "Lift", "Wait", "Hold", "move-left_2", "Z"};
  write(dir / "task.json", kTask);
  for (int f = 0; f < files; ++f) {
    const std::string eol = f % 3 == 2 ? "\r\n" : "\n";
    std::string csv = "t,r.x,l x,label:r,label:l" + eol;
    const int n = 5 + static_cast<int>(rng() % 40);
    for (int i = 0; i < n; ++i) {
      csv += number_text(0.01 * i + f) + ",";
      const double x = std::ldexp(static_cast<double>(rng() % 100000) - 50000.0, -static_cast<int>(rng() % 30));
      switch (rng() % 5) {
        case 0: {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.17g", x);
          csv += buf;
          break;
        }
        case 1:
          csv += "+.5e1";
          break;
        case 2:
          csv += "1." + std::string(130, '7');
          break;
        default:
          csv += number_text(x);
      }
      csv += "," + number_text(-x) + "," + pool[rng() % pool.size()] + "," + pool[rng() % 3] + eol;
    }
    char name[32];
    std::snprintf(name, sizeof name, "demo_%02d.csv", f);
    write(dir / name, csv);
  }
}

void expect_identical(const DemoSet& a, const DemoSet& b) {
  EXPECT_EQ(a.mp_names, b.mp_names);
  ASSERT_EQ(a.demos.size(), b.demos.size());
  for (size_t i = 0; i < a.demos.size(); ++i) {
    EXPECT_EQ(a.demos[i].name, b.demos[i].name);
    EXPECT_EQ(a.demos[i].labels, b.demos[i].labels);
    ASSERT_EQ(a.demos[i].t.size(), b.demos[i].t.size());
    ASSERT_EQ(a.demos[i].F.size(), b.demos[i].F.size());
    EXPECT_EQ(std::memcmp(a.demos[i].t.data(), b.demos[i].t.data(), sizeof(double) * a.demos[i].t.size()), 0);
    EXPECT_EQ(std::memcmp(a.demos[i].F.data(), b.demos[i].F.data(), sizeof(double) * a.demos[i].F.size()), 0);
  }
  EXPECT_EQ(content_hash(a), content_hash(b));
}

// Issue 17: the files are parsed in parallel and numbered in file order. The set equals the one
// a sequential read gives (each file through parse_demo_csv into the set, in name order), for any
// thread count, MP ids included.
TEST_F(DemoSetTest, ParallelLoadEqualsSequentialRead) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_random_set(dir_, 23, seed);
    DemoSet sequential;
    sequential.task = parse_task_json(read_file(dir_ / "task.json"), "task.json");
    for (int f = 0; f < 23; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "demo_%02d.csv", f);
      Demonstration demo = parse_demo_csv(read_file(dir_ / name), name, sequential);
      demo.name = name;
      sequential.demos.push_back(std::move(demo));
    }
    for (int threads : {1, 2, 5, 0}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(threads) + " threads");
      expect_identical(load_demo_set(dir_, threads), sequential);
    }
    // The order of first appearance over the files decides the ids, not the pool's order.
    EXPECT_NE(sequential.mp_names[1],
              (std::vector<std::string>{"Reach", "Grasp", "Lift", "Wait", "Hold", "move-left_2", "Z"}));
  }
}

// One buffer read into again and again (the loader's per-thread buffer) holds exactly the last
// file: a shorter file after a longer one leaves nothing of the longer behind.
TEST_F(DemoSetTest, ReadFileIntoReusesTheBufferAndHoldsExactlyTheFile) {
  fs::create_directories(dir_);
  const std::string long_text(300000, 'x'), short_text = "t,a\n0,1\n";
  write(dir_ / "long.csv", long_text);
  write(dir_ / "short.csv", short_text);
  write(dir_ / "empty.csv", "");
  std::string buffer;
  read_file_into(dir_ / "long.csv", buffer);
  EXPECT_EQ(buffer, long_text);
  const std::size_t capacity = buffer.capacity();
  read_file_into(dir_ / "short.csv", buffer);
  EXPECT_EQ(buffer, short_text);
  EXPECT_EQ(buffer.capacity(), capacity) << "the memory is kept";
  read_file_into(dir_ / "empty.csv", buffer);
  EXPECT_EQ(buffer, "");
  EXPECT_EQ(read_file(dir_ / "short.csv"), short_text);
  EXPECT_THROW(read_file_into(dir_ / "missing.csv", buffer), InputError);
}

// The error of a defective set is the first bad file's in name order, however the files are
// spread over the threads: a parse error, or a file without labels after labelled ones.
TEST_F(DemoSetTest, ParallelLoadReportsTheFirstBadFile) {
  write_random_set(dir_, 12, 4);
  write(dir_ / "demo_09.csv", kHeader + std::string("0,1,2,A,B\n0,1,2,A,B\n"));
  write(dir_ / "demo_04.csv", kHeader + std::string("0,1,2,A,B\n0.1,1,zz,A,B\n"));
  for (int threads : {1, 2, 7}) {
    try {
      load_demo_set(dir_, threads);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                (dir_ / "demo_04.csv").string() + ":3: column 'r.x': 'zz' is not a finite number");
    }
  }
  write(dir_ / "demo_04.csv", "t,l x,r.x\n0,1,2\n");
  for (int threads : {1, 2, 7}) {
    try {
      load_demo_set(dir_, threads);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), (dir_ / "demo_04.csv").string());
      EXPECT_NE(e.message().find("labels for some demonstrations but not others"), std::string::npos) << e.what();
    }
  }
}

TEST_F(DemoSetTest, ContentHash) {
  const DemoSet set = awkward_set();
  const std::uint64_t h = content_hash(set);
  EXPECT_EQ(content_hash(awkward_set()), h);  // equal content, equal hash

  DemoSet changed = awkward_set();
  changed.demos[1].F(2, 3) = std::nextafter(changed.demos[1].F(2, 3), 1e300);
  EXPECT_NE(content_hash(changed), h);

  changed = awkward_set();
  changed.demos[0].t[3] += 1e-9;
  EXPECT_NE(content_hash(changed), h);

  changed = awkward_set();
  changed.demos[0].labels[0][3] = 0;  // Alpha-1 -> Zed at one sample
  EXPECT_NE(content_hash(changed), h);

  changed = awkward_set();
  changed.task.features[0] = "arm X";
  EXPECT_NE(content_hash(changed), h);

  changed = awkward_set();
  changed.demos[0].name = "renamed.csv";
  EXPECT_NE(content_hash(changed), h);

  // Loaded and in-memory sets with equal content hash equal.
  const fs::path out = root_ / "out";
  save_demo_set(set, out, false);
  const DemoSet a = load_demo_set(out);
  const DemoSet b = load_demo_set(out);
  EXPECT_EQ(content_hash(a), content_hash(b));
}

// The one naming of written demonstrations: numbered from 1, and byte-wise order (the order a set
// is read in) is recording order at any count; valid file names.
TEST(DemoFileName, NumberedFromOneInRecordingOrder) {
  EXPECT_EQ(demo_file_name(0, 8), "demo_01.csv");
  EXPECT_EQ(demo_file_name(7, 8), "demo_08.csv");
  EXPECT_EQ(demo_file_name(98, 99), "demo_99.csv");
  EXPECT_EQ(demo_file_name(0, 100), "demo_001.csv");
  EXPECT_EQ(demo_file_name(99, 100), "demo_100.csv");
  EXPECT_EQ(demo_file_name(1000, 1001), "demo_1001.csv");
  for (int count : {1, 9, 10, 11, 99, 100, 101, 999, 1000, 1001, 12345}) {
    std::vector<std::string> names;
    for (int m = 0; m < count; ++m) names.push_back(demo_file_name(m, count));
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end())) << count;
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << count;
    for (const auto& n : names) ASSERT_TRUE(valid_demo_file_name(n)) << n;
  }
}

}  // namespace
}  // namespace seqsync
