// Bindings of the Executor: step() from numpy with the C++ step's statuses. Everything a step
// needs is made once in the constructor (the state, a buffer for strided input, the Python strings
// of flows, MPs and statuses), so a step allocates only the two dicts and the tuple it returns;
// step_indices() allocates nothing.
#include "seqsync/execute/executor.hpp"

#include <array>
#include <limits>

#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"

namespace seqsync::python {

namespace {

constexpr std::array<StepResult, 4> kResults = {StepResult::ok, StepResult::input_rejected, StepResult::wrong_size,
                                                StepResult::time_not_increasing};
constexpr std::array<FlowStatus, 5> kStatuses = {FlowStatus::not_started, FlowStatus::running, FlowStatus::waiting,
                                                 FlowStatus::rejected, FlowStatus::stalled};

class PyExecutor {
 public:
  explicit PyExecutor(ModelPtr model) : model_(std::move(model)), state_(model_->model) {
    const SkillModel& m = model_->model;
    size_ = static_cast<int>(m.task.features.size());
    scratch_.resize(size_);
    for (const auto& f : m.flows) {
      flow_keys_.emplace_back(f.name);
      mp_names_.emplace_back();
      for (const auto& n : f.nodes) mp_names_.back().emplace_back(n.mp);
    }
    for (FlowStatus s : kStatuses) status_names_.emplace_back(to_string(s));
  }

  const ModelPtr& model() const { return model_; }
  int size() const { return size_; }
  int num_flows() const { return static_cast<int>(flow_keys_.size()); }

  void reset(py::handle start_times) {
    starts_ = per_flow_values(start_times, model_->model.task, "start_times");
    check_start_offsets(starts_, model_->model.task, std::numeric_limits<double>::infinity(), "", "start_times");
    seqsync::reset(model_->model, state_, starts_);
    last_ = StepResult::ok;
  }

  // One tick; returns (dict flow -> active MP or None, dict flow -> status).
  py::tuple step(double t, py::handle features) {
    step_raw(t, features);
    py::dict mps, statuses;
    for (int c = 0; c < num_flows(); ++c) {
      const FlowState& f = state_.flows[c];
      mps[flow_keys_[c]] = f.node >= 0 ? py::object(mp_names_[c][f.node]) : py::object(py::none());
      statuses[flow_keys_[c]] = status_names_[static_cast<int>(f.status)];
    }
    return py::make_tuple(std::move(mps), std::move(statuses));
  }

  // One tick writing every flow's active node (-1 before its start) into `nodes`; returns the
  // StepResult as an int (an index into seqsync.STEP_RESULTS).
  int step_indices(double t, py::handle features, py::handle nodes) {
    if (!py::array_t<std::int64_t>::check_(nodes))
      throw py::type_error("nodes must be a numpy int64 array of shape (" + std::to_string(num_flows()) + ",)");
    py::array out = py::reinterpret_borrow<py::array>(nodes);
    if (out.ndim() != 1 || out.shape(0) != num_flows())
      throw py::value_error("nodes must have shape (" + std::to_string(num_flows()) + ",), got " + shape_text(out));
    if (!out.writeable()) throw py::value_error("nodes must be writeable");
    step_raw(t, features);
    auto* base = static_cast<char*>(out.mutable_data());
    const py::ssize_t stride = out.strides(0);
    for (int c = 0; c < num_flows(); ++c) *reinterpret_cast<std::int64_t*>(base + c * stride) = state_.flows[c].node;
    return static_cast<int>(last_);
  }

  const char* result() const { return to_string(last_); }
  const ExecutorState& state() const { return state_; }
  const std::vector<py::str>& flow_keys() const { return flow_keys_; }
  const std::vector<py::str>& status_names() const { return status_names_; }

