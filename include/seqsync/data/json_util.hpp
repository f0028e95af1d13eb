// Shared helpers of seqsync's JSON readers (task.json, model files): parsing with the line of a
// syntax error, and the task part every file shares. The get_* helpers are JsonField
// (json_field.hpp) under older names, kept for readers not yet written with JsonField: a new
// reader uses JsonField, which names the whole field path.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/json_field.hpp"

namespace seqsync {

// Parses JSON text; a syntax error becomes InputError(file, line, ...).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

// Checks "format" (== expected) and "version" (== 1). When !required both may be absent.
// (JsonField::check_format.)
void check_format_and_version(const nlohmann::json& j, const std::string& file, const char* expected, bool required);

const nlohmann::json& get_member(const nlohmann::json& j, const char* key, const std::string& file);
std::string get_string(const nlohmann::json& j, const char* key, const std::string& file);
double get_number(const nlohmann::json& j, const char* key, const std::string& file);
long long get_integer(const nlohmann::json& j, const char* key, const std::string& file);
bool get_bool(const nlohmann::json& j, const char* key, const std::string& file);

// The task part of a demonstration set or model file ("format" and "version" optional); errors
// name the field path from `j` ("flows[1].controls[0]: unknown feature 'x'").
Task task_from_json(const JsonField& j, const char* expected_format);
Task task_from_json(const nlohmann::json& j, const std::string& file, const char* expected_format);
nlohmann::json task_to_json_value(const Task& task, bool with_format);

}  // namespace seqsync
