// libFuzzer harness: `seqsync import hdf5` on one hostile file. The input's first byte picks the
// layout (even: aloha, odd: robomimic); the rest is written as episode.hdf5 and imported.
//
// The import must throw InputError (naming the file) or return a set in which every flow's controls
// and grasp are features, every value is finite, every grasp 0 or 1, the time column i / rate, and
// that saves and reads back with the same content hash. Anything else is a bug. libhdf5 itself is
// not instrumented (Debian's build): a crash inside it is HDF5's, reported as found.
#include <hdf5.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "fuzz_folder.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/hdf5_import.hpp"

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_import_hdf5: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  seqsync::Hdf5ImportConfig config;
  config.layout = data[0] % 2 == 0 ? seqsync::Hdf5Layout::aloha : seqsync::Hdf5Layout::robomimic;
  config.isolate = false;  // in this process: coverage, and crashes inside libhdf5 are seen

  const fs::path& scratch = fuzz::scratch_folder("import-hdf5");
  const fs::path file = scratch / "episode.hdf5", out = scratch / "out";
  std::error_code ec;
  fs::remove_all(scratch, ec);
  fs::create_directories(scratch, ec);
  if (ec) fail("cannot create the scratch folder " + scratch.string());
  {
    std::ofstream f(file, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    if (!f) fail("cannot write " + file.string());
  }

  // Every HDF5 identifier the import opened is closed again, whatever it found.
  const auto check_closed = [] {
    if (const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); open != 0)
      fail(std::to_string(open) + " HDF5 identifiers left open");
  };
  seqsync::DemoSet set;
  try {
    set = seqsync::import_hdf5({file}, config);
  } catch (const seqsync::InputError& e) {
    if (e.file() != file.string()) fail("an error names another file: " + std::string(e.what()));
    check_closed();
    return 0;
  }
  check_closed();
  const seqsync::Task& task = set.task;
  if (set.demos.empty() || task.flows.empty()) fail("a set without demonstrations or flows");
  if (config.layout == seqsync::Hdf5Layout::aloha && (set.demos.size() != 1 || task.flows.size() != 2))
    fail("an aloha episode is not one demonstration of two flows");
  if (task.rate_hz != seqsync::default_rate_hz(config.layout)) fail("not the layout's rate");
  for (const auto& flow : task.flows) {
    if (flow.controls.empty() || flow.contacts.size() != 1) fail("a flow without joints or grasp");
    for (const int f : flow.controls)
      if (f < 0 || f >= static_cast<int>(task.features.size())) fail("a control out of range");
  }
  for (const auto& demo : set.demos) {
    if (!seqsync::valid_demo_file_name(demo.name)) fail("a demonstration named '" + demo.name + "'");
    if (demo.F.rows() != static_cast<Eigen::Index>(task.features.size()) || demo.F.cols() != demo.t.size())
      fail("a feature matrix of the wrong shape");
    if (!demo.F.allFinite()) fail("a non-finite value was imported");
    for (Eigen::Index i = 0; i < demo.t.size(); ++i)
      if (demo.t[i] != static_cast<double>(i) / task.rate_hz) fail("t is not i / rate");
    for (const auto& flow : task.flows)
      for (Eigen::Index i = 0; i < demo.F.cols(); ++i) {
        const double g = demo.F(flow.contacts[0], i);
        if (g != 0.0 && g != 1.0) fail("a grasp that is neither 0 nor 1");
      }
  }
  try {
    seqsync::save_demo_set(set, out, false);
  } catch (const std::exception& e) {
    fail(std::string("an imported set cannot be saved: ") + e.what());
  }
  try {
    if (seqsync::content_hash(seqsync::load_demo_set(out)) != seqsync::content_hash(set))
      fail("the saved set reads back different");
  } catch (const seqsync::InputError& e) {
    fail(std::string("the saved set does not read back: ") + e.what());
  }
  return 0;
}
