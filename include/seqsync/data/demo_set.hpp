// Demonstration sets: the task description (task.json) and the recorded demonstrations (one CSV
// each), as read by every later stage. The on-disk format is documented in docs/formats.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "seqsync/data/goals.hpp"

namespace seqsync {

// One flow: an independently sequenced control variable (an arm, a hand).
struct FlowSpec {
  std::string name;           // matches [A-Za-z0-9_]+
  std::vector<int> controls;  // indices into Task::features: the features this flow moves
  std::vector<int> contacts;  // indices into Task::features: its 0/1 contact or grasp signals
  // The controls that are commands the flow sets rather than states it measures (a gripper's
  // open/close): part of every goal, read by no classifier, since in closed loop they echo the
  // executor's own decision. A subset of `controls`, usually empty.
  std::vector<int> commands = {};
};

// What was demonstrated: feature names (the column order of every feature matrix) and flows.
struct Task {
  std::string name;
  double rate_hz = 0.0;
  std::vector<std::string> features;
  std::vector<FlowSpec> flows;

  // Index of a feature or flow by name, -1 if absent.
  int feature_index(const std::string& feature) const;
  int flow_index(const std::string& flow) const;
};

// The task's contact features: every flow's `contacts`, in flow order, each once.
std::vector<int> contact_features(const Task& task);

// One recorded demonstration: n samples of d features and, when labelled, one MP label per flow.
struct Demonstration {
  std::string name;   // file name, e.g. "demo_01.csv"
  Eigen::VectorXd t;  // n sample times in seconds, strictly increasing
  Eigen::MatrixXd F;  // d x n features, one column per sample, in Task::features order
  // labels[c][i]: MP id (index into DemoSet::mp_names[c]) of flow c at sample i; empty if unlabelled.
  std::vector<std::vector<int>> labels;

  int num_samples() const { return static_cast<int>(t.size()); }
  bool labelled() const { return !labels.empty(); }
};

// Rows `features` of F (d x n), in that order: e.g. a flow's controls in one demonstration.
Eigen::MatrixXd feature_rows(const Eigen::Ref<const Eigen::MatrixXd>& F, const std::vector<int>& features);

// A task and its demonstrations, in byte-wise file-name order.
struct DemoSet {
  Task task;
  // mp_names[c]: the MP names of flow c, ids in order of first appearance over the demonstrations.
  std::vector<std::vector<std::string>> mp_names;
  std::vector<Demonstration> demos;
  // MP goals learned by the Segmenter (goals.json in the folder), when present.
  std::optional<GoalSet> goals;

  bool labelled() const { return !demos.empty() && demos.front().labelled(); }
  // Id of an MP of flow c, adding it to mp_names when absent.
  int intern_mp(int flow, const std::string& mp);
};

// ---- reading (throws InputError naming file and line) ----

// Parses task.json text. `file` names the source in error messages.
Task parse_task_json(const std::string& text, const std::string& file);

// Parses one demonstration CSV against a task: columns `t`, every feature exactly once in any
// order, and either no label columns or `label:<flow>` for every flow. Label names are interned
// into `set.mp_names`. Throws InputError(file, line, ...) on any defect.
Demonstration parse_demo_csv(const std::string& text, const std::string& file, DemoSet& set);

// One demonstration CSV read on its own, with its own MP numbering: demo.labels[c] are ids into
// mp_names[c], the file's MP names in order of first appearance. Files read this way can be read
// in parallel (load_demo_set does); number_labels then gives them the set's ids in file order.
struct ParsedDemo {
  Demonstration demo;
  std::vector<std::vector<std::string>> mp_names;  // one list per flow of the task
};
ParsedDemo parse_demo_csv(const std::string& text, const std::string& file, const Task& task);
// Interns a parsed file's MP names into `set.mp_names` (new names appended in the file's order of
// first appearance) and returns the demonstration with its labels renumbered to the set's ids.
// parse_demo_csv(text, file, set) is parse_demo_csv(text, file, set.task) and then this, so files
// numbered in file order get the ids a sequential read gives.
Demonstration number_labels(ParsedDemo parsed, DemoSet& set);

// Loads a demonstration-set folder: task.json, every *.csv in byte-wise name order (hidden files,
// starting with '.', are skipped; other names must be valid_demo_file_name), and goals.json when
// present.
// All CSVs must agree on being labelled or not. The files are read and parsed on up to `threads`
// threads (0: all cores), then numbered in file order: the set, its MP ids and the error reported
// for a defective set (that of the first bad file in name order) do not depend on the thread count.
DemoSet load_demo_set(const std::filesystem::path& dir, int threads = 0);

// The largest input file seqsync reads (docs/formats.md, "Limits"): 1 GiB.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{1} << 30;
// Reads a whole regular file of at most `max_bytes`; throws InputError(path, 0, ...) when it cannot
// be read, is not a regular file (a folder, a device, a FIFO or a socket: never opened for reading
// in a way that could block) or is larger.
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxInputFileBytes);
// The same into `text`, whose memory is reused (read one file after another into one buffer).
void read_file_into(const std::filesystem::path& path, std::string& text,
                    std::uintmax_t max_bytes = kMaxInputFileBytes);

// ---- writing ----

std::string task_to_json(const Task& task);
// One CSV: header `t,<features...>[,label:<flow>...]`, one row per sample.
std::string demo_to_csv(const DemoSet& set, const Demonstration& demo);
// Writes the set as a folder (task.json + CSVs + goals.json when the set has goals). Writes into a temporary sibling
// and renames, so on failure nothing half-written is left; refuses a non-empty `dir` unless `force`.
void save_demo_set(const DemoSet& set, const std::filesystem::path& dir, bool force);

// ---- checks ----

// Requires labels on every demonstration and at least `min_demos` of them; throws InputError.
void require_labelled(const DemoSet& set, const std::string& where, int min_demos);

// A stable 64-bit hash (FNV-1a) of the parsed content: task, times, features, labels.
std::uint64_t content_hash(const DemoSet& set);

// Valid names: flows [A-Za-z0-9_]+, MPs [A-Za-z0-9_-]+, features non-empty without , " or newline.
bool valid_flow_name(const std::string& s);
bool valid_mp_name(const std::string& s);
bool valid_feature_name(const std::string& s);
// A demonstration's file name, read and written back under it by every command: a plain name
// ending in .csv, not hidden, without '/', '\\' or control characters, UTF-8. (A set's loader skips
// hidden *.csv files and refuses other invalid names.)
bool valid_demo_file_name(const std::string& s);
// The file name of demonstration `index` (0-based) of `count` that seqsync writes (generate, teach,
// the Python module): demo_01.csv, demo_02.csv, ..., numbered from 1, zero-padded to the digits of
// `count` (at least two), so byte-wise order is recording order (demo_001.csv ... demo_100.csv).
std::string demo_file_name(int index, int count);
extern const char* const kDemoFileNameRule;  // that rule in words, for messages

}  // namespace seqsync
