// The seqsync binary, run as a user would: exit codes, "seqsync: error: FILE:LINE: ..." on
// stderr, outputs refused or written whole, and the JSON/DOT outputs other tools parse.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../file_util.hpp"
#include "seqsync/version.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seqsync::test::cli_path;
using seqsync::test::listing;
using seqsync::test::read;
using seqsync::test::write;

// Single-quoted for /bin/sh.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct Result {
  int code = -1;
  std::string out, err;
};

// A tiny labelled set that sync-points and learn accept: two flows, three demonstrations.
constexpr const char* kTask =
    R"({"name": "tiny", "rate_hz": 10, "features": ["l x", "r.x"],
        "flows": [{"name": "l", "controls": ["l x"]}, {"name": "r", "controls": ["r.x"], "contacts": []}]})";
constexpr const char* kHeader = "t,l x,r.x,label:l,label:r\n";
const std::map<std::string, std::string> kGoodSet = {
    {"task.json", kTask},
    {"a.csv", std::string(kHeader) + "0,0,0,A,A\n0.1,0,0,A,A\n0.2,1,1,B,B\n0.3,1,1,B,B\n"},
    {"b.csv", std::string(kHeader) + "0,0,0,A,A\n0.1,0,0,A,A\n0.2,0,0,A,A\n0.3,1,1,B,B\n0.4,1,1,B,B\n"},
    {"c.csv", std::string(kHeader) + "0,0,0,A,A\n0.1,1,1,B,B\n0.2,1,1,B,B\n"},
};

class CliTest : public testing::Test {
 protected:
  void SetUp() override {
    // Parameterised test names hold '/': flatten them into one folder name.
    std::string name = testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    root_ = fs::temp_directory_path() / ("seqsync_cli_test-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(root_);
    fs::create_directories(root_ / "io");
    fs::create_directories(root_ / "out");
    ASSERT_TRUE(fs::is_regular_file(cli_path())) << cli_path();
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs `seqsync ARGS` (ARGS already shell-quoted), capturing both streams.
  Result run(const std::string& args) {
    const fs::path out = root_ / "io" / "stdout", err = root_ / "io" / "stderr";
    const std::string command =
        quote(cli_path()) + " " + args + " >" + quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(command.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read(out);
    r.err = read(err);
    return r;
  }

  // Writes `files` (name -> content) as the folder `name` under root_.
  fs::path make_set(const std::map<std::string, std::string>& files, const std::string& name = "set") {
    const fs::path dir = root_ / name;
    fs::create_directories(dir);
    for (const auto& [file, text] : files) write(dir / file, text);
    return dir;
  }

  // Generates a box set with the real generator; small to keep the test fast.
  fs::path generate_box(int demos, const std::string& name = "box") {
    const fs::path dir = root_ / name;
    const Result r =
        run("generate " + quote(dir.string()) + " --task box --demos " + std::to_string(demos) + " --rate 20");
    EXPECT_EQ(r.code, 0) << r.err;
    return dir;
  }

  // Learns a model of `set` into out/NAME.
  fs::path learn(const fs::path& set, const std::string& name = "model.json") {
    const fs::path model = root_ / "out" / name;
    const Result r = run("learn " + quote(set.string()) + " -o " + quote(model.string()));
    EXPECT_EQ(r.code, 0) << r.err;
    return model;
  }

  fs::path root_;
};

// The one error line: the last line of stderr; earlier lines may only be progress lines.
void expect_error(const Result& r, const std::string& prefix, const std::string& message) {
  EXPECT_EQ(r.code, 2) << r.err;
  const auto ls = lines(r.err);
  ASSERT_FALSE(ls.empty()) << "nothing on stderr";
  EXPECT_EQ(ls.back().rfind(prefix, 0), 0u) << "expected prefix: " << prefix << "\nstderr: " << r.err;
  EXPECT_NE(ls.back().find(message), std::string::npos) << "expected: " << message << "\nstderr: " << r.err;
  for (size_t i = 0; i + 1 < ls.size(); ++i) {
    EXPECT_EQ(ls[i].rfind("seqsync: ", 0), 0u) << ls[i];
    EXPECT_NE(ls[i].rfind("seqsync: error: ", 0), 0u) << "two error lines: " << r.err;
  }
  EXPECT_TRUE(r.err.ends_with("\n")) << r.err;
}

TEST_F(CliTest, Version) {
  const Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("seqsync ") + seqsync::kVersion + "\n");
  EXPECT_EQ(std::string(seqsync::kVersion), SEQSYNC_VERSION);
}

TEST_F(CliTest, HelpForEveryCommand) {
  const std::map<std::string, std::string> option_of = {{"", "sync-points"},     {"sync-points", "--var-threshold"},
                                                        {"learn", "--approach"}, {"replay", "--start"},
                                                        {"graph", "--flow"},     {"generate", "--demos"}};
  for (const auto& [command, option] : option_of) {
    const Result r = run(command + " --help");
    EXPECT_EQ(r.code, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << command << ": " << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << command << ": " << r.out;
  }
}

TEST_F(CliTest, UsageErrorsExit2) {
  const fs::path set = make_set(kGoodSet);
  const std::string s = quote(set.string());
  const std::string model = quote((root_ / "out" / "model.json").string());
  for (const std::string& args : {
           std::string(),                                 // no subcommand
           "sync-points " + s + " --bogus",               // unknown option
           std::string("sync-points"),                    // missing DEMO_DIR
           "sync-points " + s + " --mean-threshold abc",  // not a number
           "learn " + s,                                  // missing -o
           "learn " + s + " -o " + model + " --approach bogus", "learn " + s + " -o " + model + " --classifier bogus",
           "generate " + quote((root_ / "gen").string()) + " --task bogus",
           "generate " + quote((root_ / "gen").string()) + " --demos many",
           "replay " + model,  // missing DEMO_CSV
       }) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
  EXPECT_FALSE(fs::exists(root_ / "gen"));
}

// DISABLED: fails; CLI11 2.1 converts "-3" to an unsigned seed by wrapping (the model gets
// seed 18446744073709551613) instead of refusing it. See the report.
// A failing machine is its own message and exit code: a file system that refuses the output
// (/proc takes no new entries, even from root) is "seqsync: machine error: ...", exit 1.
TEST_F(CliTest, FailingWriteIsMachineErrorExit1) {
  const Result r = run("generate /proc/seqsync-cli-test --demos 2 --rate 20");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto ls = lines(r.err);
  ASSERT_FALSE(ls.empty());
  EXPECT_EQ(ls.back().rfind("seqsync: machine error: /proc/seqsync-cli-test: cannot create output folder", 0), 0u)
      << r.err;
  EXPECT_FALSE(fs::exists("/proc/seqsync-cli-test"));
}

// More threads than the machine starts is not a crash ("terminate called without an active
// exception" before): the work runs on the threads there are.
TEST_F(CliTest, ManyThreadsDoNotAbort) {
  const fs::path set = generate_box(3);
  const Result r =
      run("learn " + quote(set.string()) + " -o " + quote((root_ / "out" / "m.json").string()) + " --threads 600");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(root_ / "out" / "m.json"));
  // Issue 15, finding 4: more threads than cores are clamped to the cores, with a notice.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (cores < 600) {
    EXPECT_NE(r.err.find("seqsync: --threads 600 is more than the " + std::to_string(cores) +
                         " cores of this machine: using " + std::to_string(cores)),
              std::string::npos)
        << r.err;
  }
}

// Configuration that cannot work is exit 2 with the error line, like bad input.
TEST_F(CliTest, ConfigErrorsExit2) {
  expect_error(run("generate " + quote((root_ / "g").string()) + " --task simple --variants"),
               "seqsync: error: ", "--variants: only the box task has variants");
  EXPECT_FALSE(fs::exists(root_ / "g"));
}

TEST_F(CliTest, NegativeSeedRefused) {
  const fs::path set = make_set(kGoodSet);
  const Result l =
      run("learn " + quote(set.string()) + " -o " + quote((root_ / "out" / "m.json").string()) + " --seed -3");
  EXPECT_EQ(l.code, 2) << l.err;
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
  const Result g = run("generate " + quote((root_ / "gen").string()) + " --demos 2 --rate 20 --seed -1");
  EXPECT_EQ(g.code, 2) << g.err;
  EXPECT_FALSE(fs::exists(root_ / "gen"));
}

TEST_F(CliTest, BadParameterValuesExit2) {
  const fs::path set = make_set(kGoodSet);
  const std::string s = quote(set.string());
  const Result r = run("sync-points " + s + " --mean-threshold -1");
  expect_error(r, "seqsync: error: --mean-threshold: ", "must be a positive number");
  const Result l = run("learn " + s + " -o " + quote((root_ / "out" / "m.json").string()) + " --var-threshold 0");
  expect_error(l, "seqsync: error: --var-threshold: ", "must be a positive number");
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
  const Result g = run("generate " + quote((root_ / "gen").string()) + " --demos 0");
  EXPECT_EQ(g.code, 2) << g.err;
  EXPECT_EQ(g.err.rfind("seqsync: error: ", 0), 0u) << g.err;
  EXPECT_FALSE(fs::exists(root_ / "gen"));
  const std::string out = quote((root_ / "out" / "m.json").string());
  for (const std::string& command : {"sync-points " + s, "learn " + s + " -o " + out}) {
    expect_error(run(command + " --min-support 0"), "seqsync: error: --min-support: ", "must be a fraction in (0, 1]");
    expect_error(run(command + " --min-support 1.5"), "seqsync: error: --min-support: ", "got '1.5'");
    expect_error(run(command + " --min-support nan"), "seqsync: error: --min-support: ", "must be a fraction");
    expect_error(run(command + " --thresholds sometimes"),
                 "seqsync: error: --thresholds: ", "must be fixed or auto, got 'sometimes'");
    expect_error(run(command + " --thresholds auto --mean-threshold 0.2"),
                 "seqsync: error: --thresholds: ", "do not give --mean-threshold");
  }
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
}

TEST_F(CliTest, GoodTinySetSucceeds) {
  const fs::path set = make_set(kGoodSet);
  const Result r = run("sync-points " + quote(set.string()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 demonstrations"), std::string::npos) << r.out;
  const fs::path model = learn(set);
  EXPECT_EQ(listing(root_ / "out"), (std::set<std::string>{"model.json"}));
  const json j = json::parse(read(model));
  EXPECT_EQ(j.at("format"), "seqsync-model");
  EXPECT_EQ(j.at("version"), 1);
}

// ---- every bad input, via sync-points and learn

struct BadSet {
  const char* name;
  std::map<std::string, std::optional<std::string>> changes;  // nullopt: remove the file
  std::string where;                                          // "b.csv:3", "task.json", or "" for the folder itself
  const char* message;
};

class CliBadSetTest : public CliTest, public testing::WithParamInterface<BadSet> {};

TEST_P(CliBadSetTest, RefusedWithFileAndLine) {
  const BadSet& c = GetParam();
  std::map<std::string, std::string> files = kGoodSet;
  for (const auto& [name, text] : c.changes) {
    if (text) {
      files[name] = *text;
    } else {
      files.erase(name);
    }
  }
  const fs::path set = make_set(files);
  const std::string prefix = "seqsync: error: " + (c.where.empty() ? set.string() : (set / c.where).string()) + ": ";

  const Result sp = run("sync-points " + quote(set.string()) + " --json");
  expect_error(sp, prefix, c.message);
  EXPECT_EQ(sp.out, "");

  const Result lr = run("learn " + quote(set.string()) + " -o " + quote((root_ / "out" / "model.json").string()));
  expect_error(lr, prefix, c.message);
  // No model and no temporary beside it.
  EXPECT_TRUE(fs::is_empty(root_ / "out")) << listing(root_ / "out").size() << " files left";
  // The input folder is not touched either.
  std::set<std::string> names;
  for (const auto& [name, text] : files) names.insert(name);
  EXPECT_EQ(listing(set), names);
}

const std::string H = kHeader;
const std::string kTaskPrefix = R"({"name": "tiny", "rate_hz": 10, "features": ["l x", "r.x"], )";

INSTANTIATE_TEST_SUITE_P(
    Inputs, CliBadSetTest,
    testing::Values(
        BadSet{"MissingColumn", {{"b.csv", "t,l x,label:l,label:r\n0,0,A,A\n"}}, "b.csv:1", "missing column 'r.x'"},
        BadSet{"UnknownColumn", {{"b.csv", "t,l x,r.x,z\n0,0,0,0\n"}}, "b.csv:1", "unknown column 'z'"},
        BadSet{"UnknownLabelColumn",
               {{"b.csv", "t,l x,r.x,label:l,label:q\n0,0,0,A,A\n"}},
               "b.csv:1",
               "unknown column 'label:q'"},
        BadSet{"WrongFieldCount", {{"b.csv", H + "0,0,0,A,A\n0.1,0,0,A\n"}}, "b.csv:3", "expected 5 fields, found 4"},
        BadSet{"NotFinite", {{"c.csv", H + "0,0,0,A,A\n0.1,inf,0,A,A\n"}}, "c.csv:3", "is not a finite number"},
        BadSet{"NotANumber", {{"a.csv", H + "0,zero,0,A,A\n"}}, "a.csv:2", "is not a finite number"},
        // Issue 15, finding 2: finite values of +-1e308 were learned into a model whose mean was null.
        BadSet{"HugeFeature",
               {{"b.csv", H + "0,0,0,A,A\n0.1,1e308,0,A,A\n0.2,-1e308,1,B,B\n"}},
               "b.csv:3",
               "column 'l x': '1e308' is out of range: values must be within +-1e100"},
        // Issue 15, finding 11: goals.json entries for MPs that do not exist were accepted.
        BadSet{"GoalOfNoMp",
               {{"goals.json",
                 R"({"format": "seqsync-goals", "version": 1, "flows": {"l": {"A": {"frame": "world", "goal": [0]},
                     "Lfit": {"frame": "world", "goal": [1]}}}})"}},
               "goals.json",
               "flows.l.Lfit: no demonstration labels flow 'l' with MP 'Lfit'"},
        BadSet{"HugeTime",
               {{"c.csv", H + "0,0,0,A,A\n1e101,1,1,B,B\n"}},
               "c.csv:3",
               "column 't': '1e101' is out of range"},
        BadSet{"TimeNotIncreasing",
               {{"b.csv", H + "0,0,0,A,A\n0.2,0,0,A,A\n0.1,0,0,B,B\n"}},
               "b.csv:4",
               "t is not strictly increasing"},
        BadSet{"EmptyLabel", {{"b.csv", H + "0,0,0,A,A\n0.1,0,0,,B\n"}}, "b.csv:3", "empty label for flow 'l'"},
        BadSet{"InvalidLabel", {{"b.csv", H + "0,0,0,A,A\n0.1,0,0,B.1,B\n"}}, "b.csv:3", "not a valid MP name"},
        BadSet{"LabelsForSomeFlows",
               {{"b.csv", "t,l x,r.x,label:l\n0,0,0,A\n"}},
               "b.csv:1",
               "labels for some flows but not others"},
        BadSet{"LabelsForSomeDemonstrations",
               {{"b.csv", "t,l x,r.x\n0,0,0\n0.1,1,1\n"}},
               "b.csv:1",
               "labels for some demonstrations but not others"},
        BadSet{"EmptyLineInside", {{"b.csv", H + "0,0,0,A,A\n\n0.1,0,0,A,A\n"}}, "b.csv:3", "empty line"},
        BadSet{"HeaderOnly", {{"b.csv", H}}, "b.csv:2", "no samples"},
        BadSet{"OneDemonstration", {{"b.csv", std::nullopt}, {"c.csv", std::nullopt}}, "", "at least 2 demonstrations"},
        BadSet{"Unlabelled",
               {{"a.csv", "t,l x,r.x\n0,0,0\n"}, {"b.csv", "t,r.x,l x\n0,0,0\n"}, {"c.csv", std::nullopt}},
               "a.csv:1",
               "no label columns"},
        BadSet{"NoDemonstrations",
               {{"a.csv", std::nullopt}, {"b.csv", std::nullopt}, {"c.csv", std::nullopt}},
               "",
               "no demonstrations"},
        BadSet{"MissingTaskJson", {{"task.json", std::nullopt}}, "task.json", "missing task.json"},
        BadSet{"ControlsUnknownFeature",
               {{"task.json",
                 kTaskPrefix + R"("flows": [{"name": "l", "controls": ["lx"]}, {"name": "r", "controls": ["r.x"]}]})"}},
               "task.json",
               "flows[0].controls[0]: unknown feature 'lx'"},
        BadSet{"ContactsUnknownFeature",
               {{"task.json", kTaskPrefix + R"("flows": [{"name": "l", "controls": ["l x"], "contacts": ["grip"]},
                                                        {"name": "r", "controls": ["r.x"]}]})"}},
               "task.json",
               "flows[0].contacts[0]: unknown feature 'grip'"},
        BadSet{"UnsupportedVersion",
               {{"task.json",
                 R"({"format": "seqsync-demoset", "version": 2, )" + kTaskPrefix.substr(1) +
                     R"("flows": [{"name": "l", "controls": ["l x"]}, {"name": "r", "controls": ["r.x"]}]})"}},
               "task.json",
               "unsupported version 2"},
        BadSet{"WrongFormat",
               {{"task.json",
                 R"({"format": "seqsync-model", )" + kTaskPrefix.substr(1) +
                     R"("flows": [{"name": "l", "controls": ["l x"]}, {"name": "r", "controls": ["r.x"]}]})"}},
               "task.json",
               "format: is 'seqsync-model'"},
        BadSet{"InvalidFlowName",
               {{"task.json",
                 kTaskPrefix +
                     R"("flows": [{"name": "l-arm", "controls": ["l x"]}, {"name": "r", "controls": ["r.x"]}]})"}},
               "task.json",
               "invalid flow name 'l-arm'"},
        BadSet{"JsonSyntax",
               {{"task.json", "{\n  \"name\": \"tiny\"\n  \"rate_hz\": 10\n}\n"}},
               "task.json:3",
               "invalid JSON"}),
    [](const testing::TestParamInfo<BadSet>& info) { return std::string(info.param.name); });