 private:
  // Checks the sample (shape and dtype raise; values are the step's business: a non-finite one is
  // rejected with a status) and steps. A strided array is copied into the preallocated buffer.
  void step_raw(double t, py::handle features) {
    if (!py::isinstance<py::array>(features))
      throw py::type_error("features must be a numpy float64 or float32 array of shape (" + std::to_string(size_) +
                           ",), got " + py::str(py::type::of(features).attr("__name__")).cast<std::string>());
    const py::array a = py::reinterpret_borrow<py::array>(features);
    const bool f64 = py::array_t<double>::check_(a), f32 = py::array_t<float>::check_(a);
    if (!f64 && !f32)
      throw py::type_error("features must be a numpy float64 or float32 array, got dtype " +
                           py::str(a.dtype()).cast<std::string>() + " (convert with .astype(numpy.float64))");
    if (a.ndim() != 1 || a.shape(0) != size_)
      throw py::value_error("features must have shape (" + std::to_string(size_) + ",) (the model's features), got " +
                            shape_text(a));
    const double* x = static_cast<const double*>(a.data());
    const auto* bytes = static_cast<const char*>(a.data());
    if (f32) {  // widened exactly into the preallocated buffer (ROS and torch data are float32)
      for (int i = 0; i < size_; ++i) scratch_[i] = *reinterpret_cast<const float*>(bytes + i * a.strides(0));
      x = scratch_.data();
    } else if (a.strides(0) != static_cast<py::ssize_t>(sizeof(double))) {
      for (int i = 0; i < size_; ++i) scratch_[i] = *reinterpret_cast<const double*>(bytes + i * a.strides(0));
      x = scratch_.data();
    }
    last_ = seqsync::step(model_->model, state_, t, x, size_);
  }

  ModelPtr model_;
  ExecutorState state_;
  int size_ = 0;
  std::vector<double> scratch_;
  std::vector<double> starts_;
  std::vector<py::str> flow_keys_;
  std::vector<std::vector<py::str>> mp_names_;
  std::vector<py::str> status_names_;
  StepResult last_ = StepResult::ok;
};

}  // namespace

void bind_executor(py::module_& m) {
  py::tuple results(kResults.size()), statuses(kStatuses.size());
  for (size_t i = 0; i < kResults.size(); ++i) results[i] = to_string(kResults[i]);
  for (size_t i = 0; i < kStatuses.size(); ++i) statuses[i] = to_string(kStatuses[i]);
  m.attr("STEP_RESULTS") = results;
  m.attr("FLOW_STATUSES") = statuses;

  py::class_<PyExecutor>(m, "Executor", "Runs a model tick by tick: which MP each flow runs.")
      .def(py::init([](ModelPtr model, py::handle start_times) {
             auto e = std::make_unique<PyExecutor>(std::move(model));
             e->reset(start_times);
             return e;
           }),
           py::arg("model"), py::arg("start_times") = py::none(), "start_times as in reset().")
      .def("reset", &PyExecutor::reset, py::arg("start_times") = py::none(),
           "Restarts execution; flow c starts at start_times (absolute time, the step's clock): None (all at 0), a "
           "list in flow order or a dict flow -> seconds.")
      .def("step", &PyExecutor::step, py::arg("t"), py::arg("features"),
           "One tick at time t (s) with features, a (d,) float64 or float32 array in model.features order. Returns "
           "(dict "
           "flow -> active MP or None before its start, dict flow -> status). A non-finite value is rejected "
           "(status 'rejected', every MP held); a wrong shape or dtype raises.")
      .def("step_indices", &PyExecutor::step_indices, py::arg("t"), py::arg("features"), py::arg("nodes"),
           "step() without Python objects: writes each flow's node index (model.mps order, -1 before its start) "
           "into nodes, an (num_flows,) int64 array; returns the result's index in seqsync.STEP_RESULTS.")
      .def_property_readonly("result", &PyExecutor::result,
                             "the last step's result: 'ok', 'input_rejected', 'wrong_size' or 'time_not_increasing'")
      .def_property_readonly("model", &PyExecutor::model)
      .def_property_readonly("num_flows", &PyExecutor::num_flows)
      .def_property_readonly("num_features", &PyExecutor::size)
      .def_property_readonly("nodes",
                             [](const PyExecutor& e) {
                               std::vector<int> v;
                               for (const auto& f : e.state().flows) v.push_back(f.node);
                               return v;
                             })
      .def_property_readonly(
          "switched",
          [](const PyExecutor& e) {
            py::dict d;
            for (int c = 0; c < e.num_flows(); ++c) d[e.flow_keys()[c]] = e.state().flows[c].switched;
            return d;
          },
          "dict flow -> whether it changed MP (or started) in the last step")
      .def_property_readonly(
          "fired_groups",
          [](const PyExecutor& e) {
            return std::vector<int>(e.state().fired_groups.begin(),
                                    e.state().fired_groups.begin() + e.state().num_fired);
          },
          "indices into model.sync_groups of the groups that switched in the last step")
      .def_property_readonly("time_in_node", [](const PyExecutor& e) {
        py::dict d;
        for (int c = 0; c < e.num_flows(); ++c) d[e.flow_keys()[c]] = e.state().flows[c].time_in_node;
        return d;
      });
}

}  // namespace seqsync::python
