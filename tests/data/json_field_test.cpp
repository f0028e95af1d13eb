// The JSON field reader: every error names the file and the field path.
#include "seqsync/data/json_field.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const nlohmann::json kDoc = nlohmann::json::parse(R"({
  "format": "seqsync-x", "version": 1,
  "flows": [{"name": "wam", "nodes": [{"gamma": 0.5}, {"gamma": -1}]}, {"name": ""}],
  "goal": [1, 2], "wait": [2, 1], "count": 3.5, "big": 18446744073709551615
})");

TEST(JsonField, NamesTheFileAndTheFieldPath) {
  const JsonField doc(kDoc, "m.json");
  EXPECT_EQ(doc["flows"].items()[0]["nodes"].items()[1]["gamma"].path(), "flows[0].nodes[1].gamma");
  EXPECT_EQ(error_of([&] { doc["flows"].items()[0]["nodes"].items()[1]["gamma"].positive(); }),
            "m.json: flows[0].nodes[1].gamma: expected a positive number");
  EXPECT_EQ(error_of([&] { doc["flows"].items()[1]["name"].name(); }),
            "m.json: flows[1].name: expected a non-empty name");
  EXPECT_EQ(error_of([&] { doc["flows"].items()[1]["nodes"]; }), "m.json: flows[1]: missing \"nodes\"");
  EXPECT_EQ(error_of([&] { doc["goal"].vector3(); }), "m.json: goal: expected 3 finite numbers [x, y, z]");
  EXPECT_EQ(error_of([&] { doc["wait"].interval(0, 10); }),
            "m.json: wait: expected an interval [lo, hi] with lo <= hi");
  EXPECT_EQ(error_of([&] { doc["count"].integer(0, 10); }), "m.json: count: expected an integer, found a number");
  EXPECT_EQ(error_of([&] { doc["big"].integer(0, 10); }), "m.json: big: expected an integer in [0, 10]");
  EXPECT_EQ(error_of([&] { doc["format"].number(); }), "m.json: format: expected a number, found a string");
  EXPECT_EQ(error_of([&] { doc.check_format("seqsync-y"); }), "m.json: format: is 'seqsync-x', expected 'seqsync-y'");
  EXPECT_EQ(error_of([&] { doc.check_format("seqsync-x"); }), "");
}

TEST(JsonField, RefusesUnknownMembersAndReadsDefaults) {
  const JsonField doc(kDoc, "m.json");
  const std::string e = error_of([&] { doc["flows"].items()[0].allow_only({"name"}); });
  EXPECT_EQ(e, "m.json: flows[0].nodes: unknown field (expected one of: name)");
  EXPECT_EQ(doc.number_or("absent", 4.0), 4.0);
  EXPECT_EQ(doc.string_or("format", ""), "seqsync-x");
  EXPECT_FALSE(doc.find("absent").has_value());
  EXPECT_EQ(doc["wait"].items().size(), 2u);
}

// members(): every member with its path, whatever its name (a NUL inside one too).
TEST(JsonField, MembersNameTheirPath) {
  const nlohmann::json j = nlohmann::json::parse(R"({"flows": {"a": 1, "a\u0000b": "x"}})");
  const JsonField doc(j, "g.json");
  const auto members = doc["flows"].members();
  ASSERT_EQ(members.size(), 2u);
  EXPECT_EQ(members[0].first, "a");
  EXPECT_EQ(members[1].first, std::string("a\0b", 3));
  EXPECT_EQ(members[1].second.value(), "x");
  EXPECT_EQ(error_of([&] { members[0].second.string(); }), "g.json: flows.a: expected a string, found a number");
  EXPECT_EQ(error_of([&] { doc["flows"]["a"].members(); }), "g.json: flows.a: expected an object, found a number");
}

// check_format(expected, false): each of "format" and "version" checked only when present.
TEST(JsonField, OptionalFormatAndVersion) {
  const nlohmann::json none = nlohmann::json::object();
  EXPECT_EQ(error_of([&] { JsonField(none, "t.json").check_format("x", false); }), "");
  EXPECT_EQ(error_of([&] { JsonField(none, "t.json").check_format("x"); }), "t.json: missing \"format\"");
  const nlohmann::json v2 = {{"version", 2}};
  EXPECT_EQ(error_of([&] { JsonField(v2, "t.json").check_format("x", false); }),
            "t.json: version: unsupported version 2 (this seqsync reads version 1)");
  const nlohmann::json vs = {{"version", "1"}};
  EXPECT_EQ(error_of([&] { JsonField(vs, "t.json").check_format("x", false); }),
            "t.json: version: expected an integer");
}

}  // namespace
}  // namespace seqsync
