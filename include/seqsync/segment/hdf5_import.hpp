// Import of HDF5 episodes as the bimanual learning community records them (ALOHA: one
// episode_N.hdf5 per demonstration; robomimic: data/demo_N groups in one file) into a
// demonstration set in joint space, for the Segmenter and the rest of the pipeline.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

// Where the episodes' arrays are (docs/formats.md, "seqsync import hdf5").
//   aloha      /observations/qpos, T x 14: left arm joints 0-5, left gripper 6, right arm joints
//              7-12, right gripper 13 (/action and /observations/qvel are checked, not imported)
//   robomimic  /data/demo_N/obs/robotR_joint_pos (T x J) and robotR_gripper_qpos (T x G), R = 0, 1, ...
enum class Hdf5Layout { aloha, robomimic };

// Which end of the gripper signal is closed: ALOHA's normalised gripper position and a parallel
// gripper's finger positions are low when closed (the default); a Robotiq's joint angles are high.
enum class GripperClosed { low, high };

struct Hdf5ImportConfig {
  Hdf5Layout layout = Hdf5Layout::aloha;
  double rate_hz = 0.0;                     // Hz; 0: the layout's (default_rate_hz)
  std::optional<double> gripper_threshold;  // closed beyond it; default: midway between the set's extremes
  GripperClosed gripper_closed = GripperClosed::low;
  double gripper_hysteresis = 0.1;  // half-width of the hysteresis band, as a fraction of the set's gripper range
  // Read each file in a child process (fork), so that a crash inside libhdf5 on a malformed file is
  // an InputError rather than the end of the program. Off: in this process (the fuzz harness, to
  // see such crashes).
  bool isolate = true;
};

// The layout's recording rate: ALOHA 50 Hz, robomimic (robosuite's control_freq) 20 Hz.
double default_rate_hz(Hdf5Layout layout);
// "aloha" or "robomimic".
const char* layout_name(Hdf5Layout layout);

// Returns an empty string when valid, otherwise what is wrong (naming the CLI option).
std::string check(const Hdf5ImportConfig& config);

// The 0/1 grasp signal of one gripper (opening: n values): with closed GripperClosed::low, 1 from
// the sample where the opening falls below threshold - band until it rises above threshold + band
// (hysteresis, so noise around the threshold does not chatter); the first sample is 1 when below
// the threshold. GripperClosed::high mirrors it.
Eigen::VectorXd grasp_signal(const Eigen::VectorXd& opening, double threshold, double band, GripperClosed closed);

// One demonstration per episode: ALOHA, `<stem>.csv` per file; robomimic, `<stem>_<demo>.csv` per
// group under /data (the set in byte-wise name order, as always). Features in joint space, one flow per arm whose
// controls are its joints and whose contact is its gripper's grasp signal (grasp_signal, threshold
// and band from the whole set unless config.gripper_threshold); t = i / rate. Throws InputError
// naming the file and the dataset path at fault (`episode_3.hdf5: /observations/qpos: expected
// shape T x 14, found 100 x 12`; `FILE: libhdf5 crashed reading it (...)` with config.isolate);
// ConfigError when `config` fails check() or `files` is empty; MachineError when the reading
// process cannot be started.
DemoSet import_hdf5(const std::vector<std::filesystem::path>& files, const Hdf5ImportConfig& config);

}  // namespace seqsync
