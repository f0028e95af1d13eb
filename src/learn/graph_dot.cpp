#include "seqsync/learn/graph_dot.hpp"

namespace seqsync {

namespace {
std::string node_id(const ModelFlow& f, int node) { return "\"" + f.name + "." + f.nodes[node].mp + "\""; }
}  // namespace

std::string graph_dot(const SkillModel& model, const std::string& flow) {
  std::string out = "digraph seqsync {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n";
  for (const ModelFlow& f : model.flows) {
    if (!flow.empty() && f.name != flow) continue;
    out += "  subgraph \"cluster_" + f.name + "\" {\n    label=\"" + f.name + "\";\n";
    out += "    \"" + f.name + ".start\" [shape=point];\n";
    for (size_t n = 0; n < f.nodes.size(); ++n) {
      out += "    " + node_id(f, static_cast<int>(n)) + " [label=\"" + f.nodes[n].mp + "\\n(" +
             to_string(f.nodes[n].classifier.kind) + ")\"];\n";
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
  return out + "}\n";
}

}  // namespace seqsync
