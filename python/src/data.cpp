// Bindings of the data stage: Task, Demonstration (zero-copy numpy views), DemoSet (load, build
// from numpy arrays, save) and the kinematic teacher (generate).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync::python {

namespace {

// One demonstration of a set, as Python sees it: a view that keeps the set alive.
struct DemoView {
  DemoSetPtr owner;
  int index = 0;
  const Demonstration& demo() const { return owner->set.demos[index]; }
};

Task task_from_parts(const std::string& name, double rate_hz, const std::vector<std::string>& features,
                     const py::list& flows) {
  // Built as task.json text, so the task.json reader checks it with its own messages.
  nlohmann::json j{{"format", "seqsync-demoset"}, {"version", 1},         {"name", name},
                   {"rate_hz", rate_hz},          {"features", features}, {"flows", nlohmann::json::array()}};
  for (py::handle f : flows) {
    if (!py::isinstance<py::dict>(f))
      throw py::type_error("Task: each flow must be a dict {'name': str, 'controls': [str], 'contacts': [str]}");
    const py::dict d = py::reinterpret_borrow<py::dict>(f);
    nlohmann::json flow = nlohmann::json::object();
    for (auto [key, value] : d) {
      const std::string k = py::cast<std::string>(key);
      if (k == "name")
        flow[k] = py::cast<std::string>(value);
      else
        flow[k] = py::cast<std::vector<std::string>>(value);
    }
    j["flows"].push_back(flow);
  }
  return parse_task_json(j.dump(), "task");
}

// The labels of one demonstration: None, a dict flow -> n MP names, or a sequence of them per
// flow in task order. Interns the names into `set`.
std::vector<std::vector<int>> labels_from_object(py::handle obj, int n, DemoSet& set, const std::string& where) {
  const Task& task = set.task;
  std::vector<std::vector<int>> labels;
  if (obj.is_none()) return labels;
  std::vector<py::object> per_flow(task.flows.size());
  if (py::isinstance<py::dict>(obj)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(obj);
    for (auto [key, value] : d) {
      const std::string flow = py::cast<std::string>(key);
      if (task.flow_index(flow) < 0) throw InputError(where, 0, "labels for unknown flow '" + flow + "'");
      per_flow[task.flow_index(flow)] = py::reinterpret_borrow<py::object>(value);
    }
    for (size_t c = 0; c < task.flows.size(); ++c)
      if (!per_flow[c])
        throw InputError(where, 0, "labels for some flows but not others: missing flow '" + task.flows[c].name + "'");
  } else if (py::isinstance<py::sequence>(obj) && !py::isinstance<py::str>(obj)) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
    if (s.size() != task.flows.size())
      throw py::value_error(where + ": labels must have one entry per flow (" + std::to_string(task.flows.size()) +
                            "), got " + std::to_string(s.size()));
    for (size_t c = 0; c < task.flows.size(); ++c) per_flow[c] = s[c];
  } else {
    throw py::type_error(where + ": labels must be None, a dict flow -> MP names, or a list of MP names per flow");
  }
  labels.resize(task.flows.size());
  for (size_t c = 0; c < task.flows.size(); ++c) {
    const std::string& flow = task.flows[c].name;
    if (!py::isinstance<py::sequence>(per_flow[c]) || py::isinstance<py::str>(per_flow[c]))
      throw py::type_error(where + ": labels of flow '" + flow + "' must be a sequence of MP names (str)");
    const py::sequence s = py::reinterpret_borrow<py::sequence>(per_flow[c]);
    if (static_cast<int>(s.size()) != n)
      throw py::value_error(where + ": labels of flow '" + flow + "' must have one MP name per sample (" +
                            std::to_string(n) + "), got " + std::to_string(s.size()));
    labels[c].reserve(n);
    for (int i = 0; i < n; ++i) {
      const py::object item = s[i];
      if (!py::isinstance<py::str>(item))
        throw py::type_error(where + ": labels of flow '" + flow + "' must be str, got " +
                             py::str(py::type::of(item).attr("__name__")).cast<std::string>());
      const std::string mp = item.cast<std::string>();
      const std::string at = "sample " + std::to_string(i) + ": ";
      if (mp.empty()) throw InputError(where, 0, at + "empty label for flow '" + flow + "'");
      if (!valid_mp_name(mp))
        throw InputError(where, 0,
                         at + "label '" + mp + "' for flow '" + flow + "' is not a valid MP name ([A-Za-z0-9_-]+)");
      labels[c].push_back(set.intern_mp(static_cast<int>(c), mp));
    }
  }
  return labels;
}

