// Bindings of the Segmenter: segment() labels an unlabelled set with MPs and their learned goals.
#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/segment/segmenter.hpp"

namespace seqsync::python {

namespace {

// num_mps: dict flow -> K, checked as `seqsync segment --num-mps FLOW=K` checks it.
std::map<std::string, int> num_mps_of(const py::handle obj, const Task& task) {
  std::map<std::string, int> out;
  if (obj.is_none()) return out;
  if (!py::isinstance<py::dict>(obj)) throw py::type_error("num_mps must be a dict flow -> number of MPs");
  for (auto [key, value] : py::reinterpret_borrow<py::dict>(obj)) {
    const std::string flow = py::cast<std::string>(key);
    flow_named(task, flow, "num_mps");  // the CLI's message
    const int k = py::cast<int>(value);
    if (k < 1 || k > 100) throw ConfigError("num_mps: '" + std::to_string(k) + "' is not a number of MPs in [1, 100]");
    out[flow] = k;
  }
  return out;
}

}  // namespace

void bind_segment(py::module_& m) {
  const SegmenterConfig d;
  m.def(
      "segment",
      [](const DemoSetPtr& demos, std::uint64_t seed, py::handle num_mps, int min_mps, int max_mps, int restarts,
         double smoothing, double rest_fraction, double peak_fraction, double dip_fraction, double min_segment,
         double covariance_floor) {
        SegmenterConfig config;
        config.hmm.seed = seed;
        config.hmm.min_mps = min_mps;
        config.hmm.max_mps = max_mps;
        config.hmm.restarts = restarts;
        config.hmm.covariance_floor = covariance_floor;
        config.cuts.smoothing_s = smoothing;
        config.cuts.rest_fraction = rest_fraction;
        config.cuts.peak_fraction = peak_fraction;
        config.cuts.dip_fraction = dip_fraction;
        config.cuts.min_segment_s = min_segment;
        // As `seqsync segment`: the config is checked before anything else.
        if (std::string s = check(config); !s.empty()) throw ConfigError(s);
        config.num_mps = num_mps_of(num_mps, demos->set.task);
        auto out = std::make_shared<DemoSetHandle>();
        py::gil_scoped_release release;
        out->set = apply_segmentation(demos->set, segment(demos->set, config));
        return out;
      },
      py::arg("demos"), py::arg("seed") = d.hmm.seed, py::arg("num_mps") = py::none(),
      py::arg("min_mps") = d.hmm.min_mps, py::arg("max_mps") = d.hmm.max_mps, py::arg("restarts") = d.hmm.restarts,
      py::arg("smoothing") = d.cuts.smoothing_s, py::arg("rest_fraction") = d.cuts.rest_fraction,
      py::arg("peak_fraction") = d.cuts.peak_fraction, py::arg("dip_fraction") = d.cuts.dip_fraction,
      py::arg("min_segment") = d.cuts.min_segment_s, py::arg("covariance_floor") = d.hmm.covariance_floor,
      "The set labelled by the Segmenter (labels it had are ignored), with its MP goals (DemoSet.goals), as "
      "`seqsync segment`. num_mps: dict flow -> K to fit K MPs instead of choosing by BIC.");
}

}  // namespace seqsync::python
