// libFuzzer harness: `seqsync import qualisys` as a whole (issue 15). The input's first line is the
// command's options, TAB-separated: a word of flags ('s' --segmentation, 'g' --fill-gaps), then the
// --flow entries (NAME=MARKER[,MARKER]...). The rest is the folder of recordings, written as text
// (fuzz_folder.hpp): every file ending in ".tsv" is imported, in the order written, and
// <stem>_manually_segmented.json files are the segmentations --segmentation reads.
//
// Parsing the flows must throw seqsync::ConfigError or give what check() accepts; the import must
// throw InputError or ConfigError, or return a set with one demonstration per TSV, the markers'
// features and per flow its controls, each the mean of its markers (recomputed here), labelled
// exactly when --segmentation is given; that set saves and reads back with the same content hash.
// Anything else is a bug.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_folder.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_import: %s\n", what.c_str());
  std::abort();
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Each flow's controls are the mean of its markers' x/y/z features.
void check_flow_means(const seqsync::DemoSet& set, const seqsync::QualisysImportConfig& config) {
  const seqsync::Task& task = set.task;
  for (size_t c = 0; c < config.flows.size(); ++c) {
    const seqsync::FlowSpec& spec = task.flows[c];
    if (spec.name != config.flows[c].name || spec.controls.size() != 3) fail("a flow is not as given");
    for (const auto& demo : set.demos) {
      for (int axis = 0; axis < 3; ++axis) {
        const char* suffix[] = {".x", ".y", ".z"};
        Eigen::VectorXd mean = Eigen::VectorXd::Zero(demo.num_samples());
        for (const auto& m : config.flows[c].markers) {
          const int f = task.feature_index(m + suffix[axis]);
          if (f < 0) fail("a flow's marker has no feature");
          mean += demo.F.row(f).transpose();
        }
        mean /= static_cast<double>(config.flows[c].markers.size());
        const Eigen::VectorXd got = demo.F.row(spec.controls[axis]).transpose();
        for (Eigen::Index i = 0; i < mean.size(); ++i)
          if (!(std::abs(got[i] - mean[i]) <= 1e-9 * (1.0 + std::abs(mean[i]))))
            fail("a control is not its markers' mean");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t eol = text.find('\n');
  if (eol == std::string::npos) return 0;
  std::vector<std::string> options;
  std::stringstream line(text.substr(0, eol));
  for (std::string item; std::getline(line, item, '\t');) options.push_back(item);
  if (options.empty()) return 0;

  seqsync::QualisysImportConfig config;
  config.segmentation = options[0].find('s') != std::string::npos;
  config.fill_gaps = options[0].find('g') != std::string::npos;
  try {
    for (size_t k = 1; k < options.size(); ++k) {
      const seqsync::QualisysFlow flow = seqsync::parse_qualisys_flow(options[k]);
      if (flow.markers.empty()) fail("--flow: an entry without markers was accepted");
      for (const auto& m : flow.markers)
        if (m.empty() || m.find(',') != std::string::npos) fail("--flow: an empty marker or one holding a comma");
      config.flows.push_back(flow);
    }
  } catch (const seqsync::ConfigError&) {
    return 0;
  }
  const bool valid = seqsync::check(config).empty();

  const fs::path& scratch = fuzz::scratch_folder("import");
  const fs::path in = scratch / "in", out = scratch / "out";
  std::error_code ec;
  fs::remove_all(scratch, ec);
  fs::create_directories(in, ec);
  if (ec) fail("cannot create the scratch folder " + in.string());
  std::vector<fs::path> files;
  for (const std::string& name : fuzz::write_folder(text.substr(eol + 1), in))
    if (ends_with(name, ".tsv")) files.push_back(in / name);

  seqsync::DemoSet set;
  try {
    set = seqsync::import_qualisys(files, config);
  } catch (const seqsync::InputError&) {
    if (!valid) fail("a configuration check() refuses was not refused as such");
    return 0;
  } catch (const seqsync::ConfigError&) {
    if (valid && !files.empty()) fail("a valid configuration was refused");
    return 0;
  }
  if (!valid) fail("a configuration check() refuses was accepted");
  if (set.demos.size() != files.size()) fail("not one demonstration per TSV");
  if (set.task.flows.size() != config.flows.size()) fail("not one flow per --flow");
  if (set.labelled() != config.segmentation) fail("labelled without --segmentation, or not labelled with it");
  for (const auto& demo : set.demos) {
    if (!seqsync::valid_demo_file_name(demo.name)) fail("a demonstration named '" + demo.name + "'");
    if (!demo.F.allFinite() || !demo.t.allFinite()) fail("a non-finite value was imported");
  }
  check_flow_means(set, config);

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
