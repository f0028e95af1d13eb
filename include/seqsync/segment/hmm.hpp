// Inference in a hidden Markov model with K discrete hidden states, given the log-likelihood of
// every observation under every state: forward-backward and Viterbi decoding, both in log space so
// long sequences do not underflow. The Segmenter's states are a flow's MPs.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace seqsync {

struct HmmParams {
  Eigen::VectorXd initial;     // K: P(first state = k)
  Eigen::MatrixXd transition;  // K x K: transition(i, j) = P(next state = j | state = i); rows sum to 1
};

// What forward-backward infers about one sequence.
struct HmmPosterior {
  double log_likelihood = 0.0;  // log p(o_1..o_T); -infinity when the model cannot produce them
  Eigen::MatrixXd state;        // K x T: state(k, t) = P(s_t = k | o_1..o_T)
  Eigen::MatrixXd transitions;  // K x K: expected number of i -> j steps, sum over t of P(s_t = i, s_t+1 = j | o)
};

// log_emission: K x T, log p(o_t | s_t = k) (any finite values or -infinity). T may be 0.
// Neither emissions that differ by thousands of nats nor thousands of steps underflow: every sum
// is a log-sum-exp (computed the scaled way when that is exact enough, which is almost always).
HmmPosterior forward_backward(const HmmParams& hmm, const Eigen::MatrixXd& log_emission);

// The most probable state sequence (T states) for log_emission (K x T). When log_probability is
// given it receives log p(s_1..s_T, o_1..o_T) of that sequence. Ties go to the lower state index.
std::vector<int> viterbi(const HmmParams& hmm, const Eigen::MatrixXd& log_emission, double* log_probability = nullptr);

}  // namespace seqsync