// One demonstration from (t, F[, labels]): t (n,) and F (n, d) of floats (float16/32/64, read as
// float64), any strides. `name` is its file name in the set; `where` names it in messages
// ("demos[2] (demo_03.csv)": an in-memory demonstration has no file to name).
Demonstration demo_from_arrays(py::handle entry, DemoSet& set, const std::string& name, const std::string& where) {
  if (!py::isinstance<py::sequence>(entry) || py::isinstance<py::str>(entry))
    throw py::type_error(where + ": expected a tuple (t, F) or (t, F, labels)");
  const py::sequence e = py::reinterpret_borrow<py::sequence>(entry);
  if (e.size() != 2 && e.size() != 3)
    throw py::type_error(where + ": expected a tuple (t, F) or (t, F, labels), got " + std::to_string(e.size()) +
                         " items");
  const py::array t_obj = require_float_array(e[0], 1, where + ": t");
  const py::array f_obj = require_float_array(e[1], 2, where + ": F");
  const int d = static_cast<int>(set.task.features.size());
  const auto n = t_obj.shape(0);
  if (f_obj.shape(0) != n || f_obj.shape(1) != d)
    throw py::value_error(where + ": F must have shape (n, d) = (" + std::to_string(n) + ", " + std::to_string(d) +
                          ") (one row per sample of t, one column per task feature), got " + shape_text(f_obj));
  if (n == 0) throw InputError(where, 0, "no samples");
  Demonstration demo;
  demo.name = name;
  demo.t.resize(n);
  demo.F.resize(d, n);
  const auto t = py::array_t<double>(t_obj).unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    demo.t[i] = t(i);
    if (!std::isfinite(demo.t[i]))
      throw InputError(where, 0,
                       "sample " + std::to_string(i) + ": t: " + number_text(demo.t[i]) + " is not a finite number");
    if (const std::string p = value_range_problem(demo.t[i]); !p.empty())
      throw InputError(where, 0, "sample " + std::to_string(i) + ": t: " + number_text(demo.t[i]) + " " + p);
    if (i > 0 && !(demo.t[i] > demo.t[i - 1]))
      throw InputError(where, 0,
                       "sample " + std::to_string(i) + ": t is not strictly increasing (" + number_text(demo.t[i]) +
                           " after " + number_text(demo.t[i - 1]) + ")");
  }
  // A C-contiguous n x d array has the layout of the d x n column-major matrix: one copy.
  if ((f_obj.flags() & py::array::c_style) != 0) {
    std::memcpy(demo.F.data(), f_obj.data(), sizeof(double) * static_cast<size_t>(n) * d);
  } else {
    const auto f = py::array_t<double>(f_obj).unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i)
      for (int j = 0; j < d; ++j) demo.F(j, i) = f(i, j);
  }
  for (py::ssize_t i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j)
      if (!std::isfinite(demo.F(j, i)))
        throw InputError(where, 0,
                         "sample " + std::to_string(i) + ": column '" + set.task.features[j] +
                             "': " + number_text(demo.F(j, i)) + " is not a finite number");
      else if (const std::string p = value_range_problem(demo.F(j, i)); !p.empty())
        throw InputError(where, 0,
                         "sample " + std::to_string(i) + ": column '" + set.task.features[j] +
                             "': " + number_text(demo.F(j, i)) + " " + p);
  demo.labels = labels_from_object(e.size() == 3 ? py::object(e[2]) : py::none(), static_cast<int>(n), set, where);
  return demo;
}

