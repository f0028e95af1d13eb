// Demonstration sets: loading a folder, writing one, validation helpers and the content hash.
#include "seqsync/data/demo_set.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/input_file.hpp"
#include "seqsync/data/parallel.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace fs = std::filesystem;

int Task::feature_index(const std::string& feature) const {
  for (size_t i = 0; i < features.size(); ++i)
    if (features[i] == feature) return static_cast<int>(i);
  return -1;
}

int Task::flow_index(const std::string& flow) const {
  for (size_t i = 0; i < flows.size(); ++i)
    if (flows[i].name == flow) return static_cast<int>(i);
  return -1;
}

std::vector<int> contact_features(const Task& task) {
  std::vector<int> out;
  for (const FlowSpec& flow : task.flows)
    for (int f : flow.contacts)
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  return out;
}

int DemoSet::intern_mp(int flow, const std::string& mp) {
  if (mp_names.size() <= static_cast<size_t>(flow)) mp_names.resize(flow + 1);
  auto& names = mp_names[flow];
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == mp) return static_cast<int>(i);
  names.push_back(mp);
  return static_cast<int>(names.size()) - 1;
}

bool valid_flow_name(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) != 0 || c == '_'; });
}

bool valid_mp_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return (c < 128 && std::isalnum(c) != 0) || c == '_' || c == '-';
  });
}

const char* const kDemoFileNameRule =
    "a plain name ending in .csv, not starting with '.', without '/', '\\' or control characters, in UTF-8";

bool valid_demo_file_name(const std::string& s) {
  return s.size() > 4 && s.compare(s.size() - 4, 4, ".csv") == 0 && s[0] != '.' &&
         std::none_of(s.begin(), s.end(),
                      [](unsigned char c) { return c == '/' || c == '\\' || c < 0x20 || c == 0x7f; }) &&
         valid_utf8(s);
}

std::string demo_file_name(int index, int count) {
  int width = 2;
  for (int n = count; n >= 100; n /= 10) ++width;
  char buf[48];
  std::snprintf(buf, sizeof(buf), "demo_%0*d.csv", width, index + 1);
  return buf;
}

bool valid_feature_name(const std::string& s) {
  return !s.empty() && s.find_first_of(",\"\n\r") == std::string::npos && valid_utf8(s);
}

Eigen::MatrixXd feature_rows(const Eigen::Ref<const Eigen::MatrixXd>& F, const std::vector<int>& features) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(features.size()), F.cols());
  for (size_t j = 0; j < features.size(); ++j) out.row(static_cast<Eigen::Index>(j)) = F.row(features[j]);
  return out;
}

namespace {

// An open file descriptor, closed unless released.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};

// Opens `path` for reading and checks it is a regular file of at most `max_bytes` (read_file's
// checks); returns the open descriptor and sets `size`. Throws InputError(path, 0, ...).
int open_regular_file(const fs::path& path, std::uintmax_t max_bytes, std::uintmax_t& size) {
  // Opened without blocking (a FIFO would wait for a writer), then checked on the open file itself,
  // so what is read is what was checked.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(path.string(), 0, "is a folder, expected a file");
    throw InputError(path.string(), 0, std::string("cannot open: ") + std::strerror(err));
  }
  Descriptor closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path.string(), 0, std::string("cannot read: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path.string(), 0, "is a folder, expected a file");
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISCHR(st.st_mode)    ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw InputError(path.string(), 0, std::string("is ") + kind + ", expected a regular file");
  }
  size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) {
    throw InputError(path.string(), 0,
                     "is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes) +
                         " bytes for an input file (docs/formats.md, \"Limits\")");
  }
  return closer.release();
}

}  // namespace

std::uintmax_t require_regular_file(const fs::path& path, std::uintmax_t max_bytes) {
  std::uintmax_t size = 0;
  ::close(open_regular_file(path, max_bytes, size));
  return size;
}

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  std::string text;
  read_file_into(path, text, max_bytes);
  return text;
}

void read_file_into(const fs::path& path, std::string& text, std::uintmax_t max_bytes) {
  std::uintmax_t size = 0;
  const int fd = open_regular_file(path, max_bytes, size);
  const Descriptor closer{fd};
  text.clear();
  text.resize(static_cast<size_t>(size));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t got = ::read(fd, text.data() + done, text.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path.string(), 0, std::string("read error: ") + std::strerror(errno));
    if (got == 0) break;  // shrank while reading
    done += static_cast<size_t>(got);
  }
  text.resize(done);
}

