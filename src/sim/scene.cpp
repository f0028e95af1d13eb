// Scene specifications, lookup of the MJCF files, loading and validation.
#include "seqsync/sim/scene.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "seqsync/data/error.hpp"

#ifndef SEQSYNC_MODELS_SOURCE_DIR
#define SEQSYNC_MODELS_SOURCE_DIR ""
#endif

namespace seqsync::sim {

const char* to_string(SceneKind kind) { return kind == SceneKind::box ? "box" : "simple"; }

bool parse_scene_kind(const std::string& s, SceneKind& out) {
  if (s == "box") {
    out = SceneKind::box;
  } else if (s == "simple") {
    out = SceneKind::simple;
  } else {
    return false;
  }
  return true;
}

namespace {

Eigen::Matrix3d columns(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

ArmSpec six_dof_arm(const std::string& flow, std::vector<std::string> geoms, double facing,
                    const Eigen::Vector3d& start) {
  ArmSpec a;
  a.flow = flow;
  for (int j = 1; j <= 6; ++j) a.joints.push_back(flow + "_j" + std::to_string(j));
  a.hand_site = flow + "_hand";
  a.hand_geoms = std::move(geoms);
  a.hold_orientation = true;
  // The hand points horizontally toward the table (+y for the wam, -y for the schunk), its x axis
  // along world x: R_x(-90 deg) and R_x(+90 deg).
  a.hand_orientation = columns({1, 0, 0}, {0, 0, -facing}, {0, facing, 0});
  a.start = start;
  // Elbow-up posture reaching forward; the sign follows the direction the arm faces.
  a.home = vec({0.0, -0.5 * facing, -1.4 * facing, 0.0, 0.33 * facing, 0.0});
  return a;
}

ArmSpec op2_arm(const std::string& flow, double side) {
  ArmSpec a;
  a.flow = flow;
  a.joints = {flow + "_shoulder_pitch", flow + "_shoulder_roll", flow + "_elbow"};
  a.hand_site = flow + "_hand";
  a.start = Eigen::Vector3d(0.02, side * 0.12, 0.18);
  a.home = vec({0.3, 0.15 * side, -0.8});
  return a;
}

SceneSpec make_box_spec() {
  SceneSpec s;
  s.kind = SceneKind::box;
  s.file = "box_picking.xml";
  s.task_name = "box_picking";
  s.has_box = true;
  s.arms.push_back(six_dof_arm("wam", {"wam_paddle"}, 1.0, {-0.05, -0.28, 0.95}));
  s.arms.push_back(six_dof_arm("schunk", {"schunk_palm", "schunk_fence"}, -1.0, {0.05, 0.40, 0.92}));
  return s;
}

SceneSpec make_simple_spec() {
  SceneSpec s;
  s.kind = SceneKind::simple;
  s.file = "simple_task.xml";
  s.task_name = "simple_task";
  s.arms.push_back(op2_arm("left", 1.0));
  s.arms.push_back(op2_arm("right", -1.0));
  return s;
}

// ---- MuJoCo message handlers ----

std::mutex warning_mutex;
std::string warning_text;

void on_mujoco_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }

void on_mujoco_warning(const char* msg) {
  std::lock_guard<std::mutex> lock(warning_mutex);
  warning_text = msg;
}

}  // namespace

const SceneSpec& scene_spec(SceneKind kind) {
  static const SceneSpec box = make_box_spec();
  static const SceneSpec simple = make_simple_spec();
  return kind == SceneKind::box ? box : simple;
}

Task scene_task(SceneKind kind, double rate_hz) {
  const SceneSpec& spec = scene_spec(kind);
  Task task;
  task.name = spec.task_name;
  task.rate_hz = rate_hz;
  for (const auto& arm : spec.arms)
    for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(arm.flow + axis);
  if (spec.has_box) {
    for (const char* axis : {"box.x", "box.y", "box.z"}) task.features.push_back(axis);
    for (const auto& arm : spec.arms) task.features.push_back(arm.flow + ".contact");
  }
  const int n = static_cast<int>(spec.arms.size());
  for (int c = 0; c < n; ++c) {
    FlowSpec f;
    f.name = spec.arms[c].flow;
    f.controls = {3 * c, 3 * c + 1, 3 * c + 2};
    if (spec.has_box) f.contacts = {3 * n + 3 + c};
    task.flows.push_back(f);
  }
  return task;
}

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

std::string last_mujoco_warning() {
  std::lock_guard<std::mutex> lock(warning_mutex);
  return warning_text;
}

std::filesystem::path models_dir() {
  namespace fs = std::filesystem;
  auto holds_scenes = [](const fs::path& dir) {
    std::error_code ec;
    return fs::is_regular_file(dir / scene_spec(SceneKind::box).file, ec) &&
           fs::is_regular_file(dir / scene_spec(SceneKind::simple).file, ec);
  };
  if (const char* env = std::getenv("SEQSYNC_MODELS_DIR"); env && *env) {
    if (!holds_scenes(env))
      throw InputError(env, 0, "SEQSYNC_MODELS_DIR does not hold the scene files box_picking.xml and simple_task.xml");
    return env;
  }
  // Installed: <prefix>/bin/<exe> -> <prefix>/share/seqsync/models.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "seqsync" / "models";
    if (holds_scenes(installed)) return installed;
  }
  const fs::path source = SEQSYNC_MODELS_SOURCE_DIR;
  if (!source.empty() && holds_scenes(source)) return source;
  throw InputError("models", 0,
                   "cannot find the MuJoCo scene files (looked in <prefix>/share/seqsync/models next to the "
                   "executable and in the source tree); set SEQSYNC_MODELS_DIR");
}

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

