// HDF5 episode import (ALOHA, robomimic) with Debian's libhdf5 C API: every HDF5 handle in RAII,
// HDF5's own error printing off, its failures turned into InputError naming file and dataset path.
#include "seqsync/segment/hdf5_import.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

#include "seqsync/data/error.hpp"
#include "seqsync/data/input_file.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

// The most doubles one dataset may hold (1 GiB, as kMaxInputFileBytes): a hostile file can declare
// any shape without storing it.
constexpr unsigned long long kMaxDatasetValues = (1ULL << 30) / sizeof(double);
// How many times smaller than its values a dataset's storage may be (compression; joint positions
// compress a few-fold, a constant column more).
constexpr unsigned long long kMaxCompression = 1000;
// Robots of a robomimic file (flows), at most.
constexpr int kMaxRobots = 16;
// A gripper moves when its range over the set exceeds this many times its noise (opening_noise; a
// gripper that holds still spans a few noise deviations).
constexpr double kGripperMotionNoiseFactor = 20.0;

// One HDF5 identifier, closed with its kind's close function.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Hid& operator=(Hid&& other) noexcept {
    std::swap(id_, other.id_);
    std::swap(close_, other.close_);
    return *this;
  }
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The deepest description on HDF5's error stack (the most specific: "truncated file: ...",
// "required filter 'lzf' is not registered"), then the stack cleared.
std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
        // The plugin loader's own entries ("can't open directory: .../plugins") explain less than
        // the one above them ("required filter 'lzf' is not registered").
        const bool plugin_search = err->func_name != nullptr && std::string_view(err->func_name).substr(0, 4) == "H5PL";
        if (err->desc != nullptr && err->desc[0] != '\0' && !plugin_search)
          *static_cast<std::string*>(data) = err->desc;
        return 0;
      },
      &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail.empty() ? "HDF5 error" : detail;
}

// Failures of one file, all as "FILE: PATH: message".
struct Hdf5File {
  std::string file;
  Hid id{-1, H5Fclose};

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file, 0, path.empty() ? message : path + ": " + message);
  }
};

const char* type_class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "floating-point";
    case H5T_STRING:
      return "string";
    case H5T_BITFIELD:
      return "bit-field";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_COMPOUND:
      return "compound";
    case H5T_REFERENCE:
      return "reference";
    case H5T_ENUM:
      return "enum";
    case H5T_VLEN:
      return "variable-length";
    case H5T_ARRAY:
      return "array";
    default:
      return "unknown";
  }
}

// The members of a group, for a message: the first ten names, then how many in all.
std::string member_list(hid_t group) {
  H5G_info_t info{};
  if (H5Gget_info(group, &info) < 0) return hdf5_error_detail();
  std::string list;
  constexpr hsize_t kShown = 10;
  for (hsize_t i = 0; i < info.nlinks && i < kShown; ++i) {
    char name[256] = {};
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof(name), H5P_DEFAULT) < 0) {
      H5Eclear2(H5E_DEFAULT);
      continue;
    }
    list += (list.empty() ? "" : ", ") + quoted_value(name);
  }
  if (info.nlinks > kShown) list += ", ... (" + std::to_string(info.nlinks) + " in all)";
  return list.empty() ? "nothing" : list;
}

enum class Kind { missing, group, dataset, other };

