// Demonstration CSV reader: every defect named by file and line, and the accepted variants
// (column order, CRLF, a final empty line, labels interned in order of first appearance).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {
namespace {

using namespace std::string_literals;

// Two flows, one feature each; "b c" checks that names with spaces work.
DemoSet make_set() {
  DemoSet set;
  set.task.name = "csv";
  set.task.rate_hz = 10.0;
  set.task.features = {"a", "b c"};
  set.task.flows = {{"L", {0}, {}}, {"R", {1}, {}}};
  return set;
}

constexpr const char* kHeader = "t,a,b c,label:L,label:R\n";

// The InputError parsing `text` throws, or nullopt (with a test failure) when it does not throw.
std::optional<InputError> parse_error(const std::string& text) {
  DemoSet set = make_set();
  try {
    parse_demo_csv(text, "dir/d.csv", set);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return std::nullopt;
}

struct BadCsv {
  const char* name;
  std::string text;
  int line;
  const char* message;  // a key part of message()
};

class BadCsvTest : public testing::TestWithParam<BadCsv> {};

TEST_P(BadCsvTest, NamesFileLineAndDefect) {
  const BadCsv& c = GetParam();
  const auto e = parse_error(c.text);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "dir/d.csv");
  EXPECT_EQ(e->line(), c.line) << e->what();
  EXPECT_NE(e->message().find(c.message), std::string::npos) << e->message();
  // what() is the CLI's "FILE:LINE: message".
  const std::string where = c.line > 0 ? "dir/d.csv:" + std::to_string(c.line) + ": " : "dir/d.csv: ";
  EXPECT_EQ(std::string(e->what()), where + e->message());
}

const std::string H = kHeader;

INSTANTIATE_TEST_SUITE_P(
    Defects, BadCsvTest,
    testing::Values(BadCsv{"MissingFeature", "t,a,label:L,label:R\n0,1,X,Y\n", 1, "missing column 'b c'"},
                    BadCsv{"UnknownColumn", "t,a,b c,zz\n0,1,2,3\n", 1, "unknown column 'zz'"},
                    BadCsv{"UnknownLabelFlow", "t,a,b c,label:L,label:Q\n0,1,2,X,Y\n", 1, "unknown column 'label:Q'"},
                    BadCsv{"DuplicateFeature", "t,a,b c,a\n0,1,2,3\n", 1, "duplicate column 'a'"},
                    BadCsv{"DuplicateT", "t,a,b c,t\n0,1,2,3\n", 1, "duplicate column 't'"},
                    BadCsv{"DuplicateLabel", "t,a,b c,label:L,label:L\n0,1,2,X,Y\n", 1, "duplicate column 'label:L'"},
                    BadCsv{"FirstColumnNotT", "a,t,b c\n1,0,2\n", 1, "first column must be 't'"},
                    // Feature names are case-sensitive and not trimmed.
                    BadCsv{"FeatureNameTrimmed", "t,a,bc\n0,1,2\n", 1, "unknown column 'bc'"},
                    BadCsv{"LabelsForSomeFlows", "t,a,b c,label:R\n0,1,2,Y\n", 1,
                           "labels for some flows but not others: missing column 'label:L'"},
                    BadCsv{"TooFewFields", H + "0,1,2,X,Y\n0.1,1,2,X\n", 3, "expected 5 fields, found 4"},
                    BadCsv{"TooManyFields", H + "0,1,2,X,Y,Z\n", 2, "expected 5 fields, found 6"},
                    BadCsv{"UnlabelledTooFew", "t,a,b c\n0,1,2\n0.1,1\n", 3, "expected 3 fields, found 2"},
                    BadCsv{"NaN", H + "0,nan,2,X,Y\n", 2, "column 'a': 'nan' is not a finite number"},
                    BadCsv{"Inf", H + "0,1,inf,X,Y\n", 2, "column 'b c': 'inf' is not a finite number"},
                    BadCsv{"NegInf", H + "0,-inf,2,X,Y\n", 2, "column 'a': '-inf' is not a finite number"},
                    BadCsv{"Overflow", H + "0,1e999,2,X,Y\n", 2, "column 'a': '1e999' is not a finite number"},
                    BadCsv{"Text", H + "0,1,two,X,Y\n", 2, "column 'b c': 'two' is not a finite number"},
                    BadCsv{"EmptyValue", H + "0,,2,X,Y\n", 2, "column 'a': '' is not a finite number"},
                    BadCsv{"LeadingSpace", H + "0, 1,2,X,Y\n", 2, "column 'a': ' 1' is not a finite number"},
                    BadCsv{"TrailingSpace", H + "0,1 ,2,X,Y\n", 2, "column 'a': '1 ' is not a finite number"},
                    BadCsv{"TrailingGarbage", H + "0,1.5x,2,X,Y\n", 2, "column 'a': '1.5x' is not a finite number"},
                    BadCsv{"TimeNaN", H + "0,1,2,X,Y\nnan,1,2,X,Y\n", 3, "column 't': 'nan' is not a finite number"},
                    BadCsv{"TimeEmpty", H + ",1,2,X,Y\n", 2, "column 't': '' is not a finite number"},
                    BadCsv{"TimeRepeated", H + "0,1,2,X,Y\n0.1,1,2,X,Y\n0.1,1,2,X,Y\n", 4,
                           "t is not strictly increasing"},
                    BadCsv{"TimeDecreasing", H + "0.2,1,2,X,Y\n0.1,1,2,X,Y\n", 3, "t is not strictly increasing"},
                    BadCsv{"EmptyLabel", H + "0,1,2,,Y\n", 2, "empty label for flow 'L'"},
                    BadCsv{"EmptyLastLabel", H + "0,1,2,X,Y\n0.1,1,2,X,\n", 3, "empty label for flow 'R'"},
                    BadCsv{"InvalidLabel", H + "0,1,2,X Y,Y\n", 2, "label 'X Y' for flow 'L' is not a valid MP name"},
                    BadCsv{"EmptyLineInside", H + "0,1,2,X,Y\n\n0.1,1,2,X,Y\n", 3, "empty line"},
                    // Only one final empty line is allowed.
                    BadCsv{"TwoFinalEmptyLines", H + "0,1,2,X,Y\n\n\n", 3, "empty line"},
                    BadCsv{"EmptyFile", "", 1, "empty file"}, BadCsv{"HeaderOnly", H, 2, "no samples"},
                    BadCsv{"CrlfLineNumbers", "t,a,b c\r\n0,1,2\r\n0.1,1\r\n", 3, "expected 3 fields, found 2"},
                    BadCsv{"NulByte", H + "0,1,2,X,Y\n0.1,1\0,2,X,Y\n"s, 0, "NUL"}),
    [](const testing::TestParamInfo<BadCsv>& info) { return std::string(info.param.name); });

TEST(CsvTest, ColumnsInAnyOrderMapToTaskOrder) {
  DemoSet set = make_set();
  const Demonstration d = parse_demo_csv("t,b c,a,label:R,label:L\n0,20,10,r0,l0\n0.5,21,11,r1,l0\n", "d.csv", set);
  ASSERT_EQ(d.num_samples(), 2);
  ASSERT_EQ(d.F.rows(), 2);
  EXPECT_EQ(d.t[0], 0.0);
  EXPECT_EQ(d.t[1], 0.5);
  // Row 0 is feature "a", row 1 is "b c", whatever the column order.
  EXPECT_EQ(d.F(0, 0), 10.0);
  EXPECT_EQ(d.F(0, 1), 11.0);
  EXPECT_EQ(d.F(1, 0), 20.0);
  EXPECT_EQ(d.F(1, 1), 21.0);
  ASSERT_TRUE(d.labelled());
  ASSERT_EQ(set.mp_names.size(), 2u);
  EXPECT_EQ(set.mp_names[0], (std::vector<std::string>{"l0"}));
  EXPECT_EQ(set.mp_names[1], (std::vector<std::string>{"r0", "r1"}));
  EXPECT_EQ(d.labels[0], (std::vector<int>{0, 0}));
  EXPECT_EQ(d.labels[1], (std::vector<int>{0, 1}));
}

// Feature names must be UTF-8 (they go into task.json and model files). Hand-checked byte sequences
// from RFC 3629 and the Unicode standard's table 3-7.
TEST(CsvTest, FeatureNamesMustBeUtf8) {
  EXPECT_TRUE(valid_utf8("hand x"));
  EXPECT_TRUE(
      valid_utf8("Kn\xc3\xb6"
                 "chel"));                       // o with diaeresis
  EXPECT_TRUE(valid_utf8("\xe2\x82\xac"));       // euro sign
  EXPECT_TRUE(valid_utf8("\xf0\x9f\xa4\x96"));   // U+1F916, four bytes
  EXPECT_TRUE(valid_utf8("\xf4\x8f\xbf\xbf"));   // U+10FFFF, the last code point
  EXPECT_FALSE(valid_utf8("Box\xe9"));           // Latin-1
  EXPECT_FALSE(valid_utf8("\xc0\x80"));          // overlong NUL
  EXPECT_FALSE(valid_utf8("\xe0\x80\xaf"));      // overlong '/'
  EXPECT_FALSE(valid_utf8("\xed\xa0\x80"));      // a surrogate, U+D800
  EXPECT_FALSE(valid_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(valid_utf8("\xe2\x82"));          // truncated
  EXPECT_FALSE(valid_utf8("\x80"));              // a lone continuation byte
  EXPECT_FALSE(valid_feature_name("Box\xe9.x"));
  EXPECT_TRUE(
      valid_feature_name("Kn\xc3\xb6"
                         "chel.x"));
}

// Issue 15, finding 7: a bad 50 MB field gave a 50 MB error line. Messages quote 80 bytes of it.
TEST(CsvTest, ErrorsQuoteAtMost80BytesOfABadValue) {
  DemoSet set;
  set.task = parse_task_json(
      R"({"name": "n", "rate_hz": 10, "features": ["a"], "flows": [{"name": "L", "controls": ["a"]}]})", "task.json");
  const std::string huge(5'000'000, 'x');
  try {
    parse_demo_csv("t,a\n0," + huge + "\n", "d.csv", set);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "d.csv:2: column 'a': '" + std::string(80, 'x') + "...' (5000000 bytes) is not a finite number");
  }
  EXPECT_EQ(quoted_value("short"), "'short'");
  EXPECT_EQ(quoted_value(std::string(80, 'y')), "'" + std::string(80, 'y') + "'");
}

TEST(CsvTest, CrlfLineEndings) {
  DemoSet set = make_set();
  const Demonstration d = parse_demo_csv("t,a,b c,label:L,label:R\r\n0,1,2,X,Y\r\n0.1,3,4,X,Z\r\n", "d.csv", set);
  ASSERT_EQ(d.num_samples(), 2);
  EXPECT_EQ(d.t[1], 0.1);
  EXPECT_EQ(d.F(1, 1), 4.0);
  // The '\r' belongs to the line ending, not to the last label.
  EXPECT_EQ(set.mp_names[1], (std::vector<std::string>{"Y", "Z"}));
}

TEST(CsvTest, FinalEmptyLineAllowed) {
  for (const std::string& text :
       {H + "0,1,2,X,Y\n0.1,1,2,X,Y\n\n", std::string("t,a,b c\r\n0,1,2\r\n0.1,1,2\r\n\r\n")}) {
    DemoSet set = make_set();
    const Demonstration d = parse_demo_csv(text, "d.csv", set);
    EXPECT_EQ(d.num_samples(), 2) << text;
  }
}

TEST(CsvTest, UnlabelledFile) {
  DemoSet set = make_set();
  const Demonstration d = parse_demo_csv("t,a,b c\n0,1,2\n", "d.csv", set);
  EXPECT_FALSE(d.labelled());
  EXPECT_TRUE(d.labels.empty());
  ASSERT_EQ(set.mp_names.size(), 2u);
  EXPECT_TRUE(set.mp_names[0].empty());
  EXPECT_TRUE(set.mp_names[1].empty());
}

TEST(CsvTest, NumbersParseExactly) {
  DemoSet set = make_set();
  const Demonstration d =
      parse_demo_csv("t,a,b c\n-1.5,0.1,1e-3\n0,-0,+4\n2.5e1,4.9406564584124654e-324,1e100\n", "d.csv", set);
  ASSERT_EQ(d.num_samples(), 3);
  EXPECT_EQ(d.t[0], -1.5);
  EXPECT_EQ(d.t[2], 25.0);
  EXPECT_EQ(d.F(0, 0), 0.1);  // correctly rounded, bit for bit
  EXPECT_EQ(d.F(1, 0), 1e-3);
  EXPECT_EQ(d.F(0, 1), 0.0);
  EXPECT_TRUE(std::signbit(d.F(0, 1)));
  EXPECT_EQ(d.F(1, 1), 4.0);
  EXPECT_EQ(d.F(0, 2), 4.9406564584124654e-324);  // subnormal: finite
  EXPECT_EQ(d.F(1, 2), 1e100);                    // the largest magnitude a demonstration may hold (kMaxValueMagnitude)
  // The number reader itself is exact up to the largest double; the CSV reader refuses it.
  double v = 0.0;
  EXPECT_TRUE(parse_decimal("1.7976931348623157e308", v));
  EXPECT_EQ(v, 1.7976931348623157e308);
  EXPECT_EQ(value_range_problem(v).rfind("is out of range", 0), 0u);
  EXPECT_EQ(value_range_problem(-1e100), "");
}

TEST(CsvTest, LabelsInternedInOrderOfFirstAppearanceAcrossFiles) {
  DemoSet set = make_set();
  const Demonstration d1 = parse_demo_csv(H + "0,0,0,Reach,Wait\n1,0,0,Grasp,Wait\n", "d1.csv", set);
  const Demonstration d2 = parse_demo_csv(H + "0,0,0,Lift,Hold\n1,0,0,Reach,Wait\n", "d2.csv", set);
  EXPECT_EQ(set.mp_names[0], (std::vector<std::string>{"Reach", "Grasp", "Lift"}));
  EXPECT_EQ(set.mp_names[1], (std::vector<std::string>{"Wait", "Hold"}));
  EXPECT_EQ(d1.labels[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(d2.labels[0], (std::vector<int>{2, 0}));
  EXPECT_EQ(d2.labels[1], (std::vector<int>{1, 0}));
}

TEST(CsvTest, MpNamesMayHoldDigitsUnderscoresAndHyphens) {
  DemoSet set = make_set();
  const Demonstration d = parse_demo_csv(H + "0,0,0,move-left_2,Y\n", "d.csv", set);
  EXPECT_EQ(set.mp_names[0], (std::vector<std::string>{"move-left_2"}));
  EXPECT_EQ(d.labels[0], (std::vector<int>{0}));
}

}  // namespace
}  // namespace seqsync