DemoSetPtr from_arrays(py::handle task_obj, const py::sequence& demos,
                       const std::optional<std::vector<std::string>>& names) {
  auto handle = std::make_shared<DemoSetHandle>();
  DemoSet& set = handle->set;
  set.task = task_from_object(task_obj);
  set.mp_names.resize(set.task.flows.size());
  if (names && names->size() != demos.size())
    throw py::value_error("from_arrays: names must have one entry per demonstration (" + std::to_string(demos.size()) +
                          "), got " + std::to_string(names->size()));
  for (size_t m = 0; m < demos.size(); ++m) {
    const std::string name = names ? (*names)[m] : demo_file_name(static_cast<int>(m), static_cast<int>(demos.size()));
    DemoSet trial;  // labels are interned into a copy, so a failed entry leaves the set as it was
    trial.task = set.task;
    trial.mp_names = set.mp_names;
    const std::string where = "demos[" + std::to_string(m) + "] (" + name + ")";
    Demonstration demo = demo_from_arrays(demos[m], trial, name, where);
    if (!set.demos.empty() && demo.labelled() != set.demos.front().labelled())
      throw InputError(where, 0,
                       std::string("labels for some demonstrations but not others: this one ") +
                           (demo.labelled() ? "has" : "has no") + " labels, " + set.demos.front().name +
                           (demo.labelled() ? " has none" : " has them"));
    set.mp_names = std::move(trial.mp_names);
    set.demos.push_back(std::move(demo));
  }
  return handle;
}

py::object goals_object(const DemoSet& set) {
  if (!set.goals) return py::none();
  py::dict flows;
  for (const auto& [flow, mps] : set.goals->flows) {
    py::dict d;
    for (const auto& [mp, g] : mps) {
      py::dict goal;
      goal["frame"] = g.frame;
      goal["goal"] = py::array_t<double>(g.goal.size(), g.goal.data());
      d[py::str(mp)] = goal;
    }
    flows[py::str(flow)] = d;
  }
  return flows;
}

}  // namespace

NamedTransition named(const Task& task, const std::vector<std::vector<std::string>>& mp_names, const TransitionId& id,
                      bool repeats) {
  NamedTransition t;
  t.flow = task.flows[id.flow].name;
  if (!id.is_start()) t.from = mp_names[id.flow][id.from];
  t.to = mp_names[id.flow][id.to];
  t.repeats = repeats;
  return t;
}