// What `path` (absolute, "/a/b/c") names in the file; every link on the way must be a hard or soft
// link inside the file (an external link, to another file, is refused, not followed).
Kind object_kind(const Hdf5File& f, const std::string& path) {
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    const htri_t exists = H5Lexists(f.id.get(), prefix.c_str(), H5P_DEFAULT);
    if (exists < 0) f.fail(path, "cannot be looked up: " + hdf5_error_detail());
    if (exists == 0) return Kind::missing;
    H5L_info_t link{};
    if (H5Lget_info(f.id.get(), prefix.c_str(), &link, H5P_DEFAULT) < 0)
      f.fail(prefix, "cannot be read: " + hdf5_error_detail());
    if (link.type != H5L_TYPE_HARD && link.type != H5L_TYPE_SOFT)
      f.fail(prefix, "is an external or user-defined link (to another file): not followed");
    const Hid obj(H5Oopen(f.id.get(), prefix.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.valid()) f.fail(prefix, "cannot be opened: " + hdf5_error_detail());
    const H5I_type_t type = H5Iget_type(obj.get());
    if (pos == std::string::npos)
      return type == H5I_GROUP ? Kind::group : type == H5I_DATASET ? Kind::dataset : Kind::other;
    if (type != H5I_GROUP) return Kind::missing;
  }
  return Kind::missing;
}

// "/a/b/c" -> "/a/b" ("/" for "/a").
std::string parent_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == 0 ? "/" : path.substr(0, slash);
}

// A missing dataset: what the layout needs, and what the nearest existing group holds.
[[noreturn]] void fail_missing(const Hdf5File& f, const std::string& path, const std::string& needed) {
  std::string parent = parent_of(path);
  while (parent != "/" && object_kind(f, parent) != Kind::group) parent = parent_of(parent);
  const Hid group(H5Gopen2(f.id.get(), parent.c_str(), H5P_DEFAULT), H5Gclose);
  const std::string has = group.valid() ? member_list(group.get()) : hdf5_error_detail();
  f.fail(path,
         "missing: " + needed + " (" + (parent == "/" ? std::string("the file's root") : parent) + " has " + has + ")");
}

// A 2-D floating-point dataset of T x C values as a C x T matrix (one column per sample).
// `cols` -1 accepts any column count >= 1; `rows` -1 any T >= 2. Every value must be finite and
// within +-kMaxValueMagnitude.
Eigen::MatrixXd read_matrix(const Hdf5File& f, const std::string& path, long long rows, long long cols,
                            const std::string& shape_note) {
  const Hid ds(H5Dopen2(f.id.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) f.fail(path, "cannot be opened: " + hdf5_error_detail());
  const Hid type(H5Dget_type(ds.get()), H5Tclose);
  if (!type.valid()) f.fail(path, "cannot read its type: " + hdf5_error_detail());
  const H5T_class_t cls = H5Tget_class(type.get());
  const size_t size = H5Tget_size(type.get());
  if (cls != H5T_FLOAT || (size != 4 && size != 8))
    f.fail(path, "expected 32- or 64-bit floating-point values, found " + std::to_string(size * 8) + "-bit " +
                     type_class_name(cls) + " values");
  const Hid space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.valid()) f.fail(path, "cannot read its shape: " + hdf5_error_detail());
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) f.fail(path, "cannot read its shape: " + hdf5_error_detail());
  hsize_t dims[H5S_MAX_RANK] = {};
  if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    f.fail(path, "cannot read its shape: " + hdf5_error_detail());
  std::string found;
  for (int k = 0; k < rank; ++k) found += (k == 0 ? "" : " x ") + std::to_string(dims[k]);
  if (rank == 0) found = "a scalar";
  const std::string expected = "expected shape " + (rows < 0 ? std::string("T") : "T = " + std::to_string(rows)) +
                               " x " + (cols < 0 ? std::string("N") : std::to_string(cols)) + shape_note;
  if (rank != 2 || (cols >= 0 && dims[1] != static_cast<hsize_t>(cols)) ||
      (rows >= 0 && dims[0] != static_cast<hsize_t>(rows)) || dims[1] == 0)
    f.fail(path, expected + ", found " + found);
  if (dims[0] < 2) f.fail(path, expected + " with at least 2 samples, found " + found);
  if (dims[0] > kMaxDatasetValues / dims[1])
    f.fail(path, found + " values, more than the limit of " + std::to_string(kMaxDatasetValues) +
                     " (1 GiB of doubles) for a dataset (docs/formats.md, \"Limits\")");
  // A declared shape costs a file nothing: before allocating, the values must be stored (a
  // dataset never written reads as its fill value), at most kMaxCompression-fold compressed.
  const hsize_t stored = H5Dget_storage_size(ds.get());
  const unsigned long long bytes = dims[0] * dims[1] * size;
  if (stored == 0) f.fail(path, found + " values declared, none stored (the dataset was never written)");
  if (bytes / kMaxCompression > stored)
    f.fail(path, found + " values declared (" + std::to_string(bytes) + " bytes) in " + std::to_string(stored) +
                     " bytes stored: more than " + std::to_string(kMaxCompression) +
                     "-fold compression, not a recording");
  // Row-major T x C is column-major C x T: read straight into the matrix.
  Eigen::MatrixXd M(static_cast<Eigen::Index>(dims[1]), static_cast<Eigen::Index>(dims[0]));
  if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, M.data()) < 0)
    f.fail(path, "cannot be read: " + hdf5_error_detail());
  for (Eigen::Index i = 0; i < M.cols(); ++i)
    for (Eigen::Index j = 0; j < M.rows(); ++j) {
      const double v = M(j, i);
      if (!std::isfinite(v) || std::abs(v) > kMaxValueMagnitude) {
        char what[160];
        std::snprintf(what, sizeof(what), "row %lld, column %lld is %g: values must be finite and within +-1e100",
                      static_cast<long long>(i), static_cast<long long>(j), v);
        f.fail(path, what);
      }
    }
  return M;
}

