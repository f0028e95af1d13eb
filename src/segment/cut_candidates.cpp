// Cut candidates: speed from a local linear fit, thresholds relative to the flow's speed scale with
// a noise floor, valleys of the speed between movements, and contact changes.
#include "seqsync/segment/cut_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seqsync {

std::string check(const CutConfig& c) {
  if (!(c.smoothing_s >= 0.0 && c.smoothing_s <= 10.0)) return "smoothing must be in [0, 10] s";
  if (!(c.max_smoothing_s >= c.smoothing_s && c.max_smoothing_s <= 10.0))
    return "maximum smoothing must be in [smoothing, 10] s";
  if (!(c.speed_quantile > 0.0 && c.speed_quantile <= 1.0)) return "speed quantile must be in (0, 1]";
  if (!(c.rest_fraction > 0.0 && c.rest_fraction < 1.0)) return "rest fraction must be in (0, 1)";
  if (!(c.peak_fraction > c.rest_fraction && c.peak_fraction <= 1.0))
    return "peak fraction must be in (rest fraction, 1]";
  if (!(c.dip_fraction >= 0.0 && c.dip_fraction <= 1.0)) return "dip fraction must be in [0, 1]";
  if (!(c.dip_ratio > 0.0 && c.dip_ratio <= 1.0)) return "dip ratio must be in (0, 1]";
  if (!(c.noise_factor >= 0.0 && c.noise_factor <= 100.0)) return "noise factor must be in [0, 100]";
  if (!(c.onset_factor >= 0.0 && c.onset_factor <= 100.0)) return "onset factor must be in [0, 100]";
  if (!(c.still_factor >= 0.0 && c.still_factor <= 100.0)) return "still factor must be in [0, 100]";
  if (!(c.min_segment_s >= 0.0 && c.min_segment_s <= 100.0)) return "minimum segment must be in [0, 100] s";
  if (!(c.contact_snap_s >= 0.0 && c.contact_snap_s <= 100.0)) return "contact snap must be in [0, 100] s";
  if (!(c.contact_turn_deg >= 0.0 && c.contact_turn_deg <= 180.0)) return "contact turn must be in [0, 180] degrees";
  return "";
}

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

namespace {

SpeedThresholds thresholds_for(const std::vector<Eigen::VectorXd>& speeds,
                               const std::vector<Eigen::MatrixXd>& positions, const std::vector<Eigen::VectorXd>& times,
                               double smoothing_s, const CutConfig& config) {
  SpeedThresholds th;
  th.smoothing_s = smoothing_s;
  std::vector<double> all;
  for (const auto& s : speeds) all.insert(all.end(), s.data(), s.data() + s.size());
  th.scale = quantile(all, config.speed_quantile);

  // Sensor noise: robust standard deviation of the positions' second differences (which motion
  // barely touches at these rates), per axis, pooled; var(x[i+1] - 2x[i] + x[i-1]) = 6 sigma^2.
  // It becomes a speed through the local fit: var(slope) = sigma^2 / sum (t_k - t_mean)^2.
  std::vector<double> second;
  std::vector<double> stt;
  Eigen::Index dims = 0;
  for (size_t m = 0; m < positions.size(); ++m) {
    const Eigen::MatrixXd& X = positions[m];
    dims = X.rows();
    for (Eigen::Index i = 1; i + 1 < X.cols(); ++i)
      for (Eigen::Index a = 0; a < X.rows(); ++a) second.push_back(std::abs(X(a, i + 1) - 2.0 * X(a, i) + X(a, i - 1)));
    const Eigen::VectorXd& t = times[m];
    for (int i = 0; i < static_cast<int>(t.size()); i += std::max(1, static_cast<int>(t.size()) / 50)) {
      int lo = 0, hi = 0;
      sample_window(t, i, smoothing_s, lo, hi);
      const double t_mean = t.segment(lo, hi - lo + 1).mean();
      double s = 0.0;
      for (int k = lo; k <= hi; ++k) s += (t[k] - t_mean) * (t[k] - t_mean);
      if (s > 0.0) stt.push_back(s);
    }
  }
  const double sigma = 1.4826 * quantile(second, 0.5) / std::sqrt(6.0);
  th.position_noise = sigma;
  th.dims = static_cast<int>(dims);
  const double sigma_speed = stt.empty() ? 0.0 : sigma / std::sqrt(quantile(stt, 0.5));
  // The norm of `dims` Gaussian components concentrates at sqrt(dims) sigma, with O(1) sigma spread.
  th.noise = sigma_speed * (std::sqrt(static_cast<double>(dims)) + config.noise_factor);
  // A demonstrator who never quite stops (a human hand drifts and trembles) rests at its stillest
  // speed: its 5 % quantile.
  th.still = quantile(all, 0.05);
  th.rest = std::max({config.rest_fraction * th.scale, th.noise, config.still_factor * th.still});
  th.peak = std::max({config.peak_fraction * th.scale, 1.5 * th.noise, 1.5 * th.rest});
  th.dip = config.dip_fraction * th.scale;
  return th;
}

}  // namespace

