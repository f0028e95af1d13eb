// Bindings of the sequencer, synchronisation points and learner: sync_points(), learn(), Model.
#include <cmath>
#include <limits>

#include "common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/learn/graph_dot.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sync/sync_json.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::python {

namespace {

// A sync analysis with what names its transitions.
struct SyncResult {
  DemoSetPtr set;
  std::vector<SequenceGraph> graphs;
  SyncAnalysis analysis;
  NamedTransition name(const TransitionId& id) const {
    const Transition* t = graphs[id.flow].find(id);
    return named(set->set.task, set->set.mp_names, id, t != nullptr && t->repeats());
  }
};
using SyncResultPtr = std::shared_ptr<SyncResult>;

struct NamedPair {
  NamedTransition a, b;
  double mean = 0.0, variance = 0.0, support = 0.0;
  bool sync = false;
};

struct NamedSkipped {
  NamedTransition transition;
  int occurs_in = 0;
  std::string reason;
};

struct NamedOrder {
  NamedTransition before, after;
  double min_lag = 0.0, support = 0.0;
};

// The object `seqsync sync-points --json` prints (docs/formats.md), key for key.
py::object analysis_dict(const SyncResult& r) {
  std::vector<std::string> demo_names;
  for (const auto& d : r.set->set.demos) demo_names.push_back(d.name);
  return to_python(sync_analysis_json(r.set->set.task, r.graphs, r.analysis, demo_names));
}

// The thesis's table 5.1/5.2 for two flows as arrays (NaN where a pair was not compared).
py::dict analysis_matrix(const SyncResult& r, const std::string& flow_a, const std::string& flow_b) {
  const Task& task = r.set->set.task;
  const int fa = task.flow_index(flow_a), fb = task.flow_index(flow_b);
  if (fa < 0) throw py::key_error("unknown flow '" + flow_a + "'");
  if (fb < 0) throw py::key_error("unknown flow '" + flow_b + "'");
  if (fa >= fb) throw py::value_error("flow_a must come before flow_b in the task's flow order");
  const SyncMatrix sm = sync_matrix(r.analysis, fa, fb);
  const auto rows = static_cast<py::ssize_t>(sm.rows.size()), cols = static_cast<py::ssize_t>(sm.cols.size());
  py::array_t<double> mean({rows, cols}), variance({rows, cols}), support({rows, cols});
  py::array_t<bool> sync({rows, cols});
  auto mv = mean.mutable_unchecked<2>();
  auto vv = variance.mutable_unchecked<2>();
  auto sv = sync.mutable_unchecked<2>();
  auto pv = support.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t k = 0; k < cols; ++k) {
      const TransitionPair* p = sm.cell(i, k);
      mv(i, k) = p ? p->mean : std::numeric_limits<double>::quiet_NaN();
      vv(i, k) = p ? p->variance : std::numeric_limits<double>::quiet_NaN();
      sv(i, k) = p ? p->sync : false;
      pv(i, k) = p ? p->support : std::numeric_limits<double>::quiet_NaN();
    }
  py::list row_labels, col_labels, row_ids, col_ids;
  for (const auto& id : sm.rows) {
    row_labels.append(entered_label(r.graphs[fa], id));
    row_ids.append(r.name(id));
  }
  for (const auto& id : sm.cols) {
    col_labels.append(entered_label(r.graphs[fb], id));
    col_ids.append(r.name(id));
  }
  py::dict d;
  d["rows"] = row_labels;
  d["cols"] = col_labels;
  d["row_transitions"] = row_ids;
  d["col_transitions"] = col_ids;
  d["mean"] = mean;
  d["variance"] = variance;
  d["sync"] = sync;
  d["support"] = support;
  return d;
}

// The sync options of sync_points() and learn(), checked as the CLI checks them.
SyncConfig sync_config(double mean_threshold, double var_threshold, double min_support, const std::string& thresholds) {
  SyncConfig config;
  config.mean_threshold = mean_threshold;
  config.var_threshold = var_threshold;
  config.min_support = min_support;
  if (!parse_threshold_method(thresholds, config.method))
    throw py::value_error("thresholds must be 'fixed' or 'auto', got '" + thresholds + "'");
  if (!(min_support > 0.0 && min_support <= 1.0)) throw py::value_error("min_support must be a fraction in (0, 1]");
  return config;
}

