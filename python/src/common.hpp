// Shared pieces of the seqsync Python bindings: the objects Python holds (a demonstration set or a
// model with the name it was read from, for error messages like the CLI's), zero-copy numpy views
// and argument checks. Each stage binds itself in its own file (bind_data, bind_pipeline, ...).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sequence/sequence_graph.hpp"

namespace seqsync::python {

namespace py = pybind11;

// A demonstration set as Python sees it: immutable, shared by the numpy views into it.
// `where` names it in error messages: the folder it was loaded from ("" for one built in memory),
// passed to the library exactly as the CLI passes its DEMO_DIR argument.
struct DemoSetHandle {
  DemoSet set;
  std::string where;
};
using DemoSetPtr = std::shared_ptr<DemoSetHandle>;  // never modified once built

// A learned model and the file it came from ("" when learned in this process).
struct ModelHandle {
  SkillModel model;
  std::string source;
};
using ModelPtr = std::shared_ptr<ModelHandle>;  // never modified once built

// A transition by name, the T of docs/formats.md: {"flow", "from" (None for a start), "to",
// "occurrence": 1}, or {..., "repeats": True} for a loop.
struct NamedTransition {
  std::string flow;
  std::optional<std::string> from;
  std::string to;
  bool repeats = false;
  friend bool operator==(const NamedTransition&, const NamedTransition&) = default;
};
NamedTransition named(const Task& task, const std::vector<std::vector<std::string>>& mp_names, const TransitionId& id,
                      bool repeats);
py::dict transition_dict(const NamedTransition& t);

// A JSON value as plain Python: dict, list, str, int, float, bool, None.
py::object to_python(const nlohmann::json& j);

// A read-only numpy view of `count` elements of T at `data` (rows x cols when cols > 0, with the
// given strides in bytes), keeping `owner` alive.
template <typename T, typename Owner>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                        const std::shared_ptr<Owner>& owner) {
  auto* keep = new std::shared_ptr<Owner>(owner);
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// "(3, 4)": a numpy shape as Python prints it.
std::string shape_text(const py::array& a);
// `obj` as a float64 array of `ndim` dimensions: a float64 array as it is, a float32 or float16
// one (ROS and torch data) widened, exactly, in a copy. TypeError for another dtype or not an
// array, ValueError for another number of dimensions; `what` names the argument in the message.
py::array require_float_array(py::handle obj, int ndim, const std::string& what);

// Task from a Task object or a dict in task.json's layout (checked by the task.json reader).
Task task_from_object(py::handle obj);
py::dict task_dict(const Task& task);

// Per-flow values from None, a sequence in flow order, or a dict flow -> value. Unknown flows
// and wrong lengths throw InputError naming `what`.
std::vector<double> per_flow_values(py::handle obj, const Task& task, const std::string& what);

void bind_data(py::module_& m);
void bind_pipeline(py::module_& m);
void bind_executor(py::module_& m);
void bind_segment(py::module_& m);
void bind_sim(py::module_& m);  // module.cpp calls it only when built with the simulator

}  // namespace seqsync::python