int require_id(const mjModel* m, int type, const std::string& name, const char* what, const std::string& file) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw InputError(file, 0, std::string("scene has no ") + what + " named '" + name + "'");
  return id;
}

void validate_arm(const mjModel* m, const ArmSpec& spec, SceneModel::ArmIndex& arm, const std::string& file) {
  const int n = static_cast<int>(spec.joints.size());
  if (n < 3 || n > 8) throw InputError(file, 0, "arm '" + spec.flow + "' must have 3 to 8 joints");
  if (spec.hold_orientation && n < 6)
    throw InputError(file, 0, "arm '" + spec.flow + "' holds its hand orientation and needs at least 6 joints");
  for (const auto& jn : spec.joints) {
    const int j = require_id(m, mjOBJ_JOINT, jn, "joint", file);
    if (m->jnt_type[j] != mjJNT_HINGE) throw InputError(file, 0, "joint '" + jn + "' must be a hinge");
    if (!m->jnt_limited[j]) throw InputError(file, 0, "joint '" + jn + "' must have a range");
    const int a = require_id(m, mjOBJ_ACTUATOR, jn, "actuator", file);
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j)
      throw InputError(file, 0, "actuator '" + jn + "' must drive joint '" + jn + "'");
    const double kp = m->actuator_gainprm[a * mjNGAIN];
    if (m->actuator_biastype[a] != mjBIAS_AFFINE || !(kp > 0.0) ||
        std::abs(m->actuator_biasprm[a * mjNBIAS + 1] + kp) > 1e-9 * kp || m->actuator_dyntype[a] != mjDYN_NONE)
      throw InputError(file, 0, "actuator '" + jn + "' must be a position servo (gain kp, affine bias 0 -kp -kv)");
    arm.joints.push_back(j);
    arm.qpos.push_back(m->jnt_qposadr[j]);
    arm.dofs.push_back(m->jnt_dofadr[j]);
    arm.actuators.push_back(a);
    arm.lower.push_back(m->jnt_range[2 * j]);
    arm.upper.push_back(m->jnt_range[2 * j + 1]);
  }
  arm.site = require_id(m, mjOBJ_SITE, spec.hand_site, "site", file);
  for (const auto& g : spec.hand_geoms) {
    const int id = require_id(m, mjOBJ_GEOM, g, "geom", file);
    if (m->geom_conaffinity[id] == 0 && m->geom_contype[id] == 0)
      throw InputError(file, 0, "hand geom '" + g + "' must be able to touch the box (contype/conaffinity)");
    arm.hand_geoms.push_back(id);
  }
}

// A world geom's axis-aligned bounds.
void world_box(const mjModel* m, int g, const std::string& name, const std::string& file, Eigen::Vector3d& lo,
               Eigen::Vector3d& hi) {
  if (m->geom_bodyid[g] != 0 || m->geom_type[g] != mjGEOM_BOX || std::abs(m->geom_quat[4 * g] - 1.0) > 1e-9)
    throw InputError(file, 0, "geom '" + name + "' must be an axis-aligned box of the world body");
  for (int k = 0; k < 3; ++k) {
    lo[k] = m->geom_pos[3 * g + k] - m->geom_size[3 * g + k];
    hi[k] = m->geom_pos[3 * g + k] + m->geom_size[3 * g + k];
  }
}

