#include "seqsync/data/json_util.hpp"

#include <algorithm>
#include <cmath>

#include "seqsync/data/error.hpp"

namespace seqsync {

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; count the lines before it.
    const size_t end = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
    std::string what = e.what();
    const size_t colon = what.find("syntax error");
    throw InputError(file, line, "invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon)));
  } catch (const nlohmann::json::exception& e) {
    // E.g. a number literal that overflows a double (1e400): out_of_range.406.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    throw InputError(file, 0, "invalid JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

void check_format_and_version(const nlohmann::json& j, const std::string& file, const char* expected,
                              bool required) {
  if (j.contains("format") || required) {
    const std::string format = get_string(j, "format", file);
    if (format != expected)
      throw InputError(file, 0, "\"format\" is '" + format + "', expected '" + expected + "'");
  }
  if (j.contains("version") || required) {
    const auto& v = get_member(j, "version", file);
    if (!v.is_number_integer() && !v.is_number_unsigned())
      throw InputError(file, 0, "\"version\" must be an integer");
    if (v.get<long long>() != 1)
      throw InputError(file, 0, "unsupported version " + v.dump() + " (this seqsync reads version 1)");
  }
}

const nlohmann::json& get_member(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, 0, std::string("missing \"") + key + "\"");
  return j.at(key);
}

std::string get_string(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto& v = get_member(j, key, file);
  if (!v.is_string()) throw InputError(file, 0, std::string("\"") + key + "\" must be a string");
  return v.get<std::string>();
}

double get_number(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto& v = get_member(j, key, file);
  if (!v.is_number()) throw InputError(file, 0, std::string("\"") + key + "\" must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(file, 0, std::string("\"") + key + "\" must be finite");
  return x;
}

long long get_integer(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto& v = get_member(j, key, file);
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw InputError(file, 0, std::string("\"") + key + "\" must be an integer");
  return v.get<long long>();
}

bool get_bool(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto& v = get_member(j, key, file);
  if (!v.is_boolean()) throw InputError(file, 0, std::string("\"") + key + "\" must be true or false");
  return v.get<bool>();
}

}  // namespace seqsync
