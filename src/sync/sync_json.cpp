#include "seqsync/sync/sync_json.hpp"

namespace seqsync {

using nlohmann::json;

json transition_json(const std::string& flow, const std::optional<std::string>& from, const std::string& to,
                     bool repeats) {
  json j{{"flow", flow}, {"from", from ? json(*from) : json(nullptr)}, {"to", to}};
  if (repeats)
    j["repeats"] = true;
  else
    j["occurrence"] = 1;
  return j;
}

json transition_json(const Task& task, const std::vector<SequenceGraph>& graphs, const TransitionId& id) {
  const SequenceGraph& g = graphs[id.flow];
  const Transition* t = g.find(id);
  return transition_json(task.flows[id.flow].name,
                         id.is_start() ? std::nullopt : std::optional<std::string>(g.mp_names[id.from]),
                         g.mp_names[id.to], t != nullptr && t->repeats());
}

namespace {

json statistics_json(const PairStatistics& s) {
  return json{
      {"mean", s.mean}, {"variance", s.variance}, {"support", s.support}, {"matched", s.matched}, {"sync", s.sync}};
}

json occurrences_json(const TransitionPair& p, const std::vector<std::string>& demo_names) {
  json a = json::array();
  for (const auto& o : p.occurrences) {
    const std::string demo = o.demo < static_cast<int>(demo_names.size()) ? demo_names[o.demo] : std::to_string(o.demo);
    a.push_back(json{{"demo", demo}, {"a", o.a}, {"b", o.b}});
  }
  return a;
}

}  // namespace

json sync_analysis_json(const Task& task, const std::vector<SequenceGraph>& graphs, const SyncAnalysis& an,
                        const std::vector<std::string>& demo_names) {
  const auto T = [&](const TransitionId& id) { return transition_json(task, graphs, id); };
  json j;
  j["flows"] = json::array();
  for (const auto& f : task.flows) j["flows"].push_back(f.name);
  j["demonstrations"] = an.demonstrations;
  j["thresholds"] = {{"mean", an.config.mean_threshold},
                     {"variance", an.config.var_threshold},
                     {"method", to_string(an.config.method)},
                     {"min_support", an.config.min_support}};
  if (an.config.method == ThresholdMethod::auto_) j["thresholds"]["tempo"] = an.tempo;
  j["pairs"] = json::array();
  for (const auto& p : an.pairs) {
    json pj{{"a", T(p.a)},
            {"b", T(p.b)},
            {"mean", p.mean},
            {"variance", p.variance},
            {"sync", p.sync},
            {"support", p.support},
            {"occurrences", occurrences_json(p, demo_names)}};
    if (p.pooled) pj["entry"] = statistics_json(p.entry);
    j["pairs"].push_back(std::move(pj));
  }
  j["sync_points"] = json::array();
  for (const auto& [a, b] : an.sync_points) {
    const TransitionPair* p = an.find(a, b);
    json sj{{"a", T(a)}, {"b", T(b)}, {"support", p->support}, {"occurrences", occurrences_json(*p, demo_names)}};
    sj["mean"] = p->mean;
    sj["variance"] = p->variance;
    if (p->pooled) sj["entry"] = statistics_json(p->entry);
    j["sync_points"].push_back(std::move(sj));
  }
  j["groups"] = json::array();
  for (const auto& g : an.groups) {
    json members = json::array();
    for (const auto& id : g) members.push_back(T(id));
    j["groups"].push_back(members);
  }
  j["order_constraints"] = json::array();
  for (const auto& oc : an.order_constraints)
    j["order_constraints"].push_back(
        {{"before", T(oc.before)}, {"after", T(oc.after)}, {"min_lag", oc.min_lag}, {"support", oc.support}});
  j["skipped"] = json::array();
  for (const auto& s : an.skipped)
    j["skipped"].push_back({{"transition", T(s.transition)}, {"occurs_in", s.occurs_in}, {"reason", s.reason}});
  return j;
}

}  // namespace seqsync
