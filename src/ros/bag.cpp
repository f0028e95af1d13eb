// A bag's messages as plain data, and the bag script that reads and writes bag files.
#include "seqsync/ros/bag.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

extern char** environ;

namespace seqsync {

namespace fs = std::filesystem;

namespace {

// A number of the line format: a JSON number, or "nan", "inf", "-inf".
double number_of(const nlohmann::json& v, const std::string& bag, int line) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": expected a number");
}

nlohmann::json json_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

std::vector<double> numbers_of(const nlohmann::json& j, const char* key, const std::string& bag, int line) {
  std::vector<double> out;
  if (!j.contains(key)) return out;
  const nlohmann::json& list = j.at(key);
  if (!list.is_array()) throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": bad " + key);
  for (const auto& v : list) out.push_back(number_of(v, bag, line));
  return out;
}

// A ROS time in ns: secs and nsecs are unsigned 32-bit, so [0, 2^32 s).
std::int64_t integer_of(const nlohmann::json& j, const char* key, const std::string& bag, int line) {
  constexpr std::int64_t kMaxRosTimeNs = (std::int64_t{1} << 32) * 1000000000;
  const auto it = j.find(key);
  if (it == j.end() || !(it->is_number_unsigned() || it->is_number_integer()))
    throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": missing integer \"" + key + "\"");
  const bool in_range = it->is_number_unsigned()
                            ? it->get<std::uint64_t>() < static_cast<std::uint64_t>(kMaxRosTimeNs)
                            : it->get<std::int64_t>() >= 0 && it->get<std::int64_t>() < kMaxRosTimeNs;
  if (!in_range)
    throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": \"" + key + "\" is not a ROS time");
  return it->get<std::int64_t>();
}

// A temporary folder, removed with its files when it goes out of scope.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string name = (fs::temp_directory_path() / "seqsync-bag-XXXXXX").string();
    if (!::mkdtemp(name.data()))
      throw MachineError("cannot create a temporary folder in " + fs::temp_directory_path().string() + ": " +
                         std::strerror(errno));
    path = name;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// Runs `argv` with stdin from `in` (or /dev/null), stdout and stderr to files; returns the exit
// status (-1 when killed by a signal).
int run_program(const std::vector<std::string>& args, const fs::path* in, const fs::path& out, const fs::path& err) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, in ? in->c_str() : "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned == ENOENT || spawned == EACCES)  // a wrong --python or SEQSYNC_PYTHON
    throw ConfigError("cannot run the Python interpreter " + args[0] +
                      " (--python or SEQSYNC_PYTHON): " + std::strerror(spawned));
  if (spawned != 0) throw MachineError("cannot run " + args[0] + ": " + std::strerror(spawned));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw MachineError("cannot wait for " + args[0] + ": " + std::strerror(errno));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The script's stderr, trimmed to its last line(s) for a message.