Hdf5File open_hdf5(const std::filesystem::path& path) {
  Hdf5File f;
  f.file = path.string();
  // The file is opened by HDF5 itself: never read whole (an ALOHA episode with its camera images
  // is gigabytes), so any size, but only a regular file (a FIFO would block).
  if (require_regular_file(path, std::numeric_limits<std::uintmax_t>::max()) == 0)
    f.fail("", "is empty, expected an HDF5 file");
  const htri_t is_hdf5 = H5Fis_hdf5(f.file.c_str());
  if (is_hdf5 <= 0) {
    H5Eclear2(H5E_DEFAULT);
    f.fail("", "not an HDF5 file (no HDF5 signature)");
  }
  f.id = Hid(H5Fopen(f.file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.id.valid()) f.fail("", "cannot be opened as HDF5: " + hdf5_error_detail());
  return f;
}

// One episode read from a file: its arrays in feature order (C x T) and each flow's gripper
// opening (T values).
struct Episode {
  std::string name;  // the CSV's name
  Eigen::MatrixXd values;
  std::vector<Eigen::VectorXd> openings;
};

// The column layout all episodes of the set share, fixed by the first one.
struct Columns {
  std::vector<std::string> flows;
  std::vector<std::vector<std::string>> features;  // per flow: its array features, in order
  std::vector<std::vector<int>> joints;            // per flow: indices (into the array features) of its controls
  std::vector<std::string> first;                  // per flow: "FILE:PATH" of the first episode, for messages
};

constexpr int kAlohaColumns = 14;

Episode read_aloha(const std::filesystem::path& path, Columns& columns) {
  const Hdf5File f = open_hdf5(path);
  const std::string qpos = "/observations/qpos";
  const std::string note = " (left arm joints 0-5, left gripper 6, right arm joints 7-12, right gripper 13)";
  const Kind kind = object_kind(f, qpos);
  if (kind == Kind::missing) fail_missing(f, qpos, "the aloha layout needs the joint positions, a T x 14 dataset");
  if (kind != Kind::dataset) f.fail(qpos, "expected a T x 14 dataset, found a group");
  Episode ep;
  ep.values = read_matrix(f, qpos, -1, kAlohaColumns, note);
  const auto T = static_cast<long long>(ep.values.cols());
  // Checked, not imported: /action is the leader arms' command (qpos is what the robot did), and
  // the Segmenter takes speeds from the positions themselves.
  for (const char* optional : {"/action", "/observations/qvel"}) {
    const Kind found = object_kind(f, optional);
    if (found == Kind::missing) continue;
    if (found != Kind::dataset) f.fail(optional, "expected a T x 14 dataset, found a group");
    read_matrix(f, optional, T, kAlohaColumns, " as " + qpos);
  }
  if (columns.flows.empty()) {
    for (const char* arm : {"left", "right"}) {
      columns.flows.emplace_back(arm);
      columns.features.emplace_back();
      columns.joints.emplace_back();
      for (int j = 0; j < 6; ++j) {
        columns.joints.back().push_back(j);
        columns.features.back().push_back(std::string(arm) + ".j" + std::to_string(j));
      }
      columns.features.back().push_back(std::string(arm) + ".gripper");
    }
  }
  ep.openings = {ep.values.row(6).transpose(), ep.values.row(13).transpose()};
  ep.name = path.stem().string() + ".csv";
  return ep;
}

// demo_N groups in the order of N, then any other group by name (robomimic writes demo_0 ...).
std::vector<std::string> robomimic_demos(const Hdf5File& f) {
  if (object_kind(f, "/data") != Kind::group)
    fail_missing(f, "/data", "the robomimic layout needs the group of demonstrations, data/demo_0, data/demo_1, ...");
  const Hid data(H5Gopen2(f.id.get(), "/data", H5P_DEFAULT), H5Gclose);
  if (!data.valid()) f.fail("/data", "cannot be opened: " + hdf5_error_detail());
  H5G_info_t info{};
  if (H5Gget_info(data.get(), &info) < 0) f.fail("/data", "cannot be read: " + hdf5_error_detail());
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(data.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) f.fail("/data", "cannot list its members: " + hdf5_error_detail());
    std::string name(static_cast<size_t>(len), '\0');
    H5Lget_name_by_idx(data.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    if (object_kind(f, "/data/" + name) == Kind::group) names.push_back(name);
  }
  if (names.empty()) f.fail("/data", "no demonstrations (groups demo_0, demo_1, ...)");
  // The number of demo_N, or -1.
  const auto number = [](const std::string& s) -> long long {
    if (s.size() < 6 || s.compare(0, 5, "demo_") != 0 || s.size() > 5 + 15) return -1;
    long long n = 0;
    for (size_t k = 5; k < s.size(); ++k) {
      if (s[k] < '0' || s[k] > '9') return -1;
      n = 10 * n + (s[k] - '0');
    }
    return n;
  };
  std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    const long long na = number(a), nb = number(b);
    if ((na < 0) != (nb < 0)) return na >= 0;
    return na != nb ? na < nb : a < b;
  });
  return names;
}

