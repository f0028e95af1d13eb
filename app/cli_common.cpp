#include "cli_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <set>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"

namespace seqsync::cli {

void log(const std::string& line) {
  // One write(2) for the whole line: under mpirun each rank's stderr is forwarded through a pipe,
  // and the launcher's own banner lands between two writes of one line.
  std::cerr.flush();
  const std::string text = "seqsync: " + line + "\n";
  for (size_t at = 0; at < text.size();) {
    const ssize_t wrote = ::write(STDERR_FILENO, text.data() + at, text.size() - at);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) return;  // stderr closed: nowhere left to report
    at += static_cast<size_t>(wrote);
  }
}

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f s", s);
  return text;
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || !(v > 0.0))
          return "must be a positive number, got '" + s + "'";
        return "";
      },
      "X>0");
}

CLI::Validator fraction() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !(v >= 0.0 && v <= 1.0))
          return "must be a number from 0 to 1, got " + quoted_value(s);
        return "";
      },
      "0..1");
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
          return "must be a non-negative integer, got '" + s + "'";
        return "";
      },
      "N");
}

CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (std::string e = non_negative_integer()(s); !e.empty()) return e;
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        if (s.size() > 9 || std::stoul(s) > cores) {
          log("--threads " + (s.size() > 9 ? s.substr(0, 9) + "..." : s) + " is more than the " +
              std::to_string(cores) + " cores of this machine: using " + std::to_string(cores));
          s = std::to_string(cores);
        }
        return "";
      },
      "N");
}

CLI::Validator in_range(double lo, double hi, bool integer) {
  auto text = [integer](double v) { return integer ? std::to_string(static_cast<long long>(v)) : number_text(v); };
  const std::string range = text(lo) + " to " + text(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !(v >= lo && v <= hi) || (integer && v != std::floor(v)))
          return std::string("must be ") + (integer ? "an integer" : "a number") + " from " + range + ", got " +
                 quoted_value(s);
        return "";
      },
      text(lo) + ".." + text(hi));
}

namespace {
// CLI11's names of value types: what the help shows when no validator names the values.
std::string plain_type(const std::string& type) {
  if (type == "UINT" || type == "INT") return "N";
  if (type == "FLOAT") return "X";
  return type;
}
}  // namespace

std::string HelpFormatter::make_option_opts(const CLI::Option* opt) const {
  if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
  std::string out;
  if (opt->get_type_size() != 0) {
    // get_type_name() is "TYPE" or "TYPE:VALIDATOR:...": the last validator name says most.
    const std::string type = opt->get_type_name();
    const size_t colon = type.rfind(':');
    std::string takes = colon == std::string::npos ? plain_type(type) : type.substr(colon + 1);
    if (takes.size() > 1 && takes.front() == '{' && takes.back() == '}') {  // CLI::IsMember: the choices
      takes = takes.substr(1, takes.size() - 2);
      std::replace(takes.begin(), takes.end(), ',', '|');
    }
    if (takes == "TEXT" && !opt->get_lnames().empty()) {  // as argparse: --scene SCENE, --rest-label REST_LABEL
      takes = opt->get_lnames().front();
      for (char& ch : takes) ch = ch == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    }
    // A positional is named by what it takes (MODEL, OUT_DIR): no type after its name.
    if (opt->nonpositional() && !takes.empty()) out += " " + takes;
    if (!opt->get_default_str().empty()) out += " [" + opt->get_default_str() + "]";
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    if (opt->get_required()) out += " REQUIRED";
  }
  auto names = [](const std::set<CLI::Option*>& options) {
    std::string list;
    for (const CLI::Option* o : options) list += (list.empty() ? "" : ", ") + o->get_name();
    return list;
  };
  if (!opt->get_needs().empty()) out += " (with " + names(opt->get_needs()) + ")";
  if (!opt->get_excludes().empty()) out += " (not with " + names(opt->get_excludes()) + ")";
  return out;
}

std::string OutputFolder::resolve(const std::string& fallback) const {
  if (!positional.empty() && !option.empty() && positional != option)
    throw ConfigError("give the output folder once: " + quoted_value(positional) + " and -o " + quoted_value(option) +
                      " differ");
  if (!positional.empty()) return positional;
  if (!option.empty()) return option;
  if (fallback.empty()) throw ConfigError("no output folder: give it as the last argument or with -o DIR");
  return fallback;
}

void add_output_folder(CLI::App* sub, OutputFolder& out, const std::string& name, const std::string& help,
                       bool required) {
  sub->add_option(name, out.positional, help + " (or -o " + name + (required ? "; one of them is needed)" : ")"));
  sub->add_option("-o,--output", out.option, help + " (or as the last argument, " + name + ")")->type_name("DIR");
}

void add_max_memory_option(CLI::App* sub, std::uint64_t& cap) {
  cap = kDefaultMaxMemoryBytes;
  sub->add_option_function<std::string>(
         "--max-memory",
         [&cap](const std::string& s) {
           if (!parse_memory_size(s, cap))
             throw CLI::ValidationError("--max-memory",
                                        "must be a size such as 8G, 512M or a number of bytes, got '" + s + "'");
         },
         "Refuse to start when the estimated memory exceeds this (4G unless given; docs/formats.md, \"Limits\")")
      ->type_name("SIZE");
}

