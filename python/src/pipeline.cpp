// Bindings of the sequencer, synchronisation points and learner: sync_points(), learn(), Model.
#include <cmath>
#include <limits>

#include "common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/graph_dot.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::python {

namespace {

// A sync analysis with what names its transitions.
struct SyncResult {
  DemoSetPtr set;
  std::vector<SequenceGraph> graphs;
  SyncAnalysis analysis;
  NamedTransition name(const TransitionId& id) const { return named(set->set.task, set->set.mp_names, id); }
};
using SyncResultPtr = std::shared_ptr<SyncResult>;

struct NamedPair {
  NamedTransition a, b;
  double mean = 0.0, variance = 0.0;
  bool sync = false;
};

struct NamedSkipped {
  NamedTransition transition;
  int occurs_in = 0;
  std::string reason;
};

// The object `seqsync sync-points --json` prints (docs/formats.md), key for key.
py::dict analysis_dict(const SyncResult& r) {
  const SyncAnalysis& an = r.analysis;
  py::dict j;
  py::list flows;
  for (const auto& f : r.set->set.task.flows) flows.append(f.name);
  j["flows"] = flows;
  j["demonstrations"] = an.demonstrations;
  py::dict thresholds;
  thresholds["mean"] = an.config.mean_threshold;
  thresholds["variance"] = an.config.var_threshold;
  j["thresholds"] = thresholds;
  py::list pairs;
  for (const auto& p : an.pairs) {
    py::dict d;
    d["a"] = transition_dict(r.name(p.a));
    d["b"] = transition_dict(r.name(p.b));
    d["mean"] = p.mean;
    d["variance"] = p.variance;
    d["sync"] = p.sync;
    pairs.append(d);
  }
  j["pairs"] = pairs;
  py::list points;
  for (const auto& [a, b] : an.sync_points) {
    py::dict d;
    d["a"] = transition_dict(r.name(a));
    d["b"] = transition_dict(r.name(b));
    points.append(d);
  }
  j["sync_points"] = points;
  py::list groups;
  for (const auto& g : an.groups) {
    py::list members;
    for (const auto& id : g) members.append(transition_dict(r.name(id)));
    groups.append(members);
  }
  j["groups"] = groups;
  py::list skipped;
  for (const auto& s : an.skipped) {
    py::dict d;
    d["transition"] = transition_dict(r.name(s.transition));
    d["occurs_in"] = s.occurs_in;
    d["reason"] = s.reason;
    skipped.append(d);
  }
  j["skipped"] = skipped;
  return j;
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
  py::array_t<double> mean({rows, cols}), variance({rows, cols});
  py::array_t<bool> sync({rows, cols});
  auto mv = mean.mutable_unchecked<2>();
  auto vv = variance.mutable_unchecked<2>();
  auto sv = sync.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t k = 0; k < cols; ++k) {
      const TransitionPair* p = sm.cell(i, k);
      mv(i, k) = p ? p->mean : std::numeric_limits<double>::quiet_NaN();
      vv(i, k) = p ? p->variance : std::numeric_limits<double>::quiet_NaN();
      sv(i, k) = p ? p->sync : false;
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
  return d;
}

SyncResultPtr run_sync_points(const DemoSetPtr& demos, double mean_threshold, double var_threshold) {
  auto r = std::make_shared<SyncResult>();
  r->set = demos;
  SyncConfig config;
  config.mean_threshold = mean_threshold;
  config.var_threshold = var_threshold;
  py::gil_scoped_release release;
  // As `seqsync sync-points DEMO_DIR`: the same checks in the same order.
  require_labelled(demos->set, demos->where, 2);
  r->graphs = build_sequence_graphs(demos->set);
  r->analysis = find_sync_points(r->graphs, static_cast<int>(demos->set.demos.size()), config, demos->where);
  return r;
}

ModelPtr run_learn(const DemoSetPtr& demos, const std::string& approach, const std::string& classifier,
                   double mean_threshold, double var_threshold, bool joint_gate, std::uint64_t seed, int threads,
                   double quiet_tolerance) {
  LearnerConfig config;
  if (!parse_approach(approach, config.approach))
    throw py::value_error("approach must be one of sync, implicit, local, mixed, hierarchical; got '" + approach + "'");
  if (!parse_classifier_type(classifier, config.classifier.type))
    throw py::value_error("classifier must be 'svm' or 'sparse-lr', got '" + classifier + "'");
  config.sync.mean_threshold = mean_threshold;
  config.sync.var_threshold = var_threshold;
  config.joint_gate = joint_gate;
  config.seed = seed;
  config.threads = threads;
  config.quiet_tolerance = quiet_tolerance;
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
    for (const auto& id : g) out.back().push_back(named(model.task, names, id));
  }
  return out;
}

}  // namespace