std::vector<Episode> read_robomimic(const std::filesystem::path& path, Columns& columns) {
  const Hdf5File f = open_hdf5(path);
  std::vector<Episode> episodes;
  for (const std::string& demo : robomimic_demos(f)) {
    const std::string obs = "/data/" + demo + "/obs";
    int robots = 0;
    while (robots <= kMaxRobots &&
           object_kind(f, obs + "/robot" + std::to_string(robots) + "_joint_pos") != Kind::missing)
      ++robots;
    if (robots == 0)
      fail_missing(f, obs + "/robot0_joint_pos", "the robomimic layout needs each robot's joint positions, T x J");
    if (robots > kMaxRobots) f.fail(obs, "more than " + std::to_string(kMaxRobots) + " robots (robot0_joint_pos ...)");
    if (!columns.flows.empty() && robots != static_cast<int>(columns.flows.size()))
      f.fail(obs, std::to_string(robots) + (robots == 1 ? " robot" : " robots") + " (robot0_joint_pos ...), but " +
                      columns.first[0] + " has " + std::to_string(columns.flows.size()));
    Episode ep;
    ep.name = path.stem().string() + "_" + demo + ".csv";
    if (!valid_demo_file_name(ep.name))
      f.fail("/data/" + demo, "its demonstration would be named " + quoted_value(ep.name) +
                                  ", which is not a demonstration file name (" + kDemoFileNameRule + ")");
    std::vector<Eigen::MatrixXd> blocks;
    long long T = -1;
    const bool first = columns.flows.empty();
    for (int r = 0; r < robots; ++r) {
      const std::string robot = "robot" + std::to_string(r);
      const std::string joints = obs + "/" + robot + "_joint_pos", gripper = obs + "/" + robot + "_gripper_qpos";
      if (object_kind(f, joints) != Kind::dataset) f.fail(joints, "expected a dataset, found a group");
      if (object_kind(f, gripper) != Kind::dataset)
        fail_missing(f, gripper, "the robomimic layout needs each robot's gripper joint positions, T x G");
      const long long J = first ? -1 : static_cast<long long>(columns.joints[static_cast<size_t>(r)].size());
      const long long G = first ? -1 : static_cast<long long>(columns.features[static_cast<size_t>(r)].size()) - J;
      Eigen::MatrixXd q =
          read_matrix(f, joints, T, J, first ? "" : " (as " + columns.first[static_cast<size_t>(r)] + ")");
      T = q.cols();
      Eigen::MatrixXd g = read_matrix(f, gripper, T, G, " as " + joints);
      if (first) {
        columns.flows.push_back(robot);
        columns.first.push_back(f.file + ":" + joints);
        columns.features.emplace_back();
        columns.joints.emplace_back();
        for (Eigen::Index j = 0; j < q.rows(); ++j) {
          columns.joints.back().push_back(static_cast<int>(j));
          columns.features.back().push_back(robot + ".j" + std::to_string(j));
        }
        for (Eigen::Index j = 0; j < g.rows(); ++j)
          columns.features.back().push_back(robot + ".gripper" + std::to_string(j));
      }
      // The opening: the mean absolute gripper joint position (a parallel gripper's two fingers
      // move in opposite directions, a Robotiq's mimic joints with either sign).
      ep.openings.push_back(g.cwiseAbs().colwise().mean().transpose());
      blocks.push_back(std::move(q));
      blocks.push_back(std::move(g));
    }
    Eigen::Index rows = 0;
    for (const auto& b : blocks) rows += b.rows();
    ep.values.resize(rows, T);
    rows = 0;
    for (const auto& b : blocks) {
      ep.values.middleRows(rows, b.rows()) = b;
      rows += b.rows();
    }
    episodes.push_back(std::move(ep));
  }
  return episodes;
}

