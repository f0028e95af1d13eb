// task.json reader and writer: accepted forms, every refused defect (file named, no line except
// for JSON syntax errors), and the writer's round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

// A valid task with `extra` spliced in front of the other members, e.g. "\"version\": 2, ".
std::string task_text(const std::string& extra = "", const std::string& flows = R"([{"name": "L", "controls": ["a"]}])",
                      const std::string& features = R"(["a", "b c"])") {
  return "{" + extra + R"("name": "n", "rate_hz": 10, "features": )" + features + R"(, "flows": )" + flows + "}";
}

std::optional<InputError> parse_error(const std::string& text) {
  try {
    parse_task_json(text, "set/task.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return std::nullopt;
}

TEST(TaskJsonTest, FullTask) {
  const Task task = parse_task_json(R"({"format": "seqsync-demoset", "version": 1, "name": "box picking",
    "rate_hz": 12.5, "features": ["arm x", "arm.y", "hand", "grip"],
    "flows": [{"name": "arm_1", "controls": ["arm.y", "arm x"], "contacts": ["grip"]},
              {"name": "Hand2", "controls": ["hand"]}]})",
                                    "task.json");
  EXPECT_EQ(task.name, "box picking");
  EXPECT_EQ(task.rate_hz, 12.5);
  EXPECT_EQ(task.features, (std::vector<std::string>{"arm x", "arm.y", "hand", "grip"}));
  ASSERT_EQ(task.flows.size(), 2u);
  EXPECT_EQ(task.flows[0].name, "arm_1");
  // Indices into features, in the order listed.
  EXPECT_EQ(task.flows[0].controls, (std::vector<int>{1, 0}));
  EXPECT_EQ(task.flows[0].contacts, (std::vector<int>{3}));
  EXPECT_EQ(task.flows[1].name, "Hand2");
  EXPECT_EQ(task.flows[1].controls, (std::vector<int>{2}));
  EXPECT_TRUE(task.flows[1].contacts.empty());  // contacts are optional
  EXPECT_EQ(task.feature_index("grip"), 3);
  EXPECT_EQ(task.feature_index("nope"), -1);
  EXPECT_EQ(task.flow_index("Hand2"), 1);
  EXPECT_EQ(task.flow_index("hand2"), -1);
}

// A flow's commands (a gripper's open/close) are a subset of its controls, absent unless given,
// and written only when there are some, so task files without them are unchanged.
TEST(TaskJsonTest, CommandsAreOptionalControlsWrittenOnlyWhenPresent) {
  const Task task = parse_task_json(task_text("", R"([{"name": "L", "controls": ["a", "b c"], "commands": ["b c"]},
                                                     {"name": "R", "controls": ["d"]}])",
                                              R"(["a", "b c", "d"])"),
                                    "task.json");
  EXPECT_EQ(task.flows[0].commands, (std::vector<int>{1}));
  EXPECT_TRUE(task.flows[1].commands.empty());
  const nlohmann::json j = nlohmann::json::parse(task_to_json(task));
  EXPECT_EQ(j["flows"][0]["commands"], nlohmann::json::array({"b c"}));
  EXPECT_FALSE(j["flows"][1].contains("commands"));
  EXPECT_EQ(parse_task_json(j.dump(), "task.json").flows[0].commands, task.flows[0].commands);
}

TEST(TaskJsonTest, FormatAndVersionMayBeAbsent) {
  for (const std::string extra : {"", R"("version": 1, )", R"("format": "seqsync-demoset", )"}) {
    const Task task = parse_task_json(task_text(extra), "task.json");
    EXPECT_EQ(task.name, "n") << extra;
    EXPECT_EQ(task.features.size(), 2u) << extra;
  }
}

TEST(TaskJsonTest, WriterRoundTripsAndWritesFormatAndVersion) {
  Task task;
  task.name = "round \"trip\"";
  task.rate_hz = 1.0 / 3.0;
  task.features = {"p q", "r", "s"};
  task.flows = {{"A", {2, 0}, {1}}, {"B", {1}, {}}};
  const std::string text = task_to_json(task);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("format"), "seqsync-demoset");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_TRUE(j.at("version").is_number_integer());
  const Task back = parse_task_json(text, "task.json");
  EXPECT_EQ(back.name, task.name);
  EXPECT_EQ(back.rate_hz, task.rate_hz);  // exactly
  EXPECT_EQ(back.features, task.features);
  ASSERT_EQ(back.flows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.flows[i].name, task.flows[i].name);
    EXPECT_EQ(back.flows[i].controls, task.flows[i].controls);
    EXPECT_EQ(back.flows[i].contacts, task.flows[i].contacts);
  }
}

