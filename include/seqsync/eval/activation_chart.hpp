// Activation charts (thesis figures 5.3, 5.10): one row per flow, a coloured bar per active MP over
// time, as a self-contained SVG.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "seqsync/data/text_fields.hpp"

namespace seqsync::eval {

struct ActivationRow {
  std::string flow;
  std::vector<std::string> mps;  // names of the row's MPs (the values in `nodes`)
  std::vector<int> nodes;        // per tick: index into mps, -1 = not started
};

using seqsync::xml_escape;  // data/text_fields.hpp

// The colour of every MP name of `rows` ("#RRGGBB"): a colour-blind-friendly palette (Okabe-Ito, then
// greys) in the order the names first appear; activation charts and 3D replays (eval/view.hpp) share it.
std::map<std::string, std::string> mp_colours(const std::vector<ActivationRow>& rows);

// t: tick times (s), one per entry of every row's nodes. title: a heading ("" for none).
// MPs with the same name get the same colour in every row.
std::string activation_svg(const std::vector<double>& t, const std::vector<ActivationRow>& rows,
                           const std::string& title = "");

}  // namespace seqsync::eval