// The gripper signal's noise: the root mean square of its deviation from its running median over
// 5 samples (centred; 3 and 1 at the ends). A median keeps the gripper's own moves (a ramp, even a one-sample step) and
// removes noise, including a quantised reading's occasional one-step jitter, which a median of the sample-to-sample
// changes would miss (it is 0 when fewer than half the samples jitter).
double opening_noise(const std::vector<Episode>& episodes, size_t flow) {
  double sum = 0.0;
  long long count = 0;
  for (const auto& ep : episodes) {
    const Eigen::VectorXd& g = ep.openings[flow];
    const Eigen::Index n = g.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      // Centred, narrower at the ends (the first and last sample are their own median).
      const Eigen::Index half = std::min<Eigen::Index>({2, i, n - 1 - i});
      double window[5];
      int k = 0;
      for (Eigen::Index j = i - half; j <= i + half; ++j) window[k++] = g[j];
      std::nth_element(window, window + k / 2, window + k);
      const double r = g[i] - window[k / 2];
      sum += r * r;
      ++count;
    }
  }
  return count == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(count));
}

// The episodes of one file, read by the layout's reader (`columns`: those of the files before).
std::vector<Episode> read_episodes(const std::filesystem::path& path, Hdf5Layout layout, Columns& columns) {
  if (layout == Hdf5Layout::aloha) return {read_aloha(path, columns)};
  return read_robomimic(path, columns);
}

