// The main job's report: one self-contained HTML file (inline SVG and PNG, no network) with the
// synchronisation tables in the layout of thesis tables 5.1/5.2, the sequence graphs, activation
// charts of every approach, success rates with intervals, error-case counts and scene pictures.
#pragma once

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
  // The sync run as a 3D replay (eval/view.hpp's replay_html; "" for none): the report adds
  // three.js and the player once when any scene has one.
  std::string replay;
};

// The HTML report. Sequence graphs are drawn with Graphviz `dot` when it is installed (else
// their DOT source is shown).
std::string report_html(const std::vector<SceneReport>& scenes, const std::string& title);

// A synchronisation table (means or variances) as an HTML table; SP cells are highlighted.
std::string sync_table_html(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis, int fa, int fb,
                            bool variances);

}  // namespace seqsync::eval
