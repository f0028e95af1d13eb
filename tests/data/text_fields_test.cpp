// The strict decimal reader (parse_decimal and its fast path read_decimal_prefix) against an
// independent reference: strtod on a NUL-terminated copy, with the rules parse_decimal has always
// had (no leading space, no hexadecimal, finite only). Hand-picked edge cases, then seeded
// generated strings, valid and not, compared for acceptance and value bit for bit.
#include "seqsync/data/text_fields.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace seqsync {
namespace {

// The language parse_decimal accepted when it was strtod alone (before issue 17).
bool reference_decimal(const std::string& field, double& value) {
  if (field.empty() || std::isspace(static_cast<unsigned char>(field[0])) != 0) return false;
  if (field.find_first_of("xX") != std::string::npos) return false;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(value);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// parse_decimal agrees with the reference on `s`; whenever the fast path reads a prefix, the
// reference accepts that prefix with the same value.
void expect_agrees(const std::string& s) {
  double expected = 0.0, got = 0.0;
  const bool want = reference_decimal(s, expected);
  ASSERT_EQ(parse_decimal(s, got), want) << "'" << s << "'";
  if (want) {
    ASSERT_TRUE(same_bits(got, expected)) << "'" << s << "': " << got << " vs " << expected;
  }
  double prefix_value = 0.0;
  const char* end = read_decimal_prefix(s.data(), s.data() + s.size(), prefix_value);
  if (end != nullptr) {
    const std::string prefix(s.data(), end);
    double reference = 0.0;
    ASSERT_TRUE(reference_decimal(prefix, reference)) << "fast path read '" << prefix << "' of '" << s << "'";
    ASSERT_TRUE(same_bits(prefix_value, reference)) << "'" << prefix << "'";
  }
}

TEST(TextFieldsTest, DecimalEdgeCasesMatchStrtod) {
  const std::vector<std::string> cases = {"",
                                          "+",
                                          "-",
                                          ".",
                                          "+.",
                                          "-.",
                                          "e",
                                          "e5",
                                          "1.",
                                          ".5",
                                          "+.5",
                                          "-.5",
                                          "+1",
                                          "+-1",
                                          "-+1",
                                          "++1",
                                          "--1",
                                          "1e",
                                          "1e+",
                                          "1e-",
                                          "1e+5",
                                          "1E5",
                                          "1e05",
                                          "1.5e-3",
                                          "-0",
                                          "+0",
                                          "0e0",
                                          "00001",
                                          "0.000",
                                          "1_000",
                                          "1,5",
                                          "1 ",
                                          " 1",
                                          "\t1",
                                          "\n1",
                                          "1\r",
                                          "0x10",
                                          "0X1p3",
                                          "1x",
                                          "inf",
                                          "-inf",
                                          "+inf",
                                          "INF",
                                          "infinity",
                                          "nan",
                                          "-nan",
                                          "NAN",
                                          "nan(123)",
                                          "1e308",
                                          "1e309",
                                          "-1e309",
                                          "1e999",
                                          "1e-400",
                                          "-1e-400",
                                          "1e-320",
                                          "4.9406564584124654e-324",
                                          "2.4703282292062328e-324",
                                          "2.4703282292062327e-324",
                                          "2.2250738585072014e-308",
                                          "1.7976931348623157e308",
                                          "1.7976931348623158e308",
                                          "1.7976931348623159e308",
                                          "0.1",
                                          "0.30000000000000004",
                                          "9007199254740993",
                                          "123456789012345678901234567890",
                                          "1e100",
                                          "-1e100",
                                          "1.0000000000000000000000000000001",
                                          std::string(200, '9'),
                                          "0." + std::string(150, '0') + "1",
                                          "1" + std::string(400, '0'),
                                          std::string(127, '1'),
                                          std::string(128, '1'),
                                          "1e" + std::string(100, '0') + "1"};
  for (const std::string& s : cases) expect_agrees(s);
  double v = 0.0;
  EXPECT_FALSE(parse_decimal("1e309", v));  // overflow is not finite
  EXPECT_TRUE(parse_decimal("1e-400", v));  // underflow reads as zero, as strtod gives it
  EXPECT_EQ(v, 0.0);
  EXPECT_TRUE(parse_decimal("+.5", v));
  EXPECT_EQ(v, 0.5);
  EXPECT_FALSE(parse_decimal("+-1", v));
}

// Random strings over the characters numbers are made of, and of what is near them.
TEST(TextFieldsTest, GeneratedStringsMatchStrtod) {
  std::mt19937_64 rng(17);
  const std::string alphabet = "0123456789.eE+-xXinfaINFA \t";
  for (int trial = 0; trial < 200000; ++trial) {
    const size_t n = rng() % 13;
    std::string s;
    for (size_t i = 0; i < n; ++i) s += alphabet[rng() % alphabet.size()];
    expect_agrees(s);
    if (HasFatalFailure()) return;
  }
}

// Well-formed decimal spellings: sign, digits, point, digits, exponent, with lengths and
// exponents around the limits of double (overflow, subnormals, underflow).
TEST(TextFieldsTest, GeneratedDecimalsMatchStrtod) {
  std::mt19937_64 rng(1717);
  auto digits = [&](size_t max) {
    std::string d;
    const size_t n = rng() % (max + 1);
    for (size_t i = 0; i < n; ++i) d += static_cast<char>('0' + rng() % 10);
    return d;
  };
  const char* signs[] = {"", "", "-", "+"};
  for (int trial = 0; trial < 200000; ++trial) {
    std::string s = signs[rng() % 4];
    s += digits(rng() % 8 == 0 ? 40 : 6);
    if (rng() % 3 != 0) s += "." + digits(rng() % 8 == 0 ? 40 : 17);
    if (rng() % 2 == 0) {
      s += (rng() % 2 != 0) ? "e" : "E";
      s += signs[rng() % 4];
      const int exponent = static_cast<int>(rng() % 420);
      s += std::to_string(rng() % 4 == 0 ? exponent : exponent % 30);
    }
    expect_agrees(s);
    if (HasFatalFailure()) return;
  }
}

// What seqsync writes (number_text, the shortest round trip) and what other tools write (%.17g,
// %g, fixed) of random doubles of every magnitude: read back bit for bit, by the fast path.
TEST(TextFieldsTest, WrittenNumbersReadBackByTheFastPath) {
  std::mt19937_64 rng(99);
  int checked = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const std::uint64_t bits = rng();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    char buf[64];
    for (const std::string& s : {number_text(x), (std::snprintf(buf, sizeof buf, "%.17g", x), std::string(buf)),
                                 (std::snprintf(buf, sizeof buf, "%g", x), std::string(buf))}) {
      expect_agrees(s);
      double fast = 0.0, reference = 0.0;
      const char* end = read_decimal_prefix(s.data(), s.data() + s.size(), fast);
      // Every spelling of a normal number goes the fast way (libc++'s fallback copies at most 63 bytes).
      if (reference_decimal(s, reference) && std::fpclassify(reference) == FP_NORMAL) {
        ASSERT_EQ(end, s.data() + s.size()) << s;
      }
    }
    double back = 0.0;
    ASSERT_TRUE(parse_decimal(number_text(x), back));
    ASSERT_TRUE(same_bits(back, x)) << number_text(x);
    std::snprintf(buf, sizeof buf, "%.6f", std::fmod(x, 1e6));
    expect_agrees(buf);
    ++checked;
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(checked, 90000);
}

// The fast path reads a number where a CSV field ends (a comma, a line end) and stops there.
TEST(TextFieldsTest, PrefixStopsAtTheFieldEnd) {
  for (const std::string& s : {std::string("0.25,1"), std::string("0.25\n"), std::string("0.25\r\n")}) {
    double v = 0.0;
    const char* end = read_decimal_prefix(s.data(), s.data() + s.size(), v);
    ASSERT_NE(end, nullptr) << s;
    EXPECT_EQ(end - s.data(), 4) << s;
    EXPECT_EQ(v, 0.25);
  }
  // The end of the buffer is respected: "12" of "123".
  const std::string s = "123";
  double v = 0.0;
  EXPECT_EQ(read_decimal_prefix(s.data(), s.data() + 2, v), s.data() + 2);
  EXPECT_EQ(v, 12.0);
  EXPECT_EQ(read_decimal_prefix(s.data(), s.data(), v), nullptr);
}

}  // namespace
}  // namespace seqsync
