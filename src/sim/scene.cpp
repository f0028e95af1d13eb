// Finding scene files, loading their robots (MJCF, or URDF with added servos) and validating
// them against the scene file.
#include "seqsync/sim/scene.hpp"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>

#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

#ifndef SEQSYNC_MODELS_SOURCE_DIR
#define SEQSYNC_MODELS_SOURCE_DIR ""
#endif

namespace seqsync::sim {

namespace {

namespace fs = std::filesystem;

// ---- MuJoCo message handlers ----

std::mutex warning_mutex;
std::string warning_text;

// MuJoCo's errors end the call that raised them. Running out of memory is the machine's failure, said
// with what to change; anything else is MuJoCo's own message.
void on_mujoco_error(const char* msg) {
  const std::string text(msg);
  if (text.find("allocate") != std::string::npos || text.find("memory") != std::string::npos)
    throw MachineError("out of memory: MuJoCo could not allocate a simulation (" + text +
                       "); run fewer simulations at once (--threads) or free memory");
  throw std::runtime_error("MuJoCo error: " + text);
}

void on_mujoco_warning(const char* msg) {
  std::lock_guard<std::mutex> lock(warning_mutex);
  warning_text = msg;
}

// The built-in scenes every models folder holds.
constexpr const char* kBuiltinScenes[] = {"box", "simple"};

bool holds_scenes(const fs::path& dir) {
  std::error_code ec;
  for (const char* s : kBuiltinScenes)
    if (!fs::is_regular_file(dir / (std::string(s) + ".json"), ec)) return false;
  return true;
}

}  // namespace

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

fs::path models_dir() {
  if (const char* env = std::getenv("SEQSYNC_MODELS_DIR"); env && *env) {
    if (!holds_scenes(env))
      throw InputError(env, 0, "SEQSYNC_MODELS_DIR does not hold the scene files box.json and simple.json");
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
                   "cannot find the built-in scene files (looked in <prefix>/share/seqsync/models next to the "
                   "executable and in the source tree); set SEQSYNC_MODELS_DIR");
}

std::vector<std::string> builtin_scenes() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(models_dir(), ec)) {
    if (entry.path().extension() == ".json" && entry.is_regular_file(ec)) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path resolve_scene(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".json") == 0);
  if (is_path) return name_or_path;
  const fs::path file = models_dir() / (name_or_path + ".json");
  std::error_code ec;
  if (name_or_path.empty() || name_or_path[0] == '.' || !fs::is_regular_file(file, ec)) {
    std::string list;
    for (const auto& n : builtin_scenes()) list += (list.empty() ? "" : ", ") + n;
    throw InputError(name_or_path, 0, "no such scene (built-in scenes: " + list + "; or give a scene file's path)");
  }
  return file;
}

