// The speed of a flow's hand from sampled positions (the slope of a local linear fit), which the
// Segmenter cuts on, and where a hand's own movement came to rest: an MP's goal as one
// demonstration shows it, for the Segmenter's and the Learner's goals.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace seqsync {

// Samples within +-half_width seconds of sample i of t: [lo, hi], with at least one neighbour on
// each side that has one, so a slope is defined.
void sample_window(const Eigen::VectorXd& t, int i, double half_width, int& lo, int& hi);

// Speed of the controls `controls` (feature rows of F) of one demonstration: the norm of the
// slope of a local linear fit over +-smoothing_s around each sample (t: n times, F: d x n).
Eigen::VectorXd flow_speed(const Eigen::VectorXd& t, const Eigen::MatrixXd& F, const std::vector<int>& controls,
                           double smoothing_s);

// Where the hand's own movement over samples t (n) with positions X (k x n, one MP occurrence)
// came to rest: usually the last sample. But a hand that has reached its goal can still be moved a
// little while it waits, by the other arm pushing an object against it; the goal is where its own
// movement ended, not where it was pushed to. So: the movements are the runs of samples faster than
// kSettleRestFraction of the peak speed (flow_speed, +-kSettleSmoothing_s); movements that displace
// the hand by less than kSettleMinorFraction of the largest are minor; the result is the stillest
// sample of the rest between the last major movement and the first minor one after it (the last
// sample when no minor movement follows, the samples end moving or hold no rest). Where sensor
// noise alone (kSettleNoiseFactor standard deviations of the speed it causes) reaches the rest
// speed, a push of millimetres cannot be told from noise: there it is the last sample.
inline constexpr double kSettleSmoothing_s = 0.04, kSettleRestFraction = 0.01, kSettleNoiseFactor = 3.0,
                        kSettleMinorFraction = 0.2;
Eigen::VectorXd settled_position(const Eigen::VectorXd& t, const Eigen::MatrixXd& X);

}  // namespace seqsync
