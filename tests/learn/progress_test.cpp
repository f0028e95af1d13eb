// Tests of the progress-prediction classifier (src/learn/classifiers/progress.cpp): on a 1-D case
// whose switch point is known, and against an independent solve of its kernel ridge regression
// with Eigen's column-pivoting QR (the row itself uses a Cholesky factorisation).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/decision.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

// An MP whose one feature x moves from 0 to 1 (so its phase is x), then the successor's samples
// beyond it, x in (1, 1.5]: the switch point is x = 1.
struct Ramp {
  Eigen::MatrixXd X;
  std::vector<int> y;
};
Ramp ramp() {
  Ramp r;
  r.X.resize(1, 151);
  for (int i = 0; i <= 100; ++i) {
    r.X(0, i) = i / 100.0;
    r.y.push_back(kStay);
  }
  for (int i = 1; i <= 50; ++i) {
    r.X(0, 100 + i) = 1.0 + i / 100.0;
    r.y.push_back(1);
  }
  return r;
}

ClassifierConfig progress_config() {
  ClassifierConfig config;
  config.type = ClassifierType::progress;
  return config;
}

TEST(ProgressClassifier, SwitchesWhereTheMpEnds) {
  const Ramp r = ramp();
  const TransitionClassifier c = train_classifier(r.X, r.y, {0}, progress_config(), 1);
  ASSERT_EQ(c.kind, ClassifierKind::progress);
  EXPECT_EQ(c.labels, (std::vector<int>{kStay, 1}));
  ASSERT_EQ(c.threshold.size(), 1);
  EXPECT_GE(c.threshold[0], 0.5);
  EXPECT_LE(c.threshold[0], 1.0);
  EXPECT_GT(c.cv_accuracy, 0.9);
  DecisionScratch scratch;
  scratch.reserve(c);
  double first_switch = NAN;
  for (int i = 0; i <= 150; ++i) {
    const double x = i / 100.0;
    const int label = decide(c, &x, scratch);
    if (label == 1 && std::isnan(first_switch)) first_switch = x;
    if (!std::isnan(first_switch)) {
      EXPECT_EQ(label, 1) << "switched back at x = " << x;
    }
  }
  EXPECT_GE(first_switch, 0.85);
  EXPECT_LE(first_switch, 1.05);
  // The predicted progress rises with the phase in the MP.
  const double early = 0.2, late = 0.8;
  decision_values(c, &early, scratch);
  const double p_early = scratch.dec[0];
  decision_values(c, &late, scratch);
  EXPECT_LT(p_early, scratch.dec[0]);
  EXPECT_NEAR(p_early, 0.2, 0.1);
}

// The same model from an independent computation: standardise, the RBF kernel matrix, targets
// (phase in the MP, 1 after the switch), centred, solved with a column-pivoting QR; its decision
// values and threshold must agree with the trained row's.
TEST(ProgressClassifier, MatchesAnIndependentKernelRidgeSolve) {
  const Ramp r = ramp();
  const TransitionClassifier c = train_classifier(r.X, r.y, {0}, progress_config(), 3);
  ASSERT_EQ(c.kind, ClassifierKind::progress);
  const int m = static_cast<int>(r.y.size());
  const double lambda = 1.0 / c.C;
  Eigen::VectorXd z(m), t(m);
  const double mean = r.X.row(0).mean();
  const double sd = std::sqrt((r.X.row(0).array() - mean).square().mean());
  EXPECT_NEAR(c.mean[0], mean, 1e-12);
  EXPECT_NEAR(c.scale[0], sd, 1e-12);
  for (int i = 0; i < m; ++i) {
    z[i] = (r.X(0, i) - mean) / sd;
    t[i] = r.y[i] == kStay ? i / 100.0 : 1.0;
  }
  Eigen::MatrixXd K(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) K(a, b) = std::exp(-c.gamma * (z[a] - z[b]) * (z[a] - z[b]));
  const double bias = t.mean();
  const Eigen::MatrixXd G = K + lambda * Eigen::MatrixXd::Identity(m, m);
  const Eigen::VectorXd alpha = G.colPivHouseholderQr().solve(t.array().matrix() - Eigen::VectorXd::Constant(m, bias));
  EXPECT_NEAR(c.bias_w[0], bias, 1e-12);
  ASSERT_EQ(c.sv_coef.cols(), m);
  DecisionScratch scratch;
  scratch.reserve(c);
  for (double x : {-0.3, 0.0, 0.25, 0.5, 0.9, 1.0, 1.2, 1.7}) {
    const double zx = (x - mean) / sd;
    double expected = bias;
    for (int i = 0; i < m; ++i) expected += alpha[i] * std::exp(-c.gamma * (zx - z[i]) * (zx - z[i]));
    ASSERT_EQ(decision_values(c, &x, scratch), 1);
    EXPECT_NEAR(scratch.dec[0], expected, 1e-6) << "x = " << x;
  }
  // The threshold is one of the grid values with the best training accuracy.
  const Eigen::VectorXd pred = K * alpha + Eigen::VectorXd::Constant(m, bias);
  auto hits = [&](double thr) {
    int n = 0;
    for (int i = 0; i < m; ++i) n += (pred[i] >= thr) == (r.y[i] == 1);
    return n;
  };
  int best = 0;
  for (int g = 0; g <= 50; ++g) best = std::max(best, hits(0.5 + 0.01 * g));
  EXPECT_EQ(hits(c.threshold[0]), best);
}