py::dict transition_dict(const NamedTransition& t) {
  py::dict d;
  d["flow"] = t.flow;
  d["from"] = t.from ? py::object(py::str(*t.from)) : py::object(py::none());
  d["to"] = t.to;
  if (t.repeats)
    d["repeats"] = true;
  else
    d["occurrence"] = 1;
  return d;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = to_python(value);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& value : j) l.append(to_python(value));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k > 0 ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array require_float_array(py::handle obj, int ndim, const std::string& what) {
  if (!py::isinstance<py::array>(obj))
    throw py::type_error(what + " must be a numpy float array, got " +
                         py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (a.dtype().kind() != 'f' || a.dtype().itemsize() > 8)  // float16/32 widen to float64 exactly
    throw py::type_error(what + " must be a numpy float array (float64, float32 or float16), got dtype " +
                         py::str(a.dtype()).cast<std::string>() + " (convert with .astype(numpy.float64))");
  if (a.ndim() != ndim)
    throw py::value_error(what + " must be " + std::to_string(ndim) + "-dimensional, got shape " + shape_text(a));
  if (!py::array_t<double>::check_(a)) a = a.attr("astype")("float64");
  return a;
}

py::dict task_dict(const Task& task) {
  py::list flows;
  for (const auto& f : task.flows) {
    py::dict d;
    d["name"] = f.name;
    py::list controls, contacts, commands;
    for (int i : f.controls) controls.append(task.features[i]);
    for (int i : f.contacts) contacts.append(task.features[i]);
    for (int i : f.commands) commands.append(task.features[i]);
    d["controls"] = controls;
    d["contacts"] = contacts;
    d["commands"] = commands;
    flows.append(d);
  }
  py::dict d;
  d["name"] = task.name;
  d["rate_hz"] = task.rate_hz;
  d["features"] = task.features;
  d["flows"] = flows;
  return d;
}

Task task_from_object(py::handle obj) {
  if (py::isinstance<Task>(obj)) return obj.cast<Task>();
  if (py::isinstance<py::dict>(obj)) {
    const std::string text = py::module_::import("json").attr("dumps")(obj).cast<std::string>();
    return parse_task_json(text, "task");
  }
  throw py::type_error("task must be a seqsync.Task or a dict in task.json's layout");
}

std::vector<double> per_flow_values(py::handle obj, const Task& task, const std::string& what) {
  std::vector<double> values(task.flows.size(), 0.0);
  if (obj.is_none()) return values;
  auto value_of = [&](py::handle v, const std::string& flow) {
    // A number (int, float, numpy scalar); anything else is the caller's type error, named.
    if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) || !PyNumber_Check(v.ptr()))
      throw py::type_error(what + ": flow '" + flow + "': expected a number of seconds, got " +
                           std::string(py::str(py::type::of(v).attr("__name__"))));
    const double x = py::cast<double>(v);
    if (!std::isfinite(x))
      throw InputError(what, 0, "flow '" + flow + "': " + number_text(x) + " is not a finite number");
    return x;
  };
  if (py::isinstance<py::dict>(obj)) {
    for (auto [key, v] : py::reinterpret_borrow<py::dict>(obj)) {
      if (!py::isinstance<py::str>(key))
        throw py::type_error(what + ": flow names must be str, got " +
                             std::string(py::str(py::type::of(key).attr("__name__"))));
      const std::string flow = py::cast<std::string>(key);
      const int c = task.flow_index(flow);
      if (c < 0) throw InputError(what, 0, "unknown flow " + quoted_value(flow) + " (flows: " + flow_list(task) + ")");
      values[c] = value_of(v, flow);
    }
    return values;
  }
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) || !PySequence_Check(obj.ptr()))
    throw py::type_error(what + ": expected a dict flow -> seconds or a sequence of seconds per flow, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  if (s.size() != task.flows.size())  // a short list would leave a flow at 0 without a word
    throw InputError(what, 0,
                     counted(static_cast<long long>(s.size()), "value") + " for " +
                         counted(static_cast<long long>(task.flows.size()), "flow") + " (" + flow_list(task) +
                         "): give one per flow, or a dict flow -> seconds");
  for (size_t c = 0; c < s.size(); ++c) values[c] = value_of(s[c], task.flows[c].name);
  return values;
}