// ---- one file in a child process: a crash inside libhdf5 becomes an InputError ----

// The child's answer, as bytes through a pipe: 'R' and the columns and episodes, or 'E' and an
// InputError's message, or 'M' (out of memory).
class ByteWriter {
 public:
  void raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  void count(std::uint64_t n) { raw(&n, sizeof n); }
  void text(const std::string& s) {
    count(s.size());
    raw(s.data(), s.size());
  }
  void texts(const std::vector<std::string>& v) {
    count(v.size());
    for (const auto& s : v) text(s);
  }
  void matrix(const Eigen::MatrixXd& m) {
    count(static_cast<std::uint64_t>(m.rows()));
    count(static_cast<std::uint64_t>(m.cols()));
    raw(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  void raw(void* p, size_t n) {
    if (n > bytes_.size() - pos_) throw MachineError("import hdf5: the reading process's answer is cut short");
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
  }
  std::uint64_t count() {
    std::uint64_t n = 0;
    raw(&n, sizeof n);
    return n;
  }
  std::string text() {
    std::string s(checked(count(), 1), '\0');
    raw(s.data(), s.size());
    return s;
  }
  std::vector<std::string> texts() {
    std::vector<std::string> v(checked(count(), sizeof(std::uint64_t)));
    for (auto& s : v) s = text();
    return v;
  }
  Eigen::MatrixXd matrix() {
    const std::uint64_t rows = count(), cols = count();
    if (cols != 0 && rows > (bytes_.size() - pos_) / sizeof(double) / cols)
      throw MachineError("import hdf5: the reading process's answer is cut short");
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    raw(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
    return m;
  }

 private:
  // n items of at least `item` bytes each must fit in what is left.
  size_t checked(std::uint64_t n, size_t item) const {
    if (n > (bytes_.size() - pos_) / item) throw MachineError("import hdf5: the reading process's answer is cut short");
    return static_cast<size_t>(n);
  }
  const std::string& bytes_;
  size_t pos_ = 0;
};

void write_columns(ByteWriter& w, const Columns& c) {
  w.texts(c.flows);
  w.texts(c.first);
  w.count(c.features.size());
  for (size_t k = 0; k < c.features.size(); ++k) {
    w.texts(c.features[k]);
    w.count(c.joints[k].size());
    for (int j : c.joints[k]) w.count(static_cast<std::uint64_t>(j));
  }
}

Columns read_columns(ByteReader& r) {
  Columns c;
  c.flows = r.texts();
  c.first = r.texts();
  const std::uint64_t flows = r.count();
  for (std::uint64_t k = 0; k < flows; ++k) {
    c.features.push_back(r.texts());
    c.joints.emplace_back();
    const std::uint64_t joints = r.count();
    for (std::uint64_t j = 0; j < joints && j <= c.features.back().size(); ++j)
      c.joints.back().push_back(static_cast<int>(r.count()));
  }
  return c;
}

// Writes all of `bytes` to `fd` (in the child; no exceptions).
bool write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// read_episodes in a child process: libhdf5 (1.10.8) can crash inside itself on a malformed file
// (fuzz_import_hdf5 found a NULL read in H5Gget_info after 2,000 inputs), and a damaged recording is
// bad input, exit 2, not a crash of seqsync. The child has the parent's memory (fork), so it
// starts from the same columns; it answers through a pipe and ends with _exit.
std::vector<Episode> read_episodes_isolated(const std::filesystem::path& path, Hdf5Layout layout, Columns& columns) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw MachineError(std::string("import hdf5: pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw MachineError(std::string("import hdf5: fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    ByteWriter w;
    try {
      Columns c = columns;
      const std::vector<Episode> episodes = read_episodes(path, layout, c);
      w.raw("R", 1);
      write_columns(w, c);
      w.count(episodes.size());
      for (const auto& ep : episodes) {
        w.text(ep.name);
        w.matrix(ep.values);
        w.count(ep.openings.size());
        for (const auto& o : ep.openings) w.matrix(o);
      }
    } catch (const InputError& e) {
      w.bytes() = "E" + e.message();
    } catch (const std::bad_alloc&) {
      w.bytes() = "M";
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(write_all(fds[1], w.bytes()) ? 0 : 4);
  }
  ::close(fds[1]);
  std::string answer;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw InputError(path.string(), 0,
                     std::string("libhdf5 crashed reading it (") + ::strsignal(WTERMSIG(status)) + ", signal " +
                         std::to_string(WTERMSIG(status)) + "): a damaged or malformed HDF5 file");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || answer.empty())
    throw MachineError("import hdf5: the process reading " + path.string() + " failed (exit " +
                       std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (answer[0] == 'E') throw InputError(path.string(), 0, answer.substr(1));
  if (answer[0] == 'M') throw std::bad_alloc();
  ByteReader r(answer);
  char tag = 0;
  r.raw(&tag, 1);
  columns = read_columns(r);
  std::vector<Episode> episodes;
  for (std::uint64_t k = 0, n = r.count(); k < n; ++k) {
    Episode ep;
    ep.name = r.text();
    ep.values = r.matrix();
    for (std::uint64_t j = 0, m = r.count(); j < m; ++j) ep.openings.emplace_back(r.matrix());
    episodes.push_back(std::move(ep));
  }
  return episodes;
}

}  // namespace

double default_rate_hz(Hdf5Layout layout) { return layout == Hdf5Layout::aloha ? 50.0 : 20.0; }

const char* layout_name(Hdf5Layout layout) { return layout == Hdf5Layout::aloha ? "aloha" : "robomimic"; }

std::string check(const Hdf5ImportConfig& config) {
  if (!(std::isfinite(config.rate_hz) && config.rate_hz >= 0.0 && config.rate_hz <= 1e6))
    return "--rate: must be a positive number of Hz, at most 1e6";
  if (config.gripper_threshold &&
      !(std::isfinite(*config.gripper_threshold) && std::abs(*config.gripper_threshold) <= kMaxValueMagnitude))
    return "--gripper-threshold: must be a finite number";
  if (!(config.gripper_hysteresis >= 0.0 && config.gripper_hysteresis < 0.5))
    return "--gripper-hysteresis: must be in [0, 0.5)";
  return "";
}

Eigen::VectorXd grasp_signal(const Eigen::VectorXd& opening, double threshold, double band, GripperClosed closed) {
  // Mirrored for a gripper that is closed high: closed below -threshold of -opening.
  const double sign = closed == GripperClosed::low ? 1.0 : -1.0;
  Eigen::VectorXd grasp(opening.size());
  bool is_closed = opening.size() > 0 && sign * opening[0] < sign * threshold;
  for (Eigen::Index i = 0; i < opening.size(); ++i) {
    const double g = sign * opening[i], thr = sign * threshold;
    if (is_closed && g > thr + band)
      is_closed = false;
    else if (!is_closed && g < thr - band)
      is_closed = true;
    grasp[i] = is_closed ? 1.0 : 0.0;
  }
  return grasp;
}

DemoSet import_hdf5(const std::vector<std::filesystem::path>& files, const Hdf5ImportConfig& config) {
  if (std::string s = check(config); !s.empty()) throw ConfigError(s);
  if (files.empty()) throw ConfigError("no HDF5 files to import");
  // HDF5 prints its error stack to stderr by default; its failures become InputErrors instead.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);

  std::vector<std::filesystem::path> sorted = files;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.stem().string() < b.stem().string(); });
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].stem() == sorted[k - 1].stem())
      throw InputError(sorted[k].string(), 0,
                       "same name as " + sorted[k - 1].string() + ": both would give demonstrations named " +
                           sorted[k].stem().string() + (config.layout == Hdf5Layout::aloha ? ".csv" : "_*.csv"));
  Columns columns;
  std::vector<Episode> episodes;
  for (const auto& path : sorted) {
    // Each ALOHA episode becomes <stem>.csv: a name the set's reader and writer take.
    if (const std::string name = path.stem().string() + ".csv";
        config.layout == Hdf5Layout::aloha && !valid_demo_file_name(name))
      throw InputError(path.string(), 0,
                       "its demonstration would be named " + quoted_value(name) +
                           ", which is not a demonstration file name (" + kDemoFileNameRule + "): rename the file");
    for (auto& ep : config.isolate ? read_episodes_isolated(path, config.layout, columns)
                                   : read_episodes(path, config.layout, columns))
      episodes.push_back(std::move(ep));
  }
  std::sort(episodes.begin(), episodes.end(), [](const Episode& a, const Episode& b) { return a.name < b.name; });
  for (size_t k = 1; k < episodes.size(); ++k)
    if (episodes[k].name == episodes[k - 1].name)
      throw InputError(sorted.front().string(), 0, "two episodes would both become " + quoted_value(episodes[k].name));

  DemoSet set;
  Task& task = set.task;
  task.name = layout_name(config.layout);
  task.rate_hz = config.rate_hz > 0.0 ? config.rate_hz : default_rate_hz(config.layout);
  int offset = 0;
  for (size_t c = 0; c < columns.flows.size(); ++c) {
    FlowSpec flow;
    flow.name = columns.flows[c];
    // Controls: the arm's joints and its gripper's (ALOHA's /action commands all of them): a grasp
    // with the arm still is the gripper's own movement, so the Segmenter cuts at its onset.
    for (int j = 0; j < static_cast<int>(columns.features[c].size()); ++j) flow.controls.push_back(offset + j);
    for (const auto& name : columns.features[c]) task.features.push_back(name);
    offset += static_cast<int>(columns.features[c].size());
    task.flows.push_back(std::move(flow));
  }
  for (size_t c = 0; c < columns.flows.size(); ++c) {
    task.flows[c].contacts.push_back(static_cast<int>(task.features.size()));
    task.features.push_back(columns.flows[c] + ".grasp");
  }
  set.mp_names.resize(task.flows.size());

  // Each gripper's threshold and hysteresis band from the whole set.
  std::vector<double> threshold(columns.flows.size()), band(columns.flows.size());
  for (size_t c = 0; c < columns.flows.size(); ++c) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& ep : episodes) {
      lo = std::min(lo, ep.openings[c].minCoeff());
      hi = std::max(hi, ep.openings[c].maxCoeff());
    }
    band[c] = config.gripper_hysteresis * (hi - lo);
    if (config.gripper_threshold) {
      threshold[c] = *config.gripper_threshold;
    } else if (hi - lo > kGripperMotionNoiseFactor * opening_noise(episodes, c)) {
      threshold[c] = 0.5 * (lo + hi);
    } else {
      // A gripper that never moves (only noise): open throughout.
      threshold[c] = config.gripper_closed == GripperClosed::low ? -std::numeric_limits<double>::infinity()
                                                                 : std::numeric_limits<double>::infinity();
      band[c] = 0.0;
    }
  }

  const auto d = static_cast<Eigen::Index>(task.features.size());
  for (auto& ep : episodes) {
    Demonstration demo;
    demo.name = ep.name;
    const Eigen::Index n = ep.values.cols();
    demo.t.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) demo.t[i] = static_cast<double>(i) / task.rate_hz;
    demo.F.resize(d, n);
    demo.F.topRows(ep.values.rows()) = ep.values;
    for (size_t c = 0; c < columns.flows.size(); ++c)
      demo.F.row(task.flows[c].contacts[0]) =
          grasp_signal(ep.openings[c], threshold[c], band[c], config.gripper_closed).transpose();
    set.demos.push_back(std::move(demo));
  }
  return set;
}

}  // namespace seqsync