// An explicit phase (as the learner gives) overrides the one derived from the order of y, and a
// phase outside [0, 1] is refused.
TEST(ProgressClassifier, ExplicitPhaseIsUsedAndChecked) {
  const Ramp r = ramp();
  SamplePhase phase;
  for (size_t i = 0; i < r.y.size(); ++i) {
    phase.progress.push_back(r.y[i] == kStay ? static_cast<double>(i) / 100.0 : NAN);
    phase.toward.push_back(r.y[i] == kStay ? 1 : kStay);
  }
  const TransitionClassifier derived = train_classifier(r.X, r.y, {0}, progress_config(), 1);
  const TransitionClassifier given = train_classifier(r.X, r.y, {0}, progress_config(), 1, nullptr, &phase);
  EXPECT_EQ(derived.sv_coef, given.sv_coef);
  EXPECT_EQ(derived.threshold, given.threshold);
  phase.progress[3] = 1.5;
  EXPECT_THROW(train_classifier(r.X, r.y, {0}, progress_config(), 1, nullptr, &phase), std::invalid_argument);
  phase.progress.pop_back();
  EXPECT_THROW(train_classifier(r.X, r.y, {0}, progress_config(), 1, nullptr, &phase), std::invalid_argument);
}

// The model file's progress fields are checked, errors naming the field path.
TEST(ProgressClassifier, ModelFileFieldsAreChecked) {
  KinematicTeacherConfig tc;
  tc.demonstrations = 4;
  tc.rate_hz = 25;
  LearnerConfig lc;
  lc.classifier.type = ClassifierType::progress;
  const auto good = nlohmann::json::parse(model_to_json(learn(teach_kinematic(tc), lc)));
  const std::string node = "flows[0].nodes[0].classifier";
  ASSERT_EQ(good["flows"][0]["nodes"][0]["classifier"]["kind"], "progress");
  struct Case {
    std::function<void(nlohmann::json&)> mutate;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](auto& c) { c["threshold"].push_back(0.5); }, node + ".threshold: expected 1 values, found 2"},
      {[](auto& c) { c["alpha"][0].push_back(0.5); }, node + ".alpha[0]: expected"},
      {[](auto& c) { c["gamma"] = -1.0; }, node + ".gamma: must be positive"},
      {[](auto& c) {
         c["labels"] = {1, 0};
       },
       node + ".labels: a progress classifier's first label must be 0"},
      {[](auto& c) { c.erase("bias"); }, node + ": missing \"bias\""},
      {[](auto& c) { c["w"] = 1; }, node + ": unknown field \"w\""},
      {[](auto& c) { c["sv"] = nlohmann::json::array(); }, node + ".sv: needs at least one support point"},
  };
  for (const Case& k : cases) {
    auto j = good;
    k.mutate(j["flows"][0]["nodes"][0]["classifier"]);
    try {
      parse_model_json(j.dump(), "m.json");
      ADD_FAILURE() << "accepted: " << k.expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.json: " + k.expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace seqsync
