#include "seqsync/data/text_fields.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace seqsync {

void split_fields(std::string_view line, char separator, std::vector<std::string_view>& out) {
  out.clear();
  size_t begin = 0;
  while (true) {
    const size_t at = line.find(separator, begin);
    if (at == std::string_view::npos) {
      out.push_back(line.substr(begin));
      return;
    }
    out.push_back(line.substr(begin, at - begin));
    begin = at + 1;
  }
}

bool parse_decimal(std::string_view field, double& value) {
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
