// The scene file reader (format in docs/formats.md, "Scene file"): JSON -> SceneSpec, with every
// name resolved to an index and the teacher's order, the judge's switch conditions and the
// demonstrated synchronisation points derived.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/sim/outcome.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync::sim {

int SceneSpec::flow_index(const std::string& flow) const {
  for (size_t c = 0; c < arms.size(); ++c)
    if (arms[c].flow == flow) return static_cast<int>(c);
  return -1;
}

int SceneSpec::mp_index(int flow, const std::string& mp) const {
  if (flow < 0 || flow >= static_cast<int>(arms.size())) return -1;
  const auto& mps = arms[static_cast<size_t>(flow)].mps;
  for (size_t k = 0; k < mps.size(); ++k)
    if (mps[k].name == mp) return static_cast<int>(k);
  return -1;
}

int SceneSpec::object_index(const std::string& name) const {
  for (size_t o = 0; o < objects.size(); ++o)
    if (objects[o].name == name) return static_cast<int>(o);
  return -1;
}

namespace {

constexpr double kSyncFollowWait = 0.1;  // s: a step following another flow's start this fast is an SP
constexpr int kMaxExpansionDepth = 4;

bool valid_flow_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(),
                                   [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; });
}

class SceneReader {
 public:
  SceneReader(const JsonField& root, SceneSpec& spec) : root_(root), spec_(spec) {}

  void read() {
    root_.check_format("seqsync-scene");
    root_.allow_only({"format", "version", "name", "task", "robot", "flows", "objects", "geom_groups", "contacts",
                      "regions", "conditions", "teacher", "outcome", "judge", "camera", "description"});
    if (root_.has("name")) spec_.name = root_["name"].name();
    spec_.task_name = root_.has("task") ? root_["task"].name() : spec_.name;
    read_robot(root_["robot"]);
    read_flows(root_["flows"]);
    if (auto o = root_.find("objects")) read_objects(*o);
    if (auto g = root_.find("geom_groups")) read_geom_groups(*g);
    if (auto c = root_.find("contacts")) read_contacts(*c);
    if (auto r = root_.find("regions")) read_regions(*r);
    named_field_ = root_.find("conditions");
    read_goal_frames();
    read_teacher(root_["teacher"]);
    read_outcome(root_["outcome"]);
    if (auto j = root_.find("judge")) {
      j->allow_only({"reach_tolerance", "reach_speed"});
      spec_.judge.reach_tolerance = j->has("reach_tolerance") ? (*j)["reach_tolerance"].positive() : 0.02;
      spec_.judge.reach_speed = j->has("reach_speed") ? (*j)["reach_speed"].positive() : 0.1;
    }
    if (auto c = root_.find("camera")) read_camera(*c);
    derive();
  }

