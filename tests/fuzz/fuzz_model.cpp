// libFuzzer harness: the model-file reader.
//
// parse_model_json must either throw seqsync::InputError or return a model that
//  - serialises and reads back: model_to_json, parse again, model_to_json again gives the same
//    text (the writer's output depends only on the model, so a difference is a lost or changed
//    field), and
//  - can be evaluated: the reader promises the executor a consistent model, so every node's
//    classifier is run once through the allocation-free decide() on a feature vector derived
//    from the input, and its answer must be kStay or one of the node's successor classes.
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

void check_decisions(const seqsync::SkillModel& model, const std::string& text) {
  const auto d = static_cast<Eigen::Index>(model.task.features.size());
  Eigen::VectorXd x(d);
  for (Eigen::Index i = 0; i < d; ++i)
    x[i] = text.empty() ? 0.0 : (static_cast<unsigned char>(text[static_cast<size_t>(i) % text.size()]) - 128) / 32.0;
  seqsync::DecisionScratch scratch;
  for (const auto& flow : model.flows)
    for (const auto& node : flow.nodes) scratch.reserve(node.classifier);
  for (const auto& flow : model.flows) {
    for (const auto& node : flow.nodes) {
      const int k = seqsync::decide(node.classifier, x.data(), scratch);
      if (k < seqsync::kStay || k > static_cast<int>(node.successors.size())) {
        std::fprintf(stderr, "fuzz_model: decide() returned class %d for a node with %zu successors\n", k,
                     node.successors.size());
        std::abort();
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seqsync::SkillModel model;
  try {
    model = seqsync::parse_model_json(text, "model.json");
  } catch (const seqsync::InputError&) {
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
  return 0;
}