namespace {

mjModel* load_xml(const fs::path& path, const std::string& scene_file, const std::string& what) {
  char err[1024] = "";
  mjModel* raw = nullptr;
  try {
    raw = mj_loadXML(path.string().c_str(), nullptr, err, sizeof(err));
  } catch (const std::exception& e) {
    throw InputError(scene_file, 0, what + ": " + e.what());
  }
  if (!raw) throw InputError(scene_file, 0, what + ": MuJoCo cannot load " + path.string() + ": " + err);
  return raw;
}

// A scratch folder for a URDF's conversion, removed when done.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    static std::mutex mutex;
    static int counter = 0;
    std::lock_guard<std::mutex> lock(mutex);
    path = fs::temp_directory_path() / ("seqsync-urdf-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::error_code ec;
    fs::remove_all(path, ec);
    if (!fs::create_directories(path, ec)) throw MachineError("cannot create the scratch folder " + path.string());
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Adds the scene file's sites to the bodies of a URDF's MJCF conversion (URDF has no sites).
void add_sites(const fs::path& robot, const SceneSpec& spec) {
  std::string xml;
  {
    std::ifstream in(robot, std::ios::binary);
    xml.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw MachineError("cannot read " + robot.string());
  }
  for (size_t i = 0; i < spec.sites.size(); ++i) {
    const SiteSpec& s = spec.sites[i];
    const std::string tag = "<body name=\"" + xml_escape(s.body) + "\"";
    const size_t at = xml.find(tag);
    if (at == std::string::npos)
      throw InputError(
          spec.file.string(), 0,
          "robot.sites." + s.name + ".body: no body (URDF link) '" + s.body + "' in " + spec.robot.filename().string());
    const size_t end = xml.find('>', at);
    char pos[128];
    std::snprintf(pos, sizeof(pos), "%.17g %.17g %.17g", s.pos.x(), s.pos.y(), s.pos.z());
    const std::string site = "<site name=\"" + xml_escape(s.name) + "\" pos=\"" + pos + "\"/>";
    if (end != std::string::npos && end > at && xml[end - 1] == '/') {
      xml.replace(end - 1, 2, ">" + site + "</body>");
    } else if (end != std::string::npos) {
      xml.insert(end + 1, site);
    }
  }
  std::ofstream out(robot, std::ios::binary);
  out << xml;
  if (!out) throw MachineError("cannot write " + robot.string());
}

// A URDF robot: MuJoCo compiles it, writes it back as MJCF, and a wrapper adds the environment
// and a position servo per flow joint (gain kp, affine bias 0 -kp -kv: what validation expects).
mjModel* load_urdf(const SceneSpec& spec) {
  const std::string scene_file = spec.file.string();
  mjModel* urdf = load_xml(spec.robot, scene_file, "robot.urdf");
  ScratchDir dir;
  char err[1024] = "";
  const fs::path robot = dir.path / "robot.xml";
  const int saved = mj_saveLastXML(robot.string().c_str(), urdf, err, sizeof(err));
  mj_deleteModel(urdf);
  if (!saved) throw MachineError("cannot write the URDF's MJCF conversion to " + robot.string() + ": " + err);
  if (!spec.sites.empty()) add_sites(robot, spec);
  std::string xml = "<mujoco model=\"" + xml_escape(spec.name) + "\">\n  <include file=\"robot.xml\"/>\n";
  if (!spec.environment.empty()) {
    std::error_code ec;
    fs::copy_file(spec.environment, dir.path / "environment.xml", ec);
    if (ec) throw MachineError("cannot copy " + spec.environment.string() + ": " + ec.message());
    xml += "  <include file=\"environment.xml\"/>\n";
  }
  xml += "  <actuator>\n";
  char gains[160];
  std::snprintf(gains, sizeof(gains), "gainprm=\"%.17g\" biastype=\"affine\" biasprm=\"0 %.17g %.17g\"", spec.servo_kp,
                -spec.servo_kp, -spec.servo_kv);
  for (const ArmSpec& arm : spec.arms)
    for (const std::string& j : arm.joints)
      xml += "    <general name=\"" + xml_escape(j) + "\" joint=\"" + xml_escape(j) + "\" " + gains + "/>\n";
  xml += "  </actuator>\n</mujoco>\n";
  const fs::path wrapper = dir.path / "scene.xml";
  {
    std::ofstream out(wrapper);
    out << xml;
    if (!out) throw MachineError("cannot write " + wrapper.string());
  }
  return load_xml(wrapper, scene_file, "robot.urdf with its servos");
}

std::string at(const std::string& path, const std::string& what) { return path + ": " + what; }

void validate_arm(const mjModel* m, const ArmSpec& spec, size_t c, SceneModel::ArmIndex& arm, const std::string& file,
                  const std::string& robot) {
  const std::string base = "flows[" + std::to_string(c) + "]";
  for (size_t i = 0; i < spec.joints.size(); ++i) {
    const std::string& jn = spec.joints[i];
    const std::string path = base + ".joints[" + std::to_string(i) + "]";
    const int j = mj_name2id(m, mjOBJ_JOINT, jn.c_str());
    if (j < 0) throw InputError(file, 0, at(path, "no joint '" + jn + "' in " + robot));
    if (m->jnt_type[j] != mjJNT_HINGE) throw InputError(file, 0, at(path, "joint '" + jn + "' must be a hinge"));
    if (!m->jnt_limited[j]) throw InputError(file, 0, at(path, "joint '" + jn + "' must have a range"));
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, jn.c_str());
    if (a < 0)
      throw InputError(file, 0, at(path, "no actuator named '" + jn + "' (a position servo of the joint) in " + robot));
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j)
      throw InputError(file, 0, at(path, "actuator '" + jn + "' must drive joint '" + jn + "'"));
    const double kp = m->actuator_gainprm[a * mjNGAIN];
    if (m->actuator_biastype[a] != mjBIAS_AFFINE || !(kp > 0.0) ||
        std::abs(m->actuator_biasprm[a * mjNBIAS + 1] + kp) > 1e-9 * kp || m->actuator_dyntype[a] != mjDYN_NONE)
      throw InputError(file, 0,
                       at(path, "actuator '" + jn + "' must be a position servo (gain kp, affine bias 0 -kp -kv)"));
    arm.joints.push_back(j);
    arm.qpos.push_back(m->jnt_qposadr[j]);
    arm.dofs.push_back(m->jnt_dofadr[j]);
    arm.actuators.push_back(a);
    arm.lower.push_back(m->jnt_range[2 * j]);
    arm.upper.push_back(m->jnt_range[2 * j + 1]);
  }
  arm.site = mj_name2id(m, mjOBJ_SITE, spec.hand_site.c_str());
  if (arm.site < 0) throw InputError(file, 0, at(base + ".hand_site", "no site '" + spec.hand_site + "' in " + robot));
  if (spec.has_gripper()) {
    const std::string path = base + ".gripper.actuator";
    arm.gripper = mj_name2id(m, mjOBJ_ACTUATOR, spec.gripper.c_str());
    if (arm.gripper < 0) throw InputError(file, 0, at(path, "no actuator '" + spec.gripper + "' in " + robot));
    if (std::find(arm.actuators.begin(), arm.actuators.end(), arm.gripper) != arm.actuators.end())
      throw InputError(file, 0, at(path, "actuator '" + spec.gripper + "' is the servo of a flow joint"));
    // A limited actuator would clamp the commands silently: they must be inside its range.
    const double lo = m->actuator_ctrlrange[2 * arm.gripper], hi = m->actuator_ctrlrange[2 * arm.gripper + 1];
    for (const double v : {spec.grip_open, spec.grip_closed})
      if (m->actuator_ctrllimited[arm.gripper] && (v < lo || v > hi))
        throw InputError(
            file, 0,
            at(base + ".gripper", "the open and closed commands must be inside the ctrlrange of '" + spec.gripper +
                                      "' [" + number_text(lo) + ", " + number_text(hi) + "]"));
  }
}

}  // namespace