SyncResultPtr run_sync_points(const DemoSetPtr& demos, double mean_threshold, double var_threshold, double min_support,
                              const std::string& thresholds) {
  auto r = std::make_shared<SyncResult>();
  r->set = demos;
  const SyncConfig config = sync_config(mean_threshold, var_threshold, min_support, thresholds);
  py::gil_scoped_release release;
  // As `seqsync sync-points DEMO_DIR`: the same checks in the same order.
  require_labelled(demos->set, demos->where, 2);
  r->graphs = build_sequence_graphs(demos->set);
  r->analysis = find_sync_points(r->graphs, static_cast<int>(demos->set.demos.size()), config, demos->where);
  return r;
}

ModelPtr run_learn(const DemoSetPtr& demos, const std::string& approach, const std::string& classifier,
                   double mean_threshold, double var_threshold, bool joint_gate, std::uint64_t seed, int threads,
                   double quiet_tolerance, double min_support, const std::string& thresholds, bool order_constraints,
                   double stall_after) {
  LearnerConfig config;
  if (!parse_approach(approach, config.approach))
    throw py::value_error("approach must be one of " + approach_choices() + "; got '" + approach + "'");
  if (!parse_classifier_type(classifier, config.classifier.type))
    throw py::value_error("classifier must be " + classifier_choices_quoted() + ", got '" + classifier + "'");
  config.sync = sync_config(mean_threshold, var_threshold, min_support, thresholds);
  config.joint_gate = joint_gate;
  config.order_constraints = order_constraints;
  config.seed = seed;
  config.threads = threads;
  config.quiet_tolerance = quiet_tolerance;
  config.stall_after = stall_after;
  auto h = std::make_shared<ModelHandle>();
  py::gil_scoped_release release;
  h->model = learn(demos->set, config, demos->where);
  return h;
}

std::string fspath(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

std::vector<std::vector<NamedTransition>> named_groups(const SkillModel& model) {
  const auto names = model.mp_names();
  std::vector<std::vector<NamedTransition>> out;
  for (const auto& g : model.sync_groups) {
    out.emplace_back();
    for (const auto& id : g) out.back().push_back(named(model.task, names, id, model.repeats(id)));
  }
  return out;
}

}  // namespace

