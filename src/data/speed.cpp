#include "seqsync/data/speed.hpp"

namespace seqsync {

void sample_window(const Eigen::VectorXd& t, int i, double half_width, int& lo, int& hi) {
  const int n = static_cast<int>(t.size());
  lo = i;
  hi = i;
  while (lo > 0 && t[i] - t[lo - 1] <= half_width + 1e-12) --lo;
  while (hi + 1 < n && t[hi + 1] - t[i] <= half_width + 1e-12) ++hi;
  if (lo == i && i > 0) --lo;
  if (hi == i && i + 1 < n) ++hi;
}

Eigen::VectorXd flow_speed(const Eigen::VectorXd& t, const Eigen::MatrixXd& F, const std::vector<int>& controls,
                           double smoothing_s) {
  const int n = static_cast<int>(t.size());
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(n);
  if (n < 2) return speed;
  Eigen::VectorXd slope(static_cast<Eigen::Index>(controls.size()));
  for (int i = 0; i < n; ++i) {
    int lo = 0, hi = 0;
    sample_window(t, i, smoothing_s, lo, hi);
    const double t_mean = t.segment(lo, hi - lo + 1).mean();
    double stt = 0.0;
    slope.setZero();
    for (int k = lo; k <= hi; ++k) {
      const double dt = t[k] - t_mean;
      stt += dt * dt;
      for (size_t j = 0; j < controls.size(); ++j) slope[static_cast<Eigen::Index>(j)] += dt * F(controls[j], k);
    }
    speed[i] = stt > 0.0 ? slope.norm() / stt : 0.0;
  }
  return speed;
}

}  // namespace seqsync