SpeedThresholds flow_speeds(const std::vector<Eigen::VectorXd>& times, const std::vector<Eigen::MatrixXd>& positions,
                            const CutConfig& config, std::vector<Eigen::VectorXd>& speeds) {
  std::vector<int> rows;
  if (!positions.empty())
    for (int j = 0; j < positions.front().rows(); ++j) rows.push_back(j);
  double smoothing = config.smoothing_s;
  while (true) {
    speeds.clear();
    for (size_t m = 0; m < positions.size(); ++m) speeds.push_back(flow_speed(times[m], positions[m], rows, smoothing));
    SpeedThresholds th = thresholds_for(speeds, positions, times, smoothing, config);
    // Doubling the window divides the noise's speed by about 2.8.
    if (th.noise <= 2.0 * config.rest_fraction * th.scale || 2.0 * smoothing > config.max_smoothing_s + 1e-12)
      return th;
    smoothing = smoothing > 0.0 ? 2.0 * smoothing : config.max_smoothing_s;
  }
}

namespace {

// A valley of the speed between two movements: samples [l, r], its lowest speed, and the cut it
// makes (the first sample of the next segment).
struct Valley {
  int l = 0, r = 0;
  double value = 0.0;
  int cut = 0;
};

// The motion onset after the rest [l, r]. The smoothed speed first exceeds the rest threshold at
// r + 1, but its window sees the movement up to smoothing_s ahead, so the crossing can be early by
// that much (or late, for a gentle start). Within a window's reach of the crossing, the first
// sample that left the rest (a line fitted to the last rest samples) by more than the noise and
// stays away is found; then, as a movement from rest departs as a (t - t0)^2 / 2, sqrt(deviation)
// is fitted over the following samples and extrapolated to t0. The onset is the first sample
// after t0 (the crossing itself when no sample leaves the rest).
int refine_onset(const Eigen::VectorXd& t, const Eigen::MatrixXd& X, int l, int r, const SpeedThresholds& th,
                 const CutConfig& config) {
  const int n = static_cast<int>(t.size());
  const int crossing = r + 1;
  int reach = crossing;  // the earliest sample whose window sees past the crossing
  while (reach > l && t[crossing] - t[reach - 1] <= th.smoothing_s + 1e-12) --reach;
  // The rest: a line fitted to the positions over the rest samples whose windows do not see the
  // movement (the last 2 x smoothing_s of them), since a flow still settling from its last
  // movement creeps; its slope is kept only where it is significant against the noise.
  const int rest_end = std::max(l, reach - 1);
  int rest_begin = rest_end;
  while (rest_begin > l &&
         (t[rest_end] - t[rest_begin - 1] <= 2.0 * th.smoothing_s + 1e-12 || rest_end - rest_begin < 2))
    --rest_begin;
  const auto m = static_cast<Eigen::Index>(rest_end - rest_begin + 1);
  const Eigen::VectorXd tr = t.segment(rest_begin, m);
  const double t_mean = tr.mean();
  const double stt_rest = (tr.array() - t_mean).square().sum();
  const Eigen::VectorXd rest_mean = X.middleCols(rest_begin, m).rowwise().mean();
  Eigen::VectorXd drift = Eigen::VectorXd::Zero(X.rows());
  if (stt_rest > 0.0) {
    drift = (X.middleCols(rest_begin, m).colwise() - rest_mean) * (tr.array() - t_mean).matrix() / stt_rest;
    const double sigma_drift = th.position_noise / std::sqrt(stt_rest);
    if (drift.norm() <= 3.0 * sigma_drift * std::sqrt(static_cast<double>(X.rows()))) drift.setZero();
  }
  auto deviation = [&](int i) { return (X.col(i) - rest_mean - drift * (t[i] - t_mean)).norm(); };
  // Moved: by more than the noise, and (for noise-free data) by more than half a sample's travel
  // at the rest threshold.
  const double dt = (t[n - 1] - t[0]) / std::max(1, n - 1);
  const double tolerance =
      std::max(th.position_noise * (std::sqrt(static_cast<double>(std::max(th.dims, 1))) + config.onset_factor),
               0.5 * th.rest * dt);
  auto moved = [&](int i) { return deviation(i) > tolerance; };
  int last = crossing;  // the crossing may also come early by up to the window: search as far ahead
  while (last + 1 < n && t[last + 1] - t[crossing] <= th.smoothing_s + 1e-12) ++last;
  int first = -1;
  for (int i = reach; i <= last && first < 0; ++i) {
    bool stays = true;  // moved at i and the two samples after
    for (int j = i; j <= std::min(n - 1, i + 2); ++j) stays = stays && moved(j);
    if (stays) first = i;
  }
  if (first < 0) return crossing;
  // Noise hides the first millimetres of a movement; sqrt(deviation) is linear in t from t0 on.
  double sw = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (int j = first; j < n && j <= first + 8; ++j) {
    const double d = deviation(j);
    if (j > first + 1 && d > 8.0 * tolerance) break;
    const double y = std::sqrt(d);
    sw += 1;
    st += t[j];
    sy += y;
    stt += t[j] * t[j];
    sty += t[j] * y;
  }
  const double det = sw * stt - st * st;
  const double slope = det > 0.0 ? (sw * sty - st * sy) / det : 0.0;
  if (slope > 0.0) {
    const double t0 = (st - sy / slope) / sw;  // where the fitted line reaches zero
    // The onset sample is the first one after t0: the first that has left the rest.
    int onset = first;
    while (onset - 1 > std::max(l, reach - 1) && t[onset - 1] > t0) --onset;
    return std::max(onset, l + 1);
  }
  return std::max(first, l + 1);
}

}  // namespace