void bind_pipeline(py::module_& m) {
  py::class_<NamedTransition>(m, "Transition",
                              "A transition, the edge (flow, from MP, to MP); from_mp is None for a start; repeats "
                              "when a demonstration takes it more than once (a loop).")
      .def(py::init([](std::string flow, std::optional<std::string> from, std::string to, bool repeats) {
             return NamedTransition{std::move(flow), std::move(from), std::move(to), repeats};
           }),
           py::arg("flow"), py::arg("from_mp"), py::arg("to_mp"), py::arg("repeats") = false)
      .def_readonly("flow", &NamedTransition::flow)
      .def_readonly("from_mp", &NamedTransition::from)
      .def_readonly("to_mp", &NamedTransition::to)
      .def_readonly("repeats", &NamedTransition::repeats)
      .def_property_readonly(
          "occurrence",
          [](const NamedTransition& t) { return t.repeats ? py::object(py::none()) : py::object(py::int_(1)); },
          "1, or None for a repeating transition (as the JSON's 'occurrence')")
      .def_property_readonly("is_start", [](const NamedTransition& t) { return !t.from.has_value(); })
      .def("to_dict", &transition_dict,
           "{'flow', 'from', 'to', 'occurrence': 1} (or 'repeats': True) as in the CLI's JSON")
      .def("__eq__", [](const NamedTransition& a, const NamedTransition& b) { return a == b; })
      .def("__hash__",
           [](const NamedTransition& t) {
             return py::hash(py::make_tuple(t.flow, t.from ? py::object(py::str(*t.from)) : py::object(py::none()),
                                            t.to, t.repeats));
           })
      .def("__repr__", [](const NamedTransition& t) {
        return t.flow + ": " + (t.from ? *t.from : std::string("start")) + " -> " + t.to +
               (t.repeats ? " (repeats)" : "");
      });

  py::class_<NamedPair>(m, "TransitionPair", "Two transitions of different flows compared over the demonstrations.")
      .def_readonly("a", &NamedPair::a)
      .def_readonly("b", &NamedPair::b)
      .def_readonly("mean", &NamedPair::mean, "s: mean of t_a - t_b")
      .def_readonly("variance", &NamedPair::variance, "s^2: sample variance (M-1) of t_a - t_b")
      .def_readonly("support", &NamedPair::support, "fraction of the demonstrations in which the pair was matched")
      .def_readonly("sync", &NamedPair::sync, "accepted as a synchronisation point")
      .def("__repr__", [](const NamedPair& p) {
        return "TransitionPair(" + py::repr(py::cast(p.a)).cast<std::string>() + " | " +
               py::repr(py::cast(p.b)).cast<std::string>() + ", mean=" + std::to_string(p.mean) +
               ", variance=" + std::to_string(p.variance) + (p.sync ? ", sync" : "") + ")";
      });

  py::class_<NamedSkipped>(m, "SkippedTransition")
      .def_readonly("transition", &NamedSkipped::transition)
      .def_readonly("occurs_in", &NamedSkipped::occurs_in)
      .def_readonly("reason", &NamedSkipped::reason);

  py::class_<NamedOrder>(m, "OrderConstraint", "before always starts at least min_lag s before after (thesis 6.4).")
      .def_readonly("before", &NamedOrder::before)
      .def_readonly("after", &NamedOrder::after)
      .def_readonly("min_lag", &NamedOrder::min_lag)
      .def_readonly("support", &NamedOrder::support);

  py::class_<SyncResult, SyncResultPtr>(m, "SyncAnalysis",
                                        "Synchronisation points of a demonstration set (Algorithm 2).")
      .def_property_readonly("demonstrations", [](const SyncResult& r) { return r.analysis.demonstrations; })
      .def_property_readonly("mean_threshold", [](const SyncResult& r) { return r.analysis.config.mean_threshold; })
      .def_property_readonly("var_threshold", [](const SyncResult& r) { return r.analysis.config.var_threshold; })
      .def_property_readonly("min_support", [](const SyncResult& r) { return r.analysis.config.min_support; })
      .def_property_readonly("thresholds",
                             [](const SyncResult& r) { return std::string(to_string(r.analysis.config.method)); })
      .def_property_readonly(
          "tempo", [](const SyncResult& r) { return r.analysis.tempo; },
          "s: the median MP duration, the base of automatic thresholds")
      .def_property_readonly("pairs",
                             [](const SyncResult& r) {
                               std::vector<NamedPair> out;
                               for (const auto& p : r.analysis.pairs)
                                 out.push_back({r.name(p.a), r.name(p.b), p.mean, p.variance, p.support, p.sync});
                               return out;
                             })
      .def_property_readonly("sync_points",
                             [](const SyncResult& r) {
                               std::vector<std::pair<NamedTransition, NamedTransition>> out;
                               for (const auto& [a, b] : r.analysis.sync_points) out.emplace_back(r.name(a), r.name(b));
                               return out;
                             })
      .def_property_readonly("groups",
                             [](const SyncResult& r) {
                               std::vector<std::vector<NamedTransition>> out;
                               for (const auto& g : r.analysis.groups) {
                                 out.emplace_back();
                                 for (const auto& id : g) out.back().push_back(r.name(id));
                               }
                               return out;
                             })
      .def_property_readonly("skipped",
                             [](const SyncResult& r) {
                               std::vector<NamedSkipped> out;
                               for (const auto& s : r.analysis.skipped)
                                 out.push_back({r.name(s.transition), s.occurs_in, s.reason});
                               return out;
                             })
      .def_property_readonly("order_constraints",
                             [](const SyncResult& r) {
                               std::vector<NamedOrder> out;
                               for (const auto& oc : r.analysis.order_constraints)
                                 out.push_back({r.name(oc.before), r.name(oc.after), oc.min_lag, oc.support});
                               return out;
                             })
      .def("matrix", &analysis_matrix, py::arg("flow_a"), py::arg("flow_b"),
           "The thesis's table 5.1/5.2: rows flow_a's transitions, columns flow_b's; mean, variance (NaN where not "
           "compared) and sync as (rows, cols) arrays, with 'rows'/'cols' headings.")
      .def("to_dict", &analysis_dict, "The object `seqsync sync-points --json` prints.")
      .def("__repr__", [](const SyncResult& r) {
        return "SyncAnalysis(" + std::to_string(r.analysis.sync_points.size()) + " synchronisation points, " +
               std::to_string(r.analysis.groups.size()) + " groups)";
      });

  const SyncConfig sync;
  m.def("sync_points", &run_sync_points, py::arg("demos"), py::arg("mean_threshold") = sync.mean_threshold,
        py::arg("var_threshold") = sync.var_threshold, py::arg("min_support") = sync.min_support,
        py::arg("thresholds") = "fixed", "Synchronisation points of a labelled set (as `seqsync sync-points`).");

  py::class_<ModelHandle, ModelPtr>(m, "Model", "A learned skill model (immutable), saved as the model file.")
      .def_static(
          "load",
          [](const py::object& path) {
            auto h = std::make_shared<ModelHandle>();
            h->source = fspath(path);
            py::gil_scoped_release release;
            h->model = load_model(h->source);
            return h;
          },
          py::arg("path"))
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& name) {
            auto h = std::make_shared<ModelHandle>();
            h->model = parse_model_json(text, name);
            return h;
          },
          py::arg("text"), py::arg("name") = "model")
      .def(
          "to_json", [](const ModelHandle& h) { return model_to_json(h.model); }, "The model file's text.")
      .def(
          "save",
          [](const ModelHandle& h, const py::object& path, bool force) {
            const std::string file = fspath(path);
            const std::string text = model_to_json(h.model);
            py::gil_scoped_release release;
            write_file_atomically(file, text, force);
          },
          py::arg("path"), py::arg("force") = false,
          "Writes the model file atomically; refuses an existing file unless force.")
      .def_property_readonly(
          "source", [](const ModelHandle& h) { return h.source; }, "the file it was loaded from, or ''")
      .def_property_readonly("task", [](const ModelHandle& h) { return h.model.task; })
      .def_property_readonly("features", [](const ModelHandle& h) { return h.model.task.features; })
      .def_property_readonly("approach", [](const ModelHandle& h) { return std::string(to_string(h.model.approach)); })
      .def_property_readonly("classifier",
                             [](const ModelHandle& h) { return std::string(to_string(h.model.classifier.type)); })
      .def_property_readonly("joint_gate", [](const ModelHandle& h) { return h.model.joint_gate; })
      .def_property_readonly("stall_after", [](const ModelHandle& h) { return h.model.stall_after; })
      .def_property_readonly("seed", [](const ModelHandle& h) { return h.model.seed; })
      .def_property_readonly("flows",
                             [](const ModelHandle& h) {
                               std::vector<std::string> names;
                               for (const auto& f : h.model.flows) names.push_back(f.name);
                               return names;
                             })
      .def_property_readonly(
          "mps",
          [](const ModelHandle& h) {
            py::dict d;
            const auto names = h.model.mp_names();
            for (size_t c = 0; c < names.size(); ++c) d[py::str(h.model.flows[c].name)] = names[c];
            return d;
          },
          "dict flow -> MP names in node order (Executor.step_indices' node indices)")
      .def_property_readonly("initial",
                             [](const ModelHandle& h) {
                               py::dict d;
                               for (const auto& f : h.model.flows) d[py::str(f.name)] = f.nodes[f.initial_node].mp;
                               return d;
                             })
      .def_property_readonly("sync_groups", [](const ModelHandle& h) { return named_groups(h.model); })
      .def_property_readonly(
          "order_constraints",
          [](const ModelHandle& h) {
            const auto names = h.model.mp_names();
            std::vector<NamedOrder> out;
            for (const auto& oc : h.model.order_constraints)
              out.push_back({named(h.model.task, names, oc.before, false), named(h.model.task, names, oc.after, false),
                             oc.min_lag, oc.support});
            return out;
          },
          "[OrderConstraint]: the executor holds a flow choosing `after` until `before` happened min_lag earlier")
      .def_property_readonly("provenance",
                             [](const ModelHandle& h) {
                               py::dict d;
                               d["seqsync_version"] = h.model.provenance.seqsync_version;
                               d["input_hash"] = h.model.provenance.input_hash;
                               d["demonstrations"] = h.model.provenance.demonstrations;
                               return d;
                             })
      .def(
          "graph_dot",
          [](const ModelHandle& h, const std::string& flow) {
            if (!flow.empty() && h.model.task.flow_index(flow) < 0) throw py::key_error("unknown flow '" + flow + "'");
            return graph_dot(h.model, flow);
          },
          py::arg("flow") = "", "The sequence graphs as Graphviz DOT (as `seqsync graph`).")
      .def("__repr__", [](const ModelHandle& h) {
        return std::string("Model(") + to_string(h.model.approach) + ", " + to_string(h.model.classifier.type) + ", " +
               std::to_string(h.model.flows.size()) + " flows, " + std::to_string(h.model.sync_groups.size()) +
               " sync groups)";
      });

  const LearnerConfig learner;
  m.def("learn", &run_learn, py::arg("demos"), py::arg("approach") = "sync", py::arg("classifier") = "svm",
        py::arg("mean_threshold") = learner.sync.mean_threshold, py::arg("var_threshold") = learner.sync.var_threshold,
        py::arg("joint_gate") = learner.joint_gate, py::arg("seed") = learner.seed,
        py::arg("threads") = learner.threads, py::arg("quiet_tolerance") = learner.quiet_tolerance,
        py::arg("min_support") = learner.sync.min_support, py::arg("thresholds") = "fixed",
        py::arg("order_constraints") = learner.order_constraints, py::arg("stall_after") = learner.stall_after,
        "Learns a model from a labelled set (as `seqsync learn`; the same settings give the same model file).");
}

}  // namespace seqsync::python
