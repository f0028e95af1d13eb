// Shared helpers of seqsync's JSON readers (task.json, model files): typed access that throws
// InputError naming the file, and the format/version check every versioned file has.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

// Parses JSON text; a syntax error becomes InputError(file, line, ...).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

// Checks "format" (== expected) and "version" (== 1). When !required both may be absent.
void check_format_and_version(const nlohmann::json& j, const std::string& file, const char* expected,
                              bool required);

const nlohmann::json& get_member(const nlohmann::json& j, const char* key, const std::string& file);
std::string get_string(const nlohmann::json& j, const char* key, const std::string& file);
double get_number(const nlohmann::json& j, const char* key, const std::string& file);
long long get_integer(const nlohmann::json& j, const char* key, const std::string& file);
bool get_bool(const nlohmann::json& j, const char* key, const std::string& file);

// The task part of a demonstration set or model file.
Task task_from_json(const nlohmann::json& j, const std::string& file, const char* expected_format);
nlohmann::json task_to_json_value(const Task& task, bool with_format);

}  // namespace seqsync