std::vector<int> find_cut_candidates(const Eigen::VectorXd& t, const Eigen::MatrixXd& X, const Eigen::VectorXd& s,
                                     const Eigen::MatrixXd& contacts, const SpeedThresholds& th,
                                     const CutConfig& config) {
  const int n = static_cast<int>(s.size());
  if (n < 3) return {};
  auto max_speed = [&](int lo, int hi) {  // over [lo, hi], 0 when empty
    double v = 0.0;
    for (int i = std::max(lo, 0); i <= std::min(hi, n - 1); ++i) v = std::max(v, s[i]);
    return v;
  };

  // Rest runs (speed <= rest threshold); runs with no real movement between them are one rest.
  std::vector<Valley> valleys;
  for (int i = 0; i < n;) {
    if (s[i] > th.rest) {
      ++i;
      continue;
    }
    int r = i;
    while (r + 1 < n && s[r + 1] <= th.rest) ++r;
    if (!valleys.empty() && max_speed(valleys.back().r + 1, i - 1) <= th.peak) {
      valleys.back().r = r;
    } else {
      valleys.push_back({i, r, 0.0, 0});
    }
    i = r + 1;
  }
  std::vector<bool> in_rest(n, false);
  for (auto& v : valleys) {
    v.value = s.segment(v.l, v.r - v.l + 1).minCoeff();
    v.cut = v.r + 1 < n ? refine_onset(t, X, v.l, v.r, th, config) : n;
    for (int i = v.l; i <= v.r; ++i) in_rest[i] = true;
  }
  // A final rest starts no movement.
  if (!valleys.empty() && valleys.back().cut >= n) valleys.pop_back();
  // Dips: speed minima inside movements.
  for (int i = 1; i + 1 < n; ++i) {
    if (in_rest[i] || s[i] >= th.dip) continue;
    if (s[i] < s[i - 1] && s[i] <= s[i + 1]) valleys.push_back({i, i, s[i], i});
  }

  // Deepest first: a valley becomes a cut when the stretches between it and its accepted
  // neighbours (or the ends of the demonstration) each hold a speed peak that is a movement and
  // rises clearly above the valley, and the segments it makes are long enough.
  std::sort(valleys.begin(), valleys.end(),
            [](const Valley& a, const Valley& b) { return a.value != b.value ? a.value < b.value : a.l < b.l; });
  std::vector<Valley> accepted = {{-1, -1, 0.0, 0}, {n, n, 0.0, n}};  // sentinels, sorted by position
  for (const Valley& v : valleys) {
    auto right = std::lower_bound(accepted.begin(), accepted.end(), v,
                                  [](const Valley& a, const Valley& b) { return a.l < b.l; });
    const Valley& R = *right;
    const Valley& L = *(right - 1);
    if (L.r >= v.l || R.l <= v.r) continue;  // overlaps (cannot happen for disjoint valleys)
    const double needed = std::max(th.peak, v.value / config.dip_ratio);
    if (!(max_speed(L.r + 1, v.l - 1) > needed && max_speed(v.r + 1, R.l - 1) > needed)) continue;
    if (t[v.cut] - t[L.cut] < config.min_segment_s) continue;
    if (R.cut < n && t[R.cut] - t[v.cut] < config.min_segment_s) continue;
    accepted.insert(right, v);
  }
  std::vector<int> cuts;
  for (size_t k = 1; k + 1 < accepted.size(); ++k) cuts.push_back(accepted[k].cut);

  // Contact changes during a movement that turns there, away from the motion cuts. A change at rest
  // starts no movement; one that the movement carries on through unchanged (a box slipping off a
  // hand that keeps moving) is its effect, not the start of another MP.
  const int first_movement = [&] {
    for (int i = 0; i < n; ++i)
      if (s[i] > th.peak) return i;
    return n;
  }();
  const double cos_turn = std::cos(config.contact_turn_deg * std::numbers::pi / 180.0);
  auto turns = [&](int i) {  // direction of travel over a window before i vs after i
    int lo = i, hi = i;
    while (lo > 0 && t[i] - t[lo - 1] <= std::max(th.smoothing_s, 0.05)) --lo;
    while (hi + 1 < n && t[hi + 1] - t[i] <= std::max(th.smoothing_s, 0.05)) ++hi;
    const Eigen::VectorXd before = X.col(i) - X.col(lo), after = X.col(hi) - X.col(i);
    const double norms = before.norm() * after.norm();
    return norms > 0.0 && before.dot(after) < cos_turn * norms;
  };
  std::vector<int> contact_cuts;
  for (Eigen::Index c = 0; c < contacts.rows(); ++c) {
    for (int i = 1; i < n; ++i) {
      if ((contacts(c, i) > 0.5) == (contacts(c, i - 1) > 0.5)) continue;
      if (i <= first_movement || s[i] <= th.rest || !turns(i)) continue;
      bool near = false;
      for (int cut : cuts) near = near || std::abs(t[cut] - t[i]) <= config.contact_snap_s;
      for (int cut : contact_cuts) near = near || std::abs(t[cut] - t[i]) < config.min_segment_s;
      if (!near) contact_cuts.push_back(i);
    }
  }
  cuts.insert(cuts.end(), contact_cuts.begin(), contact_cuts.end());
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return cuts;
}

}  // namespace seqsync
