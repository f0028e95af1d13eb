// Cut candidates of the Segmenter (thesis 4.2.1): where one movement primitive of a flow may end
// and the next begin, from zero-velocity crossings (speed minima) of the flow's controls and from
// changes of its contact signals. The HMM (goal_hmm.hpp) later decides which cuts are real.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/speed.hpp"

namespace seqsync {

// Thresholds are relative to the flow's own speed scale (a high quantile of its speed over all
// demonstrations) and never below a multiple of the speed that sensor noise alone produces.
struct CutConfig {
  double smoothing_s = 0.04;       // s: half-width of the local-regression window of the derivative ...
  double max_smoothing_s = 0.32;   // s: ... widened up to this on noisy data
  double speed_quantile = 0.95;    // the flow's speed scale: this quantile of its speed over all samples
  double rest_fraction = 0.02;     // speed below this fraction of the scale is rest
  double peak_fraction = 0.03;     // a movement's speed peaks above this fraction of the scale
  double dip_fraction = 0.5;       // a speed minimum inside a movement below this fraction of the scale ...
  double dip_ratio = 0.6;          // ... and below this fraction of the peaks on both sides is a cut
  double noise_factor = 4.0;       // thresholds are at least this many noise standard deviations of the speed
  double onset_factor = 2.0;       // an onset is where the displacement from rest exceeds this many noise SDs
  double still_factor = 3.0;       // rest is also below this multiple of the flow's stillest speed (5 % quantile)
  double min_segment_s = 0.1;      // s: of two cuts closer than this only the deeper one is kept
  double contact_snap_s = 0.25;    // s: a contact change this close to a motion cut adds no cut of its own
  double contact_turn_deg = 45.0;  // a contact change cuts a movement only if its direction turns this much
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const CutConfig& config);

// The speed of one demonstration's controls: flow_speed (data/speed.hpp).

// How one flow moves, from all its demonstrations together.
struct SpeedThresholds {
  double smoothing_s = 0.0;     // the derivative window used (s)
  double scale = 0.0;           // the flow's speed scale (CutConfig::speed_quantile of all speeds)
  double noise = 0.0;           // speed that sensor noise alone stays below
  double still = 0.0;           // the flow's stillest speed: the 5 % quantile of all its speeds
  double position_noise = 0.0;  // standard deviation of the sensor noise of one control
  int dims = 0;                 // number of controls
  double rest = 0.0;            // below: at rest
  double peak = 0.0;            // a movement peaks above
  double dip = 0.0;             // a dip inside a movement reaches below
};

// Speeds and thresholds of one flow. times[m]: the n_m sample times of demonstration m;
// positions[m]: its controls (k x n_m); speeds receives one speed vector (n_m) per demonstration.
// The derivative window starts at config.smoothing_s and doubles (up to max_smoothing_s) while
// sensor noise, not the data's own speed scale, would set the rest threshold (noise above twice
// rest_fraction x scale).
SpeedThresholds flow_speeds(const std::vector<Eigen::VectorXd>& times, const std::vector<Eigen::MatrixXd>& positions,
                            const CutConfig& config, std::vector<Eigen::VectorXd>& speeds);

// Cut candidates of one flow in one demonstration, as sample indices in (0, n), increasing: a cut
// at i means a new segment starts at sample i.
// - Motion cuts: after a rest, the motion onset of the next movement (where the speed rises above
//   the rest threshold, refined to the first sample that left the rest position by more than
//   noise, so the smoothing window does not move it earlier); inside a movement, a speed minimum below the dip
//   threshold that separates two speed peaks. Every segment between cuts holds a movement, so the samples before the
//   first movement belong to the first segment and a final rest to the last.
// - Contact cuts: a change of a contact signal (0/1, at 0.5) during a movement whose direction
//   turns there (by contact_turn_deg, over a window before and after), unless a motion cut is
//   within contact_snap_s. A contact change at rest starts no movement, and one the movement
//   carries on through unchanged is its effect: neither adds a cut.
// t: n sample times; X: k x n controls; speed: n (from flow_speeds); contacts: c x n contact
// signals (c may be 0).
std::vector<int> find_cut_candidates(const Eigen::VectorXd& t, const Eigen::MatrixXd& X, const Eigen::VectorXd& speed,
                                     const Eigen::MatrixXd& contacts, const SpeedThresholds& thresholds,
                                     const CutConfig& config);

}  // namespace seqsync
