// The speed of a flow's hand from sampled positions: the slope of a local linear fit, which the
// Segmenter cuts on and the Learner finds where a movement came to rest with.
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

}  // namespace seqsync