 private:
  std::filesystem::path relative(const JsonField& f) const {
    const std::string s = f.name();
    std::filesystem::path p(s);
    if (p.is_relative()) p = spec_.file.parent_path() / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) f.fail("no such file " + quoted_value(p.string()));
    return p;
  }

  void read_robot(const JsonField& r) {
    r.allow_only({"mjcf", "urdf", "environment", "servo", "passive_joints", "sites"});
    if (r.has("mjcf") == r.has("urdf")) r.fail("needs exactly one of \"mjcf\" and \"urdf\"");
    if (r.has("mjcf")) {
      spec_.robot = relative(r["mjcf"]);
      if (r.has("environment") || r.has("servo") || r.has("sites"))
        r.fail("\"environment\", \"servo\" and \"sites\" are for URDF robots");
    } else {
      spec_.robot = relative(r["urdf"]);
      spec_.urdf = true;
      if (auto e = r.find("environment")) spec_.environment = relative(*e);
      const JsonField servo = r["servo"];
      servo.allow_only({"kp", "kv"});
      spec_.servo_kp = servo["kp"].positive();
      spec_.servo_kv = servo.has("kv") ? servo["kv"].non_negative() : 0.0;
    }
    if (auto p = r.find("passive_joints")) spec_.passive_joints = p->names();
    if (auto sites = r.find("sites")) {
      for (const std::string& name : sites->keys()) {
        const JsonField s = (*sites)[name.c_str()];
        s.allow_only({"body", "pos"});
        spec_.sites.push_back({name, s["body"].name(), s.has("pos") ? s["pos"].vector3() : Eigen::Vector3d::Zero()});
      }
    }
  }

  void read_flows(const JsonField& flows) {
    const auto items = flows.items();
    if (items.size() < 2 || items.size() > 8) flows.fail("a scene has 2 to 8 flows");
    for (const JsonField& f : items) {
      f.allow_only({"name", "joints", "hand_site", "hand_axes", "start", "home", "gripper", "mps"});
      ArmSpec a;
      a.flow = f["name"].name();
      if (!valid_flow_name(a.flow)) f["name"].fail("a flow name has only letters, digits and '_'");
      if (spec_.flow_index(a.flow) >= 0) f["name"].fail("flow " + quoted_value(a.flow) + " is listed twice");
      a.joints = f["joints"].names();
      if (a.joints.size() < 3 || a.joints.size() > 8) f["joints"].fail("an arm has 3 to 8 joints");
      a.hand_site = f["hand_site"].name();
      if (auto axes = f.find("hand_axes")) {
        axes->allow_only({"x", "y", "z"});
        a.hold_orientation = true;
        a.hand_orientation.col(0) = (*axes)["x"].vector3();
        a.hand_orientation.col(1) = (*axes)["y"].vector3();
        a.hand_orientation.col(2) = (*axes)["z"].vector3();
        const Eigen::Matrix3d& R = a.hand_orientation;
        if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0.0)
          axes->fail("the hand axes must be orthonormal and right-handed");
        if (a.joints.size() < 6) axes->fail("holding the hand orientation needs at least 6 joints");
      }
      a.start = f["start"].vector3();
      a.home = f["home"].vector();
      if (a.home.size() != static_cast<Eigen::Index>(a.joints.size()))
        f["home"].fail("expected one angle per joint (" + std::to_string(a.joints.size()) + ")");
      if (auto g = f.find("gripper")) {
        g->allow_only({"actuator", "open", "closed"});
        a.gripper = (*g)["actuator"].name();
        a.grip_open = g->has("open") ? (*g)["open"].number() : 0.0;
        a.grip_closed = g->has("closed") ? (*g)["closed"].number() : 1.0;
      }
      for (const JsonField& m : f["mps"].items()) {
        m.allow_only({"name", "goal", "frame", "omega", "max_speed", "grip"});
        MovementPrimitive mp;
        mp.name = m["name"].name();
        for (const auto& other : a.mps)
          if (other.name == mp.name) m["name"].fail("MP " + quoted_value(mp.name) + " is listed twice");
        mp.goal = m["goal"].vector3();
        mp.frame = m.has("frame") ? m["frame"].name() : kWorldFrame;
        mp.omega = m.has("omega") ? m["omega"].positive() : 0.0;
        mp.max_speed = m.has("max_speed") ? m["max_speed"].positive() : 0.0;
        mp.grip = m.boolean_or("grip", false);
        if (m.has("grip") && !a.has_gripper())
          m["grip"].fail("flow " + quoted_value(a.flow) + " has no gripper (see the flow's \"gripper\")");
        a.mps.push_back(std::move(mp));
      }
      if (a.mps.empty()) f["mps"].fail("a flow needs at least one MP");
      spec_.arms.push_back(std::move(a));
    }
  }

  void read_objects(const JsonField& objects) {
    for (const JsonField& o : objects.items()) {
      o.allow_only({"name", "body", "orientation", "jitter"});
      ObjectSpec s;
      s.name = o["name"].name();
      if (!valid_flow_name(s.name)) o["name"].fail("an object name has only letters, digits and '_'");
      if (spec_.flow_index(s.name) >= 0 || spec_.object_index(s.name) >= 0 || s.name == kWorldFrame)
        o["name"].fail(quoted_value(s.name) + " is already a flow, an object or the world");
      s.body = o["body"].name();
      s.orientation = o.boolean_or("orientation", false);
      if (auto j = o.find("jitter")) {
        s.jitter = j->vector3();
        if ((s.jitter.array() < 0.0).any() || (s.jitter.array() > 0.1).any())
          j->fail("expected 3 numbers in [0, 0.1] m");
      }
      spec_.objects.push_back(std::move(s));
    }
  }

  void read_geom_groups(const JsonField& groups) {
    for (const std::string& name : groups.keys()) {
      GeomGroup g{name, groups[name.c_str()].names()};
      if (g.geoms.empty()) groups[name.c_str()].fail("a geom group needs at least one geom");
      spec_.geom_groups.push_back(std::move(g));
    }
    if (spec_.geom_groups.size() > 64) groups.fail("at most 64 geom groups");
  }

  int group(const JsonField& f) const {
    const std::string name = f.name();
    for (size_t g = 0; g < spec_.geom_groups.size(); ++g)
      if (spec_.geom_groups[g].name == name) return static_cast<int>(g);
    f.fail("no geom group named " + quoted_value(name) + " (see \"geom_groups\")");
  }

  std::pair<int, int> group_pair(const JsonField& f) const {
    if (f.size() != 2) f.fail("expected two geom groups [a, b]");
    const auto items = f.items();
    return {group(items[0]), group(items[1])};
  }

  void read_contacts(const JsonField& contacts) {
    for (const JsonField& c : contacts.items()) {
      c.allow_only({"feature", "flow", "between"});
      ContactSpec s;
      s.feature = c["feature"].name();
      if (auto f = c.find("flow")) {
        s.flow = spec_.flow_index(f->name());
        if (s.flow < 0) f->fail("no flow named '" + f->name() + "'");
      }
      std::tie(s.a, s.b) = group_pair(c["between"]);
      spec_.contacts.push_back(std::move(s));
    }
  }

  void read_regions(const JsonField& regions) {
    for (const std::string& name : regions.keys()) {
      const JsonField r = regions[name.c_str()];
      r.allow_only({"min", "max"});
      RegionSpec s{name, r["min"].vector3(), r["max"].vector3()};
      if (!(s.min.array() < s.max.array()).all()) r.fail("expected min < max in every axis");
      spec_.regions.push_back(std::move(s));
    }
  }

  void read_goal_frames() {
    const auto flows = root_["flows"].items();
    for (size_t c = 0; c < spec_.arms.size(); ++c) {
      const auto mps = flows[c]["mps"].items();
      for (size_t k = 0; k < mps.size(); ++k) {
        const std::string& frame = spec_.arms[c].mps[k].frame;
        if (frame != kWorldFrame && spec_.object_index(frame) < 0)
          mps[k]["frame"].fail("goal frame " + quoted_value(frame) +
                               " is neither \"world\" nor an object of the scene");
      }
    }
  }

  // ---- conditions ----

  // "flow.MP" -> (flow, mp index).
  std::pair<int, int> flow_mp(const JsonField& f) const {
    const std::string s = f.name();
    const size_t dot = s.find('.');
    if (dot == std::string::npos)
      f.fail("expected \"FLOW.MP\", e.g. \"" + spec_.arms[0].flow + "." + spec_.arms[0].mps[0].name + "\"");
    const int flow = spec_.flow_index(s.substr(0, dot));
    if (flow < 0) f.fail("no flow named '" + s.substr(0, dot) + "'");
    const int mp = spec_.mp_index(flow, s.substr(dot + 1));
    if (mp < 0) f.fail("flow '" + s.substr(0, dot) + "' has no MP '" + s.substr(dot + 1) + "'");
    return {flow, mp};
  }

  int flow_or_any(const JsonField& f) const {
    const std::string s = f.name();
    if (s == "any") return -1;
    const int flow = spec_.flow_index(s);
    if (flow < 0) f.fail("no flow named " + quoted_value(s) + " (or \"any\")");
    return flow;
  }

  int object(const JsonField& f) const {
    const int o = spec_.object_index(f.name());
    if (o < 0) f.fail("no object named " + quoted_value(f.name()));
    return o;
  }

  int add(Condition c) {
    spec_.conditions.push_back(std::move(c));
    return static_cast<int>(spec_.conditions.size()) - 1;
  }

  int condition(const JsonField& f) {
    if (!f.value().is_object()) f.fail("expected a condition object");
    static const char* const kKinds[] = {
        "all",          "any",    "not",    "ever",           "active",        "started",      "reached",  "contact",
        "object_speed", "inside", "height", "tracking_error", "started_apart", "order_broken", "condition"};
    const char* kind = nullptr;
    for (const char* k : kKinds) {
      if (!f.has(k)) continue;
      if (kind) f.fail(std::string("a condition has one kind, found \"") + kind + "\" and \"" + k + "\"");
      kind = k;
    }
    if (!kind) {
      std::string list;
      for (const char* k : kKinds) list += std::string(list.empty() ? "" : ", ") + k;
      f.fail("a condition needs one of: " + list);
    }
    const std::string k = kind;
    Condition c;
    const JsonField v = f[kind];
    if (k == "all" || k == "any") {
      f.allow_only({kind, "for"});
      c.kind = k == "all" ? ConditionKind::all : ConditionKind::any;
      for (const JsonField& child : v.items()) c.children.push_back(condition(child));
      if (c.children.empty()) v.fail("expected at least one condition");
    } else if (k == "not" || k == "ever") {
      f.allow_only({kind, "for"});
      c.kind = k == "not" ? ConditionKind::negation : ConditionKind::ever;
      c.children.push_back(condition(v));
    } else if (k == "active" || k == "started") {
      f.allow_only({kind, "for"});
      c.kind = k == "active" ? ConditionKind::active : ConditionKind::started;
      std::tie(c.flow, c.mp) = flow_mp(v);
    } else if (k == "reached") {
      f.allow_only({kind, "tolerance", "hand_speed", "measure", "for"});
      c.kind = ConditionKind::reached;
      std::tie(c.flow, c.mp) = flow_mp(v);
      if (auto t = f.find("tolerance")) c.tolerance = t->positive();
      if (auto s = f.find("hand_speed")) c.hand_speed = s->positive();
      if (auto m = f.find("measure")) {
        const std::string s = m->string();
        if (s != "reference" && s != "hand") m->fail("expected \"reference\" or \"hand\"");
        c.measure_hand = s == "hand";
      }
    } else if (k == "contact") {
      f.allow_only({kind, "for"});
      c.kind = ConditionKind::contact;
      std::tie(c.a, c.b) = group_pair(v);
    } else if (k == "object_speed") {
      f.allow_only({kind, "below", "angular_below", "for"});
      c.kind = ConditionKind::object_speed;
      c.object = object(v);
      c.value = f["below"].positive();
      if (auto a = f.find("angular_below")) c.value2 = a->positive();
    } else if (k == "inside") {
      f.allow_only({kind, "region", "for"});
      c.kind = ConditionKind::inside;
      c.object = object(v);
      const std::string r = f["region"].name();
      for (size_t i = 0; i < spec_.regions.size(); ++i)
        if (spec_.regions[i].name == r) c.region = static_cast<int>(i);
      if (c.region < 0) f["region"].fail("no region named " + quoted_value(r) + " (see \"regions\")");
    } else if (k == "height") {
      f.allow_only({kind, "above", "below", "from_start", "for"});
      if (f.has("above") == f.has("below")) f.fail("a height condition has exactly one of \"above\" and \"below\"");
      c.kind = f.has("above") ? ConditionKind::object_above : ConditionKind::object_below;
      c.object = object(v);
      c.value = f.has("above") ? f["above"].number() : f["below"].number();
      c.from_start = f.boolean_or("from_start", false);
    } else if (k == "tracking_error") {
      f.allow_only({kind, "above", "for"});
      c.kind = ConditionKind::tracking_error;
      c.flow = flow_or_any(v);
      c.value = f["above"].positive();
    } else if (k == "started_apart") {
      f.allow_only({kind, "by", "for"});
      c.kind = ConditionKind::started_apart;
      if (v.size() != 2) v.fail("expected two \"FLOW.MP\" names");
      const auto items = v.items();
      std::tie(c.flow, c.mp) = flow_mp(items[0]);
      std::tie(c.flow2, c.mp2) = flow_mp(items[1]);
      c.value = f["by"].non_negative();
    } else if (k == "order_broken") {
      f.allow_only({kind, "for"});
      c.kind = ConditionKind::order_broken;
      c.flow = flow_or_any(v);
    } else {  // "condition": a named one
      f.allow_only({kind});
      return named(v);
    }
    if (auto h = f.find("for")) c.hold = h->number(0.0, 3600.0);
    return add(std::move(c));
  }

  int named(const JsonField& ref) {
    const std::string name = ref.name();
    if (const auto it = named_index_.find(name); it != named_index_.end()) {
      if (it->second < 0) ref.fail("condition " + quoted_value(name) + " refers to itself");
      return it->second;
    }
    if (!named_field_ || !named_field_->has(name.c_str()))
      ref.fail("no condition named " + quoted_value(name) + " (see \"conditions\")");
    named_index_[name] = -1;  // being read: a cycle refers back to it
    const int i = condition((*named_field_)[name.c_str()]);
    named_index_[name] = i;
    return i;
  }

  // ---- the teacher ----

  void read_teacher(const JsonField& t) {
    t.allow_only({"variants", "flows", "max_duration", "end_delay", "human", "reaction"});
    if (t.has("variants") == t.has("flows")) t.fail("needs exactly one of \"flows\" (one script) and \"variants\"");
    spec_.teacher.max_duration = t.has("max_duration") ? t["max_duration"].number(0.1, 600.0) : 30.0;
    spec_.teacher.end_delay = t.has("end_delay") ? t["end_delay"].number(0.0, 60.0) : 0.5;
    if (auto h = t.find("human")) {
      h->allow_only({"goal_scatter", "omega", "max_speed"});
      spec_.teacher.goal_scatter = h->has("goal_scatter") ? (*h)["goal_scatter"].number(0.0, 0.05) : 0.0;
      if (auto o = h->find("omega"))
        std::tie(spec_.teacher.omega_min, spec_.teacher.omega_max) = o->interval(0.1, 100.0);
      if (auto s = h->find("max_speed"))
        std::tie(spec_.teacher.max_speed_min, spec_.teacher.max_speed_max) = s->interval(0.01, 10.0);
    }
    if (auto r = t.find("reaction")) {
      r->allow_only({"mean", "std", "max"});
      TeacherSpec& ts = spec_.teacher;
      ts.reaction_mean = r->has("mean") ? (*r)["mean"].number(0.0, 5.0) : ts.reaction_mean;
      ts.reaction_std = r->has("std") ? (*r)["std"].number(0.0, 5.0) : ts.reaction_std;
      ts.reaction_max = r->has("max") ? (*r)["max"].number(0.0, 10.0) : ts.reaction_max;
      if (ts.reaction_std > 0.0 && !(ts.reaction_mean > 0.0))
        (*r)["mean"].fail("a reaction time with a spread needs a positive mean");
      if (ts.reaction_max < ts.reaction_mean) r->fail("\"max\" must not be below \"mean\"");
    }
    if (t.has("flows")) {
      spec_.teacher.variants.push_back(read_variant(t["flows"]));
    } else {
      for (const JsonField& v : t["variants"].items()) spec_.teacher.variants.push_back(read_variant(v));
      if (spec_.teacher.variants.empty()) t["variants"].fail("expected at least one variant");
    }
  }

  TeacherVariant read_variant(const JsonField& v) {
    TeacherVariant out;
    out.flows.resize(spec_.arms.size());
    for (const std::string& name : v.keys())
      if (spec_.flow_index(name) < 0) v[name.c_str()].fail("no flow named " + quoted_value(name));
    for (size_t c = 0; c < spec_.arms.size(); ++c) {
      const JsonField steps = v[spec_.arms[c].flow.c_str()];
      for (const JsonField& s : steps.items()) {
        s.allow_only({"mp", "when", "wait"});
        TeacherStep step;
        step.mp = spec_.mp_index(static_cast<int>(c), s["mp"].name());
        if (step.mp < 0) s["mp"].fail("flow '" + spec_.arms[c].flow + "' has no MP '" + s["mp"].name() + "'");
        if (auto w = s.find("when")) step.when = condition(*w);
        if (auto w = s.find("wait")) std::tie(step.wait_min, step.wait_max) = w->interval(0.0, 600.0);
        out.flows[c].push_back(step);
      }
      if (out.flows[c].empty()) steps.fail("expected at least one step");
    }
    return out;
  }

  // ---- outcome, camera ----

  void read_outcome(const JsonField& o) {
    o.allow_only({"time_limit", "rules"});
    spec_.time_limit = o.has("time_limit") ? o["time_limit"].number(0.1, 3600.0) : 60.0;
    bool any_success = false;
    for (const JsonField& r : o["rules"].items()) {
      r.allow_only({"success", "failure", "when", "detail"});
      OutcomeRule rule;
      if (r.has("success") == r.has("failure"))
        r.fail("a rule has exactly one of \"success\": true and \"failure\": REASON");
      if (r.has("success")) {
        if (!r["success"].boolean()) r["success"].fail("expected true (a failure rule names its reason instead)");
        rule.success = true;
        any_success = true;
      } else {
        rule.reason = r["failure"].name();
        if (!valid_flow_name(rule.reason)) r["failure"].fail("a reason has only letters, digits and '_'");
        if (rule.reason == kTimeout || rule.reason == kSimError)
          r["failure"].fail(quoted_value(rule.reason) + " is seqsync's own reason");
      }
      rule.when = condition(r["when"]);
      rule.detail = r.has("detail") ? r["detail"].string() : (rule.success ? "the task was solved" : rule.reason);
      spec_.outcome.push_back(std::move(rule));
    }
    if (!any_success) o["rules"].fail("expected at least one success rule");
  }

  void read_camera(const JsonField& c) {
    c.allow_only({"lookat", "distance", "azimuth", "elevation"});
    spec_.camera.set = true;
    spec_.camera.lookat = c["lookat"].vector3();
    spec_.camera.distance = c.has("distance") ? c["distance"].positive() : 0.0;
    spec_.camera.azimuth = c.has("azimuth") ? c["azimuth"].number(-360.0, 360.0) : 135.0;
    spec_.camera.elevation = c.has("elevation") ? c["elevation"].number(-90.0, 90.0) : -25.0;
  }

  // ---- derived ----

  // A copy of condition `i` in which every `started` of another flow than `self` also holds when
  // that flow's own condition for starting the MP holds (the judge's view of a follower).
  int expand(int i, int self, int depth) {
    if (i < 0) return i;
    const Condition c = spec_.conditions[static_cast<size_t>(i)];
    if (c.kind == ConditionKind::started && c.flow != self && depth < kMaxExpansionDepth) {
      const auto& order = spec_.order[static_cast<size_t>(c.flow)];
      const auto pos = std::find(order.begin(), order.end(), c.mp) - order.begin();
      if (pos <= 0 || pos >= static_cast<long>(order.size())) return i;
      Condition before;
      before.kind = ConditionKind::active;
      before.flow = c.flow;
      before.mp = order[static_cast<size_t>(pos - 1)];
      Condition leader;
      leader.kind = ConditionKind::all;
      leader.children = {add(before)};
      const int when = leader_condition(c.flow, static_cast<int>(pos), depth + 1);
      if (when >= 0) leader.children.push_back(when);
      Condition either;
      either.kind = ConditionKind::any;
      either.children = {i, add(leader)};
      return add(either);
    }
    bool changed = false;
    Condition copy = c;
    for (int& k : copy.children) {
      const int e = expand(k, self, depth);
      changed = changed || e != k;
      k = e;
    }
    return changed ? add(copy) : i;
  }

  // The condition (any variant) under which `flow` goes from order[pos - 1] to order[pos]; -1: always.
  int leader_condition(int flow, int pos, int depth) {
    Condition any;
    any.kind = ConditionKind::any;
    for (const TeacherVariant& v : spec_.teacher.variants) {
      const int when = v.flows[static_cast<size_t>(flow)][static_cast<size_t>(pos)].when;
      if (when < 0) return -1;  // some variant switches unconditionally
      any.children.push_back(expand(when, flow, depth));
    }
    return any.children.size() == 1 ? any.children[0] : add(any);
  }

  void derive() {
    const JsonField teacher = root_["teacher"];
    const size_t flows = spec_.arms.size();
    spec_.order.assign(flows, {});
    for (size_t c = 0; c < flows; ++c) {
      for (const TeacherStep& s : spec_.teacher.variants[0].flows[c]) spec_.order[c].push_back(s.mp);
      for (size_t v = 1; v < spec_.teacher.variants.size(); ++v) {
        std::vector<int> other;
        for (const TeacherStep& s : spec_.teacher.variants[v].flows[c]) other.push_back(s.mp);
        if (other != spec_.order[c])
          teacher["variants"].items()[v][spec_.arms[c].flow.c_str()].fail(
              "every variant runs a flow's MPs in the same order (variants differ in timing and conditions)");
      }
      std::set<int> seen(spec_.order[c].begin(), spec_.order[c].end());
      if (seen.size() != spec_.order[c].size())
        teacher.fail("flow '" + spec_.arms[c].flow +
                     "' runs an MP twice (loops are for recorded sets, not the scripted teacher)");
    }
    spec_.switch_conditions.assign(flows, {});
    spec_.switch_waits.assign(flows, {});
    for (size_t c = 0; c < flows; ++c) {
      spec_.switch_conditions[c].push_back(-1);
      spec_.switch_waits[c].push_back(0.0);
      for (size_t k = 1; k < spec_.order[c].size(); ++k) {
        spec_.switch_conditions[c].push_back(leader_condition(static_cast<int>(c), static_cast<int>(k), 0));
        double wait = 0.0;
        for (const TeacherVariant& v : spec_.teacher.variants) wait = std::max(wait, v.flows[c][k].wait_max);
        spec_.switch_waits[c].push_back(wait);
      }
    }
    std::set<std::pair<std::pair<int, int>, std::pair<int, int>>> seen;
    for (const TeacherVariant& v : spec_.teacher.variants) {
      for (size_t c = 0; c < flows; ++c) {
        for (size_t k = 1; k < v.flows[c].size(); ++k) {
          const TeacherStep& s = v.flows[c][k];
          if (s.when < 0 || s.wait_max > kSyncFollowWait) continue;
          const Condition& w = spec_.conditions[static_cast<size_t>(s.when)];
          if (w.kind != ConditionKind::started || w.flow == static_cast<int>(c)) continue;
          const auto& order = spec_.order[static_cast<size_t>(w.flow)];
          const auto pos = std::find(order.begin(), order.end(), w.mp) - order.begin();
          if (pos <= 0) continue;
          std::pair<int, int> a{w.flow, static_cast<int>(pos) - 1}, b{static_cast<int>(c), static_cast<int>(k) - 1};
          if (b < a) std::swap(a, b);
          if (!seen.insert({a, b}).second) continue;
          spec_.sync_points.push_back({{a.first, a.second}, {b.first, b.second}});
        }
      }
    }
  }

  const JsonField& root_;
  SceneSpec& spec_;
  std::optional<JsonField> named_field_;
  std::map<std::string, int> named_index_;
};

}  // namespace

