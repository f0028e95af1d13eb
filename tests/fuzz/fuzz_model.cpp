// libFuzzer harness: the model-file reader.
//
// parse_model_json must either throw seqsync::InputError or return a model that
//  - serialises and reads back: model_to_json, parse again, model_to_json again gives the same
//    text (the writer's output depends only on the model, so a difference is a lost or changed
//    field), and
//  - can be evaluated: the reader promises the executor a consistent model, so every node's
//    classifier is run once through the allocation-free decide() on a feature vector derived
//    from the input, and its answer must be kStay or one of the node's successor classes
//    (flow nodes and, for the hierarchical and combination approaches, the higher-level nodes).
// Anything else (another exception, a sanitizer report, an Eigen assertion) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/decision.hpp"
#include "seqsync/learn/skill_model.hpp"

namespace {

// SEQSYNC_FUZZ_VERBOSE=1 prints whether each input was accepted (for checking seed corpora:
// build-fuzz/fuzz_model corpus/fuzz_model/*).
bool verbose() {
  static const bool on = std::getenv("SEQSYNC_FUZZ_VERBOSE") != nullptr;
  return on;
}

[[noreturn]] void bad_class(int k, size_t successors, const char* where) {
  std::fprintf(stderr, "fuzz_model: decide() returned class %d for a %s with %zu successors\n", k, where, successors);
  std::abort();
}

void check_decisions(const seqsync::SkillModel& model, const std::string& text) {
  const auto d = static_cast<Eigen::Index>(model.task.features.size());
  Eigen::VectorXd x(d);
  for (Eigen::Index i = 0; i < d; ++i) {
    const auto byte = text.empty() ? 128 : static_cast<unsigned char>(text[static_cast<size_t>(i) % text.size()]);
    x[i] = (byte - 128) / 32.0;
  }
  seqsync::DecisionScratch scratch;
  for (const auto& flow : model.flows)
    for (const auto& node : flow.nodes) scratch.reserve(node.classifier);
  for (const auto& node : model.combinations) scratch.reserve(node.classifier);
  for (const auto& phase : model.phases) {
    scratch.reserve(phase.classifier);
    for (const auto& flow : phase.flows)
      for (const auto& mp : flow.mps) scratch.reserve(mp.classifier);
  }
  for (const auto& flow : model.flows) {
    for (const auto& node : flow.nodes) {
      const int k = seqsync::decide(node.classifier, x.data(), scratch);
      if (k < seqsync::kStay || k > static_cast<int>(node.successors.size()))
        bad_class(k, node.successors.size(), "flow node");
    }
  }
  for (const auto& node : model.combinations) {
    const int k = seqsync::decide(node.classifier, x.data(), scratch);
    if (k < seqsync::kStay || k > static_cast<int>(node.successors.size()))
      bad_class(k, node.successors.size(), "combination node");
  }
  for (const auto& phase : model.phases) {
    const int k = seqsync::decide(phase.classifier, x.data(), scratch);
    if (k < seqsync::kStay || k > static_cast<int>(phase.successors.size()))
      bad_class(k, phase.successors.size(), "phase");
    for (const auto& flow : phase.flows)
      for (const auto& mp : flow.mps) {
        const int j = seqsync::decide(mp.classifier, x.data(), scratch);
        if (j < seqsync::kStay || j > static_cast<int>(mp.successors.size()))
          bad_class(j, mp.successors.size(), "phase MP");
      }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seqsync::SkillModel model;
  try {
    model = seqsync::parse_model_json(text, "model.json");
  } catch (const seqsync::InputError& e) {
    if (verbose()) std::fprintf(stderr, "fuzz_model: refused: %s\n", e.what());
    return 0;  // refused with a proper error: fine
  }

  const std::string first = seqsync::model_to_json(model);
  std::string second;
  try {
    second = seqsync::model_to_json(seqsync::parse_model_json(first, "model.json"));
  } catch (const seqsync::InputError& e) {
    std::fprintf(stderr, "fuzz_model: model_to_json output does not read back: %s\n", e.what());
    std::abort();
  }
  if (first != second) {
    std::fprintf(stderr, "fuzz_model: round trip changed the model:\n--- first\n%s--- second\n%s", first.c_str(),
                 second.c_str());
    std::abort();
  }
  if (!model.flows.empty()) check_decisions(model, text);
  if (verbose()) std::fprintf(stderr, "fuzz_model: accepted\n");
  return 0;
}
