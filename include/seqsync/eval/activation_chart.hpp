// Activation charts (thesis figures 5.3, 5.10): one row per flow, a coloured bar per active MP over
// time, as a self-contained SVG.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync::eval {

struct ActivationRow {
  std::string flow;
  std::vector<std::string> mps;  // names of the row's MPs (the values in `nodes`)
  std::vector<int> nodes;        // per tick: index into mps, -1 = not started
};

using seqsync::xml_escape;  // data/text_fields.hpp

// A coordinate of the report's SVG charts, to a tenth of a pixel ("155.0").
std::string svg_number(double v);
// The colour of the k-th MP name of a chart (Okabe-Ito, colour-blind friendly, then greys): every
// chart of the report colours MPs through it.
const char* mp_colour(int k);

// A mark on an activation chart: row `row` switched along a member of sync group `group` at `time`.
// `joint`: every member flow of the group switched on that tick. (A sync group firing in a run is
// reproduce.hpp's SyncEvent.)
struct SyncMarker {
  int row = 0;
  double time = 0.0;  // s
  int group = 0;
  bool joint = false;
  std::string label;  // "left: FrontOfChest -> AboveHead"
};

struct ActivationOptions {
  // The time axis's end (s): the charts of one scene share the longest run's, so widths compare.
  // NaN (or before the last tick): the chart's own last tick.
  double t_end = std::numeric_limits<double>::quiet_NaN();
  std::vector<SyncMarker> events;  // marked on their rows (class "sync-event")
};

// The colour of every MP name of `rows` ("#RRGGBB"): a colour-blind-friendly palette (Okabe-Ito, then
// greys) in the order the names first appear; activation charts and 3D replays (eval/view.hpp) share it.
std::map<std::string, std::string> mp_colours(const std::vector<ActivationRow>& rows);

// t: tick times (s), one per entry of every row's nodes. title: a heading ("" for none).
// MPs with the same name get the same colour in every row. The <svg> carries the axis's extent
// (data-t0, data-t1, in s).
std::string activation_svg(const std::vector<double>& t, const std::vector<ActivationRow>& rows,
                           const std::string& title = "", const ActivationOptions& options = {});

// The switches of `run` (of `model`) along the members of the sync groups of `analysis`, whose
// transitions are named by `graphs`' MP names: model nodes match by MP name, so every approach
// learned from those labels is marked alike (a baseline's switches at the demonstrated SPs too).
// One event per switch, row = the switch's flow, in time order.
std::vector<SyncMarker> sync_markers(const SkillModel& model, const ReproduceRun& run,
                                     const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis);

}  // namespace seqsync::eval