SceneSpec parse_scene_text(const std::string& text, const std::filesystem::path& file) {
  const std::string name = file.string();
  const nlohmann::json j = parse_json_text(text, name);
  SceneSpec spec;
  spec.file = std::filesystem::absolute(file);
  // examples/lid_placing/scene.json is the lid_placing scene.
  spec.name = file.stem() == "scene" && spec.file.has_parent_path() ? spec.file.parent_path().filename().string()
                                                                    : file.stem().string();
  SceneReader(JsonField(j, name), spec).read();
  return spec;
}

SceneSpec read_scene_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string(), 0, "scene file not found");
  return parse_scene_text(read_file(file, kMaxSceneFileBytes), file);
}

Task scene_task(const SceneSpec& spec, double rate_hz) {
  Task task;
  task.name = spec.task_name;
  task.rate_hz = rate_hz;
  // A flow's controls are contiguous: its hand position, then its grip command.
  std::vector<int> first_control;
  for (const auto& arm : spec.arms) {
    first_control.push_back(static_cast<int>(task.features.size()));
    for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(arm.flow + axis);
    if (arm.has_gripper()) task.features.push_back(arm.flow + ".grip");
  }
  for (const auto& o : spec.objects) {
    for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(o.name + axis);
    if (o.orientation)
      for (const char* q : {".qw", ".qx", ".qy", ".qz"}) task.features.push_back(o.name + q);
  }
  const int first_contact = static_cast<int>(task.features.size());
  for (const auto& c : spec.contacts) task.features.push_back(c.feature);
  for (size_t c = 0; c < spec.arms.size(); ++c) {
    FlowSpec f;
    f.name = spec.arms[c].flow;
    const int k = first_control[c];
    f.controls = {k, k + 1, k + 2};
    if (spec.arms[c].has_gripper()) {
      f.controls.push_back(k + 3);
      f.commands.push_back(k + 3);
    }
    for (size_t i = 0; i < spec.contacts.size(); ++i)
      if (spec.contacts[i].flow == static_cast<int>(c)) f.contacts.push_back(first_contact + static_cast<int>(i));
    task.flows.push_back(f);
  }
  return task;
}

GoalSet scene_goals(const SceneSpec& spec) {
  GoalSet goals;
  for (const auto& arm : spec.arms)
    for (const auto& mp : arm.mps) {
      MpGoal g{mp.frame, mp.goal};
      if (arm.has_gripper()) {
        g.goal.conservativeResize(4);
        g.goal[3] = mp.grip ? 1.0 : 0.0;
      }
      goals.flows[arm.flow][mp.name] = std::move(g);
    }
  return goals;
}

}  // namespace seqsync::sim
