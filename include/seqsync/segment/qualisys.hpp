// Import of real recordings for the Segmenter: Qualisys motion-capture TSV exports and their
// vMCI-style manual segmentations (JSON) become a demonstration set, unlabelled or labelled with
// the human segmentation, so real human demonstrations can be segmented and scored.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

// One Qualisys TSV export: a header block of KEY<TAB>value lines (FREQUENCY, MARKER_NAMES, ...;
// NO_OF_FRAMES is ignored: real exports often start mid-recording), a row
// `Frame<TAB>Time<TAB><marker> X<TAB><marker> Y<TAB><marker> Z...`, then one row per frame.
struct QualisysRecording {
  double frequency = 0.0;            // FREQUENCY, Hz
  std::vector<std::string> markers;  // M marker names, in column order
  std::vector<int> frames;           // n: the Frame column, strictly increasing
  Eigen::VectorXd time;              // n: the Time column, s, strictly increasing
  Eigen::MatrixXd positions;         // 3M x n, metres: rows 3j, 3j+1, 3j+2 are marker j's X, Y, Z
  std::vector<int> lines;            // n: the file line of each frame
};

// Parses a TSV export (millimetres become metres). A marker sample is missing when a field is
// empty or "nan", or the exporter wrote 0 0 0 (an occlusion): an error naming file, line and marker unless
// `fill_gaps`, which interpolates linearly in time (holding the nearest sample at the ends).
// Throws InputError(file, line, ...) on any defect.
QualisysRecording parse_qualisys_tsv(const std::string& text, const std::string& file, bool fill_gaps);

// One entry of a manual segmentation (vMCI style): frames [start, end) of the Frame column.
struct ManualSegment {
  int start = 0;
  int end = 0;  // exclusive
  std::string label;
};

// Parses `<stem>_manually_segmented.json`: a list of {"start index", "end index", "label"}.
// Checks types, start < end and valid MP names; entries whose label ends in "_part" are returned
// too (see movement_segments). Throws InputError naming the file.
std::vector<ManualSegment> parse_vmci_segmentation(const std::string& text, const std::string& file);

// The movement segments: without the "_part" sub-segments; overlapping ones are an error.
std::vector<ManualSegment> movement_segments(const std::vector<ManualSegment>& segments, const std::string& file);

// Per frame (frames: n Frame numbers) the label of the movement segment holding it, "rest" outside.
std::vector<std::string> segment_labels(const std::vector<ManualSegment>& movement, const std::vector<int>& frames);

struct QualisysFlow {
  std::string name;                  // becomes features name.x/.y/.z, the flow's controls
  std::vector<std::string> markers;  // whose mean position they are
};

struct QualisysImportConfig {
  std::vector<QualisysFlow> flows;  // at least one
  bool segmentation = false;        // label every flow from <stem>_manually_segmented.json beside each TSV
  bool fill_gaps = false;           // interpolate missing marker samples instead of refusing them
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const QualisysImportConfig& config);

// One `--flow` entry, NAME=MARKER[,MARKER]... (marker names may hold spaces, never commas); throws
// ConfigError "--flow: ..." quoting at most 80 bytes of the entry. The name is checked by check().
QualisysFlow parse_qualisys_flow(const std::string& entry);

// One demonstration `<stem>.csv` per TSV file (in byte-wise name order); features `<marker>.x/.y/.z`
// of every marker (the first file's marker order; every file must hold the same markers), then
// each flow's `<name>.x/.y/.z`; t is the Time column. Throws InputError naming the file at fault;
// ConfigError when `config` fails check() or `files` is empty.
DemoSet import_qualisys(const std::vector<std::filesystem::path>& files, const QualisysImportConfig& config);

}  // namespace seqsync