std::string message_of(const fs::path& err) {
  std::string text;
  try {
    text = read_file(err, 1 << 20);
  } catch (const std::exception&) {
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  if (text.size() > 600) text = "..." + text.substr(text.size() - 600);
  return text.empty() ? "(no message)" : text;
}

// Maps the script's exit status to the error kinds (the script's docstring). `bag`: the bag at
// fault (the first whose output is missing).
void check_status(int status, const BagScript& script, const fs::path& bag, const fs::path& err) {
  if (status == 0) return;
  const std::string what = message_of(err);
  if (status == 3)
    throw ConfigError(
        "reading and writing ROS bags needs Debian's python3-rosbag (apt-get install python3-rosbag "
        "python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-tf2-msgs; the interpreter "
        "is " +
        script.python + ", set by --python or SEQSYNC_PYTHON): " + what);
  if (status == 4) throw InputError(bag.string(), 0, what);
  throw MachineError("the bag script (" + script.script + " run by " + script.python + ") failed on " + bag.string() +
                     " (exit status " + std::to_string(status) + "): " + what);
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

BagContents parse_bag_lines(const std::string& text, const std::string& bag) {
  BagContents out;
  size_t pos = 0;
  int line = 0;
  bool first = true;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view row(text.data() + pos, end - pos);
    pos = end + 1;
    ++line;
    if (row.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(row);
    } catch (const nlohmann::json::exception&) {
      throw InputError(bag, 0, "bag script output line " + std::to_string(line) + " is not JSON");
    }
    if (!j.is_object()) throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": not an object");
    if (first) {
      first = false;
      if (!j.contains("topics") || !j.at("topics").is_object())
        throw InputError(bag, 0, "bag script output: the first line must list the topics");
      for (const auto& item : j.at("topics").items())
        if (item.value().is_string()) out.topic_types[item.key()] = item.value().get<std::string>();
      continue;
    }
    BagMessage m;
    if (!j.contains("topic") || !j.at("topic").is_string() || !j.contains("type") || !j.at("type").is_string())
      throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": missing topic or type");
    m.topic = j.at("topic").get<std::string>();
    m.type = j.at("type").get<std::string>();
    m.receive = integer_of(j, "b", bag, line);
    if (j.contains("s")) {
      m.has_header = true;
      m.stamp = integer_of(j, "s", bag, line);
      if (j.contains("frame") && j.at("frame").is_string()) m.frame = j.at("frame").get<std::string>();
    }
    m.values = numbers_of(j, "v", bag, line);
    if (j.contains("names") && j.at("names").is_array())
      for (const auto& n : j.at("names")) m.names.push_back(n.is_string() ? n.get<std::string>() : std::string());
    if (j.contains("text") && j.at("text").is_string()) m.text = j.at("text").get<std::string>();
    if (j.contains("tf") && j.at("tf").is_array()) {
      for (const auto& t : j.at("tf")) {
        BagTransform tr;
        tr.stamp = integer_of(t, "s", bag, line);
        if (!t.contains("parent") || !t.at("parent").is_string() || !t.contains("child") || !t.at("child").is_string())
          throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": a transform without frames");
        tr.parent = t.at("parent").get<std::string>();
        tr.child = t.at("child").get<std::string>();
        const std::vector<double> v = numbers_of(t, "v", bag, line);
        if (v.size() != 7)
          throw InputError(bag, 0, "bag script output line " + std::to_string(line) + ": bad transform");
        for (int k = 0; k < 7; ++k) tr.pose[k] = v[static_cast<size_t>(k)];
        m.transforms.push_back(std::move(tr));
      }
    }
    out.messages.push_back(std::move(m));
  }
  if (first) throw InputError(bag, 0, "the bag script wrote nothing");
  return out;
}

std::string bag_lines(const std::vector<BagMessage>& messages) {
  std::string out;
  for (const BagMessage& m : messages) {
    nlohmann::json j;
    j["topic"] = m.topic;
    j["type"] = m.type;
    j["b"] = m.receive;
    if (m.has_header) {
      j["s"] = m.stamp;
      j["frame"] = m.frame;
    }
    if (!m.values.empty() || m.type == "sensor_msgs/JointState") {
      nlohmann::json v = nlohmann::json::array();
      for (double x : m.values) v.push_back(json_number(x));
      j["v"] = v;
    }
    if (m.type == "sensor_msgs/JointState") j["names"] = m.names;
    if (m.type == "std_msgs/String") j["text"] = m.text;
    if (m.type == "tf2_msgs/TFMessage") {
      nlohmann::json tf = nlohmann::json::array();
      for (const BagTransform& t : m.transforms) {
        nlohmann::json v = nlohmann::json::array();
        for (int k = 0; k < 7; ++k) v.push_back(json_number(t.pose[k]));
        tf.push_back({{"s", t.stamp}, {"parent", t.parent}, {"child", t.child}, {"v", v}});
      }
      j["tf"] = tf;
    }
    out += j.dump() + "\n";
  }
  return out;
}