struct BadTask {
  const char* name;
  std::string text;
  const char* message;
};

class BadTaskTest : public testing::TestWithParam<BadTask> {};

// Semantic errors have no line: the CLI prints "FILE: message".
TEST_P(BadTaskTest, NamesFileWithoutLine) {
  const auto e = parse_error(GetParam().text);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "set/task.json");
  EXPECT_EQ(e->line(), 0);
  EXPECT_NE(e->message().find(GetParam().message), std::string::npos) << e->message();
  EXPECT_EQ(std::string(e->what()), "set/task.json: " + e->message());
}

INSTANTIATE_TEST_SUITE_P(
    Defects, BadTaskTest,
    testing::Values(
        BadTask{"Version2", task_text(R"("format": "seqsync-demoset", "version": 2, )"), "unsupported version 2"},
        BadTask{"Version0", task_text(R"("version": 0, )"), "unsupported version 0"},
        BadTask{"VersionString", task_text(R"("version": "1", )"), "version: expected an integer"},
        BadTask{"WrongFormat", task_text(R"("format": "seqsync-model", "version": 1, )"),
                "format: is 'seqsync-model', expected 'seqsync-demoset'"},
        BadTask{"FormatNotString", task_text(R"("format": 1, )"), "format: expected a string, found a number"},
        BadTask{"ControlsUnknownFeature", task_text("", R"([{"name": "L", "controls": ["a", "zz"]}])"),
                "flows[0].controls[1]: unknown feature 'zz'"},
        BadTask{"ContactsUnknownFeature", task_text("", R"([{"name": "L", "controls": ["a"], "contacts": ["b"]}])"),
                "flows[0].contacts[0]: unknown feature 'b'"},
        BadTask{"CommandNotAControl", task_text("", R"([{"name": "L", "controls": ["a"], "commands": ["b c"]}])"),
                "flows[0].commands[0]: command 'b c' is not one of the flow's controls"},
        BadTask{"CommandUnknownFeature", task_text("", R"([{"name": "L", "controls": ["a"], "commands": ["g"]}])"),
                "flows[0].commands[0]: unknown feature 'g'"},
        BadTask{"ControlsMissing", task_text("", R"([{"name": "L"}])"), "flows[0]: missing \"controls\""},
        BadTask{"ControlsNotArray", task_text("", R"([{"name": "L", "controls": "a"}])"),
                "flows[0].controls: expected an array, found a string"},
        BadTask{"ControlsTwice", task_text("", R"([{"name": "L", "controls": ["a", "a"]}])"),
                "flows[0].controls[1]: feature 'a' is listed twice"},
        BadTask{"FlowNameHyphen", task_text("", R"([{"name": "left-arm", "controls": ["a"]}])"),
                "flows[0].name: invalid flow name 'left-arm'"},
        BadTask{"FlowNameSpace", task_text("", R"([{"name": "left arm", "controls": ["a"]}])"), "invalid flow name"},
        BadTask{"FlowNameEmpty", task_text("", R"([{"name": "", "controls": ["a"]}])"), "invalid flow name"},
        BadTask{"FlowTwice", task_text("", R"([{"name": "L", "controls": ["a"]}, {"name": "L", "controls": ["b c"]}])"),
                "flows[1].name: flow 'L' is listed twice"},
        BadTask{"NoFlows", task_text("", "[]"), "flows: expected a non-empty array of flows"},
        BadTask{"FeatureComma", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "b,c"])"),
                "features[1]: invalid feature name 'b,c'"},
        BadTask{"FeatureQuote", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "b\"c"])"),
                "invalid feature name"},
        BadTask{"FeatureNewline", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "b\nc"])"),
                "invalid feature name"},
        BadTask{"FeatureEmpty", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", ""])"),
                "invalid feature name"},
        BadTask{"FeatureTwice", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "a"])"),
                "features[1]: feature 'a' is listed twice"},
        // 't' and 'label:*' would be ambiguous CSV columns.
        BadTask{"FeatureT", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "t"])"),
                "features[1]: feature name 't' is reserved"},
        BadTask{"FeatureLabel", task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "label:L"])"),
                "reserved"},
        BadTask{"NoFeatures", task_text("", R"([{"name": "L", "controls": []}])", "[]"), "features: must not be empty"},
        BadTask{"NameMissing", R"({"rate_hz": 10, "features": ["a"], "flows": [{"name": "L", "controls": ["a"]}]})",
                "missing \"name\""},
        BadTask{"RateMissing", R"({"name": "n", "features": ["a"], "flows": [{"name": "L", "controls": ["a"]}]})",
                "missing \"rate_hz\""},
        BadTask{"RateString",
                R"({"name": "n", "rate_hz": "10", "features": ["a"], "flows": [{"name": "L", "controls": ["a"]}]})",
                "rate_hz: expected a number, found a string"},
        BadTask{"RateZero",
                R"({"name": "n", "rate_hz": 0, "features": ["a"], "flows": [{"name": "L", "controls": ["a"]}]})",
                "rate_hz: expected a positive number"},
        BadTask{"NotAnObject", "[1, 2]", "expected a JSON object"}),
    [](const testing::TestParamInfo<BadTask>& info) { return std::string(info.param.name); });