TEST_F(CliTest, MissingSetFolder) {
  const fs::path missing = root_ / "nope";
  expect_error(run("sync-points " + quote(missing.string())), "seqsync: error: " + missing.string() + ": ",
               "no such demonstration-set folder");
  expect_error(run("learn " + quote(missing.string()) + " -o " + quote((root_ / "out" / "m.json").string())),
               "seqsync: error: " + missing.string() + ": ", "no such demonstration-set folder");
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
}

// ---- outputs: refused unless --force, written whole

TEST_F(CliTest, LearnRefusesExistingModelUnlessForced) {
  const fs::path set = make_set(kGoodSet);
  const fs::path model = root_ / "out" / "model.json";
  write(model, "old");
  const std::string args = "learn " + quote(set.string()) + " -o " + quote(model.string());
  const Result r = run(args);
  expect_error(r, "seqsync: error: " + model.string() + ": ", "--force");
  EXPECT_EQ(read(model), "old");
  EXPECT_EQ(listing(root_ / "out"), (std::set<std::string>{"model.json"}));

  const Result f = run(args + " --force");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(json::parse(read(model)).at("format"), "seqsync-model");
  EXPECT_EQ(listing(root_ / "out"), (std::set<std::string>{"model.json"}));
}

TEST_F(CliTest, LearnIntoMissingFolderFails) {
  const fs::path set = make_set(kGoodSet);
  const fs::path model = root_ / "out" / "sub" / "model.json";
  const Result r = run("learn " + quote(set.string()) + " -o " + quote(model.string()));
  expect_error(r, "seqsync: error: " + model.string() + ": ", "does not exist");
  EXPECT_TRUE(fs::is_empty(root_ / "out"));
}

TEST_F(CliTest, GenerateRefusesNonEmptyFolderUnlessForced) {
  const fs::path dir = generate_box(4);
  const std::set<std::string> four = {"task.json", "demo_01.csv", "demo_02.csv", "demo_03.csv", "demo_04.csv"};
  EXPECT_EQ(listing(dir), four);
  const std::string first = read(dir / "demo_01.csv");

  const std::string args = "generate " + quote(dir.string()) + " --task box --demos 2 --rate 20 --seed 7";
  const Result r = run(args);
  expect_error(r, "seqsync: error: " + dir.string() + ": ", "--force");
  EXPECT_EQ(listing(dir), four);
  EXPECT_EQ(read(dir / "demo_01.csv"), first);

  // Forced: the folder is replaced, not merged.
  const Result f = run(args + " --force");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(listing(dir), (std::set<std::string>{"task.json", "demo_01.csv", "demo_02.csv"}));
  EXPECT_NE(read(dir / "demo_01.csv"), first);
  // No temporaries beside the output.
  EXPECT_EQ(listing(root_), (std::set<std::string>{"box", "io", "out"}));
}

TEST_F(CliTest, GenerateRefusesFolderWithOtherFiles) {
  const fs::path dir = root_ / "gen";
  fs::create_directory(dir);
  write(dir / "notes.txt", "mine");
  const Result r = run("generate " + quote(dir.string()) + " --demos 2 --rate 20");
  expect_error(r, "seqsync: error: " + dir.string() + ": ", "--force");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"notes.txt"}));
  EXPECT_EQ(read(dir / "notes.txt"), "mine");
}

