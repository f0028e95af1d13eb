// The 3D replay: the scene's visible geometry and the bodies' poses from MuJoCo, written as JSON
// into an HTML fragment that the inlined player (view_player.js, on three.js) draws and animates.
#include "seqsync/eval/view.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync::eval {

namespace fs = std::filesystem;

namespace {

std::string joint_name(const mjModel* m, int j) {
  const char* name = mj_id2name(m, mjOBJ_JOINT, j);
  return name && *name ? name : "joint" + std::to_string(j);
}

const char* geom_type_name(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // height fields and others: not drawn
  }
}

// A number with at most `decimals` decimals and no trailing zeros ("0.125", "-1", "0"): the
// page's poses to a tenth of a millimetre keep it small.
std::string short_number(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

// A JSON array of numbers written with short_number (nlohmann would print every digit).
std::string number_array(const double* v, size_t n, int decimals) {
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) s += (i ? "," : "") + short_number(v[i], decimals);
  return s + "]";
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-';
  });
}

// Text that may sit inside <script type="application/json">: "</" cannot end it early.
std::string script_safe(std::string s) {
  for (size_t p = s.find("</"); p != std::string::npos; p = s.find("</", p)) s.replace(p, 2, "<\\/");
  return s;
}

// The recorded ticks a replay shows: about `rate` per second, always the first and the last.
std::vector<int> frame_ticks(const std::vector<double>& t, double rate) {
  std::vector<int> frames;
  double next = -INFINITY;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] + 1e-9 >= next || i + 1 == t.size()) {
      frames.push_back(static_cast<int>(i));
      next = t[i] + 1.0 / rate;
    }
  }
  return frames;
}

}  // namespace

std::vector<std::string> qpos_names(const sim::SceneModel& scene) {
  const mjModel* m = scene.mujoco_model();
  std::vector<std::string> names(static_cast<size_t>(m->nq));
  for (int j = 0; j < m->njnt; ++j) {
    const std::string name = joint_name(m, j);
    const int adr = m->jnt_qposadr[j];
    switch (m->jnt_type[j]) {
      case mjJNT_FREE:
        for (int k = 0; k < 7; ++k) names[adr + k] = name + "." + std::string("x\0\0y\0\0z\0\0qw\0qx\0qy\0qz" + 3 * k);
        break;
      case mjJNT_BALL:
        for (int k = 0; k < 4; ++k) names[adr + k] = name + "." + std::string("qw\0qx\0qy\0qz" + 3 * k);
        break;
      default:
        names[adr] = name;
    }
  }
  return names;
}

std::string qpos_csv(const sim::SceneModel& scene, const std::vector<double>& t, const Eigen::MatrixXd& qpos) {
  const std::vector<std::string> names = qpos_names(scene);
  if (qpos.rows() != static_cast<Eigen::Index>(names.size()) || qpos.cols() != static_cast<Eigen::Index>(t.size()))
    throw ConfigError("qpos must be nq x ticks");
  std::string csv = "t";
  for (const std::string& n : names) csv += "," + n;
  csv += "\n";
  for (size_t i = 0; i < t.size(); ++i) {
    csv += number_text(t[i]);
    for (Eigen::Index r = 0; r < qpos.rows(); ++r) csv += "," + number_text(qpos(r, static_cast<Eigen::Index>(i)));
    csv += "\n";
  }
  return csv;
}

std::string scene_reference(const std::string& name_or_path) {
  const bool builtin = sim::resolve_scene(name_or_path) != fs::path(name_or_path);
  return builtin ? name_or_path : fs::absolute(name_or_path).lexically_normal().string();
}

