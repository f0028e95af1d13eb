// seqsync graph MODEL.json [--flow NAME]: Graphviz DOT of the sequence graphs on stdout.
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string model, flow;
};

std::string node_id(const ModelFlow& f, int node) { return "\"" + f.name + "." + f.nodes[node].mp + "\""; }
}  // namespace

Runner add_graph(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("graph", "Print the model's sequence graphs as Graphviz DOT");
  sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
  sub->add_option("--flow", opt->flow, "Only this flow");
  return [opt]() {
    const SkillModel model = load_model(opt->model);
    if (!opt->flow.empty() && model.task.flow_index(opt->flow) < 0)
      throw InputError("--flow", 0, "unknown flow '" + opt->flow + "'");
    std::string out = "digraph seqsync {\n  rankdir=LR;\n  node [shape=box, style=rounded];\n";
    for (const ModelFlow& f : model.flows) {
      if (!opt->flow.empty() && f.name != opt->flow) continue;
      out += "  subgraph \"cluster_" + f.name + "\" {\n    label=\"" + f.name + "\";\n";
      out += "    \"" + f.name + ".start\" [shape=point];\n";
      for (size_t n = 0; n < f.nodes.size(); ++n) {
        out += "    " + node_id(f, static_cast<int>(n)) + " [label=\"" + f.nodes[n].mp + "\\n(" +
               to_string(f.nodes[n].classifier.kind) + ")\"];\n";
      }
      out += "    \"" + f.name + ".start\" -> " + node_id(f, f.initial_node) + ";\n";
      for (size_t n = 0; n < f.nodes.size(); ++n)
        for (int s : f.nodes[n].successors) out += "    " + node_id(f, static_cast<int>(n)) + " -> " + node_id(f, s) + ";\n";
      out += "  }\n";
    }
    // Sync groups: dashed red links between the entered MPs of the member transitions.
    for (size_t g = 0; g < model.sync_groups.size(); ++g) {
      const auto& members = model.sync_groups[g];
      for (size_t i = 0; i + 1 < members.size(); ++i) {
        const auto& a = members[i];
        const auto& b = members[i + 1];
        if (!opt->flow.empty() && (model.flows[a.flow].name != opt->flow || model.flows[b.flow].name != opt->flow)) continue;
        out += "  " + node_id(model.flows[a.flow], a.to) + " -> " + node_id(model.flows[b.flow], b.to) +
               " [dir=none, style=dashed, color=red, constraint=false, label=\"sync " + std::to_string(g) + "\"];\n";
      }
    }
    out += "}\n";
    std::cout << out;
  };
}

}  // namespace seqsync::cli
