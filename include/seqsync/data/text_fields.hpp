// The pieces every text reader of seqsync shares (demonstration CSVs, Qualisys TSVs): numbered
// lines, fields split on a separator, and strict decimal numbers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace seqsync {

// The most fields a line of a CSV or TSV may hold where the format does not fix the count (a header
// line): docs/formats.md, "Limits".
inline constexpr size_t kMaxLineFields = 1000000;
// Splits one line on `separator` into `out` (cleared first); fields hold no quoting. A line of more
// than `max_fields` fields is not split (false; `out` is left empty), so a hostile line of commas
// costs no memory: field_count() then says how many it has.
bool split_fields(std::string_view line, char separator, std::vector<std::string_view>& out,
                  size_t max_fields = kMaxLineFields);
size_t field_count(std::string_view line, char separator);

// A finite decimal number filling the whole field: no leading space, no hexadecimal floats, no
// inf or nan; the language and the value (correctly rounded) are strtod's in the C locale, which
// is what this function was before it had a fast path, and still is for anything unusual.
bool parse_decimal(std::string_view field, double& value);

// The fast path of parse_decimal, for readers that scan a line once: reads a finite number at
// `first` (at most up to `last`) and returns the end of its text, or nullptr when [first, last)
// does not start with one this path reads (a value beyond +-1.8e308, nan, a spelling it leaves
// to strtod): the caller then falls back to parse_decimal on the whole field. Whenever it returns
// p, parse_decimal accepts the field [first, p) with the same value. std::from_chars where the
// standard library has it for doubles (__cpp_lib_to_chars: libstdc++ 11 and later); otherwise
// (libc++ 14, the fuzz build) strtod on a bounded stack copy of the run of characters
// [0-9+-.eE] at `first`, no longer than 63 bytes.
const char* read_decimal_prefix(const char* first, const char* last, double& value);

// The largest magnitude of a time or feature value the demonstration readers accept (CSV and
// Python arrays): beyond it the learner's statistics (sums of squares over all samples) would
// overflow to infinity.
inline constexpr double kMaxValueMagnitude = 1e100;
// Why the finite value `x` cannot be stored ("is out of range: ..."), or "" when it can.
std::string value_range_problem(double x);

// A value quoted for an error message: 'value', or its first 80 bytes and how long it was
// ('aaaa...' (50000000 bytes)), so a bad field of a huge file does not become a huge message.
std::string quoted_value(std::string_view s);

// A count and its noun for a message, plural unless the count is 1: counted(1, "trial") is
// "1 trial", counted(3, "sync group") "3 sync groups".
std::string counted(long long n, std::string_view noun);

// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF):
// every name seqsync writes into JSON must be.
bool valid_utf8(std::string_view s);

// The shortest decimal text that reads back as the same double ("0.1", "-1", "nan"): how seqsync
// writes numbers to files and into messages.
std::string number_text(double v);

// Escapes & < > " for XML and HTML text and attribute values (SVG, the report, MJCF).
std::string xml_escape(const std::string& s);

// Iterates over the lines of a text with 1-based numbers, dropping a trailing '\r'. A text ending
// in '\n' has no extra empty line after it.
class LineReader {
 public:
  explicit LineReader(const std::string& text) : text_(text) {}
  // Returns false at the end of the text.
  bool next(std::string_view& line);
  int number() const { return number_; }
  // Whether the last line read ended with a newline.
  bool terminated() const { return terminated_; }
  void skip(size_t bytes) { pos_ += bytes; }

 private:
  const std::string& text_;
  size_t pos_ = 0;
  int number_ = 0;
  bool terminated_ = true;
};

}  // namespace seqsync
