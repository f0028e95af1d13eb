// The seqsync Python module: the library's pipeline from Python, numpy arrays in and out.
// The library's three error kinds (data/error.hpp) raise their own Python exceptions, whose text is
// the CLI's error message without its "seqsync: error: " prefix (docs/python.md):
//   InputError   -> seqsync.InputError   (a ValueError)    bad files and data
//   ConfigError  -> seqsync.ConfigError  (a ValueError)    settings that cannot work
//   MachineError -> seqsync.MachineError (an OSError)      the machine failed (a write, a thread)
// A wrong array shape or dtype raises ValueError/TypeError.
#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/version.hpp"

PYBIND11_MODULE(seqsync, m) {
  namespace py = pybind11;
  using namespace seqsync::python;
  m.doc() = "seqsync: learning sequential bimanual skills from demonstrations with synchronisation points";
  m.attr("__version__") = seqsync::kVersion;
  seqsync::silence_libraries();
  py::register_exception<seqsync::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<seqsync::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<seqsync::MachineError>(m, "MachineError", PyExc_OSError);
  bind_data(m);
  bind_pipeline(m);
  bind_executor(m);
  bind_segment(m);
#ifdef SEQSYNC_PYTHON_WITH_SIM
  bind_sim(m);
  m.attr("HAS_SIMULATION") = true;
#else
  m.attr("HAS_SIMULATION") = false;
#endif
}
