#include "seqsync/learn/graph_dot.hpp"

#include "seqsync/learn/hierarchy.hpp"

namespace seqsync {

namespace {
std::string node_id(const ModelFlow& f, int node) { return "\"" + f.name + "." + f.nodes[node].mp + "\""; }

// What decides when node `node` of flow `c` switches. A flow's own classifier for sync, implicit,
// local and mixed; for hierarchical the node's classifiers within the phases it runs in (its own
// is terminal there: the phases decide); for combination the higher level.
std::string node_decider(const SkillModel& model, size_t c, size_t node) {
  if (model.approach == Approach::combination) return "combinations decide";
  if (model.approach != Approach::hierarchical) return to_string(model.flows[c].nodes[node].classifier.kind);
  std::string kinds, phases;
  for (size_t h = 0; h < model.phases.size(); ++h) {
    const PhaseMp* mp = model.phases[h].flows[c].find(static_cast<int>(node));
    if (mp == nullptr || mp->classifier.kind == ClassifierKind::terminal) continue;
    const std::string kind = to_string(mp->classifier.kind);
    if (kinds.find(kind) == std::string::npos) kinds += (kinds.empty() ? "" : "/") + kind;
    phases += (phases.empty() ? "" : ", ") + std::to_string(h);
  }
  return phases.empty() ? "phases decide"
                        : kinds + " in phase" + (phases.find(',') == std::string::npos ? " " : "s ") + phases;
}

// The higher-level graph (approaches hierarchical and combination) as one more cluster: a node
// per phase (its contacts and every flow's entry MP) or per combination (every flow's MP).
std::string higher_level_dot(const SkillModel& model) {
  const bool phases = model.approach == Approach::hierarchical;
  const size_t count = phases ? model.phases.size() : model.combinations.size();
  const std::string name = phases ? "phase" : "combination";
  const std::vector<int> contacts = contact_features(model.task);
  std::string out = "  subgraph \"cluster_" + name + "s\" {\n    label=\"" + name + "s\";\n";
  out += "    \"" + name + ".start\" [shape=point];\n";
  for (size_t h = 0; h < count; ++h) {
    std::string label = name + " " + std::to_string(h);
    if (phases)
      for (size_t k = 0; k < contacts.size(); ++k)
        label += "\\n" + model.task.features[contacts[k]] + "=" + std::to_string(model.phases[h].contacts[k]);
    for (size_t c = 0; c < model.flows.size(); ++c) {
      const int mp = phases ? model.phases[h].flows[c].entry : model.combinations[h].mps[c];
      label += "\\n" + model.flows[c].name + (phases ? " enters " : ": ") + model.flows[c].nodes[mp].mp;
    }
    const TransitionClassifier& decider = phases ? model.phases[h].classifier : model.combinations[h].classifier;
    label += "\\n(" + std::string(to_string(decider.kind)) + ")";
    out += "    \"" + name + "." + std::to_string(h) + "\" [label=\"" + label + "\"];\n";
  }
  const int initial = phases ? model.phase_initial : model.combination_initial;
  out += "    \"" + name + ".start\" -> \"" + name + "." + std::to_string(initial) + "\";\n";
  for (size_t h = 0; h < count; ++h)
    for (int s : phases ? model.phases[h].successors : model.combinations[h].successors)
      out += "    \"" + name + "." + std::to_string(h) + "\" -> \"" + name + "." + std::to_string(s) + "\";\n";
  return out + "  }\n";
}
}  // namespace

std::string graph_dot(const SkillModel& model, const std::string& flow) {
  std::string out = "digraph seqsync {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n";
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const ModelFlow& f = model.flows[c];
    if (!flow.empty() && f.name != flow) continue;
    out += "  subgraph \"cluster_" + f.name + "\" {\n    label=\"" + f.name + "\";\n";
    out += "    \"" + f.name + ".start\" [shape=point];\n";
    for (size_t n = 0; n < f.nodes.size(); ++n) {
      out += "    " + node_id(f, static_cast<int>(n)) + " [label=\"" + f.nodes[n].mp + "\\n(" +
             node_decider(model, c, n) + ")\"];\n";
    }
    out += "    \"" + f.name + ".start\" -> " + node_id(f, f.initial_node) + ";\n";
    for (size_t n = 0; n < f.nodes.size(); ++n)
      for (int s : f.nodes[n].successors)
        out += "    " + node_id(f, static_cast<int>(n)) + " -> " + node_id(f, s) + ";\n";
    out += "  }\n";
  }
  for (size_t g = 0; g < model.sync_groups.size(); ++g) {
    const auto& members = model.sync_groups[g];
    for (size_t i = 0; i + 1 < members.size(); ++i) {
      const auto& a = members[i];
      const auto& b = members[i + 1];
      if (!flow.empty() && (model.flows[a.flow].name != flow || model.flows[b.flow].name != flow)) continue;
      out += "  " + node_id(model.flows[a.flow], a.to) + " -> " + node_id(model.flows[b.flow], b.to) +
             " [dir=none, style=dashed, color=red, constraint=false, label=\"sync " + std::to_string(g) + "\"];\n";
    }
  }
  if (flow.empty() && has_higher_level(model.approach)) out += higher_level_dot(model);
  return out + "}\n";
}

}  // namespace seqsync