DemoSet load_demo_set(const fs::path& dir, int threads) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(dir.string(), 0, "no such demonstration-set folder");
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "not a folder (a demonstration set is a folder with task.json and CSV files)");
  const fs::path task_path = dir / "task.json";
  if (!fs::exists(task_path, ec)) throw InputError(task_path.string(), 0, "missing task.json");
  DemoSet set;
  set.task = parse_task_json(read_file(task_path), task_path.string());
  set.mp_names.resize(set.task.flows.size());

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    // Hidden files (".demo.csv", "..csv": editors' and other tools' copies) are not demonstrations.
    if (name.size() <= 4 || name.compare(name.size() - 4, 4, ".csv") != 0 || name[0] == '.') continue;
    // A folder named *.csv is not a demonstration; a FIFO or a device is refused by read_file.
    std::error_code kind;
    if (entry.is_directory(kind)) continue;
    // Every demonstration is read and written back under its name (segment, teach): one rule for both.
    if (!valid_demo_file_name(name))
      throw InputError((dir / name).string(), 0,
                       "invalid demonstration file name " + quoted_value(name) + " (" + kDemoFileNameRule + ")");
    names.push_back(name);
  }
  if (ec) throw InputError(dir.string(), 0, "cannot list folder: " + ec.message());
  std::sort(names.begin(), names.end());  // byte-wise order
  if (names.empty()) throw InputError(dir.string(), 0, "no demonstrations (*.csv files) in the folder");
  // Read and parsed in parallel, each file with its own MP numbering, each job into its own slot;
  // then, in file order, the first failure is thrown and the labels are numbered in the set, which
  // gives the ids, the set and the error of reading the files one after the other.
  std::vector<ParsedDemo> parsed(names.size());
  std::vector<std::exception_ptr> failure(names.size());
  // Each thread reads into its own buffer, kept from file to file: fresh memory costs page faults.
  std::vector<std::string> buffers(static_cast<size_t>(parallel_workers(static_cast<int>(names.size()), threads)));
  run_parallel_with_worker(static_cast<int>(names.size()), threads, [&](int i, int worker) {
    const fs::path path = dir / names[static_cast<size_t>(i)];
    try {
      std::string& text = buffers[static_cast<size_t>(worker)];
      read_file_into(path, text);
      parsed[static_cast<size_t>(i)] = parse_demo_csv(text, path.string(), set.task);
    } catch (...) {
      failure[static_cast<size_t>(i)] = std::current_exception();
    }
  });
  set.demos.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    if (failure[i]) std::rethrow_exception(failure[i]);
    const fs::path path = dir / names[i];
    Demonstration demo = number_labels(std::move(parsed[i]), set);
    demo.name = names[i];
    if (!set.demos.empty() && demo.labelled() != set.demos.front().labelled()) {
      throw InputError(path.string(), 1,
                       std::string("labels for some demonstrations but not others: this file ") +
                           (demo.labelled() ? "has" : "has no") + " label columns, " + set.demos.front().name +
                           (demo.labelled() ? " has none" : " has them"));
    }
    set.demos.push_back(std::move(demo));
  }
  const fs::path goals_path = dir / "goals.json";
  if (fs::exists(goals_path, ec)) {
    set.goals = parse_goals_json(read_file(goals_path), goals_path.string(), &set.task);
    // Goals are the labels' MPs' goals: one for an MP no demonstration is labelled with is a
    // mistake (a renamed label, the goals of another segmentation).
    if (set.labelled()) {
      for (const auto& [flow, mps] : set.goals->flows) {
        const auto& names = set.mp_names[static_cast<size_t>(set.task.flow_index(flow))];
        for (const auto& [mp, goal] : mps)
          if (std::find(names.begin(), names.end(), mp) == names.end())
            throw InputError(goals_path.string(), 0,
                             "flows." + flow + "." + mp + ": no demonstration labels flow " + quoted_value(flow) +
                                 " with MP " + quoted_value(mp));
      }
    }
  }
  return set;
}

void require_labelled(const DemoSet& set, const std::string& where, int min_demos) {
  if (static_cast<int>(set.demos.size()) < min_demos) {
    throw InputError(where, 0,
                     "needs at least " + std::to_string(min_demos) + " demonstrations for statistics, found " +
                         std::to_string(set.demos.size()));
  }
  for (const auto& demo : set.demos) {
    if (!demo.labelled()) {
      const std::string file = where.empty() ? demo.name : (fs::path(where) / demo.name).string();
      throw InputError(file, 1, "no label columns (label:<flow>); segment the set first");
    }
  }
}