void bind_pipeline(py::module_& m) {
  py::class_<NamedTransition>(m, "Transition",
                              "A transition (flow, from MP, to MP, occurrence); from_mp is None for a start.")
      .def(py::init([](std::string flow, std::optional<std::string> from, std::string to, int occurrence) {
             return NamedTransition{std::move(flow), std::move(from), std::move(to), occurrence};
           }),
           py::arg("flow"), py::arg("from_mp"), py::arg("to_mp"), py::arg("occurrence") = 1)
      .def_readonly("flow", &NamedTransition::flow)
      .def_readonly("from_mp", &NamedTransition::from)
      .def_readonly("to_mp", &NamedTransition::to)
      .def_readonly("occurrence", &NamedTransition::occurrence)
      .def_property_readonly("is_start", [](const NamedTransition& t) { return !t.from.has_value(); })
      .def("to_dict", &transition_dict, "{'flow', 'from', 'to', 'occurrence'} as in the CLI's JSON")
      .def("__eq__", [](const NamedTransition& a, const NamedTransition& b) { return a == b; })
      .def("__hash__",
           [](const NamedTransition& t) {
             return py::hash(py::make_tuple(t.flow, t.from ? py::object(py::str(*t.from)) : py::object(py::none()),
                                            t.to, t.occurrence));
           })
      .def("__repr__", [](const NamedTransition& t) {
        return t.flow + ": " + (t.from ? *t.from : std::string("start")) + " -> " + t.to +
               (t.occurrence > 1 ? " #" + std::to_string(t.occurrence) : "");
      });

  py::class_<NamedPair>(m, "TransitionPair", "Two transitions of different flows compared over the demonstrations.")
      .def_readonly("a", &NamedPair::a)
      .def_readonly("b", &NamedPair::b)
      .def_readonly("mean", &NamedPair::mean, "s: mean of t_a - t_b")
      .def_readonly("variance", &NamedPair::variance, "s^2: sample variance (M-1) of t_a - t_b")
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

  py::class_<SyncResult, SyncResultPtr>(m, "SyncAnalysis",
                                        "Synchronisation points of a demonstration set (Algorithm 2).")
      .def_property_readonly("demonstrations", [](const SyncResult& r) { return r.analysis.demonstrations; })
      .def_property_readonly("mean_threshold", [](const SyncResult& r) { return r.analysis.config.mean_threshold; })
      .def_property_readonly("var_threshold", [](const SyncResult& r) { return r.analysis.config.var_threshold; })
      .def_property_readonly("pairs",
                             [](const SyncResult& r) {
                               std::vector<NamedPair> out;
                               for (const auto& p : r.analysis.pairs)
                                 out.push_back({r.name(p.a), r.name(p.b), p.mean, p.variance, p.sync});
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
        py::arg("var_threshold") = sync.var_threshold,
        "Synchronisation points of a labelled set (as `seqsync sync-points`).");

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
        "Learns a model from a labelled set (as `seqsync learn`; the same settings give the same model file).");
}

}  // namespace seqsync::python