BagScript find_bag_script(const std::string& python) {
  BagScript s;
  const char* env_python = std::getenv("SEQSYNC_PYTHON");
  s.python = !python.empty() ? python : (env_python && *env_python ? env_python : "/usr/bin/python3");
  if (const char* env = std::getenv("SEQSYNC_ROSBAG_SCRIPT"); env && *env) {
    if (!is_file(env)) throw ConfigError(std::string("SEQSYNC_ROSBAG_SCRIPT: no such file: ") + env);
    s.script = env;
    return s;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "seqsync" / "python" / "seqsync_rosbag.py";
    if (is_file(installed)) {
      s.script = installed.string();
      return s;
    }
  }
  const fs::path source = SEQSYNC_ROSBAG_SOURCE_SCRIPT;
  if (is_file(source)) {
    s.script = source.string();
    return s;
  }
  throw ConfigError(
      "cannot find the bag script seqsync_rosbag.py (looked in <prefix>/share/seqsync/python next to the executable "
      "and in the source tree); set SEQSYNC_ROSBAG_SCRIPT");
}

std::vector<BagContents> read_bags(const BagScript& script, const std::vector<fs::path>& bags,
                                   const std::vector<std::string>& topics) {
  // The script opens what it is given: refuse folders, devices and missing files first.
  for (const fs::path& bag : bags) {
    std::error_code ec;
    const fs::file_status st = fs::status(bag, ec);
    if (ec || !fs::exists(st)) throw InputError(bag.string(), 0, "no such file");
    if (!fs::is_regular_file(st)) throw InputError(bag.string(), 0, "not a regular file");
  }
  std::vector<BagContents> out;
  if (bags.empty()) return out;
  TempDir tmp;
  std::vector<std::string> args = {script.python, script.script, "read"};
  for (const std::string& t : topics) {
    args.push_back("--topic");
    args.push_back(t);
  }
  std::vector<fs::path> outputs;
  for (size_t i = 0; i < bags.size(); ++i) {
    outputs.push_back(tmp.path / (std::to_string(i) + ".lines"));
    args.push_back(bags[i].string());
    args.push_back(outputs.back().string());
  }
  const fs::path err = tmp.path / "stderr";
  const int status = run_program(args, nullptr, tmp.path / "stdout", err);
  size_t failed = 0;
  while (failed < bags.size() && is_file(outputs[failed])) ++failed;
  check_status(status, script, bags[std::min(failed, bags.size() - 1)], err);
  for (size_t i = 0; i < bags.size(); ++i) out.push_back(parse_bag_lines(read_file(outputs[i]), bags[i].string()));
  return out;
}

BagContents read_bag(const BagScript& script, const fs::path& bag, const std::vector<std::string>& topics) {
  return std::move(read_bags(script, {bag}, topics).front());
}

void write_bags(const BagScript& script, const std::vector<std::pair<fs::path, std::vector<BagMessage>>>& bags) {
  if (bags.empty()) return;
  TempDir tmp;
  std::vector<std::string> args = {script.python, script.script, "write"};
  for (size_t i = 0; i < bags.size(); ++i) {
    const fs::path in = tmp.path / (std::to_string(i) + ".lines");
    FILE* f = std::fopen(in.c_str(), "wb");
    if (!f) throw MachineError("cannot write " + in.string());
    const std::string text = bag_lines(bags[i].second);
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) throw MachineError("cannot write " + in.string());
    args.push_back(bags[i].first.string());
    args.push_back(in.string());
  }
  const fs::path err = tmp.path / "stderr";
  const int status = run_program(args, nullptr, tmp.path / "stdout", err);
  size_t failed = 0;
  while (failed < bags.size() && is_file(bags[failed].first)) ++failed;
  check_status(status, script, bags[std::min(failed, bags.size() - 1)].first, err);
}

void write_bag(const BagScript& script, const fs::path& bag, const std::vector<BagMessage>& messages) {
  write_bags(script, {{bag, messages}});
}

}  // namespace seqsync