ViewScene export_scene(const sim::SceneModel& scene) {
  const mjModel* m = scene.mujoco_model();
  ViewScene view;
  view.name = scene.name();
  std::map<int, int> body_index;  // MuJoCo body id -> index into view.bodies
  std::map<int, int> mesh_index;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* type = geom_type_name(m->geom_type[g]);
    Eigen::Vector4d rgba;
    for (int k = 0; k < 4; ++k) rgba[k] = m->geom_rgba[4 * g + k];
    // MuJoCo draws a geom with a material in the material's colour unless the geom sets its own.
    const int mat = m->geom_matid[g];
    if (mat >= 0 && rgba == Eigen::Vector4d(0.5, 0.5, 0.5, 1.0))
      for (int k = 0; k < 4; ++k) rgba[k] = m->mat_rgba[4 * mat + k];
    // MuJoCo's viewers show groups 0-2 by default; group 3 and up hold collision-only geoms.
    if (type == nullptr || m->geom_group[g] > 2 || rgba[3] <= 0.0) continue;
    const int body = m->geom_bodyid[g];
    auto [it, added] = body_index.emplace(body, static_cast<int>(view.bodies.size()));
    if (added) {
      view.bodies.push_back(body);
      const char* name = mj_id2name(m, mjOBJ_BODY, body);
      view.body_names.push_back(name && *name ? name : "body" + std::to_string(body));
      view.moving.push_back(m->body_weldid[body] != 0);
    }
    ViewGeom geom;
    geom.geom = g;
    geom.body = it->second;
    geom.type = type;
    for (int k = 0; k < 3; ++k) geom.size[k] = m->geom_size[3 * g + k];
    for (int k = 0; k < 3; ++k) geom.pos[k] = m->geom_pos[3 * g + k];
    for (int k = 0; k < 4; ++k) geom.quat[k] = m->geom_quat[4 * g + k];
    geom.rgba = rgba;
    if (m->geom_type[g] == mjGEOM_MESH) {
      const int id = m->geom_dataid[g];
      auto [mit, new_mesh] = mesh_index.emplace(id, static_cast<int>(view.meshes.size()));
      if (new_mesh) {
        ViewMesh mesh;
        const int v0 = m->mesh_vertadr[id], nv = m->mesh_vertnum[id];
        const int f0 = m->mesh_faceadr[id], nf = m->mesh_facenum[id];
        mesh.vertices.assign(m->mesh_vert + 3 * v0, m->mesh_vert + 3 * (v0 + nv));
        mesh.faces.assign(m->mesh_face + 3 * f0, m->mesh_face + 3 * (f0 + nf));
        view.meshes.push_back(std::move(mesh));
      }
      geom.mesh = mit->second;
    }
    view.geoms.push_back(std::move(geom));
  }
  return view;
}

Eigen::MatrixXd body_poses(const sim::SceneModel& scene, const ViewScene& view, const Eigen::MatrixXd& qpos) {
  const mjModel* m = scene.mujoco_model();
  if (qpos.rows() != m->nq)
    throw ConfigError("qpos has " + std::to_string(qpos.rows()) + " rows, the " + scene.name() + " scene's nq is " +
                      std::to_string(m->nq));
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m), mj_deleteData);
  if (!data) throw MachineError("MuJoCo could not allocate its data for the " + scene.name() + " scene");
  mjData* d = data.get();
  Eigen::MatrixXd poses(7 * static_cast<Eigen::Index>(view.bodies.size()), qpos.cols());
  for (Eigen::Index i = 0; i < qpos.cols(); ++i) {
    for (int k = 0; k < m->nq; ++k) d->qpos[k] = qpos(k, i);
    mj_kinematics(m, d);
    for (size_t b = 0; b < view.bodies.size(); ++b) {
      const int id = view.bodies[b];
      for (int k = 0; k < 3; ++k) poses(static_cast<Eigen::Index>(7 * b) + k, i) = d->xpos[3 * id + k];
      for (int k = 0; k < 4; ++k) poses(static_cast<Eigen::Index>(7 * b) + 3 + k, i) = d->xquat[4 * id + k];
    }
  }
  return poses;
}

std::string check(const ViewConfig& config) {
  if (!(config.frame_rate >= 1.0 && config.frame_rate <= 1000.0)) return "the frame rate must be in [1, 1000] Hz";
  if (config.width < 64 || config.width > 4096 || config.height < 64 || config.height > 4096)
    return "the view's size must be 64 to 4096 pixels";
  return "";
}

Replay replay_of(const SkillModel& model, const ReproduceRun& run, const std::string& title) {
  Replay replay;
  replay.title = title;
  replay.t = run.t;
  replay.qpos = run.qpos;
  replay.rows = activation_rows(model, run);
  for (const SyncEvent& e : run.sync_events) {
    ViewSyncEvent event{e.time, e.group, {}};
    std::set<int> flows;
    for (const TransitionId& id : model.sync_groups[static_cast<size_t>(e.group)]) flows.insert(id.flow);
    for (int c : flows) event.flows.push_back(model.flows[static_cast<size_t>(c)].name);
    replay.sync_events.push_back(std::move(event));
  }
  return replay;
}

