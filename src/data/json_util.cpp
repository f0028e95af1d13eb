#include "seqsync/data/json_util.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  // A key given twice in one object would silently keep the last value: refused.
  std::vector<std::set<std::string>> keys;  // per open object, its keys so far
  const auto unique_keys = [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end && !keys.empty()) keys.pop_back();
    if (event == E::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
      throw InputError(
          file, 0,
          "invalid JSON: the key " + quoted_value(parsed.get<std::string>()) + " is given twice in one object");
    return true;
  };
  try {
    return nlohmann::json::parse(text, unique_keys);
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

// The helpers below are the JsonField reader under their older names (one reader: json_field.hpp).

void check_format_and_version(const nlohmann::json& j, const std::string& file, const char* expected, bool required) {
  JsonField(j, file).check_format(expected, required);
}

const nlohmann::json& get_member(const nlohmann::json& j, const char* key, const std::string& file) {
  return JsonField(j, file)[key].value();
}

std::string get_string(const nlohmann::json& j, const char* key, const std::string& file) {
  return JsonField(j, file)[key].string();
}

double get_number(const nlohmann::json& j, const char* key, const std::string& file) {
  return JsonField(j, file)[key].number();
}

long long get_integer(const nlohmann::json& j, const char* key, const std::string& file) {
  const JsonField v = JsonField(j, file)[key];
  if (!v.value().is_number_integer() && !v.value().is_number_unsigned()) v.fail("expected an integer");
  return v.value().get<long long>();
}

bool get_bool(const nlohmann::json& j, const char* key, const std::string& file) {
  return JsonField(j, file)[key].boolean();
}

}  // namespace seqsync