void bind_data(py::module_& m) {
  py::class_<Task>(m, "Task", "What was demonstrated: feature names (the column order of every F) and flows.")
      .def(py::init(&task_from_parts), py::arg("name"), py::arg("rate_hz"), py::arg("features"), py::arg("flows"),
           "flows: [{'name': str, 'controls': [feature], 'contacts': [feature], 'commands': [feature]}] "
           "('commands' optional: controls the flow sets, read by no classifier); checked as task.json is.")
      .def_static(
          "from_dict", [](const py::dict& d) { return task_from_object(d); }, py::arg("task"),
          "A task from a dict in task.json's layout.")
      .def_readonly("name", &Task::name)
      .def_readonly("rate_hz", &Task::rate_hz)
      .def_readonly("features", &Task::features)
      .def_property_readonly("flows", [](const Task& t) { return task_dict(t)["flows"]; })
      .def_property_readonly("flow_names",
                             [](const Task& t) {
                               std::vector<std::string> names;
                               for (const auto& f : t.flows) names.push_back(f.name);
                               return names;
                             })
      .def("to_dict", &task_dict)
      .def("to_json", &task_to_json, "task.json text")
      .def("__repr__", [](const Task& t) {
        return "Task('" + t.name + "', " + std::to_string(t.features.size()) + " features, " +
               std::to_string(t.flows.size()) + " flows)";
      });

  py::class_<DemoView>(m, "Demonstration", "One recorded demonstration: read-only numpy views into its set.")
      .def_property_readonly("name", [](const DemoView& v) { return v.demo().name; })
      .def_property_readonly("num_samples", [](const DemoView& v) { return v.demo().num_samples(); })
      .def("__len__", [](const DemoView& v) { return v.demo().num_samples(); })
      .def_property_readonly(
          "t",
          [](const DemoView& v) {
            return readonly_view(v.demo().t.data(), {v.demo().t.size()}, {sizeof(double)}, v.owner);
          },
          "(n,) sample times in seconds (a read-only view)")
      .def_property_readonly(
          "F",
          [](const DemoView& v) {
            // The d x n column-major matrix is an n x d row-major array: no copy.
            const Eigen::MatrixXd& F = v.demo().F;
            return readonly_view(F.data(), {F.cols(), F.rows()},
                                 {static_cast<py::ssize_t>(sizeof(double) * F.rows()), sizeof(double)}, v.owner);
          },
          "(n, d) features, one row per sample, columns in task.features order (a read-only view)")
      .def_property_readonly("labelled", [](const DemoView& v) { return v.demo().labelled(); })
      .def_property_readonly(
          "label_ids",
          [](const DemoView& v) -> py::object {
            if (!v.demo().labelled()) return py::none();
            py::dict d;
            for (size_t c = 0; c < v.demo().labels.size(); ++c) {
              const auto& l = v.demo().labels[c];
              d[py::str(v.owner->set.task.flows[c].name)] =
                  readonly_view(l.data(), {static_cast<py::ssize_t>(l.size())}, {sizeof(int)}, v.owner);
            }
            return d;
          },
          "dict flow -> (n,) int32 MP ids (indices into DemoSet.mp_names[flow]), None when unlabelled")
      .def_property_readonly(
          "labels",
          [](const DemoView& v) -> py::object {
            if (!v.demo().labelled()) return py::none();
            py::dict d;
            for (size_t c = 0; c < v.demo().labels.size(); ++c) {
              const auto& names = v.owner->set.mp_names[c];
              std::vector<py::str> interned(names.begin(), names.end());
              py::list l(v.demo().labels[c].size());
              for (size_t i = 0; i < v.demo().labels[c].size(); ++i) l[i] = interned[v.demo().labels[c][i]];
              d[py::str(v.owner->set.task.flows[c].name)] = l;
            }
            return d;
          },
          "dict flow -> list of n MP names, None when unlabelled")
      .def("__repr__", [](const DemoView& v) {
        return "Demonstration('" + v.demo().name + "', " + std::to_string(v.demo().num_samples()) + " samples)";
      });

  py::class_<DemoSetHandle, DemoSetPtr>(m, "DemoSet", "A task and its demonstrations (immutable).")
      .def_static(
          "load",
          [](const py::object& path) {
            auto h = std::make_shared<DemoSetHandle>();
            h->where = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
            py::gil_scoped_release release;
            h->set = load_demo_set(h->where);
            return h;
          },
          py::arg("path"), "Loads a demonstration-set folder (task.json + CSVs [+ goals.json]).")
      .def_static("from_arrays", &from_arrays, py::arg("task"), py::arg("demos"), py::arg("names") = py::none(),
                  "demos: [(t, F) or (t, F, labels)], t (n,) and F (n, d) float arrays (float64, float32 or float16), "
                  "labels None, a dict "
                  "flow -> n MP names or a list of them per flow. names: file names (default demo_01.csv, ...).")
      .def(
          "save",
          [](const DemoSetHandle& h, const py::object& path, bool force) {
            const std::string dir = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
            py::gil_scoped_release release;
            save_demo_set(h.set, dir, force);
          },
          py::arg("path"), py::arg("force") = false,
          "Writes the set as a folder, atomically; refuses a non-empty folder unless force.")
      .def_property_readonly("task", [](const DemoSetHandle& h) { return h.set.task; })
      .def_property_readonly(
          "path", [](const DemoSetHandle& h) { return h.where; },
          "the folder it was loaded from ('' when built in memory)")
      .def_property_readonly("labelled", [](const DemoSetHandle& h) { return h.set.labelled(); })
      .def_property_readonly("mp_names",
                             [](const DemoSetHandle& h) {
                               py::dict d;
                               for (size_t c = 0; c < h.set.task.flows.size(); ++c)
                                 d[py::str(h.set.task.flows[c].name)] = h.set.mp_names[c];
                               return d;
                             })
      .def_property_readonly(
          "goals", [](const DemoSetHandle& h) { return goals_object(h.set); },
          "dict flow -> MP -> {'frame', 'goal'} from goals.json, or None")
      .def("__len__", [](const DemoSetHandle& h) { return h.set.demos.size(); })
      .def("__getitem__",
           [](const DemoSetPtr& h, py::ssize_t i) {
             const auto n = static_cast<py::ssize_t>(h->set.demos.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("demonstration index out of range");
             return DemoView{h, static_cast<int>(i)};
           })
      .def_property_readonly("demos",
                             [](const DemoSetPtr& h) {
                               std::vector<DemoView> v;
                               for (size_t i = 0; i < h->set.demos.size(); ++i) v.push_back({h, static_cast<int>(i)});
                               return v;
                             })
      .def("__repr__", [](const DemoSetHandle& h) {
        return "DemoSet('" + h.set.task.name + "', " + std::to_string(h.set.demos.size()) + " demonstrations" +
               (h.set.labelled() ? ", labelled" : "") + (h.where.empty() ? "" : ", from '" + h.where + "'") + ")";
      });

  const KinematicTeacherConfig teacher;
  m.def(
      "generate",
      [](const std::string& task, int demos, double rate, double noise, std::uint64_t seed, bool variants,
         double regrasp_probability, double cut_short_probability) {
        KinematicTeacherConfig c;
        const KinematicTaskInfo* info = find_kinematic_task(task);
        if (info == nullptr) {
          std::string names;
          for (const auto& t : kinematic_tasks()) names += (names.empty() ? "'" : ", '") + std::string(t.name) + "'";
          throw py::value_error("task must be one of " + names + ", got '" + task + "'");
        }
        c.task = info->task;
        c.demonstrations = demos;
        c.rate_hz = rate;
        c.noise = noise;
        c.seed = seed;
        c.variants = variants;
        c.regrasp_probability = regrasp_probability;
        c.cut_short_probability = cut_short_probability;
        if (const std::string s = check(c); !s.empty()) throw ConfigError(s);
        auto h = std::make_shared<DemoSetHandle>();
        py::gil_scoped_release release;
        h->set = teach_kinematic(c);
        return h;
      },
      py::arg("task") = "box", py::arg("demos") = teacher.demonstrations, py::arg("rate") = teacher.rate_hz,
      py::arg("noise") = teacher.noise, py::arg("seed") = teacher.seed, py::arg("variants") = teacher.variants,
      py::arg("regrasp_probability") = teacher.regrasp_probability,
      py::arg("cut_short_probability") = teacher.cut_short_probability,
      "A labelled set of a thesis task from the kinematic scripted teacher (as `seqsync generate`).");
}

}  // namespace seqsync::python