void add_sync_options(CLI::App* sub, SyncConfig& config, SyncOptions& options) {
  options.mean =
      sub->add_option("--mean-threshold", config.mean_threshold, "Synchronisation points: |mean| below this (s)")
          ->check(positive_number())
          ->capture_default_str();
  options.var =
      sub->add_option("--var-threshold", config.var_threshold, "Synchronisation points: variance below this (s^2)")
          ->check(positive_number())
          ->capture_default_str();
  sub->add_option("--min-support", config.min_support,
                  "Synchronisation points: matched in at least this fraction of the demonstrations (and in two); "
                  "1 is the thesis's every-demonstration rule")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (s.empty() || end != s.c_str() + s.size() || !(v > 0.0 && v <= 1.0))
              return "must be a fraction in (0, 1], got '" + s + "'";
            return "";
          },
          "FRACTION"))
      ->capture_default_str();
  sub->add_option("--thresholds", options.method,
                  "fixed: --mean-threshold and --var-threshold | auto: from the set's tempo (docs/synchronisation.md)")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            ThresholdMethod m;
            return parse_threshold_method(s, m) ? "" : "must be fixed or auto, got '" + s + "'";
          },
          "fixed|auto"))
      ->capture_default_str();
}

void apply_sync_options(SyncConfig& config, const SyncOptions& options) {
  parse_threshold_method(options.method, config.method);
  if (config.method == ThresholdMethod::auto_ && (options.mean->count() > 0 || options.var->count() > 0))
    throw ConfigError(
        "--thresholds: auto chooses the thresholds: do not give --mean-threshold or --var-threshold with it");
}

void write_text(const std::filesystem::path& path, const std::string& text) { write_text_file(path, text); }

TimingSummary summarise_times(std::vector<double> times) {
  TimingSummary s;
  s.count = static_cast<long>(times.size());
  if (times.empty()) return s;
  std::sort(times.begin(), times.end());
  // Nearest rank: the smallest value with at least q of the values at or below it.
  auto rank = [&](double q) {
    return times[static_cast<size_t>(std::ceil(q * static_cast<double>(times.size()))) - 1];
  };
  s.p50 = rank(0.5);
  s.p99 = rank(0.99);
  s.max = times.back();
  double sum = 0.0;
  for (double v : times) sum += v;
  s.mean = sum / static_cast<double>(times.size());
  return s;
}

int run_reporting_errors(const Runner& run) {
  try {
    run();
  } catch (const Interrupted& e) {
    log(e.what());
    return 128 + e.signal();
  } catch (const TaskFailed& e) {
    log(std::string("task failed: ") + e.what());
    return 3;
  } catch (const InputError& e) {
    log(std::string("error: ") + e.what());
    return 2;
  } catch (const ConfigError& e) {
    log(std::string("error: ") + e.what());
    return 2;
  } catch (const MachineError& e) {
    log(std::string("machine error: ") + e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    log("machine error: out of memory: the input or the options need more memory than this machine could give "
        "(lower --threads, --demos or --trials, or see docs/formats.md, \"Limits\")");
    return 1;
  } catch (const std::length_error& e) {
    log(std::string("machine error: out of memory: a size beyond what can be allocated (") + e.what() +
        "; see docs/formats.md, \"Limits\")");
    return 1;
  } catch (const std::system_error& e) {
    log(std::string("machine error: ") + e.what() + " (" + e.code().message() + ")");
    return 1;
  } catch (const std::exception& e) {
    log(std::string("error: ") + e.what());
    return 1;
  }
  return 0;
}

void save_imported(const DemoSet& set, const std::string& dir, bool force, const std::string& what) {
  save_demo_set(set, dir, force);
  log("imported " + counted(static_cast<long long>(set.demos.size()), what) + " (" +
      counted(static_cast<long long>(set.task.features.size()), "feature") + ", " +
      (set.labelled() ? "labelled from the manual segmentations" : "unlabelled") + ") to " + dir);
}

void run_companion_program(const std::string& program, const std::string& after) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);  // st_size 0: read to the end
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;  // NUL-terminated arguments
  for (size_t at = 0; at < cmdline.size();) {
    const size_t end = std::min(cmdline.find('\0', at), cmdline.size());
    args.push_back(cmdline.substr(at, end - at));
    at = end + 1;
  }
  const auto from = args.empty() ? args.end() : std::find(args.begin() + 1, args.end(), after);
  if (from == args.end()) throw MachineError("cannot find '" + after + "' in this process's command line");
  args.erase(args.begin(), from + 1);
  run_beside(program, std::move(args));
}

void run_beside(const std::string& program, std::vector<std::string> args) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw MachineError("cannot find the running executable (/proc/self/exe): " + ec.message());
  std::string name = (exe.parent_path() / program).string();
  std::vector<char*> argv{name.data()};
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  ::execv(name.c_str(), argv.data());
  throw MachineError("cannot run " + name + ": " + std::strerror(errno) +
                     " (it is built and installed next to seqsync)");
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error; a CLI11 validator message names its option first.
    log(std::string("error: ") + e.what() + " (see --help)");
    return 2;
  }
  return std::nullopt;
}

}  // namespace seqsync::cli