std::string demo_to_csv(const DemoSet& set, const Demonstration& demo) {
  const Task& task = set.task;
  std::string out = "t";
  for (const auto& f : task.features) out += "," + f;
  if (demo.labelled())
    for (const auto& flow : task.flows) out += ",label:" + flow.name;
  out += "\n";
  const int d = static_cast<int>(task.features.size());
  for (int i = 0; i < demo.num_samples(); ++i) {
    out += number_text(demo.t[i]);
    for (int f = 0; f < d; ++f) {
      out += ',';
      out += number_text(demo.F(f, i));
    }
    if (demo.labelled()) {
      for (size_t c = 0; c < task.flows.size(); ++c) {
        out += ',';
        out += set.mp_names[c][demo.labels[c][i]];
      }
    }
    out += '\n';
  }
  return out;
}

void save_demo_set(const DemoSet& set, const fs::path& dir, bool force) {
  // Names are plain, distinct *.csv file names: nothing may escape the folder or overwrite task.json.
  std::vector<std::string> names;
  for (const auto& demo : set.demos) {
    const std::string& n = demo.name;
    if (!valid_demo_file_name(n))
      throw InputError(dir.string(), 0,
                       "invalid demonstration file name " + quoted_value(n) + " (" + kDemoFileNameRule + ")");
    names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  if (std::adjacent_find(names.begin(), names.end()) != names.end())
    throw InputError(dir.string(), 0,
                     "two demonstrations are named '" + *std::adjacent_find(names.begin(), names.end()) + "'");
  write_folder_atomically(dir, force, [&](const fs::path& tmp) {
    auto write = [](const fs::path& path, const std::string& content) {
      std::ofstream out(path, std::ios::binary);
      out << content;
      out.close();
      if (!out) throw MachineError(path.string() + ": cannot write");
    };
    write(tmp / "task.json", task_to_json(set.task));
    for (const auto& demo : set.demos) write(tmp / demo.name, demo_to_csv(set, demo));
    if (set.goals) write(tmp / "goals.json", goals_to_json(*set.goals));
  });
}

namespace {

// FNV-1a, 64 bit: stable across platforms and runs.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ULL;
    }
  }
  void count(size_t n) {
    const std::uint64_t v = n;
    bytes(&v, sizeof(v));
  }
  void str(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof(n));
    bytes(s.data(), s.size());
  }
  void num(double v) {
    if (v == 0.0) v = 0.0;  // one zero
    bytes(&v, sizeof(v));
  }
};

}  // namespace

std::uint64_t content_hash(const DemoSet& set) {
  // Every list is preceded by its length, so no two different sets serialise alike.
  Fnv1a h;
  h.str(set.task.name);
  h.num(set.task.rate_hz);
  h.count(set.task.features.size());
  for (const auto& f : set.task.features) h.str(f);
  h.count(set.task.flows.size());
  for (const auto& flow : set.task.flows) {
    h.str(flow.name);
    h.count(flow.controls.size());
    for (int i : flow.controls) h.str(set.task.features[i]);
    h.count(flow.contacts.size());
    for (int i : flow.contacts) h.str(set.task.features[i]);
    if (!flow.commands.empty()) {  // hashed only when present: sets without commands keep their hashes
      h.str("commands");
      h.count(flow.commands.size());
      for (int i : flow.commands) h.str(set.task.features[i]);
    }
  }
  h.count(set.demos.size());
  for (const auto& demo : set.demos) {
    h.str(demo.name);
    h.count(static_cast<size_t>(demo.num_samples()));
    for (int i = 0; i < demo.num_samples(); ++i) h.num(demo.t[i]);
    for (Eigen::Index i = 0; i < demo.F.size(); ++i) h.num(demo.F.data()[i]);
    h.count(demo.labels.size());
    for (size_t c = 0; c < demo.labels.size(); ++c)
      for (int id : demo.labels[c]) h.str(set.mp_names[c][id]);
  }
  // The Segmenter's goals feed the model too.
  h.count(set.goals ? 1 : 0);
  if (set.goals) {
    for (const auto& [flow, mps] : set.goals->flows) {
      h.str(flow);
      h.count(mps.size());
      for (const auto& [mp, g] : mps) {
        h.str(mp);
        h.str(g.frame);
        h.count(static_cast<size_t>(g.goal.size()));
        for (Eigen::Index i = 0; i < g.goal.size(); ++i) h.num(g.goal[i]);
      }
    }
  }
  return h.h;
}

}  // namespace seqsync
