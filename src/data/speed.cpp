#include "seqsync/data/speed.hpp"

#include <algorithm>
#include <cmath>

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

Eigen::VectorXd settled_position(const Eigen::VectorXd& t, const Eigen::MatrixXd& X) {
  const int n = static_cast<int>(X.cols());
  const Eigen::Index k = X.rows();
  if (n < 3) return X.col(n - 1);
  std::vector<int> rows(static_cast<size_t>(k));
  for (Eigen::Index a = 0; a < k; ++a) rows[static_cast<size_t>(a)] = static_cast<int>(a);
  const Eigen::VectorXd speed = flow_speed(t, X, rows, kSettleSmoothing_s);
  const double rest = kSettleRestFraction * speed.maxCoeff();

  // Sensor noise of a control, from second differences (median absolute value; a movement's own
  // are far smaller at control rates). Its speed: the slope fitted over 2m + 1 samples h apart has
  // a standard deviation of sigma / sqrt(sum dt^2), sum dt^2 = h^2 m (m + 1) (2m + 1) / 3.
  double sigma = 0.0;
  std::vector<double> second(static_cast<size_t>(n - 2));
  for (Eigen::Index a = 0; a < k; ++a) {
    for (int i = 1; i + 1 < n; ++i)
      second[static_cast<size_t>(i - 1)] = std::abs(X(a, i + 1) - 2.0 * X(a, i) + X(a, i - 1));
    std::nth_element(second.begin(), second.begin() + static_cast<std::ptrdiff_t>(second.size() / 2), second.end());
    sigma = std::max(sigma, second[second.size() / 2] / (0.6745 * std::sqrt(6.0)));
  }
  const double h = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  const double m = std::max(1.0, std::floor(kSettleSmoothing_s / h + 1e-9));
  const double noise_speed = kSettleNoiseFactor * sigma * std::sqrt(static_cast<double>(k)) /
                             std::sqrt(h * h * m * (m + 1.0) * (2.0 * m + 1.0) / 3.0);
  // Where noise alone would reach the rest speed, a push of millimetres is not told from noise.
  if (!(rest > 0.0) || noise_speed >= rest) return X.col(n - 1);

  // Movements: maximal runs of samples above the rest speed, [first, last]; each displaces the
  // hand from the sample before it to the sample after it.
  struct Movement {
    int first, last;
    double displacement;
  };
  std::vector<Movement> movements;
  for (int i = 0; i < n;) {
    if (speed[i] <= rest) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && speed[j + 1] > rest) ++j;
    const int from = std::max(0, i - 1), to = std::min(n - 1, j + 1);
    movements.push_back({i, j, (X.col(to) - X.col(from)).norm()});
    i = j + 1;
  }
  if (movements.empty()) return X.col(n - 1);
  double largest = 0.0;
  for (const Movement& mv : movements) largest = std::max(largest, mv.displacement);
  size_t last_major = movements.size() - 1;
  while (movements[last_major].displacement < kSettleMinorFraction * largest) --last_major;  // the largest stops it
  if (last_major + 1 == movements.size()) return X.col(n - 1);  // no minor movement after it
  // The rest between it and the first minor movement: its stillest sample (the last of equals),
  // where the hand had settled and the window does not yet see the push coming.
  int still = movements[last_major].last + 1;
  for (int i = still + 1; i < movements[last_major + 1].first; ++i)
    if (speed[i] <= speed[still]) still = i;
  return X.col(still);
}

}  // namespace seqsync