SceneModel::~SceneModel() {
  if (model_) mj_deleteModel(model_);
}

std::shared_ptr<const SceneModel> SceneModel::load(const std::string& name_or_path) {
  return load(read_scene_file(resolve_scene(name_or_path)));
}

std::shared_ptr<const SceneModel> SceneModel::load(SceneSpec spec) {
  install_mujoco_handlers();
  const std::string file = spec.file.string();
  const std::string robot = spec.robot.filename().string();
  std::shared_ptr<SceneModel> scene(new SceneModel());
  scene->model_ = spec.urdf ? load_urdf(spec) : load_xml(spec.robot, file, "robot.mjcf");
  const mjModel* m = scene->model_;
  std::vector<char> claimed(static_cast<size_t>(m->njnt), 0);
  std::vector<char> actuator_claimed(static_cast<size_t>(m->nu), 0);
  int joints = 0, grippers = 0;
  for (size_t c = 0; c < spec.arms.size(); ++c) {
    SceneModel::ArmIndex arm;
    validate_arm(m, spec.arms[c], c, arm, file, robot);
    for (int j : arm.joints) {
      if (claimed[static_cast<size_t>(j)])
        throw InputError(file, 0,
                         at("flows[" + std::to_string(c) + "].joints",
                            "joint '" + std::string(mj_id2name(m, mjOBJ_JOINT, j)) + "' belongs to two flows"));
      claimed[static_cast<size_t>(j)] = 1;
    }
    for (int a : arm.actuators) actuator_claimed[static_cast<size_t>(a)] = 1;
    joints += static_cast<int>(arm.joints.size());
    scene->arms_.push_back(std::move(arm));
  }
  for (size_t o = 0; o < spec.objects.size(); ++o) {
    const ObjectSpec& os = spec.objects[o];
    const std::string path = "objects[" + std::to_string(o) + "].body";
    ObjectIndex idx;
    idx.body = mj_name2id(m, mjOBJ_BODY, os.body.c_str());
    if (idx.body < 0) throw InputError(file, 0, at(path, "no body '" + os.body + "' in " + robot));
    const int j = m->body_jntadr[idx.body];
    if (m->body_jntnum[idx.body] != 1 || m->jnt_type[j] != mjJNT_FREE)
      throw InputError(file, 0, at(path, "body '" + os.body + "' must have exactly one free joint"));
    claimed[static_cast<size_t>(j)] = 1;
    idx.qpos = m->jnt_qposadr[j];
    idx.dof = m->jnt_dofadr[j];
    scene->objects_.push_back(idx);
  }
  for (size_t p = 0; p < spec.passive_joints.size(); ++p) {
    const int j = mj_name2id(m, mjOBJ_JOINT, spec.passive_joints[p].c_str());
    if (j < 0)
      throw InputError(file, 0,
                       at("robot.passive_joints[" + std::to_string(p) + "]",
                          "no joint '" + spec.passive_joints[p] + "' in " + robot));
    claimed[static_cast<size_t>(j)] = 1;
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (claimed[static_cast<size_t>(j)]) continue;
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    throw InputError(file, 0,
                     "joint '" + std::string(name ? name : "(unnamed)") + "' of " + robot +
                         " belongs to no flow and no object (list it in robot.passive_joints to leave it unactuated)");
  }
  for (size_t c = 0; c < scene->arms_.size(); ++c) {
    const int g = scene->arms_[c].gripper;
    if (g < 0) continue;
    if (actuator_claimed[static_cast<size_t>(g)])
      throw InputError(file, 0,
                       at("flows[" + std::to_string(c) + "].gripper.actuator",
                          "actuator '" + spec.arms[c].gripper + "' is already another flow's"));
    actuator_claimed[static_cast<size_t>(g)] = 1;
    ++grippers;
  }
  if (m->nu != joints + grippers)
    throw InputError(file, 0,
                     robot + " has " + std::to_string(m->nu) +
                         " actuators; expected one position servo per flow joint plus one per gripper (" +
                         std::to_string(joints) + " + " + std::to_string(grippers) + ")");
  scene->membership_.assign(static_cast<size_t>(m->ngeom), 0);
  for (size_t g = 0; g < spec.geom_groups.size(); ++g) {
    std::vector<int> ids;
    for (size_t i = 0; i < spec.geom_groups[g].geoms.size(); ++i) {
      const std::string& gn = spec.geom_groups[g].geoms[i];
      const std::string path = "geom_groups." + spec.geom_groups[g].name + "[" + std::to_string(i) + "]";
      std::vector<int> found;
      if (gn.rfind("body:", 0) == 0) {  // every geom of a body (URDF geoms have no names)
        const int body = mj_name2id(m, mjOBJ_BODY, gn.substr(5).c_str());
        if (body < 0) throw InputError(file, 0, at(path, "no body '" + gn.substr(5) + "' in " + robot));
        for (int k = 0; k < m->ngeom; ++k)
          if (m->geom_bodyid[k] == body) found.push_back(k);
        if (found.empty()) throw InputError(file, 0, at(path, "body '" + gn.substr(5) + "' has no geoms"));
      } else {
        const int id = mj_name2id(m, mjOBJ_GEOM, gn.c_str());
        if (id < 0) throw InputError(file, 0, at(path, "no geom '" + gn + "' in " + robot));
        found.push_back(id);
      }
      for (int id : found) {
        ids.push_back(id);
        scene->membership_[static_cast<size_t>(id)] |= std::uint64_t{1} << g;
      }
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    scene->groups_.push_back(std::move(ids));
  }
  scene->spec_ = std::move(spec);
  return scene;
}

std::shared_ptr<const SceneModel> load_scene(const std::string& name_or_path) { return SceneModel::load(name_or_path); }

}  // namespace seqsync::sim