void validate_box(const mjModel* m, SceneModel::BoxIndex& box, const std::string& file) {
  box.body = require_id(m, mjOBJ_BODY, "box", "body", file);
  box.geom = require_id(m, mjOBJ_GEOM, "box", "geom", file);
  const int j = m->body_jntadr[box.body];
  if (m->body_jntnum[box.body] != 1 || m->jnt_type[j] != mjJNT_FREE)
    throw InputError(file, 0, "body 'box' must have exactly one free joint");
  if (m->geom_type[box.geom] != mjGEOM_BOX || m->geom_bodyid[box.geom] != box.body)
    throw InputError(file, 0, "geom 'box' must be a box of body 'box'");
  box.qpos = m->jnt_qposadr[j];
  box.dof = m->jnt_dofadr[j];
  for (int k = 0; k < 3; ++k) box.half_size[k] = m->geom_size[3 * box.geom + k];
  box.table = require_id(m, mjOBJ_GEOM, "table", "geom", file);
  box.floor = require_id(m, mjOBJ_GEOM, "floor", "geom", file);
  Eigen::Vector3d lo, hi;
  world_box(m, box.table, "table", file, lo, hi);
  box.table_top = hi.z();
  const char* parts[] = {"drawer_bottom", "drawer_left", "drawer_right", "drawer_front", "drawer_back"};
  Eigen::Vector3d b[5][2];
  for (int i = 0; i < 5; ++i) {
    const int g = require_id(m, mjOBJ_GEOM, parts[i], "geom", file);
    box.drawer.push_back(g);
    world_box(m, g, parts[i], file, b[i][0], b[i][1]);
  }
  box.drawer_min = Eigen::Vector3d(b[1][1].x(), b[3][1].y(), b[0][1].z());
  box.drawer_max = Eigen::Vector3d(b[2][0].x(), b[4][0].y(), std::min(b[1][1].z(), b[3][1].z()));
  if (!(box.drawer_min.array() < box.drawer_max.array()).all())
    throw InputError(file, 0, "the drawer walls do not enclose a volume (left < right, front < back, bottom < top)");
  const int box_contype = m->geom_contype[box.geom];
  for (int g : {box.table, box.floor}) {
    if (!(box_contype & m->geom_conaffinity[g]) && !(m->geom_contype[g] & m->geom_conaffinity[box.geom]))
      throw InputError(file, 0, "the box cannot touch geom '" + std::string(mj_id2name(m, mjOBJ_GEOM, g)) + "'");
  }
}

}  // namespace

SceneModel::~SceneModel() {
  if (model_) mj_deleteModel(model_);
}

std::shared_ptr<const SceneModel> SceneModel::load(SceneKind kind, const std::filesystem::path& file) {
  install_mujoco_handlers();
  const SceneSpec& spec = scene_spec(kind);
  const std::filesystem::path path = file.empty() ? models_dir() / spec.file : file;
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(name, 0, "scene file not found");
  char err[1024] = "";
  mjModel* raw = nullptr;
  try {
    raw = mj_loadXML(name.c_str(), nullptr, err, sizeof(err));
  } catch (const std::exception& e) {
    throw InputError(name, 0, e.what());
  }
  if (!raw) throw InputError(name, 0, std::string("MuJoCo cannot load the scene: ") + err);
  std::shared_ptr<SceneModel> scene(new SceneModel());
  scene->model_ = raw;
  scene->spec_ = &spec;
  scene->file_ = path;
  const mjModel* m = raw;
  if (std::abs(m->opt.timestep - spec.timestep) > 1e-12)
    throw InputError(name, 0, "the physics timestep must be " + std::to_string(spec.timestep) + " s");
  int joints = 0;
  for (const auto& arm_spec : spec.arms) {
    SceneModel::ArmIndex arm;
    validate_arm(m, arm_spec, arm, name);
    joints += static_cast<int>(arm.joints.size());
    scene->arms_.push_back(std::move(arm));
  }
  if (spec.has_box) validate_box(m, scene->box_, name);
  const int expected_nq = joints + (spec.has_box ? 7 : 0);
  if (m->nq != expected_nq || m->nu != joints)
    throw InputError(name, 0,
                     "scene must have exactly the arms' joints" + std::string(spec.has_box ? " and the box" : "") +
                         " (expected " + std::to_string(expected_nq) + " position coordinates and " +
                         std::to_string(joints) + " actuators, found " + std::to_string(m->nq) + " and " +
                         std::to_string(m->nu) + ")");
  return scene;
}

std::shared_ptr<const SceneModel> load_scene(SceneKind kind) { return SceneModel::load(kind); }

}  // namespace seqsync::sim
