// The Segmenter's assignment model (thesis 4.2.1): a hidden Markov model over the segments of all
// demonstrations of one flow. Hidden states are the flow's MPs; each segment is observed through
// its end point (where the flow came to rest: the MP's attractor goal), modelled per MP as a
// Gaussian in the world frame or relative to an object's position when the segment starts.
// Fitted by Baum-Welch from several seeded starts; the number of MPs is chosen by BIC.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/data/goals.hpp"
#include "seqsync/segment/hmm.hpp"

namespace seqsync {

// The observations of one flow: N segments over all demonstrations, each seen in every frame.
struct GoalData {
  std::vector<std::string> frames;      // frames[0] = "world", then objects (feature prefixes)
  std::vector<Eigen::MatrixXd> points;  // per frame: D x N end points in that frame
  // Demonstration m holds observations [sequence_begin[m], sequence_begin[m+1]); size M + 1.
  std::vector<int> sequence_begin;
  // The frame rule compares the spread of the first frame_rows rows (0: all). Rows after them
  // (e.g. orientation, the same in every frame) still shape the emissions.
  int frame_rows = 0;

  int num_observations() const { return points.empty() ? 0 : static_cast<int>(points[0].cols()); }
  int num_sequences() const { return static_cast<int>(sequence_begin.size()) - 1; }
};

struct GoalHmmConfig {
  int min_mps = 1;                 // BIC range of the number of MPs ...
  int max_mps = 10;                // ... (capped at the number of segments)
  int restarts = 6;                // seeded initialisations per number of MPs; the best likelihood wins
  int max_iterations = 200;        // Baum-Welch iterations per start
  double tolerance = 1e-7;         // stop when the log-likelihood gains less than this, relatively
  double covariance_floor = 0.02;  // SD added to every covariance, as a fraction of the RMS spread of all end points
  double frame_margin =
      kFrameMargin;  // an object frame is chosen when its spread is below this fraction of the world's
  std::uint64_t seed = 1;
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const GoalHmmConfig& config);

struct GoalState {
  int frame = 0;               // index into GoalData::frames
  Eigen::VectorXd mean;        // D: the MP's goal in that frame
  Eigen::MatrixXd covariance;  // D x D, floored
};

struct GoalHmm {
  HmmParams params;
  std::vector<GoalState> states;  // K
  double log_likelihood = 0.0;    // of all sequences
  int parameters = 0;             // free parameters (initial, transitions, means, covariances)
  double bic = 0.0;               // -2 log-likelihood + parameters ln(N)
};

// Weighted mean (D) and covariance (D x D, divided by the total weight) of points (D x N);
// weights: N non-negative (all ones when empty).
void weighted_moments(const Eigen::MatrixXd& points, const Eigen::VectorXd& weights, Eigen::VectorXd& mean,
                      Eigen::MatrixXd& covariance);

// One MP's goal from weighted observations (weights: N, e.g. its posterior per segment): mean and
// covariance in every frame of `data`, the frame by choose_frame on the covariances' traces.
// Returns the frame index; mean (D) and covariance (D x D, unfloored) are those in that frame.
int fit_goal(const GoalData& data, const Eigen::VectorXd& weights, double margin, Eigen::VectorXd& mean,
             Eigen::MatrixXd& covariance);

// log p(o | state) for the observations [begin, end): K x (end - begin).
Eigen::MatrixXd goal_log_emission(const GoalHmm& hmm, const GoalData& data, int begin, int end);

// Fits a K-state model: `config.restarts` seeded k-means++ starts, each refined by Baum-Welch
// (the M-step also picks each state's frame); returns the best. Needs K >= 1 and N >= 1.
GoalHmm fit_goal_hmm(const GoalData& data, int num_states, const GoalHmmConfig& config);

// Fits every K in [min_mps, min(max_mps, N)] and returns the model with the lowest BIC (ties: fewer
// states). bic_by_k, when given, receives the BIC of each K tried, from min_mps up.
GoalHmm select_goal_hmm(const GoalData& data, const GoalHmmConfig& config, std::vector<double>* bic_by_k = nullptr);

// Viterbi state of every observation (N), sequence by sequence.
std::vector<int> decode_goal_hmm(const GoalHmm& hmm, const GoalData& data);

}  // namespace seqsync