TEST_F(CliTest, GenerateIsDeterministicAndLoadable) {
  const fs::path a = generate_box(2, "a");
  const fs::path b = generate_box(2, "b");
  EXPECT_EQ(read(a / "demo_02.csv"), read(b / "demo_02.csv"));
  EXPECT_EQ(json::parse(read(a / "task.json")).at("format"), "seqsync-demoset");
  EXPECT_EQ(json::parse(read(a / "task.json")).at("version"), 1);
  const Result r = run("generate " + quote((root_ / "s").string()) + " --task simple --demos 2 --rate 20");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(listing(root_ / "s"), (std::set<std::string>{"task.json", "demo_01.csv", "demo_02.csv"}));
}

TEST_F(CliTest, GenerateSawingIsReadBySyncPoints) {
  const fs::path dir = root_ / "saw";
  const Result g = run("generate " + quote(dir.string()) + " --task sawing --demos 6 --rate 20 --seed 3");
  ASSERT_EQ(g.code, 0) << g.err;
  const json task = json::parse(read(dir / "task.json"));
  EXPECT_EQ(task.at("flows").at(0).at("name"), "right");
  EXPECT_EQ(task.at("flows").at(1).at("name"), "left");
  const Result r = run("sync-points " + quote(dir.string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("demonstrations"), 6);
  EXPECT_EQ(out.at("flows"), json::array({"right", "left"}));
  // The first Push is simultaneous in both hands: one of the sync groups.
  bool first_push = false;
  for (const auto& group : out.at("groups"))
    for (const auto& t : group) first_push = first_push || (t.at("from") == "Grasp" && t.at("to") == "Push");
  EXPECT_TRUE(first_push) << r.out;
}

TEST_F(CliTest, GenerateVariantsOnlyForTheBoxTask) {
  const fs::path gen = root_ / "gen";
  for (const char* task : {"simple", "sawing"}) {
    const Result r = run("generate " + quote(gen.string()) + " --task " + task + " --variants --demos 2");
    expect_error(r, "seqsync: error: --variants: ", "only the box task has variants");
    EXPECT_FALSE(fs::exists(gen));
  }
  const Result p = run("generate " + quote(gen.string()) + " --regrasp-probability 0.5");  // without --variants
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("--variants"), std::string::npos) << p.err;
  const Result bad = run("generate " + quote(gen.string()) + " --variants --cut-short-probability 2");
  expect_error(bad, "seqsync: error: ", "cut-short probability must be in [0, 1]");
  EXPECT_FALSE(fs::exists(gen));
  // On the box task: written, loadable, and different from the set without variants.
  const fs::path plain = generate_box(6, "plain");
  const Result v =
      run("generate " + quote(gen.string()) + " --task box --variants --demos 6 --rate 20 --regrasp-probability 0.5");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(listing(gen), listing(plain));
  EXPECT_NE(read(gen / "demo_01.csv") + read(gen / "demo_02.csv") + read(gen / "demo_03.csv"),
            read(plain / "demo_01.csv") + read(plain / "demo_02.csv") + read(plain / "demo_03.csv"));
  EXPECT_EQ(run("sync-points " + quote(gen.string()) + " --json").code, 0);
}

// DISABLED: fails; "generate DIR/" exits 2 ("cannot replace output folder: Invalid argument") and
// leaves an empty DIR behind (write_folder_atomically with a trailing slash; see the report).
TEST_F(CliTest, GenerateWithTrailingSlash) {
  const fs::path dir = root_ / "gen";
  const Result r = run("generate " + quote(dir.string() + "/") + " --demos 2 --rate 20");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(listing(dir), (std::set<std::string>{"task.json", "demo_01.csv", "demo_02.csv"}));
  EXPECT_EQ(listing(root_), (std::set<std::string>{"gen", "io", "out"}));
}

// ---- sync-points --json

json transition(const std::string& flow, const json& from, const std::string& to) {
  return json{{"flow", flow}, {"from", from}, {"to", to}, {"occurrence", 1}};
}

void expect_transition_object(const json& t) {
  ASSERT_TRUE(t.is_object()) << t;
  EXPECT_EQ(t.size(), 4u) << t;
  EXPECT_TRUE(t.at("flow").is_string()) << t;
  EXPECT_TRUE(t.at("from").is_string() || t.at("from").is_null()) << t;
  EXPECT_TRUE(t.at("to").is_string()) << t;
  EXPECT_TRUE(t.at("occurrence").is_number_integer()) << t;
}

