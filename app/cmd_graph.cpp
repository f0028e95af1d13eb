// seqsync graph MODEL.json [--flow NAME]: Graphviz DOT of the sequence graphs on stdout.
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/graph_dot.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string model, flow;
};

}  // namespace

Runner add_graph(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("graph", "Print the model's sequence graphs as Graphviz DOT");
  sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
  sub->add_option("--flow", opt->flow, "Only this flow");
  return [opt]() {
    const SkillModel model = load_model(opt->model);
    if (!opt->flow.empty()) flow_named(model.task, opt->flow, "--flow");  // throws, naming the flows
    std::cout << graph_dot(model, opt->flow);
  };
}

}  // namespace seqsync::cli
