// Shared pieces of the seqsync subcommands: logging, --start parsing, transition JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seqsync/data/memory.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::cli {

// A line on stderr, "seqsync: " + line, in one write: every message of the CLI (errors, progress,
// logs) goes through it, so no other output, not even another process's, lands inside a line.
void log(const std::string& line);
// Seconds for a message, to the hundredth: "3.01 s".
std::string seconds_text(double s);

// Option validators with seqsync's wording (CLI11's own range messages print 1.8e308). Their
// names are what the help shows an option takes ("X>0", "0..1", "N").
CLI::Validator positive_number();
CLI::Validator fraction();  // a number from 0 to 1
CLI::Validator non_negative_integer();
// A number from lo to hi; integers only when `integer` ("must be an integer from 1 to 100").
CLI::Validator in_range(double lo, double hi, bool integer = false);
// --threads: a non-negative integer; above the machine's cores it is clamped to them, with a notice
// (threads the machine cannot start, or their simulations' memory, would end the run).
CLI::Validator thread_count();

// The help of every command: what an option takes as its validator names it (box|simple|sawing,
// 0..1, N, X>0) or as a plain N, X or TEXT, then its default in brackets, without CLI11's type
// notation (UINT:UINT, TEXT:{box,simple}). Set on the app before the subcommands are added.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override;
};

// The folder a command writes, given as its last positional OUT_DIR or as -o/--output DIR (either;
// both only when they name the same folder). resolve() in the runner returns it, or `fallback`
// when neither was given; throws ConfigError when neither was given and there is no fallback, or
// when the two differ.
struct OutputFolder {
  std::string positional, option;
  std::string resolve(const std::string& fallback = "") const;
};
// `name`: the positional's name in the help (OUT_DIR, RUN_DIR); `help`: what the folder holds;
// `required`: false when the command has a default folder (resolve's fallback).
void add_output_folder(CLI::App* sub, OutputFolder& out, const std::string& name, const std::string& help,
                       bool required = true);

// --max-memory SIZE ("4G", "512M", bytes) of the commands whose memory follows their options
// (generate, teach, eval, demo): the cap of their estimated memory, kDefaultMaxMemoryBytes unless given.
void add_max_memory_option(CLI::App* sub, std::uint64_t& cap);

// The synchronisation-point options of sync-points and learn: --mean-threshold, --var-threshold,
// --min-support, --thresholds. Call apply_sync_options() after parsing.
struct SyncOptions {
  std::string method = "fixed";
  CLI::Option* mean = nullptr;
  CLI::Option* var = nullptr;
};
void add_sync_options(CLI::App* sub, SyncConfig& config, SyncOptions& options);
// Sets config.method; refuses explicit thresholds with --thresholds auto. Throws ConfigError.
void apply_sync_options(SyncConfig& config, const SyncOptions& options);
// Writes a file inside an output folder being filled (write_folder_atomically); throws MachineError.
void write_text(const std::filesystem::path& path, const std::string& text);

// A summary of measured times (any unit): count, median, 99th percentile, mean, maximum.
struct TimingSummary {
  long count = 0;
  double p50 = 0.0, p99 = 0.0, mean = 0.0, max = 0.0;
};
TimingSummary summarise_times(std::vector<double> times);

// Subcommands: each registers itself on `app` and returns the function that runs it.
using Runner = std::function<void()>;

// The help of a SCENE argument or --scene option: the built-in scenes' names, or a path
// (cmd_teach.cpp; built with the simulator).
std::string scene_option_help();
std::string teacher_option_help();    // --teacher of teach and eval
std::string labelling_option_help();  // --labels of learn, --labelling of eval
Runner add_sync_points(CLI::App& app);
Runner add_learn(CLI::App& app);
Runner add_replay(CLI::App& app);
Runner add_graph(CLI::App& app);
Runner add_generate(CLI::App& app);
Runner add_teach(CLI::App& app);
Runner add_segment(CLI::App& app);
Runner add_segment_score(CLI::App& app);
Runner add_import(CLI::App& app);
Runner add_reproduce(CLI::App& app);
Runner add_eval(CLI::App& app);
Runner add_demo(CLI::App& app);
Runner add_sweep(CLI::App& app);
Runner add_view(CLI::App& app);
Runner add_bench(CLI::App& app);
Runner add_ros(CLI::App& app);  // the `ros` group (cmd_ros.cpp)

// What every import writes: the set, atomically (refused when the folder exists unless --force),
// and one log line ("imported 3 aloha episodes (16 features, unlabelled) to DIR").
void save_imported(const DemoSet& set, const std::string& dir, bool force, const std::string& what);

// Parses the command line into `app`. Returns the exit code when the process is done: 0 after
// --help or --version, 2 after a parse error (one line: "seqsync: error: ... (see --help)");
// nothing when the command is to run.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

// Replaces this process by `program` (a program next to the running executable) run with `args`.
// Only returns by throwing MachineError, when it cannot start.
[[noreturn]] void run_beside(const std::string& program, std::vector<std::string> args);

// Replaces this process by `program` (seqsync-ros, seqsync-hdf5: a program next to the running
// executable that links a library seqsync itself does not load, so that every other seqsync
// process starts without it) with the arguments that followed the first `after` on this process's
// command line (/proc/self/cmdline). Only returns by throwing MachineError, when it cannot start.
[[noreturn]] void run_companion_program(const std::string& program, const std::string& after);

// Thrown by a command that ran and wrote its outputs but whose task failed (reproduce's outcome,
// eval --require-success): "seqsync: task failed: ..." on stderr, exit code 3.
class TaskFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs a subcommand and turns its error into a message on stderr and an exit code (the CLI's one
// mapping of the error kinds, data/error.hpp): InputError and ConfigError "seqsync: error: ..." 2,
// MachineError "seqsync: machine error: ..." 1, TaskFailed "seqsync: task failed: ..." 3, anything
// else "seqsync: error: ..." 1; 0 on success.
int run_reporting_errors(const Runner& run);

}  // namespace seqsync::cli