std::string replay_html(const sim::SceneModel& scene, const Replay& replay, const std::string& id,
                        const ViewConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  if (!valid_id(id)) throw ConfigError("a replay's id must be 1 to 64 letters, digits or '-', got " + quoted_value(id));
  if (replay.t.empty()) throw ConfigError("the replay has no ticks");
  const ViewScene view = export_scene(scene);
  const std::vector<int> ticks = frame_ticks(replay.t, config.frame_rate);
  Eigen::MatrixXd qpos(replay.qpos.rows(), static_cast<Eigen::Index>(ticks.size()));
  if (replay.qpos.cols() != static_cast<Eigen::Index>(replay.t.size()))
    throw ConfigError("the replay's qpos has " + std::to_string(replay.qpos.cols()) + " columns for " +
                      std::to_string(replay.t.size()) + " ticks");
  for (size_t f = 0; f < ticks.size(); ++f) qpos.col(static_cast<Eigen::Index>(f)) = replay.qpos.col(ticks[f]);
  const Eigen::MatrixXd poses = body_poses(scene, view, qpos);

  // The scene: bodies (a static one's pose once), geoms, meshes, the camera.
  std::string json = "{\"title\":" + nlohmann::json(replay.title).dump() +
                     ",\"scene\":" + nlohmann::json(view.name).dump() + ",\"bodies\":[";
  for (size_t b = 0; b < view.bodies.size(); ++b) {
    json += std::string(b ? "," : "") + "{\"name\":" + nlohmann::json(view.body_names[b]).dump() +
            ",\"moving\":" + (view.moving[b] ? "true" : "false");
    if (!view.moving[b]) {
      const Eigen::VectorXd pose = poses.block(static_cast<Eigen::Index>(7 * b), 0, 7, 1);
      json += ",\"pose\":" + number_array(pose.data(), 7, 5);
    }
    json += "}";
  }
  json += "],\"geoms\":[";
  for (size_t g = 0; g < view.geoms.size(); ++g) {
    const ViewGeom& geom = view.geoms[g];
    json += std::string(g ? "," : "") + "{\"body\":" + std::to_string(geom.body) + ",\"type\":\"" + geom.type +
            "\",\"size\":" + number_array(geom.size.data(), 3, 5) + ",\"pos\":" + number_array(geom.pos.data(), 3, 5) +
            ",\"quat\":" + number_array(geom.quat.data(), 4, 5) + ",\"rgba\":" + number_array(geom.rgba.data(), 4, 3);
    if (geom.mesh >= 0) json += ",\"mesh\":" + std::to_string(geom.mesh);
    json += "}";
  }
  json += "],\"meshes\":[";
  for (size_t k = 0; k < view.meshes.size(); ++k) {
    const ViewMesh& mesh = view.meshes[k];
    const std::vector<double> v(mesh.vertices.begin(), mesh.vertices.end());
    const std::vector<double> f(mesh.faces.begin(), mesh.faces.end());
    json += std::string(k ? "," : "") + "{\"vertices\":" + number_array(v.data(), v.size(), 5) +
            ",\"faces\":" + number_array(f.data(), f.size(), 0) + "}";
  }
  const mjModel* m = scene.mujoco_model();
  const sim::CameraSpec& camera = scene.spec().camera;
  const Eigen::Vector3d centre(m->stat.center[0], m->stat.center[1], m->stat.center[2]);
  const Eigen::Vector3d lookat = camera.set ? camera.lookat : centre;
  const double distance = camera.set && camera.distance > 0 ? camera.distance : 1.5 * m->stat.extent;
  json += "],\"camera\":{\"lookat\":" + number_array(lookat.data(), 3, 4) +
          ",\"distance\":" + short_number(distance, 4) +
          ",\"azimuth\":" + short_number(camera.set ? camera.azimuth : sim::CameraSpec{}.azimuth, 3) +
          ",\"elevation\":" + short_number(camera.set ? camera.elevation : sim::CameraSpec{}.elevation, 3) + "}";
  json += ",\"width\":" + std::to_string(config.width) + ",\"height\":" + std::to_string(config.height);

  // The frames: per frame its time and the moving bodies' poses.
  json += ",\"frames\":{\"t\":";
  std::vector<double> frame_t;
  for (int i : ticks) frame_t.push_back(replay.t[static_cast<size_t>(i)]);
  json += number_array(frame_t.data(), frame_t.size(), 4) + ",\"poses\":[";
  for (size_t f = 0; f < ticks.size(); ++f) {
    std::string frame;
    for (size_t b = 0; b < view.bodies.size(); ++b) {
      if (!view.moving[b]) continue;
      for (int k = 0; k < 7; ++k)
        frame += (frame.empty() ? "" : ",") +
                 short_number(poses(static_cast<Eigen::Index>(7 * b) + k, static_cast<Eigen::Index>(f)), 4);
    }
    json += std::string(f ? "," : "") + "[" + frame + "]";
  }
  json += "]}";

  // The timeline: per flow its MP bars (from, to, MP), coloured as in the activation charts.
  const std::map<std::string, std::string> colours = mp_colours(replay.rows);
  json += ",\"timeline\":{\"flows\":[";
  const double t_end = replay.t.back();
  for (size_t r = 0; r < replay.rows.size(); ++r) {
    const ActivationRow& row = replay.rows[r];
    if (row.nodes.size() != replay.t.size()) throw ConfigError("flow " + row.flow + ": one node per tick expected");
    json += std::string(r ? "," : "") + "{\"name\":" + nlohmann::json(row.flow).dump() + ",\"bars\":[";
    bool first = true;
    for (size_t i = 0; i < row.nodes.size();) {
      size_t j = i;
      while (j < row.nodes.size() && row.nodes[j] == row.nodes[i]) ++j;
      const int node = row.nodes[i];
      if (node >= 0 && node < static_cast<int>(row.mps.size())) {
        const std::string& mp = row.mps[static_cast<size_t>(node)];
        json += std::string(first ? "" : ",") + "{\"mp\":" + nlohmann::json(mp).dump() +
                ",\"from\":" + short_number(replay.t[i], 4) +
                ",\"to\":" + short_number(j < replay.t.size() ? replay.t[j] : t_end, 4) + ",\"colour\":\"" +
                colours.at(mp) + "\"}";
        first = false;
      }
      i = j;
    }
    json += "]}";
  }
  json += "],\"events\":[";
  for (size_t e = 0; e < replay.sync_events.size(); ++e) {
    const ViewSyncEvent& event = replay.sync_events[e];
    json += std::string(e ? "," : "") + "{\"time\":" + short_number(event.time, 4) +
            ",\"group\":" + std::to_string(event.group) + ",\"flows\":" + nlohmann::json(event.flows).dump() + "}";
  }
  json += "]}}";

  const std::string p = "view-" + id;
  return "<div class=\"seqsync-view\" id=\"" + p + "\">\n<div class=\"seqsync-view-title\">" +
         xml_escape(replay.title) + "</div>\n<canvas id=\"" + p + "-canvas\" width=\"" + std::to_string(config.width) +
         "\" height=\"" + std::to_string(config.height) + "\"></canvas>\n<div class=\"seqsync-view-controls\">" +
         "<button type=\"button\" id=\"" + p + "-play\">Play</button> <input type=\"range\" id=\"" + p +
         "-scrub\" min=\"0\" max=\"" + short_number(t_end, 4) + "\" step=\"0.01\" value=\"0\"> <span id=\"" + p +
         "-time\">0.00 s</span> <label>speed <select id=\"" + p +
         "-speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
         "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option><option value=\"4\">4x</option>"
         "</select></label></div>\n<svg id=\"" +
         p + "-timeline\" class=\"seqsync-view-timeline\"></svg>\n<script type=\"application/json\" id=\"" + p +
         "-data\">" + script_safe(json) + "</script>\n</div>\n";
}

