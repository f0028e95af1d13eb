// The one JSON reader of seqsync's files (task.json, model, scene and map files): a JSON value
// together with the file it came from and its field path, so every error names both
// ("scene.json: flows[1].mps[3].goal: expected 3 finite numbers"). Algorithms never see file
// names: readers turn JSON into plain structs with this, and stop there.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace seqsync {

class JsonField {
 public:
  // `value` must outlive the field (fields are views).
  JsonField(const nlohmann::json& value, std::string file, std::string path = {});

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }  // "" for the document itself

  // Throws InputError(file, 0, "<path>: <what>").
  [[noreturn]] void fail(const std::string& what) const;

  // ---- objects ----
  bool has(const char* key) const;                       // false as well when this is not an object
  JsonField operator[](const char* key) const;           // a required member; this must be an object
  std::optional<JsonField> find(const char* key) const;  // an optional member
  // Refuses members not in `keys` (a misspelt option is an error, not silently ignored).
  void allow_only(std::initializer_list<const char*> keys) const;
  std::vector<std::string> keys() const;  // member names (sorted: nlohmann::json keeps no order)
  // The members as (name, field at "<path>.<name>"), in keys() order; this must be an object.
  // (Unlike operator[], it finds any name, one holding a NUL character too.)
  std::vector<std::pair<std::string, JsonField>> members() const;

  // ---- arrays ----
  std::vector<JsonField> items() const;  // the elements; this must be an array
  size_t size() const;                   // array length; this must be an array

  // ---- values (each checks the type and says what was expected) ----
  std::string string() const;
  std::string name() const;  // a non-empty string without control characters
  bool boolean() const;
  double number() const;                      // finite
  double number(double lo, double hi) const;  // finite, in [lo, hi]
  double positive() const;                    // finite, > 0
  double non_negative() const;                // finite, >= 0
  long long integer(long long lo, long long hi) const;
  Eigen::Vector3d vector3() const;         // [x, y, z], finite
  Eigen::VectorXd vector() const;          // [..], finite
  std::vector<std::string> names() const;  // ["a", "b"], each a name()
  // [lo, hi] with lo <= hi, both in [min, max].
  std::pair<double, double> interval(double min, double max) const;

  // Optional members with a default.
  double number_or(const char* key, double fallback) const { return has(key) ? (*this)[key].number() : fallback; }
  bool boolean_or(const char* key, bool fallback) const { return has(key) ? (*this)[key].boolean() : fallback; }
  std::string string_or(const char* key, const std::string& fallback) const {
    return has(key) ? (*this)[key].string() : fallback;
  }

  // Checks "format" == expected and "version" == 1 (both required unless !required; then each is
  // checked when present).
  void check_format(const char* expected, bool required = true) const;

 private:
  JsonField child(const nlohmann::json& v, std::string path) const { return JsonField(v, file_, std::move(path)); }
  std::string type_name() const;
  const nlohmann::json* value_;
  std::string file_, path_;
};

}  // namespace seqsync