// The simple task's script sends the right hand sideways first, the left 1.5-3 s later: an order
// constraint (thesis 6.4); which hand goes to the chest first varies, so nothing there.
TEST_F(CliTest, SyncPointsJsonReportsOrderConstraints) {
  const fs::path dir = root_ / "simple";
  Result r = run("generate " + quote(dir.string()) + " --task simple --demos 8 --rate 20");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("sync-points " + quote(dir.string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json oc = json::parse(r.out).at("order_constraints");
  ASSERT_EQ(oc.size(), 1u) << oc;
  std::set<std::string> keys;
  for (const auto& item : oc[0].items()) keys.insert(item.key());
  EXPECT_EQ(keys, (std::set<std::string>{"before", "after", "min_lag", "support"}));
  expect_transition_object(oc[0].at("before"));
  EXPECT_EQ(oc[0].at("before"),
            json({{"flow", "right"}, {"from", "AboveHead"}, {"to", "Sideways"}, {"occurrence", 1}}));
  EXPECT_EQ(oc[0].at("after"), json({{"flow", "left"}, {"from", "AboveHead"}, {"to", "Sideways"}, {"occurrence", 1}}));
  EXPECT_GE(oc[0].at("min_lag").get<double>(), 1.0);
  EXPECT_EQ(oc[0].at("support"), 1.0);
  r = run("sync-points " + quote(dir.string()));
  EXPECT_NE(r.out.find("right: AboveHead -> Sideways  before  left: AboveHead -> Sideways"), std::string::npos)
      << r.out;
}

// learn stores the order constraints in the model (its executor enforces them);
// --no-order-constraints leaves them out.
TEST_F(CliTest, LearnStoresOrderConstraintsUnlessTurnedOff) {
  const fs::path dir = root_ / "simple";
  Result r = run("generate " + quote(dir.string()) + " --task simple --demos 8 --rate 20");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path with = root_ / "with.json", without = root_ / "without.json";
  r = run("learn " + quote(dir.string()) + " -o " + quote(with.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("1 order constraint from"), std::string::npos) << r.err;
  const json oc = json::parse(read(with)).at("order_constraints");
  ASSERT_EQ(oc.size(), 1u) << oc;
  EXPECT_EQ(oc[0].at("before"),
            json({{"flow", "right"}, {"from", "AboveHead"}, {"to", "Sideways"}, {"occurrence", 1}}));
  EXPECT_EQ(oc[0].at("after"), json({{"flow", "left"}, {"from", "AboveHead"}, {"to", "Sideways"}, {"occurrence", 1}}));
  r = run("learn " + quote(dir.string()) + " -o " + quote(without.string()) + " --no-order-constraints");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(read(without)).at("order_constraints"), json::array());
  // Baselines without synchronisation points have none either.
  r = run("learn " + quote(dir.string()) + " -o " + quote((root_ / "implicit.json").string()) + " --approach implicit");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(read(root_ / "implicit.json")).at("order_constraints"), json::array());
}

TEST_F(CliTest, SyncPointsJsonOnBoxSet) {
  const fs::path dir = generate_box(6);
  const Result r = run("sync-points " + quote(dir.string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  std::set<std::string> keys;
  for (const auto& item : j.items()) keys.insert(item.key());
  EXPECT_EQ(keys, (std::set<std::string>{"flows", "demonstrations", "thresholds", "pairs", "sync_points", "groups",
                                         "order_constraints", "skipped"}));
  // The box's orders all follow from the flows' own order and its synchronisation points.
  EXPECT_EQ(j.at("order_constraints"), json::array());
  EXPECT_EQ(j.at("flows"), json({"wam", "schunk"}));
  EXPECT_EQ(j.at("demonstrations"), 6);
  EXPECT_EQ(j.at("thresholds"), json({{"mean", 0.5}, {"variance", 0.3}, {"method", "fixed"}, {"min_support", 0.5}}));

  // Pairs: every wam transition against every schunk one (5 x 4 here), each T object complete.
  ASSERT_TRUE(j.at("pairs").is_array());
  EXPECT_EQ(j.at("pairs").size(), 20u);
  std::set<std::string> sync_pairs;
  bool start_pair_seen = false;
  for (const json& p : j.at("pairs")) {
    expect_transition_object(p.at("a"));
    expect_transition_object(p.at("b"));
    EXPECT_TRUE(p.at("mean").is_number());
    EXPECT_TRUE(p.at("variance").is_number());
    EXPECT_EQ(p.at("support"), 1.0);
    EXPECT_EQ(p.at("occurrences").size(), 6u);
    EXPECT_FALSE(p.contains("entry"));  // no MP is entered from two MPs
    if (p.at("sync").get<bool>()) sync_pairs.insert(p.at("a").dump() + p.at("b").dump());
    if (p.at("a") == transition("wam", nullptr, "Init") && p.at("b") == transition("schunk", nullptr, "Init")) {
      start_pair_seen = true;
      // Both start at t = 0 in every demonstration, yet starts are not synchronisation points.
      EXPECT_FALSE(p.at("sync").get<bool>()) << p;
    }
  }
  EXPECT_TRUE(start_pair_seen);
  // Documented order: a's flow first, a's transitions by time, then b's by time.
  const std::vector<std::string> wam = {"Init", "Push", "Lift", "MoveLeft", "LetGo"};
  const std::vector<std::string> schunk = {"Init", "Lift", "MoveLeft", "LetGo"};
  for (size_t i = 0; i < j.at("pairs").size() && i < 20; ++i) {
    const json& p = j.at("pairs")[i];
    EXPECT_EQ(p.at("a").at("flow"), "wam") << i;
    EXPECT_EQ(p.at("a").at("to"), wam[i / 4]) << i;
    EXPECT_EQ(p.at("b").at("flow"), "schunk") << i;
    EXPECT_EQ(p.at("b").at("to"), schunk[i % 4]) << i;
  }

  const std::set<std::string> expected = {
      transition("wam", "Push", "Lift").dump() + transition("schunk", "Init", "Lift").dump(),
      transition("wam", "Lift", "MoveLeft").dump() + transition("schunk", "Lift", "MoveLeft").dump(),
      transition("wam", "MoveLeft", "LetGo").dump() + transition("schunk", "MoveLeft", "LetGo").dump(),
  };
  ASSERT_EQ(j.at("sync_points").size(), 3u) << j.at("sync_points").dump(1);
  std::set<std::string> reported;
  for (const json& sp : j.at("sync_points")) {
    EXPECT_EQ(sp.at("support"), 1.0);
    // Every demonstration's switch of a and of b, on the same sample in this teacher's sets.
    ASSERT_EQ(sp.at("occurrences").size(), 6u);
    std::set<std::string> demos;
    for (const json& o : sp.at("occurrences")) {
      demos.insert(o.at("demo").get<std::string>());
      EXPECT_EQ(o.at("a"), o.at("b")) << o;
    }
    EXPECT_EQ(demos.size(), 6u);
    EXPECT_TRUE(demos.count("demo_01.csv"));
    reported.insert(sp.at("a").dump() + sp.at("b").dump());
  }
  EXPECT_EQ(reported, expected);
  EXPECT_EQ(sync_pairs, expected);  // the pairs' flags agree with the list

  ASSERT_EQ(j.at("groups").size(), 3u);
  for (const json& g : j.at("groups")) {
    ASSERT_EQ(g.size(), 2u) << g;
    expect_transition_object(g[0]);
    expect_transition_object(g[1]);
    // Members in flow order.
    EXPECT_EQ(g[0].at("flow"), "wam");
    EXPECT_EQ(g[1].at("flow"), "schunk");
    EXPECT_EQ(g[0].at("to"), g[1].at("to"));
  }
  EXPECT_TRUE(j.at("skipped").is_array());
  EXPECT_TRUE(j.at("skipped").empty()) << j.at("skipped");  // every transition occurs in every demonstration
}

TEST_F(CliTest, SyncPointsJsonReportsThresholds) {
  const fs::path dir = generate_box(4);
  const Result r = run("sync-points " + quote(dir.string()) + " --json --mean-threshold 0.25 --var-threshold 0.125");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("thresholds").at("mean"), 0.25);
  EXPECT_EQ(j.at("thresholds").at("variance"), 0.125);
  EXPECT_EQ(j.at("demonstrations"), 4);
}

// --thresholds auto: the tempo and the chosen values are reported; --min-support is echoed.
TEST_F(CliTest, SyncPointsAutomaticThresholds) {
  const fs::path dir = generate_box(6);
  const Result r = run("sync-points " + quote(dir.string()) + " --json --thresholds auto --min-support 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const json th = json::parse(r.out).at("thresholds");
  EXPECT_EQ(th.at("method"), "auto");
  EXPECT_EQ(th.at("min_support"), 1.0);
  const double tempo = th.at("tempo").get<double>();
  EXPECT_GT(tempo, 0.5);
  EXPECT_DOUBLE_EQ(th.at("mean").get<double>(), tempo / 8.0);
  EXPECT_DOUBLE_EQ(th.at("variance").get<double>(), tempo * tempo / 16.0);
  EXPECT_EQ(json::parse(r.out).at("sync_points").size(), 3u);
  const Result text = run("sync-points " + quote(dir.string()) + " --thresholds auto");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("thresholds auto (from the tempo"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("support (fraction of demonstrations matched)"), std::string::npos) << text.out;
}

// A looped set from the CLI: learn, then replay a demonstration: the replay runs the
// demonstration's strokes, and the model's groups mark the stroke transitions as repeating.
TEST_F(CliTest, SawingLearnAndReplayRunTheStrokes) {
  const fs::path dir = root_ / "saw";
  ASSERT_EQ(run("generate " + quote(dir.string()) + " --task sawing --demos 8 --seed 2").code, 0);
  const fs::path model = root_ / "saw.json";
  const Result l = run("learn " + quote(dir.string()) + " -o " + quote(model.string()));
  ASSERT_EQ(l.code, 0) << l.err;
  int repeating = 0;
  const json model_json = json::parse(read(model));
  for (const auto& g : model_json.at("sync_groups"))
    for (const auto& t : g) repeating += t.value("repeats", false) ? 1 : 0;
  EXPECT_GE(repeating, 2) << model_json.at("sync_groups");
  const Result r = run("replay " + quote(model.string()) + " " + quote((dir / "demo_01.csv").string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  // The demonstration's own strokes: count its Push onsets in the label column of flow right.
  const std::string csv = read(dir / "demo_01.csv");
  std::vector<std::string> labels;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    const size_t comma = line.rfind(',');
    const size_t before = line.rfind(',', comma - 1);
    labels.push_back(line.substr(before + 1, comma - before - 1));  // label:right, then label:left
  }
  int pushes = 0;
  for (size_t i = 0; i < labels.size(); ++i)
    pushes += labels[i] == "Push" && (i == 0 || labels[i - 1] != "Push") ? 1 : 0;
  ASSERT_GE(pushes, 2);
  for (const char* flow : {"right", "left"}) {
    int replayed = 0;
    for (const auto& e : j.at("flows").at(flow)) replayed += e.at("mp") == "Push" ? 1 : 0;
    EXPECT_EQ(replayed, pushes) << flow;
  }
  EXPECT_EQ(j.at("flows").at("right").size(), j.at("flows").at("left").size());
}

// ---- replay and graph on a learned box model

class CliModelTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    set_ = generate_box(4);
    model_ = learn(set_);
  }
  fs::path set_, model_;
};

TEST_F(CliModelTest, ReplayJson) {
  const Result r = run("replay " + quote(model_.string()) + " " + quote((set_ / "demo_02.csv").string()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  std::set<std::string> keys;
  for (const auto& item : j.items()) keys.insert(item.key());
  EXPECT_EQ(keys, (std::set<std::string>{"flows", "sync_events", "stalled"}));
  ASSERT_TRUE(j.at("flows").is_object());
  EXPECT_EQ(j.at("flows").size(), 2u);
  // Replaying a training demonstration walks each flow through its MPs in order.
  const std::map<std::string, std::vector<std::string>> expected = {
      {"wam", {"Init", "Push", "Lift", "MoveLeft", "LetGo"}}, {"schunk", {"Init", "Lift", "MoveLeft", "LetGo"}}};
  for (const auto& [flow, mps] : expected) {
    std::vector<std::string> seen;
    double last = -1.0;
    for (const json& e : j.at("flows").at(flow)) {
      seen.push_back(e.at("mp").get<std::string>());
      EXPECT_GT(e.at("start").get<double>(), last) << e;
      last = e.at("start").get<double>();
    }
    EXPECT_EQ(seen, mps) << flow;
  }
  ASSERT_TRUE(j.at("sync_events").is_array());
  std::vector<int> groups;
  for (const json& e : j.at("sync_events")) {
    groups.push_back(e.at("group").get<int>());
    EXPECT_TRUE(e.at("time").is_number());
    ASSERT_EQ(e.at("transitions").size(), 2u) << e;
    for (const json& t : e.at("transitions")) expect_transition_object(t);
  }
  EXPECT_EQ(groups, (std::vector<int>{0, 1, 2}));
}

// --timing adds the time of every executor step and changes nothing else.
TEST_F(CliModelTest, ReplayTimingTimesEveryStep) {
  const fs::path csv = set_ / "demo_02.csv";
  const std::string base = "replay " + quote(model_.string()) + " " + quote(csv.string()) + " --json";
  const Result plain = run(base), timed = run(base + " --timing");
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(timed.code, 0) << timed.err;
  json j = json::parse(timed.out);
  ASSERT_TRUE(j.contains("timing")) << timed.out;
  const json timing = j.at("timing");
  j.erase("timing");
  EXPECT_EQ(j, json::parse(plain.out));
  // One step per sample: the CSV's lines less the header.
  EXPECT_EQ(timing.at("steps").get<long>(), static_cast<long>(lines(read(csv)).size()) - 1);
  const double p50 = timing.at("p50_us"), p99 = timing.at("p99_us"), mean = timing.at("mean_us"),
               max = timing.at("max_us");
  EXPECT_GT(p50, 0.0);
  EXPECT_LE(p50, p99);
  EXPECT_LE(p99, max);
  EXPECT_LE(mean, max);
  const Result text = run("replay " + quote(model_.string()) + " " + quote(csv.string()) + " --timing");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("executor step: " + std::to_string(timing.at("steps").get<long>()) + " steps, p50 "),
            std::string::npos)
      << text.out;
}

// seqsync bench --json: the keys the performance issue names, with sane values. (Timings are
// not judged here: the test suite has no timed tests; docs/performance.md has the figures.)
TEST_F(CliTest, BenchJsonContract) {
  const Result r = run("bench --json --repeats 1 --steps 2000");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  // Exactly the documented keys (docs/formats.md), whichever program measures them.
  auto keys = [](const json& object) {
    std::vector<std::string> out;
    for (const auto& item : object.items()) out.push_back(item.key());
    return out;
  };
  EXPECT_EQ(keys(j),
            (std::vector<std::string>{"allocations_per_step", "bare_mujoco_at_rest_realtime_factor",
                                      "bare_mujoco_realtime_factor", "closed_loop", "data", "executor_step_us",
                                      "learn_from_files_seconds", "learn_seconds", "machine", "repeats", "ros",
                                      "segment_seconds_20", "sim_realtime_factor", "sim_vs_bare_mujoco", "targets"}));
  // The ROS section (null without SEQSYNC_BUILD_ROS): every one of its 10,000 goals came back.
  if (!j.at("ros").is_null()) {
    const json& ros = j.at("ros");
    EXPECT_EQ(keys(ros), (std::vector<std::string>{"latency_us", "lost", "publish_allocations_per_message",
                                                   "target_p99_us", "ticks"}));
    EXPECT_EQ(ros.at("ticks").get<long>(), 10000);
    EXPECT_EQ(ros.at("lost").get<long>(), 0);
    EXPECT_GT(ros.at("latency_us").at("p50").get<double>(), 0.0);
    EXPECT_LE(ros.at("latency_us").at("p50").get<double>(), ros.at("latency_us").at("p99").get<double>());
  }
  EXPECT_EQ(keys(j.at("learn_from_files_seconds")), (std::vector<std::string>{"svm_20"}));
  EXPECT_EQ(keys(j.at("closed_loop")),
            (std::vector<std::string>{"runs", "simulated_seconds", "successes", "wall_seconds"}));
  EXPECT_EQ(keys(j.at("data")), (std::vector<std::string>{"demonstrations", "description", "samples", "seed"}));
  EXPECT_EQ(keys(j.at("machine")), (std::vector<std::string>{"cores", "cpu"}));
  EXPECT_EQ(keys(j.at("targets")),
            (std::vector<std::string>{"allocations_per_step", "executor_step_p99_us", "learn_seconds",
                                      "segment_seconds_20", "sim_realtime_factor", "sim_vs_bare_mujoco"}));
  EXPECT_EQ(keys(j.at("executor_step_us").at("sync_svm")),
            (std::vector<std::string>{"max", "mean", "p50", "p99", "steps"}));
  for (const char* approach : {"sync_svm", "sync_sparse_lr"}) {
    const json& s = j.at("executor_step_us").at(approach);
    EXPECT_GT(s.at("p50").get<double>(), 0.0) << approach;
    EXPECT_LE(s.at("p50").get<double>(), s.at("p99").get<double>()) << approach;
    EXPECT_EQ(s.at("steps").get<long>(), 2000) << approach;
  }
#if defined(__SANITIZE_ADDRESS__)
  EXPECT_TRUE(j.at("allocations_per_step").is_null());  // sanitizers own malloc: not counted
#else
  EXPECT_EQ(j.at("allocations_per_step").get<double>(), 0.0);
#endif
  EXPECT_GT(j.at("learn_seconds").at("svm_20").get<double>(), 0.0);
  EXPECT_GT(j.at("learn_seconds").at("sparse_lr_20").get<double>(), 0.0);
  // The whole seqsync learn command, run as a child process.
  EXPECT_GT(j.at("learn_from_files_seconds").at("svm_20").get<double>(), 0.0);
  EXPECT_GT(j.at("segment_seconds_20").get<double>(), 0.0);
  const json& sim = j.at("sim_realtime_factor");
  EXPECT_TRUE(sim.is_null() || sim.get<double>() > 0.0) << sim;
  // Issue 17: the closed loop against bare mj_step on the same scene, measured in the same run.
  const json &bare = j.at("bare_mujoco_realtime_factor"), &ratio = j.at("sim_vs_bare_mujoco");
  const json& rest = j.at("bare_mujoco_at_rest_realtime_factor");
  EXPECT_EQ(bare.is_null(), sim.is_null());
  EXPECT_EQ(rest.is_null(), sim.is_null());
  if (!sim.is_null()) {
    EXPECT_GT(bare.get<double>(), 0.0);
    EXPECT_GT(rest.get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(ratio.get<double>(), sim.get<double>() / bare.get<double>());
  }
  EXPECT_EQ(j.at("data").at("demonstrations").get<int>(), 20);
  EXPECT_GE(j.at("machine").at("cores").get<int>(), 1);
}

TEST_F(CliModelTest, ReplayStartOffsets) {
  const std::string base = "replay " + quote(model_.string()) + " " + quote((set_ / "demo_01.csv").string());
  const Result ok = run(base + " --start schunk=0.5");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.out.rfind("wam:", 0), 0u) << ok.out;
  // A flow's first entry is its initial MP at its start, counted from the first t (0 here).
  const Result js = run(base + " --start schunk=0.5 --json");
  ASSERT_EQ(js.code, 0) << js.err;
  const json j = json::parse(js.out);
  EXPECT_EQ(j.at("flows").at("schunk").at(0), json({{"mp", "Init"}, {"start", 0.5}}));
  EXPECT_EQ(j.at("flows").at("wam").at(0), json({{"mp", "Init"}, {"start", 0.0}}));

  expect_error(run(base + " --start bogus=1"), "seqsync: error: --start: ", "unknown flow 'bogus'");
  expect_error(run(base + " --start wam"), "seqsync: error: --start: ", "is not FLOW=SECONDS");
  expect_error(run(base + " --start wam=-1"), "seqsync: error: --start: ", "is not a non-negative number");
  expect_error(run(base + " --start wam=x"), "seqsync: error: --start: ", "is not a non-negative number");
  expect_error(run(base + " --start wam=1 --start wam=2"), "seqsync: error: --start: ", "given twice");
}

TEST_F(CliModelTest, ReplayBadCsvNamesFileAndLine) {
  const fs::path csv = root_ / "bad.csv";
  std::string text = read(set_ / "demo_01.csv");
  // Break the third line's first field.
  const size_t second = text.find('\n', text.find('\n') + 1);
  text.insert(second + 1, "x");
  write(csv, text);
  expect_error(run("replay " + quote(model_.string()) + " " + quote(csv.string())),
               "seqsync: error: " + csv.string() + ":3: ", "column 't'");
}

TEST_F(CliModelTest, Graph) {
  const Result r = run("graph " + quote(model_.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("digraph", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("cluster_wam"), std::string::npos);
  EXPECT_NE(r.out.find("cluster_schunk"), std::string::npos);
  EXPECT_TRUE(r.out.ends_with("}\n"));

  const Result one = run("graph " + quote(model_.string()) + " --flow schunk");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(one.out.rfind("digraph", 0), 0u);
  EXPECT_EQ(one.out.find("cluster_wam"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("cluster_schunk"), std::string::npos);

  expect_error(run("graph " + quote(model_.string()) + " --flow bogus"), "seqsync: error: --flow: ", "unknown flow");
}

TEST_F(CliTest, GraphAndReplayRefuseBadModels) {
  const fs::path missing = root_ / "none.json";
  expect_error(run("graph " + quote(missing.string())), "seqsync: error: " + missing.string() + ": ", "cannot open");
  // A task.json is not a model.
  const fs::path set = make_set(kGoodSet);
  const fs::path task = set / "task.json";
  expect_error(run("graph " + quote(task.string())), "seqsync: error: " + task.string() + ": ", "format");
  expect_error(run("replay " + quote(task.string()) + " " + quote((set / "a.csv").string())),
               "seqsync: error: " + task.string() + ": ", "format");
  const fs::path broken = root_ / "broken.json";
  write(broken, "{\n\"format\": \"seqsync-model\",\n");
  expect_error(run("graph " + quote(broken.string())), "seqsync: error: " + broken.string() + ":", "invalid JSON");
}

// ---- Issue 15: hostile input that parses, concurrent and interrupted writers, resource bounds ----

// Starts `seqsync ARGS` without a shell, stdout and stderr to root_/io/spawn.{out,err}; its PID.
pid_t spawn(const std::vector<std::string>& args, const fs::path& io) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const int out = ::open((io / "spawn.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open((io / "spawn.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(out, 1);
  ::dup2(err, 2);
  std::vector<char*> argv;
  std::string cli = cli_path();
  argv.push_back(cli.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(cli.c_str(), argv.data());
  ::_exit(127);
}

// The exit code of `pid` (128 + N if a signal N ended it), waiting at most `seconds`.
int wait_exit(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits until `file` contains `text` (or `seconds` pass); whether it did.
bool wait_for_text(const fs::path& file, const std::string& text, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (read(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Names in `dir` that are temporaries of an atomic output (".NAME.tmp-PID-N").
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& name : listing(dir))
    if (name.find(".tmp-") != std::string::npos) out.push_back(name);
  return out;
}

// A two-flow set (the box task's columns) of two demonstrations of `rows` samples, its labels given
// per sample by `label(i)`.
std::map<std::string, std::string> labelled_rows(int rows, const std::function<std::string(int)>& label) {
  std::map<std::string, std::string> files;
  files["task.json"] = kTask;
  for (const char* name : {"a.csv", "b.csv"}) {
    std::string csv = kHeader;
    for (int i = 0; i < rows; ++i)
      csv += std::to_string(0.1 * i) + "," + std::to_string(i % 7) + ",0," + label(i) + "," + label(i) + "\n";
    files[name] = csv;
  }
  return files;
}

// Issue 15, finding 1: labels that change every sample made sync-points compare every pair of
// transitions (2,000 per flow: 3.8 GB, then std::bad_alloc). A documented limit refuses such a set
// at once (exit 2, naming the set and the limit); a label alternating between two MPs over as many
// samples is a small analysis, and runs.
TEST_F(CliTest, SyncPointsRefusesAnMpPerSampleBeforeAllocating) {
  const fs::path set = make_set(labelled_rows(2000, [](int i) { return "M" + std::to_string(i); }), "per-sample");
  const auto start = std::chrono::steady_clock::now();
  const Result r = run("sync-points " + quote(set.string()));
  expect_error(r, "seqsync: error: " + set.string() + ": ", "more than the limit of 1000");
  EXPECT_NE(r.err.find("docs/formats.md"), std::string::npos) << r.err;
  const Result l = run("learn " + quote(set.string()) + " -o " + quote((root_ / "out" / "m.json").string()));
  expect_error(l, "seqsync: error: " + set.string() + ": ", "more than the limit of 1000");
  EXPECT_FALSE(fs::exists(root_ / "out" / "m.json"));

  const fs::path alternating =
      make_set(labelled_rows(2000, [](int i) { return std::string(i % 2 == 0 ? "A" : "B"); }), "alternating");
  const Result a = run("sync-points " + quote(alternating.string()) + " --json");
  EXPECT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(json::parse(a.out).contains("pairs")) << a.out.substr(0, 200);
  (void)start;
}

// Issue 15, finding 6: task.json as a link to /dev/zero read for 18 s and 2.1 GB; a FIFO waited for
// ever. Readers take regular files only, checked on the open file (opened without blocking).
TEST_F(CliTest, ReadersRefuseDevicesAndFifos) {
  const fs::path zero = make_set(kGoodSet, "zero");
  fs::remove(zero / "task.json");
  fs::create_symlink("/dev/zero", zero / "task.json");
  expect_error(run("sync-points " + quote(zero.string())), "seqsync: error: " + (zero / "task.json").string() + ": ",
               "is a character device, expected a regular file");

  const fs::path fifo = make_set(kGoodSet, "fifo");
  fs::remove(fifo / "task.json");
  ASSERT_EQ(::mkfifo((fifo / "task.json").c_str(), 0600), 0);
  const pid_t pid = spawn({"sync-points", fifo.string()}, root_ / "io");
  EXPECT_EQ(wait_exit(pid, 60.0), 2) << "a FIFO must be refused, not waited on";
  EXPECT_NE(read(root_ / "io" / "spawn.err").find((fifo / "task.json").string() + ": is a FIFO"), std::string::npos)
      << read(root_ / "io" / "spawn.err");

  // A demonstration that is a FIFO, and a model that is one.
  const fs::path csv = make_set(kGoodSet, "csvfifo");
  fs::remove(csv / "c.csv");
  ASSERT_EQ(::mkfifo((csv / "c.csv").c_str(), 0600), 0);
  expect_error(run("sync-points " + quote(csv.string())), "seqsync: error: " + (csv / "c.csv").string() + ": ",
               "is a FIFO, expected a regular file");
  const fs::path model = root_ / "model.json";
  ASSERT_EQ(::mkfifo(model.c_str(), 0600), 0);
  expect_error(run("graph " + quote(model.string())), "seqsync: error: " + model.string() + ": ", "is a FIFO");
}

// Issue 15, finding 6: a 50 MB line of commas took 1.15 GB and a 200 MB header ended in
// std::bad_alloc without FILE:LINE. A line with more fields than the format allows is refused
// before it is split: FILE:LINE, and memory of the order of the file.
TEST_F(CliTest, LinesOfCommasAreRefusedWithoutTheirMemory) {
  const fs::path row = make_set(kGoodSet, "row");
  write(row / "c.csv", std::string(kHeader) + "0,0,0,A,A\n" + std::string(50u << 20, ',') + "\n");
  const Result r = run("sync-points " + quote(row.string()));
  expect_error(r, "seqsync: error: " + (row / "c.csv").string() + ":3: ", "expected 5 fields, found 52428801");

  const fs::path header = make_set(kGoodSet, "header");
  write(header / "c.csv", std::string(50u << 20, ',') + "\n0,0,0,A,A\n");
  expect_error(run("sync-points " + quote(header.string())), "seqsync: error: " + (header / "c.csv").string() + ":1: ",
               "52428801 columns, more than t, the task's 2 features and 2 label columns");
  // Both runs above, and every other child of this test: well below the 1.15 GB of before.
  rusage usage{};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 600L * 1024) << "KiB";
}

// Issue 15, finding 8: a set holding ".hidden.csv", "..csv" or "a\b.csv" loaded and learned, but
// segment then refused to write it back. Hidden files are not demonstrations (skipped); other names
// every command could not write back are refused at load, naming the file.
TEST_F(CliTest, HiddenAndUnwritableDemonstrationNames) {
  std::map<std::string, std::string> files = kGoodSet;
  files[".hidden.csv"] = "not a demonstration";
  files["..csv"] = "nor this";
  const fs::path hidden = make_set(files, "hidden");
  const Result s = run("sync-points " + quote(hidden.string()) + " --json");
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out).at("demonstrations"), 3);
  const fs::path out = root_ / "segmented";
  const Result g = run("segment " + quote(hidden.string()) + " -o " + quote(out.string()));
  EXPECT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(listing(out), (std::set<std::string>{"task.json", "a.csv", "b.csv", "c.csv", "goals.json"}));

  for (const std::string bad : {"a\\b.csv", "tab\tname.csv"}) {
    std::map<std::string, std::string> odd = kGoodSet;
    odd[bad] = odd["c.csv"];
    const fs::path dir = make_set(odd, "odd" + std::to_string(bad.size()));
    expect_error(run("learn " + quote(dir.string()) + " -o " + quote((root_ / "out" / "m.json").string())),
                 "seqsync: error: " + (dir / bad).string() + ": ", "invalid demonstration file name");
    EXPECT_FALSE(fs::exists(root_ / "out" / "m.json"));
  }
}

// Issue 15, finding 9: size caps were per option, not on their product: `generate --demos 10000
// --rate 10000` ended in std::bad_alloc after 16 s at 3.8 GB, `teach --demos 10000` was accepted
// (3.8 MB per demo). The memory estimated from the options is checked against --max-memory first.
TEST_F(CliTest, MemoryEstimateRefusesBeforeStarting) {
  const fs::path gen = root_ / "gen";
  const Result g = run("generate " + quote(gen.string()) + " --demos 10000 --rate 10000");
  expect_error(g, "seqsync: error: generate needs about ", "more than the --max-memory of 4.0 GiB");
  EXPECT_NE(g.err.find("lower --demos or --rate, or raise --max-memory"), std::string::npos) << g.err;
  EXPECT_FALSE(fs::exists(gen));
#ifdef SEQSYNC_WITH_SIM
  const Result t = run("teach box -o " + quote(gen.string()) + " --demos 10000");
  expect_error(t, "seqsync: error: teach needs about ", "--max-memory");
  const Result e = run("eval --scene simple --trials 2 --demos 1000 --max-memory 100M");
  expect_error(e, "seqsync: error: eval needs about ", "more than the --max-memory of 100 MiB");
#endif
  // The cap is the user's to set, both ways.
  expect_error(run("generate " + quote(gen.string()) + " --demos 4 --max-memory 1k"),
               "seqsync: error: generate needs about ", "more than the --max-memory of 1.0 KiB");
  expect_error(run("generate " + quote(gen.string()) + " --max-memory lots"), "seqsync: error: ", "--max-memory");
  const Result ok = run("generate " + quote(gen.string()) + " --demos 2 --rate 20 --max-memory 64M");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// Issue 15, finding 10: two `generate` runs into one folder both succeeded every time. Without
// --force exactly one of two concurrent writers wins; the other exits 2 saying the output exists.
TEST_F(CliTest, OfTwoConcurrentGeneratesExactlyOneWins) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const fs::path dir = root_ / ("race" + std::to_string(attempt));
    fs::create_directories(root_ / "io" / "a");
    fs::create_directories(root_ / "io" / "b");
    const pid_t a =
        spawn({"generate", dir.string(), "--demos", "3", "--rate", "20", "--seed", "1"}, root_ / "io" / "a");
    const pid_t b =
        spawn({"generate", dir.string(), "--demos", "3", "--rate", "20", "--seed", "2"}, root_ / "io" / "b");
    const int ca = wait_exit(a, 120.0), cb = wait_exit(b, 120.0);
    EXPECT_EQ(std::min(ca, cb), 0) << attempt;
    EXPECT_EQ(std::max(ca, cb), 2) << attempt << ": " << read(root_ / "io" / "a" / "spawn.err")
                                   << read(root_ / "io" / "b" / "spawn.err");
    const fs::path loser = root_ / "io" / (ca == 0 ? "b" : "a") / "spawn.err";
    EXPECT_NE(read(loser).find(dir.string() + ": output folder exists"), std::string::npos) << read(loser);
    EXPECT_EQ(listing(dir).size(), 4u);
  }
  EXPECT_TRUE(temporaries(root_).empty());
}

// Issue 15, finding 10: SIGINT and SIGTERM left ".NAME.tmp-PID-N" siblings (up to 2.3 GB) that
// nothing removed. An interrupted command removes its temporaries and exits 130 or 143.
TEST_F(CliTest, InterruptedCommandsLeaveNoTemporary) {
  // generate (and teach: the same writer) has a temporary while it writes its CSVs.
  {
    const fs::path out = root_ / "many";
    const pid_t pid = spawn({"generate", out.string(), "--demos", "1000", "--rate", "50"}, root_ / "io");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (temporaries(root_).empty() && std::chrono::steady_clock::now() < end &&
           ::waitpid(pid, nullptr, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (!temporaries(root_).empty()) {
      ::kill(pid, SIGTERM);
      EXPECT_EQ(wait_exit(pid, 120.0), 143) << read(root_ / "io" / "spawn.err");
      EXPECT_TRUE(temporaries(root_).empty());
      EXPECT_FALSE(fs::exists(out));
    } else {
      ADD_FAILURE() << "generate wrote its output before it could be interrupted: " << read(root_ / "io" / "spawn.err");
    }
  }
#ifdef SEQSYNC_WITH_SIM
  // teach interrupted while it simulates its demonstrations: nothing written, nothing left.
  {
    const fs::path out = root_ / "taught";
    const pid_t pid = spawn({"teach", "simple", "-o", out.string(), "--demos", "500"}, root_ / "io");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ::kill(pid, SIGINT);
    EXPECT_EQ(wait_exit(pid, 120.0), 130) << read(root_ / "io" / "spawn.err");
    EXPECT_NE(read(root_ / "io" / "spawn.err").find("seqsync: interrupted"), std::string::npos);
    EXPECT_TRUE(temporaries(root_).empty());
    EXPECT_FALSE(fs::exists(out));
  }
  // demo fills its output folder's temporary sibling from the start.
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = root_ / ("demo" + std::to_string(sig));
    const pid_t pid =
        spawn({"demo", "-o", out.string(), "--scene", "simple", "--demos", "2", "--trials", "50", "--threads", "1"},
              root_ / "io");
    // Interrupted once its temporary exists.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (temporaries(root_).empty() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_FALSE(temporaries(root_).empty()) << read(root_ / "io" / "spawn.err");
    ::kill(pid, sig);
    EXPECT_EQ(wait_exit(pid, 120.0), 128 + sig) << read(root_ / "io" / "spawn.err");
    EXPECT_NE(read(root_ / "io" / "spawn.err").find("seqsync: interrupted"), std::string::npos);
    EXPECT_TRUE(temporaries(root_).empty()) << temporaries(root_).front();
    EXPECT_FALSE(fs::exists(out));
  }
#else
  GTEST_SKIP() << "built without the simulator";
#endif
}

// Issue 15, finding 10: eval interrupted lost the trials it had finished. The first SIGINT lets the
// trial under way end (before its next approach), then prints and writes the finished trials and
// exits 130.
TEST_F(CliTest, InterruptedEvalKeepsTheFinishedTrials) {
#ifdef SEQSYNC_WITH_SIM
  const fs::path out = root_ / "eval";
  const int trials = 200;
  const pid_t pid = spawn({"eval", "--scene", "simple", "--trials", std::to_string(trials), "--demos", "2", "--threads",
                           "1", "--approaches", "sync,implicit", "-o", out.string()},
                          root_ / "io");
  ASSERT_TRUE(wait_for_text(root_ / "io" / "spawn.err", "trial 2/", 300.0)) << read(root_ / "io" / "spawn.err");
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid, 300.0), 130) << read(root_ / "io" / "spawn.err");
  const std::string err = read(root_ / "io" / "spawn.err");
  EXPECT_NE(err.find("trials finished and reported (written to " + out.string() + ")"), std::string::npos) << err;
  ASSERT_TRUE(fs::is_regular_file(out / "results.json")) << err;
  const json j = json::parse(read(out / "results.json"));
  EXPECT_EQ(j.at("interrupted"), true);
  EXPECT_EQ(j.at("trials"), trials);
  const int finished = j.at("finished_trials");
  EXPECT_GE(finished, 2);
  EXPECT_LT(finished, trials);
  EXPECT_EQ(j.at("approaches").at("sync").at("trials"), finished);
  EXPECT_EQ(j.at("approaches").at("implicit").at("trials"), finished);
  EXPECT_EQ(lines(read(out / "trials.csv")).size(), 1u + 2u * static_cast<size_t>(finished));
  EXPECT_NE(read(root_ / "io" / "spawn.out").find("sync"), std::string::npos);  // the table was printed
  EXPECT_TRUE(temporaries(root_).empty());
#else
  GTEST_SKIP() << "built without the simulator";
#endif
}

// Issue 15, finding 10: `learn -o /dev/null --force` renamed the model over the device node (a FIFO
// stands in for it: tests make no device nodes). A stale temporary of a killed learn is removed by
// the next learn of the same model.
TEST_F(CliTest, OutputsReplaceOnlyRegularFilesAndSweepStaleTemporaries) {
  const fs::path set = make_set(kGoodSet);
  const fs::path fifo = root_ / "out" / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_error(run("learn " + quote(set.string()) + " -o " + quote(fifo.string()) + " --force"),
               "seqsync: error: " + fifo.string() + ": ", "is a FIFO: seqsync replaces only regular files");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path stale = root_ / "out" / (".m.json.tmp-" + std::to_string(child) + "-0");
  write(stale, "half a model of a killed learn");
  const Result l = run("learn " + quote(set.string()) + " -o " + quote((root_ / "out" / "m.json").string()));
  EXPECT_EQ(l.code, 0) << l.err;
  EXPECT_FALSE(fs::exists(stale));
}

// A fault that does not parse is refused before anything runs, naming the fault, the problem and
// the forms (issue 15).
TEST_F(CliModelTest, ReproduceAndEvalRefuseABadFault) {
#ifdef SEQSYNC_WITH_SIM
  expect_error(run("reproduce " + quote(model_.string()) + " --scene box --fault block:nobody:1:2 -o " +
                   quote((root_ / "run").string())),
               "seqsync: error: --fault 'block:nobody:1:2': ", "unknown flow 'nobody' (flows: wam, schunk)");
  EXPECT_FALSE(fs::exists(root_ / "run"));
  expect_error(run("eval --scene box --trials 1 --fault shake:1"),
               "seqsync: error: --fault 'shake:1': ", "unknown fault kind 'shake'");
#else
  GTEST_SKIP() << "built without the simulator";
#endif
}

}  // namespace

namespace {

// Issue 16: one mistyped label on one sample ("Lfit" for "Lift") became an MP of its own without a
// word. learn names the file, line and MP of every probable typo; --strict refuses the set.
TEST_F(CliTest, LearnWarnsAboutProbableLabelTyposAndStrictRefusesThem) {
  const std::string a =
      std::string(kHeader) + "0,0,0,A,A\n0.1,0,0,A,A\n0.2,0,0,A,A\n0.3,1,1,B,B\n0.4,1,1,B,B\n0.5,1,1,B,B\n";
  // c.csv line 4 (its third sample): flow l labelled X, once.
  const std::string c = std::string(kHeader) +
                        "0,0,0,A,A\n0.1,0,0,A,A\n0.2,0,0,X,A\n0.3,0,0,A,A\n0.4,1,1,B,B\n0.5,1,1,B,B\n0.6,1,1,B,B\n";
  const fs::path set = make_set({{"task.json", kTask}, {"a.csv", a}, {"b.csv", a}, {"c.csv", c}});
  const fs::path model = root_ / "out" / "typo.json";
  Result r = run("learn " + quote(set.string()) + " -o " + quote(model.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string warning = "seqsync: warning: " + (set / "c.csv").string() +
                              ":4: flow l: MP 'X' lasts at most 1 sample (a real MP lasts at least 3): a label typo?";
  EXPECT_NE(r.err.find(warning + "\n"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err).size(), 2u) << "one warning and the summary line: " << r.err;
  fs::remove(model);
  r = run("learn " + quote(set.string()) + " -o " + quote(model.string()) + " --strict");
  expect_error(r, "seqsync: error: " + (set / "c.csv").string() + ":4: flow l: MP 'X' lasts at most 1 sample",
               "a label typo? (--strict)");
  EXPECT_FALSE(fs::exists(model));

  // An MP of four samples, but in one demonstration of three.
  const std::string rare = std::string(kHeader) + "0,0,0,A,A\n0.1,0,0,A,A\n0.2,0,0,A,A\n0.3,2,2,Z,B\n0.4,2,2,Z,B\n" +
                           "0.5,2,2,Z,B\n0.6,2,2,Z,B\n0.7,1,1,B,B\n0.8,1,1,B,B\n0.9,1,1,B,B\n";
  const fs::path set2 = make_set({{"task.json", kTask}, {"a.csv", a}, {"b.csv", a}, {"c.csv", rare}}, "rare");
  r = run("learn " + quote(set2.string()) + " -o " + quote(model.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find((set2 / "c.csv").string() + ":5: flow l: MP 'Z' occurs in 1 of 3 demonstrations: a label typo?"),
            std::string::npos)
      << r.err;
  // The set without typos learns without a warning.
  const fs::path clean = make_set({{"task.json", kTask}, {"a.csv", a}, {"b.csv", a}}, "clean");
  r = run("learn " + quote(clean.string()) + " -o " + quote((root_ / "out" / "clean.json").string()) + " --strict");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

// Issue 16: replaying a model of another task with the same feature names ran and printed
// decisions. The model's task name is checked against the CSV's task.json; its training range
// is recorded, and leaving it is reported once.
TEST_F(CliTest, ReplayRefusesAnotherTaskAndWarnsOnceOutsideTheTrainingRange) {
  const fs::path set = make_set(kGoodSet);
  const fs::path model = learn(set);
  const json m = json::parse(read(model));
  // Independent of the learner: the smallest and largest value of each column of kGoodSet.
  EXPECT_EQ(m.at("training_range"), json::parse(R"({"min": [0.0, 0.0], "max": [1.0, 1.0]})"));

  std::map<std::string, std::string> other = kGoodSet;
  other["task.json"] = std::regex_replace(std::string(kTask), std::regex("\"tiny\""), "\"other\"");
  const fs::path other_set = make_set(other, "other");
  const std::string replay = "replay " + quote(model.string()) + " " + quote((other_set / "a.csv").string());
  expect_error(run(replay), "seqsync: error: " + (other_set / "a.csv").string() + ": ",
               "the model was learned for the task 'tiny', not 'other' (--allow-task-mismatch runs it all the same)");
  EXPECT_EQ(run(replay + " --allow-task-mismatch").code, 0);

  // Lines 3 and 4 leave [0, 1] by more than a quarter of its width: one warning, at line 3.
  const fs::path far =
      make_set({{"task.json", kTask},
                {"far.csv", std::string(kHeader) + "0,0,0,A,A\n0.1,1.3,0,A,A\n0.2,2,0,B,B\n0.3,1,1,B,B\n"}},
               "far");
  Result r = run("replay " + quote(model.string()) + " " + quote((far / "far.csv").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("seqsync: warning: " + (far / "far.csv").string() +
                       ":3: feature 'l x' = 1.3 is outside the training range [0, 1] by more than 0.25"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  // Within the margin: no warning.
  const fs::path near = make_set(
      {{"task.json", kTask}, {"near.csv", std::string(kHeader) + "0,0,0,A,A\n0.1,1.2,-0.2,A,A\n0.2,1,1,B,B\n"}},
      "near");
  r = run("replay " + quote(model.string()) + " " + quote((near / "near.csv").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

#ifdef SEQSYNC_WITH_SIM
// Issue 16: reproduce exited 0 whatever the outcome, and a model of the kinematic set ran in the
// box scene to a timeout. The task names differ, so it is refused; allowed, the failed run is
// written and the exit code is 3.
TEST_F(CliModelTest, ReproduceOfAnotherTaskIsRefusedAndAFailedRunExitsThree) {
  const fs::path run_dir = root_ / "run";
  const std::string reproduce = "reproduce " + quote(model_.string()) + " --scene box -o " + quote(run_dir.string());
  expect_error(run(reproduce), "seqsync: error: " + model_.string() + ": the box scene: ",
               "learned for the task 'box_picking_kinematic', not 'box_picking'");
  EXPECT_FALSE(fs::exists(run_dir));

  Result r = run(reproduce + " --allow-task-mismatch");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(lines(r.err).back().rfind("seqsync: task failed: reproduce: ", 0), 0u) << r.err;
  const json result = json::parse(read(run_dir / "result.json"));
  EXPECT_EQ(result.at("outcome"), "failure");
  EXPECT_EQ(r.out.rfind("outcome      failure (" + result.at("reason").get<std::string>() + ")", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("run folder   " + run_dir.string()), std::string::npos) << r.out;

  // --json prints result.json's object, times rounded to the microsecond.
  r = run(reproduce + " --allow-task-mismatch --force --json");
  EXPECT_EQ(r.code, 3) << r.err;
  const json printed = json::parse(r.out);
  EXPECT_EQ(printed, json::parse(read(run_dir / "result.json")));
  const double t = printed.at("time").get<double>();
  EXPECT_EQ(t, std::round(t * 1e6) / 1e6);
}

// Issue 16: seqsync view of a reproduction's run folder writes one self-contained page; a bad run
// folder is refused (exit 2, naming the file at fault) and leaves no page behind.
TEST_F(CliTest, ViewWritesAReplayAndRefusesBadRunFolders) {
  const fs::path page = root_ / "out" / "view.html";
  const fs::path missing = root_ / "no-such-run";
  expect_error(run("view " + quote(missing.string()) + " -o " + quote(page.string())),
               "seqsync: error: " + missing.string() + ": ", "not a folder");
  EXPECT_FALSE(fs::exists(page));

  const fs::path demos = root_ / "demos", model = root_ / "sync.json", run_dir = root_ / "run";
  ASSERT_EQ(run("teach simple -o " + quote(demos.string()) + " --demos 2 --poses").code, 0);
  ASSERT_EQ(run("learn " + quote(demos.string()) + " -o " + quote(model.string())).code, 0);
  Result r = run("reproduce " + quote(model.string()) + " --scene simple -o " + quote(run_dir.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read(run_dir / "scene.txt"), "simple\n");
  const std::string qpos = read(run_dir / "qpos.csv");
  // One row per row of activations.csv, and result.json lists the sync events.
  EXPECT_EQ(lines(qpos).size(), lines(read(run_dir / "activations.csv")).size());
  EXPECT_TRUE(json::parse(read(run_dir / "result.json")).at("sync_events").is_array());

  r = run("view " + quote(run_dir.string()) + " -o " + quote(page.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = read(page);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* id : {"view-replay-canvas", "view-replay-play", "view-replay-scrub", "view-replay-speed"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(html.find("const THREE=Object.freeze({"), std::string::npos);  // three.js inlined
  EXPECT_EQ(html.find("<script src"), std::string::npos);                  // nothing to fetch
  // An existing page is kept without --force.
  expect_error(run("view " + quote(run_dir.string()) + " -o " + quote(page.string())),
               "seqsync: error: " + page.string() + ": ", "--force");
  EXPECT_EQ(read(page), html);
  expect_error(run("view " + quote(run_dir.string()) + " -o " + quote(page.string()) + " --force --fps 0"),
               "seqsync: error: ", "frame rate");

  // A qpos.csv of another scene, then none at all.
  const fs::path other = root_ / "out" / "other.html";
  write(run_dir / "scene.txt", "box\n");
  expect_error(run("view " + quote(run_dir.string()) + " -o " + quote(other.string())),
               "seqsync: error: " + (run_dir / "qpos.csv").string() + ":1: ", "not the box scene's joints");
  write(run_dir / "scene.txt", "simple\n");
  write(run_dir / "qpos.csv", qpos.substr(0, qpos.rfind(',')) + "\n");  // the last row a field short
  expect_error(run("view " + quote(run_dir.string()) + " -o " + quote(other.string())),
               "seqsync: error: " + (run_dir / "qpos.csv").string() + ":" + std::to_string(lines(qpos).size()) + ": ",
               "fields");
  fs::remove(run_dir / "qpos.csv");
  expect_error(run("view " + quote(run_dir.string()) + " -o " + quote(other.string())),
               "seqsync: error: " + (run_dir / "qpos.csv").string() + ": ", "missing");
  EXPECT_FALSE(fs::exists(other));

  // A taught demonstration: with --poses its qpos/ and scene.txt replay it; without, it is refused.
  r = run("view " + quote((demos / "demo_01.csv").string()) + " -o " + quote(other.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read(other).find("demonstration demo_01.csv"), std::string::npos);
  const fs::path plain = root_ / "plain";
  ASSERT_EQ(run("teach simple -o " + quote(plain.string()) + " --demos 2").code, 0);
  EXPECT_FALSE(fs::exists(plain / "qpos"));
  expect_error(run("view " + quote((plain / "demo_01.csv").string()) + " -o " + quote((root_ / "p.html").string())),
               "seqsync: error: " + (plain / "scene.txt").string() + ": ", "teach --poses");
  EXPECT_FALSE(fs::exists(root_ / "p.html"));
}

// eval --require-success RATE: exit 3 exactly when the first approach's rate (results.json) is
// below RATE; trials.csv has the start offsets of every flow.
TEST_F(CliTest, EvalRequireSuccessAndTrialStartOffsets) {
  const fs::path out = root_ / "eval";
  // The left arm held still from 0.5 s for 60 s: the sync approach cannot finish in time.
  const std::string eval = "eval --scene simple --trials 2 --demos 2 --approaches sync --threads 1 --seed 4 -o " +
                           quote(out.string()) + " --fault block:left:0.5:60";
  Result r = run(eval + " --require-success 0.5");
  const json results = json::parse(read(out / "results.json"));
  const int successes = results.at("approaches").at("sync").at("successes").get<int>();
  EXPECT_EQ(r.code, successes < 1 ? 3 : 0) << r.err;
  if (r.code == 3) {
    EXPECT_NE(r.err.find("seqsync: task failed: eval: sync succeeded in " + std::to_string(successes) + " of 2 trials"),
              std::string::npos)
        << r.err;
  }
  EXPECT_NE(r.out.find("error cases, summed over the trials"), std::string::npos) << r.out;
  EXPECT_EQ(lines(read(out / "trials.csv")).size(), 3u);
  r = run(eval + " --require-success 0 --force");
  EXPECT_EQ(r.code, 0) << r.err;

  const auto rows = lines(read(out / "trials.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(
      rows[0],
      "trial,approach,outcome,reason,time,early,late,wrong_successor,async_sync_point,stuck,start.left,start.right,"
      "seed");
  for (size_t i = 1; i < rows.size(); ++i) {
    std::vector<std::string> fields;
    std::stringstream row(rows[i]);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    ASSERT_EQ(fields.size(), 13u) << rows[i];
    const double left = std::stod(fields[10]), right = std::stod(fields[11]);
    EXPECT_TRUE(left >= 0.0 && right >= 0.0 && left * right == 0.0) << rows[i];  // one flow starts at 0
  }
  expect_error(run("eval --scene simple --trials 1 --require-success 1.5"), "seqsync: error: --require-success",
               "must be a number from 0 to 1, got '1.5'");
}

// Issue 16: no trial could be re-run or looked at. --keep-runs keeps every trial's model and run
// folder; --rerun runs one trial again from config.json and gives exactly the kept run.
TEST_F(CliTest, EvalKeepsRunsAndRerunsATrialExactly) {
  const fs::path out = root_ / "eval";
  Result r = run("eval --scene simple --trials 2 --demos 2 --approaches sync,local --threads 2 --seed 5 -o " +
                 quote(out.string()) + " --keep-runs");
  ASSERT_EQ(r.code, 0) << r.err;
  const json config = json::parse(read(out / "config.json"));
  EXPECT_EQ(config.at("format"), "seqsync-eval-config");
  EXPECT_EQ(config.at("seed"), 5);
  EXPECT_EQ(config.at("demos"), 2);
  for (const char* trial : {"trial_0000", "trial_0001"})
    for (const char* approach : {"sync", "local"})
      for (const char* file : {"model.json", "result.json", "activations.csv", "features.csv", "activations.svg"})
        EXPECT_TRUE(fs::is_regular_file(out / "runs" / trial / approach / file))
            << trial << "/" << approach << "/" << file;
  const fs::path again = root_ / "again";
  r = run("eval --rerun " + quote(out.string()) + " --trial 1 -o " + quote(again.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* approach : {"sync", "local"}) {
    EXPECT_NE(r.out.find(std::string(" ") + approach), std::string::npos) << r.out;
    // The same demonstrations, model and noise: the very same files.
    for (const char* file : {"model.json", "result.json", "activations.csv"})
      EXPECT_EQ(read(again / approach / file), read(out / "runs" / "trial_0001" / approach / file)) << approach << file;
  }
  EXPECT_EQ(lines(r.out).size(), 2u) << r.out;
  for (const std::string& line : lines(r.out)) EXPECT_NE(line.find("(as recorded)"), std::string::npos) << line;
  r = run("eval --rerun " + quote(out.string()) + " --trial 0 --approaches local -o " +
          quote((root_ / "one").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "one" / "sync"));
  EXPECT_EQ(read(root_ / "one" / "local" / "result.json"), read(out / "runs" / "trial_0000" / "local" / "result.json"));
  expect_error(run("eval --rerun " + quote(out.string()) + " --trial 2 -o " + quote((root_ / "x").string())),
               "seqsync: error: --trial", "has trials 0 to 1, not 2");
  expect_error(run("eval --rerun " + quote(out.string()) + " --trial 0 --approaches implicit -o " +
                   quote((root_ / "x").string())),
               "seqsync: error: --approaches", "did not evaluate 'implicit'");
  expect_error(run("eval --rerun " + quote(root_.string()) + " --trial 0 -o " + quote((root_ / "x").string())),
               "seqsync: error: ", "config.json");
  expect_error(run("eval --scene simple --trials 1 --keep-runs"), "seqsync: error: --keep-runs", "needs -o DIR");
  EXPECT_FALSE(fs::exists(root_ / "x"));
}
#endif

// Issue 16: `generate D -o D` failed with CLI11's "--output: At Most 1 required but received 2";
// the output folder is the last argument or -o, either.
TEST_F(CliTest, OutputFolderIsTheLastArgumentOrDashO) {
  const fs::path a = root_ / "a", b = root_ / "b", c = root_ / "c";
  EXPECT_EQ(run("generate " + quote(a.string()) + " --demos 2 --rate 20").code, 0);
  EXPECT_EQ(run("generate -o " + quote(b.string()) + " --demos 2 --rate 20").code, 0);
  Result r = run("generate " + quote(c.string()) + " -o " + quote(c.string()) + " --demos 2 --rate 20");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const fs::path& d : {a, b, c}) EXPECT_EQ(read(d / "demo_01.csv"), read(a / "demo_01.csv"));
  expect_error(run("generate " + quote((root_ / "d").string()) + " -o " + quote((root_ / "e").string())),
               "seqsync: error: give the output folder once", "differ");
  expect_error(run("generate --demos 2"), "seqsync: error: no output folder", "-o DIR");
  EXPECT_FALSE(fs::exists(root_ / "d"));
  EXPECT_FALSE(fs::exists(root_ / "e"));
  // segment takes it the same way.
  r = run("segment " + quote(a.string()) + " " + quote((root_ / "seg").string()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(root_ / "seg" / "goals.json"));
}

// Issue 16: help showed CLI11's type notation (UINT:UINT, TEXT:{box,simple}) and marked both
// OUT_DIR and -o required. Every command's help is free of it and lists its choices.
TEST_F(CliTest, HelpShowsWhatOptionsTakeWithoutTypeNoise) {
  const Result top = run("--help");
  ASSERT_EQ(top.code, 0);
  std::vector<std::string> commands;
  bool in_list = false;
  for (const std::string& line : lines(top.out)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    if (in_list && line.size() > 2 && line[0] == ' ') commands.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  ASSERT_GE(commands.size(), 10u) << top.out;
  for (const std::string& command : commands) {
    const Result r = run(command + " --help");
    EXPECT_EQ(r.code, 0) << command;
    for (const char* noise : {"UINT", "INT:", "FLOAT", "TEXT:", ":{", "POSITIVE", "Needs:", "Excludes:"})
      EXPECT_EQ(r.out.find(noise), std::string::npos) << command << " --help shows " << noise << ":\n" << r.out;
  }
  const Result generate = run("generate --help");
  EXPECT_NE(generate.out.find("--task box|simple|sawing [box]"), std::string::npos) << generate.out;
  EXPECT_NE(generate.out.find("--demos N [8]"), std::string::npos) << generate.out;
  EXPECT_EQ(generate.out.find("REQUIRED"), std::string::npos) << generate.out;  // OUT_DIR or -o: neither alone
  const Result learn = run("learn --help");
  EXPECT_NE(learn.out.find("--classifier svm|sparse-lr|progress"), std::string::npos) << learn.out;
}

// Issue 16: unknown names list the valid ones and name the option; a start after the run's end
// was accepted.
TEST_F(CliModelTest, UnknownNamesListTheValidOnesAndStartsAreBounded) {
  expect_error(run("graph " + quote(model_.string()) + " --flow schuk"), "seqsync: error: --flow",
               "unknown flow 'schuk' (flows: wam, schunk)");
  expect_error(
      run("replay " + quote(model_.string()) + " " + quote((set_ / "demo_01.csv").string()) + " --start schunk=1e9"),
      "seqsync: error: --start", "flow 'schunk' would start at 1e+09 s, after the end of");
#ifdef SEQSYNC_WITH_SIM
  expect_error(run("eval --scene box --trials 1 --approaches sync,implicitt"), "seqsync: error: --approaches",
               "unknown approach 'implicitt' (approaches: sync, ");
  expect_error(run("reproduce " + quote(model_.string()) + " --scene box -o " + quote((root_ / "r").string()) +
                   " --start schunk=61"),
               "seqsync: error: --start", "after the box scene's time limit (60 s)");
#endif
}

}  // namespace