std::string replay_styles() {
  return "<style>\n.seqsync-view{margin:0.6em 0;font-family:sans-serif;font-size:13px}"
         ".seqsync-view canvas{display:block;border:1px solid #bbb;background:#f4f6f8;touch-action:none}"
         ".seqsync-view-title{font-weight:bold;margin:0.3em 0}.seqsync-view-controls{margin:0.4em 0}"
         ".seqsync-view-controls input[type=range]{width:360px;vertical-align:middle}"
         ".seqsync-view-timeline{display:block}.seqsync-view-message{color:#a00}\n</style>\n";
}

std::string replay_scripts() {
  return std::string("<script type=\"module\">\n") + kThreeJs + "\n" + kViewPlayerJs + "\n</script>\n";
}

std::string view_page(const sim::SceneModel& scene, const Replay& replay, const ViewConfig& config) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + xml_escape(replay.title) +
         "</title>\n" + replay_styles() +
         "<style>body{font-family:sans-serif;margin:1em 2em;color:#222}</style></head><body>\n" +
         replay_html(scene, replay, "replay", config) + replay_scripts() + "</body></html>\n";
}

// ---- reading a run folder ----

namespace {

// A CSV table of a run folder (activations.csv, qpos.csv): a header whose first column is t, then
// rows with as many fields and increasing times.
struct RunTable {
  std::vector<std::string> header;  // without t
  std::vector<double> t;
  std::vector<std::vector<std::string>> cells;  // per row, header.size() fields
};

RunTable read_run_table(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(file, 0, "missing (seqsync reproduce writes it into RUN_DIR)");
  const std::string text = read_file(path);
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  if (!lines.next(line)) throw InputError(file, 1, "empty file");
  if (!split_fields(line, ',', fields) || fields.empty() || fields[0] != "t")
    throw InputError(file, 1, "the header must start with the column t");
  RunTable table;
  for (size_t k = 1; k < fields.size(); ++k) table.header.emplace_back(fields[k]);
  while (lines.next(line)) {
    if (line.empty()) continue;
    if (!split_fields(line, ',', fields) || fields.size() != table.header.size() + 1)
      throw InputError(file, lines.number(),
                       "expected " + std::to_string(table.header.size() + 1) + " fields, found " +
                           std::to_string(field_count(line, ',')));
    double t = 0.0;
    if (!parse_decimal(fields[0], t))
      throw InputError(file, lines.number(), "t " + quoted_value(fields[0]) + " is not a number");
    if (!table.t.empty() && !(t > table.t.back()))
      throw InputError(file, lines.number(), "t must increase from row to row");
    table.t.push_back(t);
    table.cells.emplace_back(fields.begin() + 1, fields.end());
  }
  if (table.t.empty()) throw InputError(file, 2, "no rows");
  return table;
}

}  // namespace

