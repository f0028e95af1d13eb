// libFuzzer harness: whole demonstration-set folders (issue 15). The input is a folder written as
// text, one file after a line "--- NAME" each; "--- @NAME TARGET" makes NAME a symbolic link to
// TARGET (a name in the folder, /dev/zero or /dev/null) and "--- |NAME" a FIFO. Names holding '/'
// or naming "." or ".." are skipped (nothing may be written outside the scratch folder); any other
// name is taken as it is (hidden, backslashes, control characters, not UTF-8).
//
// load_demo_set must throw seqsync::InputError or return a set whose demonstrations all have
// valid file names; a labelled set of two or more demonstrations then goes through the sequence
// graphs, the synchronisation analysis (InputError allowed: the documented limits) and the learner
// (the progress classifier, fast: a model whose every node is in its flow's graph), and the set
// written with save_demo_set reads back with the same content hash. Anything else is a bug.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_demo_set: %s\n", what.c_str());
  std::abort();
}

const fs::path& scratch() {
  static const fs::path dir = fs::temp_directory_path() / ("seqsync-fuzz-demo-set-" + std::to_string(::getpid()));
  return dir;
}

bool usable_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos && name.size() < 200;
}

// Writes the folder the input describes into `dir`.
void write_folder(const std::string& text, const fs::path& dir) {
  size_t pos = text.find("--- ");
  while (pos != std::string::npos) {
    const size_t eol = text.find('\n', pos);
    const std::string header = text.substr(pos + 4, eol == std::string::npos ? std::string::npos : eol - pos - 4);
    const size_t body = eol == std::string::npos ? text.size() : eol + 1;
    size_t next = text.find("\n--- ", body);
    const size_t end = next == std::string::npos ? text.size() : next + 1;
    pos = next == std::string::npos ? std::string::npos : next + 1;
    if (header.empty()) continue;
    if (header[0] == '@') {
      const size_t space = header.find(' ');
      if (space == std::string::npos) continue;
      const std::string name = header.substr(1, space - 1), target = header.substr(space + 1);
      if (!usable_name(name)) continue;
      if (target != "/dev/zero" && target != "/dev/null" && !usable_name(target)) continue;
      std::error_code ec;
      fs::create_symlink(target, dir / name, ec);
      continue;
    }
    if (header[0] == '|') {
      const std::string name = header.substr(1);
      if (usable_name(name)) ::mkfifo((dir / name).c_str(), 0600);
      continue;
    }
    if (!usable_name(header)) continue;
    std::ofstream out(dir / header, std::ios::binary);
    out << text.substr(body, end - body);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fs::path in = scratch() / "in", out = scratch() / "out";
  std::error_code ec;
  fs::remove_all(scratch(), ec);
  fs::create_directories(in, ec);
  if (ec) fail("cannot create the scratch folder " + in.string());
  write_folder(text, in);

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

  // What loads is written back and reads back the same.
  try {
    seqsync::save_demo_set(set, out, false);
  } catch (const std::exception& e) {
    fail(std::string("a loaded set cannot be saved: ") + e.what());
  }
  try {
    const seqsync::DemoSet again = seqsync::load_demo_set(out);
    if (seqsync::content_hash(again) != seqsync::content_hash(set)) fail("the saved set reads back different");
  } catch (const seqsync::InputError& e) {
    fail(std::string("the saved set does not read back: ") + e.what());
  }
  return 0;
}
