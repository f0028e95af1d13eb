// The seqsync Python module: the library's pipeline from Python, numpy arrays in and out.
// The library's three error kinds (data/error.hpp) raise their own Python exceptions, whose text is
// the CLI's error message without its "seqsync: error: " prefix (docs/python.md):
//   InputError   -> seqsync.InputError   (a ValueError)    bad files and data
//   ConfigError  -> seqsync.ConfigError  (a ValueError)    settings that cannot work
//   MachineError -> seqsync.MachineError (an OSError)      the machine failed (a write, a thread)
// A wrong array shape or dtype raises ValueError/TypeError. A mistyped keyword argument raises a
// TypeError that names it and the function's arguments, not pybind11's list of signatures.
#include <pybind11/eval.h>

#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/version.hpp"

namespace {

// Wraps the module's functions, and the constructors and static methods of its classes, so that a
// call with a keyword argument the function does not have raises "reproduce(): no keyword
// argument 'strat' (did you mean 'start'?); its arguments: model, scene, start, noise, seed"
// instead of pybind11's "incompatible function arguments" with every overload's signature. Other
// TypeErrors pass unchanged. The executor's step methods are left alone: they are the hot path
// and take positional arguments.
constexpr const char* kKeywordCheck = R"PY(
def _named_keywords():
    import difflib, functools, re

    def argument_names(fn):
        names = []
        for line in (fn.__doc__ or "").splitlines():
            m = re.match(r"^(?:\d+\. )?" + re.escape(fn.__name__) + r"\((.*)\) ->", line.strip())
            if not m:
                continue
            depth, start, parts, text = 0, 0, [], m.group(1)
            for i, c in enumerate(text):
                if c in "([{":
                    depth += 1
                elif c in ")]}":
                    depth -= 1
                elif c == "," and depth == 0:
                    parts.append(text[start:i])
                    start = i + 1
            parts.append(text[start:])
            for p in parts:
                name = p.split(":")[0].split("=")[0].strip()
                if name and name != "self" and not name.startswith("*") and name not in names:
                    names.append(name)
        return names

    def wrapped(fn, label):
        names = argument_names(fn)
        if not names:
            return fn

        @functools.wraps(fn)
        def call(*args, **kwargs):
            try:
                return fn(*args, **kwargs)
            except TypeError as e:
                unknown = [k for k in kwargs if k not in names]
                if not re.search(r"incompatible (function|constructor) arguments", str(e)) or not unknown:
                    raise
                close = difflib.get_close_matches(unknown[0], names, n=1)
                hint = " (did you mean %r?)" % close[0] if close else ""
                raise TypeError("%s(): no keyword argument %r%s; its arguments: %s"
                                % (label, unknown[0], hint, ", ".join(names))) from None
        return call

    g = globals()
    for name, obj in list(g.items()):
        if name.startswith("_"):
            continue
        if type(obj).__name__ == "builtin_function_or_method":
            g[name] = wrapped(obj, name)
        elif isinstance(obj, type) and obj.__module__ == "seqsync" and not issubclass(obj, BaseException):
            for attr, member in list(vars(obj).items()):
                if attr == "__init__":
                    init = wrapped(member, obj.__name__)
                    if init is not member:
                        setattr(obj, "__init__", init)
                elif isinstance(member, staticmethod) and not attr.startswith("_"):
                    fn = member.__func__
                    setattr(obj, attr, staticmethod(wrapped(fn, obj.__name__ + "." + attr)))

_named_keywords()
del _named_keywords
)PY";

}  // namespace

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
  py::exec(kKeywordCheck, m.attr("__dict__"));
}
