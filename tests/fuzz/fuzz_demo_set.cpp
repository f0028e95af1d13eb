// libFuzzer harness: whole demonstration-set folders (issue 15). The input is a folder written as
// text (fuzz_folder.hpp: files, links to /dev/zero and friends, FIFOs, any name but '/').
//
// load_demo_set must throw seqsync::InputError or return a set whose demonstrations all have
// valid file names; a labelled set of two or more demonstrations then goes through the sequence
// graphs, the synchronisation analysis (InputError allowed: the documented limits) and the learner
// (the progress classifier, fast: a model whose every node is in its flow's graph), and the set
// written with save_demo_set reads back with the same content hash. Every set of one or more
// demonstrations is also segmented (the Segmenter, labels ignored; InputError allowed): every
// sample of every flow gets an MP of the segmentation, each MP has a goal, and the set labelled
// with the segmentation saves and reads back the same. Anything else is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "fuzz_folder.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_demo_set: %s\n", what.c_str());
  std::abort();
}

// What loads is written to `dir` and reads back the same.
void save_and_read_back(const seqsync::DemoSet& set, const fs::path& dir) {
  try {
    seqsync::save_demo_set(set, dir, false);
  } catch (const std::exception& e) {
    fail(std::string("a loaded set cannot be saved: ") + e.what());
  }
  try {
    const seqsync::DemoSet again = seqsync::load_demo_set(dir);
    if (seqsync::content_hash(again) != seqsync::content_hash(set)) fail("the saved set reads back different");
  } catch (const seqsync::InputError& e) {
    fail(std::string("the saved set does not read back: ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fs::path& scratch = fuzz::scratch_folder("demo-set");
  const fs::path in = scratch / "in", out = scratch / "out";
  std::error_code ec;
  fs::remove_all(scratch, ec);
  fs::create_directories(in, ec);
  if (ec) fail("cannot create the scratch folder " + in.string());
  fuzz::write_folder(text, in);

  seqsync::DemoSet set;
  try {
    set = seqsync::load_demo_set(in);
  } catch (const seqsync::InputError&) {
    return 0;  // refused with FILE[:LINE]: fine
  }
  for (const auto& demo : set.demos)
    if (!seqsync::valid_demo_file_name(demo.name)) fail("a demonstration named '" + demo.name + "' was loaded");

  if (set.labelled() && set.demos.size() >= 2) {
    try {
      const auto graphs = seqsync::build_sequence_graphs(set);
      const seqsync::SyncAnalysis analysis =
          seqsync::find_sync_points(graphs, static_cast<int>(set.demos.size()), seqsync::SyncConfig{}, in.string());
      for (const auto& [a, b] : analysis.sync_points)
        if (graphs[a.flow].find(a) == nullptr || graphs[b.flow].find(b) == nullptr)
          fail("a synchronisation point names a transition that is not in the graphs");
      seqsync::LearnerConfig config;
      config.classifier.type = seqsync::ClassifierType::progress;
      config.threads = 1;
      const seqsync::SkillModel model = seqsync::learn(set, graphs, analysis, config);
      if (model.flows.size() != set.task.flows.size()) fail("a model with the wrong number of flows");
      for (size_t c = 0; c < model.flows.size(); ++c)
        if (model.flows[c].nodes.size() != graphs[c].nodes.size()) fail("a model node per graph node: not so");
    } catch (const seqsync::InputError&) {
      // a documented limit
    }
  }

  save_and_read_back(set, out);

  if (!set.demos.empty()) {
    seqsync::SegmenterConfig config;
    config.threads = 1;
    seqsync::Segmentation segmentation;
    try {
      segmentation = seqsync::segment(set, config);
    } catch (const seqsync::InputError&) {
      return 0;  // refused naming the set's file
    }
    if (segmentation.flows.size() != set.task.flows.size()) fail("segment: not one segmentation per flow");
    for (const auto& flow : segmentation.flows) {
      if (flow.goals.size() != flow.mp_names.size()) fail("segment: not one goal per MP");
      if (flow.labels.size() != set.demos.size()) fail("segment: not one label row per demonstration");
      for (size_t d = 0; d < set.demos.size(); ++d) {
        if (flow.labels[d].size() != static_cast<size_t>(set.demos[d].num_samples()))
          fail("segment: not one label per sample");
        for (int mp : flow.labels[d])
          if (mp < 0 || mp >= static_cast<int>(flow.mp_names.size())) fail("segment: a label that is not an MP");
      }
    }
    const fs::path segmented = scratch / "segmented";
    save_and_read_back(seqsync::apply_segmentation(set, segmentation), segmented);
  }
  return 0;
}
