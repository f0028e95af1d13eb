#include "seqsync/data/json_field.hpp"

#include <algorithm>
#include <cmath>

#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

JsonField::JsonField(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void JsonField::fail(const std::string& what) const {
  // A path is built from the file's own keys: a hostile key is cut like a bad value (quoted_value).
  const std::string path = path_.size() <= 200 ? path_ : path_.substr(0, 80) + "..." + path_.substr(path_.size() - 80);
  throw InputError(file_, 0, path.empty() ? what : path + ": " + what);
}

std::string JsonField::type_name() const {
  if (value_->is_number()) return "a number";
  if (value_->is_string()) return "a string";
  if (value_->is_boolean()) return "a boolean";
  if (value_->is_null()) return "null";
  if (value_->is_array()) return "an array";
  return "an object";
}

bool JsonField::has(const char* key) const { return value_->is_object() && value_->contains(key); }

JsonField JsonField::operator[](const char* key) const {
  if (!value_->is_object()) fail("expected an object, found " + type_name());
  const auto it = value_->find(key);
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (it == value_->end()) fail(std::string("missing \"") + key + "\"");
  return child(*it, path);
}

std::optional<JsonField> JsonField::find(const char* key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

void JsonField::allow_only(std::initializer_list<const char*> keys) const {
  if (!value_->is_object()) fail("expected an object, found " + type_name());
  for (const auto& item : value_->items()) {
    const bool known = std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
    if (!known) {
      std::string list;
      for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
      child(item.value(), path_.empty() ? item.key() : path_ + "." + item.key())
          .fail("unknown field (expected one of: " + list + ")");
    }
  }
}

std::vector<std::string> JsonField::keys() const {
  if (!value_->is_object()) fail("expected an object, found " + type_name());
  std::vector<std::string> out;
  for (const auto& item : value_->items()) out.push_back(item.key());
  return out;
}

std::vector<std::pair<std::string, JsonField>> JsonField::members() const {
  if (!value_->is_object()) fail("expected an object, found " + type_name());
  std::vector<std::pair<std::string, JsonField>> out;
  for (const auto& item : value_->items())
    out.emplace_back(item.key(), child(item.value(), path_.empty() ? item.key() : path_ + "." + item.key()));
  return out;
}

std::vector<JsonField> JsonField::items() const {
  if (!value_->is_array()) fail("expected an array, found " + type_name());
  std::vector<JsonField> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) out.push_back(child((*value_)[i], path_ + "[" + std::to_string(i) + "]"));
  return out;
}

size_t JsonField::size() const {
  if (!value_->is_array()) fail("expected an array, found " + type_name());
  return value_->size();
}

std::string JsonField::string() const {
  if (!value_->is_string()) fail("expected a string, found " + type_name());
  return value_->get<std::string>();
}

std::string JsonField::name() const {
  const std::string s = string();
  if (s.empty()) fail("expected a non-empty name");
  if (std::any_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    fail("a name must not hold control characters");
  return s;
}

bool JsonField::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, found " + type_name());
  return value_->get<bool>();
}

double JsonField::number() const {
  if (!value_->is_number()) fail("expected a number, found " + type_name());
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

namespace {
std::string format_number(double x) {
  std::string s = std::to_string(x);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  return s;
}
}  // namespace

double JsonField::number(double lo, double hi) const {
  const double x = number();
  if (!(x >= lo && x <= hi)) fail("expected a number in [" + format_number(lo) + ", " + format_number(hi) + "]");
  return x;
}

double JsonField::positive() const {
  const double x = number();
  if (!(x > 0.0)) fail("expected a positive number");
  return x;
}

double JsonField::non_negative() const {
  const double x = number();
  if (!(x >= 0.0)) fail("expected a non-negative number");
  return x;
}

long long JsonField::integer(long long lo, long long hi) const {
  if (!value_->is_number_integer() && !value_->is_number_unsigned()) fail("expected an integer, found " + type_name());
  if (value_->is_number_unsigned() && value_->get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const long long x = value_->get<long long>();
  if (x < lo || x > hi) fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

Eigen::VectorXd JsonField::vector() const {
  if (!value_->is_array()) fail("expected an array of numbers, found " + type_name());
  Eigen::VectorXd v(static_cast<Eigen::Index>(value_->size()));
  for (size_t i = 0; i < value_->size(); ++i) {
    const auto& x = (*value_)[i];
    if (!x.is_number() || !std::isfinite(x.get<double>())) fail("expected an array of finite numbers");
    v[static_cast<Eigen::Index>(i)] = x.get<double>();
  }
  return v;
}

Eigen::Vector3d JsonField::vector3() const {
  if (!value_->is_array() || value_->size() != 3) fail("expected 3 finite numbers [x, y, z]");
  return vector();
}

std::vector<std::string> JsonField::names() const {
  std::vector<std::string> out;
  for (const JsonField& f : items()) out.push_back(f.name());
  return out;
}

std::pair<double, double> JsonField::interval(double min, double max) const {
  if (!value_->is_array() || value_->size() != 2) fail("expected an interval [lo, hi]");
  const auto v = items();
  const double lo = v[0].number(min, max), hi = v[1].number(min, max);
  if (lo > hi) fail("expected an interval [lo, hi] with lo <= hi");
  return {lo, hi};
}

void JsonField::check_format(const char* expected, bool required) const {
  if (required || has("format")) {
    const std::string format = (*this)["format"].string();
    if (format != expected)
      (*this)["format"].fail("is " + quoted_value(format) + ", expected " + quoted_value(expected));
  }
  if (required || has("version")) {
    const JsonField version = (*this)["version"];
    if (!version.value().is_number_integer() && !version.value().is_number_unsigned())
      version.fail("expected an integer");
    if (version.value().get<long long>() != 1)
      version.fail("unsupported version " + version.value().dump() + " (this seqsync reads version 1)");
  }
}

}  // namespace seqsync
