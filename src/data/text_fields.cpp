#include "seqsync/data/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace seqsync {

size_t field_count(std::string_view line, char separator) {
  return static_cast<size_t>(std::count(line.begin(), line.end(), separator)) + 1;
}

bool split_fields(std::string_view line, char separator, std::vector<std::string_view>& out, size_t max_fields) {
  out.clear();
  if (field_count(line, separator) > max_fields) return false;
  size_t begin = 0;
  while (true) {
    const size_t at = line.find(separator, begin);
    if (at == std::string_view::npos) {
      out.push_back(line.substr(begin));
      return true;
    }
    out.push_back(line.substr(begin, at - begin));
    begin = at + 1;
  }
}

namespace {

// The reference reader: strtod over a NUL-terminated copy of the whole field, refusing leading
// space, hexadecimal floats and anything not finite. parse_decimal's language is this one.
bool parse_decimal_strtod(std::string_view field, double& value) {
  if (field.empty()) return false;
  if (std::isspace(static_cast<unsigned char>(field[0])) != 0) return false;
  if (field.find_first_of("xX") != std::string_view::npos) return false;
  char small[128];
  std::string large;
  char* buf = small;
  if (field.size() >= sizeof(small)) {
    large.assign(field);
    buf = large.data();
  } else {
    field.copy(small, field.size());
    small[field.size()] = '\0';
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(buf, &end);
  if (end != buf + field.size()) return false;
  return std::isfinite(value);
}

#if !(defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L)
// The characters of a decimal number (read_decimal_prefix's fallback).
bool decimal_char(char c) { return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'; }
#endif

}  // namespace

const char* read_decimal_prefix(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  // from_chars reads strtod's decimal language except a leading '+', which strtod takes before a
  // digit or a point only ("+-1" and "+inf" are left to the fallback, which refuses them).
  const char* p = first;
  if (p != last && *p == '+' && p + 1 != last && ((p[1] >= '0' && p[1] <= '9') || p[1] == '.')) ++p;
  double v = 0.0;
  const auto r = std::from_chars(p, last, v, std::chars_format::general);
  // Out of range (overflow, and underflow to zero where strtod gives 0 or a subnormal) goes to the
  // fallback, as do inf and nan, which are refused there.
  if (r.ec != std::errc() || !std::isfinite(v)) return nullptr;
  value = v;
  return r.ptr;
#else
  // No from_chars for doubles: strtod on a stack copy of the characters a decimal number can
  // hold, so it sees neither "inf", "nan", hexadecimal nor leading space, and reads exactly what
  // parse_decimal_strtod would of the field it ends.
  char buf[64];
  size_t n = 0;
  while (first + n != last && n < sizeof(buf) - 1 && decimal_char(first[n])) {
    buf[n] = first[n];
    ++n;
  }
  if (n == 0 || n == sizeof(buf) - 1) return nullptr;  // nothing, or maybe longer than the copy
  buf[n] = '\0';
  char* end = nullptr;
  const double v = std::strtod(buf, &end);
  if (end == buf || !std::isfinite(v)) return nullptr;
  value = v;
  return first + (end - buf);
#endif
}

bool parse_decimal(std::string_view field, double& value) {
  const char* const end = field.data() + field.size();
  if (!field.empty() && read_decimal_prefix(field.data(), end, value) == end) return true;
  return parse_decimal_strtod(field, value);
}

std::string value_range_problem(double x) {
  if (std::abs(x) <= kMaxValueMagnitude) return "";
  return "is out of range: values must be within +-1e100 (the learner's statistics would overflow)";
}

std::string quoted_value(std::string_view s) {
  constexpr size_t kShown = 80;
  if (s.size() <= kShown) return "'" + std::string(s) + "'";
  return "'" + std::string(s.substr(0, kShown)) + "...' (" + std::to_string(s.size()) + " bytes)";
}

std::string counted(long long n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

bool valid_utf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = 0;
    char32_t cp = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (i + static_cast<size_t>(extra) >= s.size()) return false;  // truncated sequence
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<size_t>(k)]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<size_t>(extra) + 1;
  }
  return true;
}

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t nl = text_.find('\n', pos_);
  terminated_ = nl != std::string::npos;
  if (nl == std::string::npos) nl = text_.size();
  line = std::string_view(text_).substr(pos_, nl - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = nl + 1;
  ++number_;
  return true;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace seqsync