TEST(TaskJsonTest, SyntaxErrorNamesLine) {
  const auto e = parse_error("{\n  \"name\": \"n\",\n  \"rate_hz\": 10,\n  oops\n}\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "set/task.json");
  EXPECT_EQ(e->line(), 4);
  EXPECT_NE(e->message().find("invalid JSON"), std::string::npos) << e->message();
  EXPECT_EQ(std::string(e->what()).rfind("set/task.json:4: invalid JSON", 0), 0u) << e->what();
}

TEST(TaskJsonTest, EmptyTextIsASyntaxError) {
  const auto e = parse_error("");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "set/task.json");
  EXPECT_EQ(e->line(), 1);
  EXPECT_NE(e->message().find("invalid JSON"), std::string::npos) << e->message();
}

// Issue 15, finding 5: task.json validation was quadratic in the number of features (100,000
// features: 8 s before any work), and so was a CSV header's. Both are linear now: four times the
// features takes about four times as long (sixteen when quadratic). Best of three runs per size.
TEST(TaskJsonTest, ManyFeaturesAreReadInLinearTime) {
  const auto seconds_for = [](int features) {
    nlohmann::json j = {{"name", "wide"}, {"rate_hz", 10}};
    std::vector<std::string> names;
    for (int i = 0; i < features; ++i) names.push_back("f" + std::to_string(i));
    j["features"] = names;
    j["flows"] = {{{"name", "a"}, {"controls", names}}};
    const std::string text = j.dump();
    std::string csv = "t";
    for (const auto& n : names) csv += "," + n;
    csv += "\n0";
    for (int i = 0; i < features; ++i) csv += ",0";
    csv += "\n";
    double best = 1e9;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      DemoSet set;
      set.task = parse_task_json(text, "task.json");
      const Demonstration demo = parse_demo_csv(csv, "wide.csv", set);
      EXPECT_EQ(demo.F.rows(), features);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
  };
  const double small = seconds_for(10000), large = seconds_for(40000);
  EXPECT_LT(large / small, 9.0) << "10,000 features: " << small << " s, 40,000: " << large << " s";
}

// Issue 15, finding 7: error messages repeated a whole bad value. A JSON file's bad value (or key)
// is quoted with at most 80 bytes, like a CSV field's.
TEST(TaskJsonTest, ErrorsQuoteAtMost80BytesOfABadValue) {
  const std::string huge(1 << 20, 'x');
  for (const std::string& text :
       {task_text("", R"([{"name": "L", "controls": [")" + huge + R"("]}])"),
        task_text("", R"([{"name": "L", "controls": ["a"]}])", R"(["a", "bad,)" + huge + R"("])"),
        task_text("", R"([{"name": ")" + huge + R"(-", "controls": ["a"]}])")}) {
    const auto e = parse_error(text);
    ASSERT_TRUE(e.has_value());
    EXPECT_LT(std::string(e->what()).size(), 400u) << std::string(e->what()).substr(0, 400);
    if (std::string(e->what()).find("bytes)") == std::string::npos &&
        std::string(e->what()).find("...") == std::string::npos)
      ADD_FAILURE() << "not cut: " << std::string(e->what()).substr(0, 400);
  }
}

}  // namespace
}  // namespace seqsync

// A number literal beyond double range is bad input (not an internal error), naming the file.
TEST(TaskJsonOverflow, NumberOverflowIsAnInputError) {
  try {
    seqsync::parse_task_json(
        R"({"name":"t","rate_hz":1e400,"features":["a"],"flows":[{"name":"f1","controls":["a"]}]})", "task.json");
    FAIL() << "accepted";
  } catch (const seqsync::InputError& e) {
    EXPECT_EQ(e.file(), "task.json");
    EXPECT_NE(e.message().find("invalid JSON"), std::string::npos) << e.message();
  }
}
