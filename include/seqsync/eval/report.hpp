// The main job's report: one self-contained HTML file (inline SVG and PNG, no network) with its
// provenance, the synchronisation tables in the layout of thesis tables 5.1/5.2 and the histograms
// behind each SP, the demonstrations' trajectories, the sequence graphs, activation charts of every
// approach on one time axis with the sync events marked, the sync run's switch scores, success
// rates with intervals and a legend of every column, error-case counts, per-trial details and
// scene pictures (docs/evaluation.md, "The report").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "seqsync/eval/evaluate.hpp"
#include "seqsync/segment/score.hpp"

namespace seqsync::eval {

struct ScenePicture {
  std::string caption;
  std::vector<unsigned char> png;
};

// Everything the report shows of one scene.
struct SceneReport {
  std::string scene;  // "box" | "simple"
  int demonstrations = 0;
  std::vector<SequenceGraph> graphs;  // of the teacher's labels
  SyncAnalysis analysis;              // of the teacher's labels
  std::vector<SequenceGraph> segmented_graphs;
  SyncAnalysis segmented_analysis;      // of the Segmenter's labels
  SegmentationScore segmentation;       // segmented against the teacher's labels
  std::vector<std::string> approaches;  // in order
  std::map<std::string, SkillModel> models;
  std::map<std::string, ReproduceRun> runs;  // one closed-loop run per approach
  std::vector<double> run_offsets;           // start offsets of those runs
  EvalResult eval;
  std::vector<ScenePicture> pictures;
  // Per approach with a failed evaluation trial: its first one, re-run, at the end of the run.
  std::vector<ScenePicture> failure_pictures;
  DemoSet demos;  // the teacher's demonstrations (their trajectories); may be empty
  // Per flow, per MP id of the Segmenter's labels: the teacher's MP it matches (segment-score's
  // matching, matched_name), "" when none.
  std::vector<std::vector<std::string>> segmented_matched;
  // The sync run as a 3D replay (eval/view.hpp's replay_html; "" for none): the report adds
  // three.js and the player once when any scene has one.
  std::string replay;
};

// Where and how a report was made: shown at its top.
struct ReportProvenance {
  std::string version;  // seqsync's (version.hpp)
  std::string command;  // the command line that made it
  std::string date;     // UTC, ISO 8601
  std::string machine;  // hostname, cores, CPU model
  std::uint64_t seed = 0;
};
// This process's provenance: the version, its command line (/proc/self/cmdline), now, this machine.
ReportProvenance current_provenance(std::uint64_t seed);

// The HTML report. Sequence graphs are drawn with Graphviz `dot` when it is installed (else
// their DOT source is shown).
std::string report_html(const std::vector<SceneReport>& scenes, const std::string& title,
                        const ReportProvenance& provenance = {});

// A synchronisation table (means or variances) as an HTML table; SP cells are highlighted.
std::string sync_table_html(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis, int fa, int fb,
                            bool variances);

}  // namespace seqsync::eval