namespace {

// The scene named by dir/scene.txt, loaded. `writer`: what writes the file, for the message when
// it is missing.
std::shared_ptr<const sim::SceneModel> scene_of_folder(const fs::path& dir, const std::string& writer) {
  std::error_code ec;
  const fs::path scene_path = dir / "scene.txt";
  if (!fs::is_regular_file(scene_path, ec)) throw InputError(scene_path.string(), 0, "missing (" + writer + ")");
  std::string scene = read_file(scene_path, 1 << 16);
  while (!scene.empty() && (scene.back() == '\n' || scene.back() == '\r')) scene.pop_back();
  if (scene.empty() || scene.find('\n') != std::string::npos)
    throw InputError(scene_path.string(), 1, "expected one line: the scene's name or file");
  return sim::SceneModel::load(scene);
}

// A qpos.csv (of a run folder, or qpos/DEMO.csv of a set) of `scene`: its times and qpos.
void read_qpos(const fs::path& path, const sim::SceneModel& scene, Replay& replay) {
  const RunTable qpos = read_run_table(path);
  const std::vector<std::string> names = qpos_names(scene);
  if (qpos.header != names) {
    std::string expected;
    for (const auto& n : names) expected += (expected.empty() ? "" : ",") + n;
    throw InputError(
        path.string(), 1,
        "the columns are not the " + scene.name() + " scene's joints (expected t," + quoted_value(expected).substr(1));
  }
  replay.t = qpos.t;
  replay.qpos.resize(static_cast<Eigen::Index>(names.size()), static_cast<Eigen::Index>(qpos.t.size()));
  for (size_t i = 0; i < qpos.cells.size(); ++i)
    for (size_t k = 0; k < names.size(); ++k) {
      double v = 0.0;
      if (!parse_decimal(qpos.cells[i][k], v))
        throw InputError(path.string(), static_cast<int>(i + 2),
                         names[k] + ": " + quoted_value(qpos.cells[i][k]) + " is not a number");
      replay.qpos(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = v;
    }
}

}  // namespace

RunFolder read_run_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "not a folder (a run folder is what seqsync reproduce -o RUN_DIR writes)");
  RunFolder run;
  run.scene =
      scene_of_folder(dir, "seqsync reproduce writes it; run folders of older versions have none: reproduce again");
  read_qpos(dir / "qpos.csv", *run.scene, run.replay);
  const std::vector<double>& qpos_t = run.replay.t;

  // activations.csv: per flow the active MP per tick (empty before its start), at the same ticks.
  const RunTable act = read_run_table(dir / "activations.csv");
  const std::string act_file = (dir / "activations.csv").string();
  if (act.t.size() != qpos_t.size())
    throw InputError(act_file, 0,
                     "has " + std::to_string(act.t.size()) + " rows, qpos.csv " + std::to_string(qpos_t.size()) +
                         ": not the same run");
  for (size_t i = 0; i < act.t.size(); ++i)
    if (std::abs(act.t[i] - qpos_t[i]) > 1e-5)
      throw InputError(act_file, static_cast<int>(i + 2), "t differs from qpos.csv's: not the same run");
  for (size_t c = 0; c < act.header.size(); ++c) {
    ActivationRow row;
    row.flow = act.header[c];
    if (!valid_flow_name(row.flow)) throw InputError(act_file, 1, "invalid flow name " + quoted_value(row.flow));
    for (size_t i = 0; i < act.cells.size(); ++i) {
      const std::string& mp = act.cells[i][c];
      if (mp.empty()) {
        row.nodes.push_back(-1);
        continue;
      }
      if (!valid_mp_name(mp))
        throw InputError(act_file, static_cast<int>(i + 2), "invalid MP name " + quoted_value(mp));
      auto it = std::find(row.mps.begin(), row.mps.end(), mp);
      if (it == row.mps.end()) it = row.mps.insert(row.mps.end(), mp);
      row.nodes.push_back(static_cast<int>(it - row.mps.begin()));
    }
    run.replay.rows.push_back(std::move(row));
  }

  // result.json: the title's outcome and the sync events.
  const fs::path result_path = dir / "result.json";
  if (!fs::is_regular_file(result_path, ec))
    throw InputError(result_path.string(), 0, "missing (seqsync reproduce writes it into RUN_DIR)");
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(read_file(result_path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(result_path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
  try {
    const std::string outcome = result.at("outcome").get<std::string>();
    run.replay.title =
        run.scene->name() + " scene, " + outcome +
        (result.contains("reason") && result["reason"].is_string() ? " (" + result["reason"].get<std::string>() + ")"
                                                                   : "");
    if (result.contains("sync_events")) {
      for (const auto& e : result.at("sync_events")) {
        ViewSyncEvent event;
        event.time = e.at("time").get<double>();
        event.group = e.at("group").get<int>();
        for (const auto& tr : e.at("transitions")) {
          const std::string flow = tr.at("flow").get<std::string>();
          if (std::find(event.flows.begin(), event.flows.end(), flow) == event.flows.end()) event.flows.push_back(flow);
        }
        if (!std::isfinite(event.time)) throw InputError(result_path.string(), 0, "sync_events: a time is not finite");
        run.replay.sync_events.push_back(std::move(event));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(result_path.string(), 0, std::string("not a reproduce result.json: ") + e.what());
  }
  return run;
}

RunFolder read_demonstration(const fs::path& csv) {
  std::error_code ec;
  if (!fs::is_regular_file(csv, ec))
    throw InputError(csv.string(), 0, "not a file (a demonstration of a set that seqsync teach wrote)");
  const fs::path dir = csv.has_parent_path() ? csv.parent_path() : fs::path(".");
  RunFolder run;
  run.scene = scene_of_folder(dir, "seqsync teach --poses writes it with the demonstrations' poses");
  const fs::path qpos_path = dir / "qpos" / csv.filename();
  if (!fs::is_regular_file(qpos_path, ec))
    throw InputError(qpos_path.string(), 0,
                     "missing (seqsync teach --poses writes the poses of every demonstration there)");
  read_qpos(qpos_path, *run.scene, run.replay);
  DemoSet set;
  const fs::path task_path = dir / "task.json";
  set.task = parse_task_json(read_file(task_path), task_path.string());
  const Demonstration demo = parse_demo_csv(read_file(csv), csv.string(), set);
  if (demo.num_samples() != static_cast<int>(run.replay.t.size()))
    throw InputError(qpos_path.string(), 0,
                     "has " + std::to_string(run.replay.t.size()) + " rows, " + csv.filename().string() + " " +
                         std::to_string(demo.num_samples()) + ": not its poses");
  for (int i = 0; i < demo.num_samples(); ++i)
    if (std::abs(demo.t[i] - run.replay.t[static_cast<size_t>(i)]) > 1e-5)
      throw InputError(qpos_path.string(), i + 2, "t differs from the demonstration's: not its poses");
  if (demo.labels.empty()) throw InputError(csv.string(), 1, "the demonstration has no labels to show");
  for (size_t c = 0; c < set.task.flows.size(); ++c) {
    ActivationRow row;
    row.flow = set.task.flows[c].name;
    row.mps = set.mp_names[c];
    row.nodes = demo.labels[c];
    run.replay.rows.push_back(std::move(row));
  }
  run.replay.title = run.scene->name() + " scene, demonstration " + csv.filename().string();
  return run;
}

}  // namespace seqsync::eval
