// Bindings of the simulation and evaluation stages (built with the simulator): Scene, teach(),
// reproduce(), evaluate(). Results are plain dicts, lists and numpy arrays (pandas and matplotlib
// take them as they are); their keys are those of the CLI's JSON (docs/formats.md).
#include <cmath>

#include "common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/demo.hpp"
#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::python {

namespace {

struct SceneHandle {
  std::shared_ptr<const sim::SceneModel> model;
};

// A Scene object, a built-in scene's name or a scene file's path (str or os.PathLike).
std::shared_ptr<const sim::SceneModel> scene_of(py::handle obj) {
  if (py::isinstance<SceneHandle>(obj)) return obj.cast<const SceneHandle&>().model;
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const std::string name = py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
    py::gil_scoped_release release;
    return sim::load_scene(name);
  }
  throw py::type_error("scene must be a seqsync.Scene, a built-in scene's name or a scene file's path");
}

// "scripted" or "human" (teach --teacher).
sim::TeacherKind teacher_kind(const std::string& name) {
  sim::TeacherKind kind;
  if (!sim::parse_teacher_kind(name, kind))
    throw ConfigError("teacher must be 'scripted' or 'human', got '" + name + "'");
  return kind;
}

// What EvalConfig::scene takes: a Scene's file, a name or a path.
std::string scene_name(py::handle obj) {
  if (py::isinstance<SceneHandle>(obj)) return obj.cast<const SceneHandle&>().model->file().string();
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

// result.json's object (docs/formats.md) plus the run's activations and features as arrays.
py::dict run_dict(const SkillModel& model, const eval::ReproduceRun& run) {
  py::dict r = to_python(eval::run_json(model, run));
  const auto n = static_cast<py::ssize_t>(run.t.size());
  r["t"] = py::array_t<double>(n, run.t.data());
  py::dict nodes, activations;
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const ModelFlow& f = model.flows[c];
    nodes[py::str(f.name)] = py::array_t<int>(n, run.nodes[c].data());
    std::vector<py::object> names;
    for (const auto& node : f.nodes) names.emplace_back(py::str(node.mp));
    py::list a(n);
    for (py::ssize_t i = 0; i < n; ++i) a[i] = run.nodes[c][i] >= 0 ? names[run.nodes[c][i]] : py::none();
    activations[py::str(f.name)] = a;
  }
  r["nodes"] = nodes;
  r["activations"] = activations;
  // features: n x d, one row per tick (a copy of the d x n matrix's memory, which has that layout).
  const Eigen::MatrixXd& F = run.features.F;
  r["features"] = py::array_t<double>({F.cols(), F.rows()}, F.data());
  r["feature_names"] = model.task.features;
  return r;
}

