// The per-flow option values of the CLI: hand-checked parses and the messages users get.
#include "seqsync/data/option_text.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

Task two_flows() {
  Task task;
  task.features = {"wam.x", "schunk.x"};
  task.flows = {FlowSpec{"wam", {0}, {}}, FlowSpec{"schunk", {1}, {}}};
  return task;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::vector<double> parse_start_offsets(const std::vector<std::string>& entries, const Task& task) {
  return seqsync::parse_start_offsets(entries, task, 60.0, "the time limit");
}

TEST(OptionText, StartOffsets) {
  const Task task = two_flows();
  EXPECT_EQ(parse_start_offsets({"schunk=1.5"}, task), (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(parse_start_offsets({}, task), (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(parse_start_offsets({"schunk=60"}, task), (std::vector<double>{0.0, 60.0}));
  // A flow that would start after the run ends never runs (issue: --start schunk=1e9 was accepted).
  EXPECT_EQ(error_of([&] { parse_start_offsets({"schunk=1e9"}, task); }),
            "--start: flow 'schunk' would start at 1e+09 s, after the time limit (60 s): it would never run");
  EXPECT_EQ(error_of([&] {
              check_start_offsets({0.0, -1.0}, task, 1e300, "", "start_times");
            }),
            "start_times: flow 'schunk': '-1' is not a non-negative number of seconds");
  EXPECT_EQ(error_of([&] { check_start_offsets({0.0}, task, 60.0, "", "start_times"); }),
            "start_times: 1 start offset for 2 flows (wam, schunk)");
  EXPECT_EQ(error_of([&] { parse_start_offsets({"schuk=0.5"}, task); }),
            "--start: unknown flow 'schuk' (flows: wam, schunk)");
  EXPECT_EQ(error_of([&] { parse_start_offsets({"wam=1", "wam=2"}, task); }), "--start: flow 'wam' given twice");
  EXPECT_EQ(error_of([&] { parse_start_offsets({"wam"}, task); }), "--start: 'wam' is not FLOW=SECONDS");
  for (const char* bad : {"wam=-1", "wam=inf", "wam=nan", "wam=", "wam=1s"})
    EXPECT_NE(error_of([&] { parse_start_offsets({bad}, task); }).find("is not a non-negative number of seconds"),
              std::string::npos)
        << bad;
}

TEST(OptionText, NumMps) {
  const Task task = two_flows();
  EXPECT_EQ(parse_num_mps({"wam=4", "schunk=100"}, task), (std::map<std::string, int>{{"wam", 4}, {"schunk", 100}}));
  EXPECT_EQ(error_of([&] { parse_num_mps({"wam=0"}, task); }), "--num-mps: '0' is not a number of MPs in [1, 100]");
  EXPECT_EQ(error_of([&] { parse_num_mps({"x=2"}, task); }), "--num-mps: unknown flow 'x' (flows: wam, schunk)");
}

TEST(OptionText, Lists) {
  EXPECT_EQ(split_list("sync,implicit,,local,"), (std::vector<std::string>{"sync", "implicit", "local"}));
  EXPECT_TRUE(split_list("").empty());
  EXPECT_TRUE(split_list(",,").empty());
  EXPECT_EQ(flow_list(two_flows()), "wam, schunk");
}

}  // namespace
}  // namespace seqsync
