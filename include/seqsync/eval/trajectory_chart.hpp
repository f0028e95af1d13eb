// Trajectories of the hands and objects over a set's demonstrations, coloured by MP, as a
// self-contained SVG (the report's picture of what the teacher did and where each MP ran).
#pragma once

#include <string>

#include "seqsync/data/demo_set.hpp"

namespace seqsync::eval {

// One panel per position in the task (features <name>.x, <name>.y, <name>.z: every flow's hand,
// then the objects), drawn in the plane of its two coordinates that move most over the set (equal
// scales), a polyline per demonstration in segments (class "mp-segment", data-mp, data-flow),
// each coloured by the MP its flow ran (mp_colour, by the MP's first appearance in flow order;
// an object by the first flow's MP). A legend names the colours. `set` must be labelled; at most
// `max_points` points per demonstration and panel are drawn (evenly spaced; MP changes kept).
std::string trajectory_svg(const DemoSet& set, const std::string& title = "", int max_points = 300);

}  // namespace seqsync::eval