// `seqsync eval --json`'s object plus one dict per trial and approach (trials.csv's columns).
py::dict eval_dict(const eval::EvalResult& result) {
  py::dict r = to_python(eval::eval_json(result));
  py::list runs;
  for (const auto& run : result.runs) {
    py::dict d;
    d["trial"] = run.trial;
    d["approach"] = run.approach;
    d["outcome"] = run.success ? "success" : "failure";
    d["reason"] = run.reason;
    d["time"] = run.time;
    for (auto [k, v] : py::dict(to_python(eval::error_cases_json(run.error_cases)))) d[k] = v;
    d["start_offsets"] = run.start_offsets;
    runs.append(d);
  }
  r["runs"] = runs;
  return r;
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<SceneHandle>(
      m, "Scene", "A MuJoCo scene: a built-in one by name ('box', 'simple', ...) or a scene file (docs/formats.md).")
      .def(py::init([](const py::object& scene) { return SceneHandle{scene_of(scene)}; }), py::arg("scene"),
           "Loads and checks the scene file and its robot.")
      .def_property_readonly("name", [](const SceneHandle& s) { return s.model->name(); })
      .def_property_readonly("file", [](const SceneHandle& s) { return s.model->file().string(); })
      .def_property_readonly("robot", [](const SceneHandle& s) { return s.model->spec().robot.string(); })
      .def_property_readonly(
          "task",
          [](const SceneHandle& s) { return sim::scene_task(s.model->spec(), sim::SimConfig{}.control_rate_hz); })
      .def("__repr__", [](const SceneHandle& s) { return "Scene('" + s.model->name() + "')"; });
  m.def("builtin_scenes", &sim::builtin_scenes, "The names of the built-in scenes.");

  const sim::TeacherConfig teacher;
  m.def(
      "teach",
      [](py::handle scene, int demos, std::uint64_t seed, double rate, const std::string& teacher) {
        sim::TeacherConfig c;
        c.scene = scene_of(scene);
        c.kind = teacher_kind(teacher);
        c.demonstrations = demos;
        c.seed = seed;
        c.control_rate_hz = rate;
        if (const std::string s = sim::check(c); !s.empty()) throw ConfigError(s);
        auto h = std::make_shared<DemoSetHandle>();
        {
          py::gil_scoped_release release;
          sim::TeacherRun run = sim::teach(c);
          // As `seqsync teach`: a teacher that fails its own task would teach the failure.
          for (size_t k = 0; k < run.outcomes.size(); ++k) {
            const sim::Outcome& o = run.outcomes[k];
            if (!o.success())
              throw std::runtime_error("demonstration " + run.set.demos[k].name + " failed: " + o.reason + " at " +
                                       std::to_string(o.time) + " s (" + o.detail + ")");
          }
          h->set = std::move(run.set);
        }
        return h;
      },
      py::arg("scene"), py::arg("demos") = teacher.demonstrations, py::arg("seed") = teacher.seed,
      py::arg("rate") = teacher.control_rate_hz, py::arg("teacher") = "scripted",
      "Labelled demonstrations from the scene's MuJoCo teacher, 'scripted' or 'human' (as `seqsync teach`).");

  m.def(
      "reproduce",
      [](const ModelPtr& model, py::handle scene, py::handle start, double noise, std::uint64_t seed,
         bool allow_task_mismatch) {
        // As `seqsync reproduce`, check for check.
        if (!(noise >= 0.0)) throw InputError("--noise", 0, "must be a non-negative number of metres");
        eval::ReproduceConfig config;
        const auto scene_model = scene_of(scene);
        config.start_offsets = per_flow_values(start, model->model.task, "--start");  // named as the CLI's
        check_start_offsets(config.start_offsets, model->model.task, scene_model->spec().time_limit,
                            "the " + scene_model->name() + " scene's time limit", "--start");
        config.seed = seed;
        config.noise = noise;
        eval::ReproduceRun run;
        {
          py::gil_scoped_release release;
          sim::Simulation simulation(scene_model);
          if (const std::string s = check_feature_names(model->model, simulation.task().features); !s.empty())
            throw InputError(model->source, 0, "the model does not fit the " + scene_model->name() + " scene: " + s);
          if (const std::string s = check_task_name(model->model, simulation.task().name);
              !s.empty() && !allow_task_mismatch)
            throw InputError(model->source, 0, "the " + scene_model->name() + " scene: " + s);
          run = eval::reproduce(model->model, simulation, config);
        }
        return run_dict(model->model, run);
      },
      py::arg("model"), py::arg("scene"), py::arg("start") = py::none(), py::arg("noise") = 0.0, py::arg("seed") = 1,
      py::arg("allow_task_mismatch") = false,
      "Runs the model in closed loop in the scene (as `seqsync reproduce`; a model of another task raises InputError "
      "unless allow_task_mismatch). start: dict flow -> delay (s). Returns "
      "result.json's keys plus 't', 'nodes', 'activations' (flow -> MP per tick, None before the start), "
      "'features' (ticks x d) and 'feature_names'.");

  const eval::EvalConfig e;
  m.def(
      "evaluate",
      [](py::handle scene, int trials, const std::vector<std::string>& approaches, const std::string& labels, int demos,
         int threads, std::uint64_t seed, double noise, double max_start_offset, const std::string& classifier,
         const std::string& teacher, const std::string& labelling) {
        eval::EvalConfig c;
        c.scene = scene_name(scene);
        c.teacher = teacher_kind(teacher);
        if (labelling != "seqsync" && labelling != "thesis")
          throw ConfigError("labelling must be 'seqsync' or 'thesis', got '" + labelling + "'");
        c.thesis_labelling = labelling == "thesis";
        c.trials = trials;
        c.approaches = approaches;
        if (labels != "truth" && labels != "segmented")
          throw py::value_error("labels must be 'truth' or 'segmented', got '" + labels + "'");
        c.segmented = labels == "segmented";
        c.demos = demos;
        c.threads = threads;
        c.seed = seed;
        c.noise = noise;
        c.max_start_offset = max_start_offset;
        if (!parse_classifier_type(classifier, c.classifier))
          throw py::value_error("classifier must be " + classifier_choices_quoted() + ", got '" + classifier + "'");
        if (const std::string s = eval::check(c); !s.empty()) throw ConfigError(s);
        eval::EvalResult result;
        {
          py::gil_scoped_release release;
          result = eval::evaluate(c);
        }
        return eval_dict(result);
      },
      py::arg("scene") = "box", py::arg("trials") = e.trials, py::arg("approaches") = e.approaches,
      py::arg("labels") = "truth", py::arg("demos") = e.demos, py::arg("threads") = e.threads, py::arg("seed") = e.seed,
      py::arg("noise") = e.noise, py::arg("max_start_offset") = e.max_start_offset, py::arg("classifier") = "svm",
      py::arg("teacher") = "scripted", py::arg("labelling") = "seqsync",
      "Compares approaches over closed-loop trials (as `seqsync eval --json`), plus 'runs': one dict per trial and "
      "approach (trials.csv's columns), e.g. for pandas.DataFrame(result['runs']).");

  const eval::DemoConfig d;
  m.def(
      "demo",
      [](const py::object& output, const std::vector<py::object>& scenes, int trials, int demos, std::uint64_t seed,
         int threads, bool force, const py::object& log, const std::string& teacher) {
        eval::DemoConfig c;
        c.teacher = teacher_kind(teacher);
        c.scenes.clear();
        for (const auto& s : scenes) c.scenes.push_back(scene_name(s));
        c.trials = trials;
        c.demos = demos;
        c.seed = seed;
        c.threads = threads;
        if (!log.is_none()) {
          c.log = [log](const std::string& line) {
            py::gil_scoped_acquire acquire;
            log(line);
          };
        }
        const std::string out = py::str(py::module_::import("os").attr("fspath")(output)).cast<std::string>();
        eval::DemoResult result;
        {
          py::gil_scoped_release release;
          result = eval::run_demo(c, out, force);
        }
        py::dict r;
        r["report"] = result.report.string();
        py::dict per_scene;
        for (const auto& s : result.scenes) per_scene[py::str(s.scene)] = eval_dict(s.eval);
        r["scenes"] = per_scene;
        return r;
      },
      py::arg("output") = "seqsync-demo", py::arg("scenes") = std::vector<std::string>(d.scenes),
      py::arg("trials") = d.trials, py::arg("demos") = d.demos, py::arg("seed") = d.seed,
      py::arg("threads") = d.threads, py::arg("force") = false, py::arg("log") = py::none(),
      py::arg("teacher") = sim::to_string(d.teacher),
      "The main job (as `seqsync demo`): teach, segment, learn every approach, reproduce, evaluate and write the "
      "HTML report into `output`. Returns {'report': path, 'scenes': {name: evaluate()'s dict}}. log: called with "
      "each progress line.");
}

}  // namespace seqsync::python
