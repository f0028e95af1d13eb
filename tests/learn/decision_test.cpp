// Tests of the allocation-free classifier evaluation: decision values and labels must agree with
// libsvm's svm_predict_values / svm_predict and liblinear's predict_values / predict evaluated on
// the same model, rebuilt in the libraries' own structs from the TransitionClassifier's fields.
#include "seqsync/learn/decision.hpp"

#include <gtest/gtest.h>
#include <libsvm/svm.h>
#include <linear.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "seqsync/learn/classifier.hpp"
#include "seqsync/learn/switch_score.hpp"

namespace seqsync {
namespace {

constexpr double kTolerance = 1e-9;

// Labelled samples of the whole feature vector: X is P x n, one column per sample.
struct Samples {
  Eigen::MatrixXd X;
  std::vector<int> y;
};

// Gaussian blobs: class labels[c] is centred at centres[c] (in the selected feature space) with
// standard deviation sd. The selected rows are mapped to 10 + 5 * value so standardisation has
// work to do; the other rows of X are noise the classifier must ignore. Classes come in blocks,
// in the order given, as segments of a demonstration would.
Samples make_blobs(int P, const std::vector<int>& features, const std::vector<Eigen::VectorXd>& centres,
                   const std::vector<int>& labels, int per_class, double sd, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = per_class * static_cast<int>(centres.size());
  Samples s;
  s.X.resize(P, n);
  for (int i = 0; i < n; ++i) {
    const int c = i / per_class;
    for (int r = 0; r < P; ++r) s.X(r, i) = 100.0 * normal(rng);
    for (std::size_t j = 0; j < features.size(); ++j) {
      s.X(features[j], i) = 10.0 + 5.0 * (centres[c][j] + sd * normal(rng));
    }
    s.y.push_back(labels[c]);
  }
  return s;
}

// Query points spread over (and beyond) the region the blobs occupy.
Eigen::MatrixXd make_queries(int P, const std::vector<int>& features, double half_width, int count,
                             std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-half_width, half_width);
  Eigen::MatrixXd Q(P, count);
  for (int i = 0; i < count; ++i) {
    for (int r = 0; r < P; ++r) Q(r, i) = 100.0 * uniform(rng);
    for (int f : features) Q(f, i) = 10.0 + 5.0 * uniform(rng);
  }
  return Q;
}

// The standardised inputs the classifier sees at x_full.
std::vector<double> standardised(const TransitionClassifier& c, const double* x_full) {
  std::vector<double> z;
  for (std::size_t j = 0; j < c.features.size(); ++j) {
    z.push_back((x_full[c.features[j]] - c.mean[static_cast<Eigen::Index>(j)]) / c.scale[static_cast<Eigen::Index>(j)]);
  }
  return z;
}

// A libsvm svm_model assembled by hand from a TransitionClassifier's fields; it owns the arrays
// the model points into, so it is neither copied nor moved.
class LibsvmModel {
 public:
  explicit LibsvmModel(const TransitionClassifier& c) {
    const int l = static_cast<int>(c.sv.rows());
    const int p = static_cast<int>(c.sv.cols());
    const int nr_class = c.num_classes();
    nodes_.resize(static_cast<std::size_t>(l) * (p + 1));
    for (int i = 0; i < l; ++i) {
      svm_node* row = nodes_.data() + static_cast<std::size_t>(i) * (p + 1);
      for (int j = 0; j < p; ++j) row[j] = svm_node{j + 1, c.sv(i, j)};
      row[p] = svm_node{-1, 0.0};
      sv_.push_back(row);
    }
    coef_.resize(nr_class - 1);
    for (int r = 0; r < nr_class - 1; ++r) {
      for (int i = 0; i < l; ++i) coef_[r].push_back(c.sv_coef(r, i));
      coef_rows_.push_back(coef_[r].data());
    }
    rho_.assign(c.rho.data(), c.rho.data() + c.rho.size());
    label_ = c.labels;
    n_sv_ = c.n_sv;
    model_.param.svm_type = C_SVC;
    model_.param.kernel_type = RBF;
    model_.param.gamma = c.gamma;
    model_.nr_class = nr_class;
    model_.l = l;
    model_.SV = sv_.data();
    model_.sv_coef = coef_rows_.data();
    model_.rho = rho_.data();
    model_.label = label_.data();
    model_.nSV = n_sv_.data();
    model_.free_sv = 0;
  }
  LibsvmModel(const LibsvmModel&) = delete;
  LibsvmModel& operator=(const LibsvmModel&) = delete;

  const svm_model* get() const { return &model_; }

 private:
  std::vector<svm_node> nodes_;
  std::vector<svm_node*> sv_;
  std::vector<std::vector<double>> coef_;
  std::vector<double*> coef_rows_;
  std::vector<double> rho_;
  std::vector<int> label_;
  std::vector<int> n_sv_;
  svm_model model_{};
};

// A liblinear model assembled by hand: w feature-major (w[j * nr_w + r]) with the bias feature
// (index p+1, value 1) as the last feature, as liblinear's train() lays it out.
class LiblinearModel {
 public:
  explicit LiblinearModel(const TransitionClassifier& c) {
    const int nr_w = static_cast<int>(c.w.rows());
    const int p = static_cast<int>(c.w.cols());
    w_.resize(static_cast<std::size_t>(p + 1) * nr_w);
    for (int r = 0; r < nr_w; ++r) {
      for (int j = 0; j < p; ++j) w_[static_cast<std::size_t>(j) * nr_w + r] = c.w(r, j);
      w_[static_cast<std::size_t>(p) * nr_w + r] = c.bias_w[r];
    }
    label_ = c.labels;
    model_.param.solver_type = L1R_LR;
    model_.nr_class = c.num_classes();
    model_.nr_feature = p;
    model_.w = w_.data();
    model_.label = label_.data();
    model_.bias = 1.0;
  }
  LiblinearModel(const LiblinearModel&) = delete;
  LiblinearModel& operator=(const LiblinearModel&) = delete;

  const model* get() const { return &model_; }

 private:
  std::vector<double> w_;
  std::vector<int> label_;
  model model_{};
};

std::vector<svm_node> svm_query(const std::vector<double>& z) {
  std::vector<svm_node> x;
  for (std::size_t j = 0; j < z.size(); ++j) x.push_back(svm_node{static_cast<int>(j) + 1, z[j]});
  x.push_back(svm_node{-1, 0.0});
  return x;
}

std::vector<feature_node> linear_query(const std::vector<double>& z) {
  std::vector<feature_node> x;
  for (std::size_t j = 0; j < z.size(); ++j) {
    x.push_back(feature_node{static_cast<int>(j) + 1, z[j]});
  }
  x.push_back(feature_node{static_cast<int>(z.size()) + 1, 1.0});
  x.push_back(feature_node{-1, 0.0});
  return x;
}

// Compares decision_values and decide with libsvm on every column of Q; returns how many of the
// labels differ from the first label (so callers can check the points cover several classes).
int expect_matches_libsvm(const TransitionClassifier& c, const Eigen::MatrixXd& Q) {
  const LibsvmModel lib(c);
  DecisionScratch scratch;
  scratch.reserve(c);
  const int n_dec = num_decision_values(c);
  std::vector<double> lib_dec(static_cast<std::size_t>(n_dec));
  int varied = 0;
  int first_label = -1;
  for (Eigen::Index q = 0; q < Q.cols(); ++q) {
    const double* x = Q.col(q).data();
    const std::vector<svm_node> node = svm_query(standardised(c, x));
    const double lib_label = svm_predict_values(lib.get(), node.data(), lib_dec.data());
    EXPECT_EQ(decision_values(c, x, scratch), n_dec);
    for (int k = 0; k < n_dec; ++k) {
      EXPECT_NEAR(scratch.dec[k], lib_dec[static_cast<std::size_t>(k)], kTolerance) << "query " << q << " pair " << k;
    }
    const int label = decide(c, x, scratch);
    EXPECT_EQ(label, static_cast<int>(lib_label)) << "query " << q;
    EXPECT_EQ(label, static_cast<int>(svm_predict(lib.get(), node.data()))) << "query " << q;
    if (first_label < 0) first_label = label;
    varied += label != first_label ? 1 : 0;
  }
  return varied;
}

// As expect_matches_libsvm, against liblinear.
int expect_matches_liblinear(const TransitionClassifier& c, const Eigen::MatrixXd& Q) {
  const LiblinearModel lib(c);
  DecisionScratch scratch;
  scratch.reserve(c);
  const int n_dec = num_decision_values(c);
  std::vector<double> lib_dec(static_cast<std::size_t>(c.num_classes()));
  int varied = 0;
  int first_label = -1;
  for (Eigen::Index q = 0; q < Q.cols(); ++q) {
    const double* x = Q.col(q).data();
    const std::vector<feature_node> node = linear_query(standardised(c, x));
    const double lib_label = predict_values(lib.get(), node.data(), lib_dec.data());
    EXPECT_EQ(decision_values(c, x, scratch), n_dec);
    for (int k = 0; k < n_dec; ++k) {
      EXPECT_NEAR(scratch.dec[k], lib_dec[static_cast<std::size_t>(k)], kTolerance) << "query " << q << " row " << k;
    }
    const int label = decide(c, x, scratch);
    EXPECT_EQ(label, static_cast<int>(lib_label)) << "query " << q;
    EXPECT_EQ(label, static_cast<int>(predict(lib.get(), node.data()))) << "query " << q;
    if (first_label < 0) first_label = label;
    varied += label != first_label ? 1 : 0;
  }
  return varied;
}

// Fraction of the columns of S the classifier labels as S says.
double accuracy(const TransitionClassifier& c, const Samples& s) {
  DecisionScratch scratch;
  scratch.reserve(c);
  int hits = 0;
  for (Eigen::Index i = 0; i < s.X.cols(); ++i) {
    hits += decide(c, s.X.col(i).data(), scratch) == s.y[static_cast<std::size_t>(i)] ? 1 : 0;
  }
  return static_cast<double>(hits) / static_cast<double>(s.X.cols());
}

ClassifierConfig small_config(ClassifierType type) {
  ClassifierConfig config;
  config.type = type;
  config.max_samples_per_class = 80;
  return config;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// Overlapping blobs, so the models have many support vectors and non-trivial boundaries.
const std::vector<int> kFeatures3 = {4, 1, 3};
const std::vector<Eigen::VectorXd> kTwoCentres = {vec({0, 0, 0}), vec({1.5, 1.0, -0.5})};
const std::vector<Eigen::VectorXd> kThreeCentres = {vec({0, 0, 0}), vec({2, 0, 0}), vec({0, 2, 1})};

TEST(DecisionTest, SvmTwoClassMatchesLibsvm) {
  const Samples s = make_blobs(6, kFeatures3, kTwoCentres, {0, 1}, 120, 1.0, 11);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::svm), 5);
  ASSERT_EQ(c.kind, ClassifierKind::svm);
  ASSERT_EQ(c.num_classes(), 2);
  EXPECT_GT(c.sv.rows(), 10);
  EXPECT_GT(expect_matches_libsvm(c, make_queries(6, kFeatures3, 3.0, 400, 12)), 20);
}

TEST(DecisionTest, SvmThreeClassMatchesLibsvm) {
  // Labels appear in the order 2, 0, 1, so libsvm's class order differs from sorted order.
  const Samples s = make_blobs(6, kFeatures3, kThreeCentres, {2, 0, 1}, 100, 1.0, 21);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::svm), 6);
  ASSERT_EQ(c.kind, ClassifierKind::svm);
  ASSERT_EQ(c.num_classes(), 3);
  EXPECT_EQ(c.labels, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(num_decision_values(c), 3);
  EXPECT_GT(expect_matches_libsvm(c, make_queries(6, kFeatures3, 3.0, 400, 22)), 40);
}

TEST(DecisionTest, SvmFourClassFiveDimsMatchesLibsvm) {
  const std::vector<int> features = {0, 1, 2, 3, 4};
  const std::vector<Eigen::VectorXd> centres = {vec({0, 0, 0, 0, 0}), vec({2, 0, 0, 1, 0}), vec({0, 2, 0, 0, 1}),
                                                vec({0, 0, 2, 1, 1})};
  const Samples s = make_blobs(5, features, centres, {0, 1, 2, 3}, 60, 1.0, 31);
  const TransitionClassifier c = train_classifier(s.X, s.y, features, small_config(ClassifierType::svm), 7);
  ASSERT_EQ(c.kind, ClassifierKind::svm);
  ASSERT_EQ(c.num_classes(), 4);
  EXPECT_EQ(num_decision_values(c), 6);
  EXPECT_GT(expect_matches_libsvm(c, make_queries(5, features, 3.0, 300, 32)), 40);
}

TEST(DecisionTest, SparseLrTwoClassMatchesLiblinear) {
  const Samples s = make_blobs(6, kFeatures3, kTwoCentres, {1, 0}, 120, 1.0, 41);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::sparse_lr), 8);
  ASSERT_EQ(c.kind, ClassifierKind::sparse_lr);
  ASSERT_EQ(c.num_classes(), 2);
  EXPECT_EQ(c.w.rows(), 1);
  EXPECT_EQ(c.w.cols(), 3);
  EXPECT_EQ(num_decision_values(c), 1);
  EXPECT_GT(expect_matches_liblinear(c, make_queries(6, kFeatures3, 3.0, 400, 42)), 20);
}

TEST(DecisionTest, SparseLrThreeClassMatchesLiblinear) {
  const Samples s = make_blobs(6, kFeatures3, kThreeCentres, {0, 2, 1}, 100, 1.0, 51);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::sparse_lr), 9);
  ASSERT_EQ(c.kind, ClassifierKind::sparse_lr);
  ASSERT_EQ(c.num_classes(), 3);
  EXPECT_EQ(c.w.rows(), 3);
  EXPECT_EQ(num_decision_values(c), 3);
  EXPECT_GT(expect_matches_liblinear(c, make_queries(6, kFeatures3, 3.0, 400, 52)), 40);
}

TEST(DecisionTest, TerminalAlwaysStays) {
  TransitionClassifier c;  // default kind is terminal
  DecisionScratch scratch;
  scratch.reserve(c);
  const double x[3] = {1.0, -2.0, 3.0};
  EXPECT_EQ(decide(c, x, scratch), kStay);
  EXPECT_EQ(num_decision_values(c), 0);
  EXPECT_EQ(decision_values(c, x, scratch), 0);
}

TEST(DecisionTest, ConstantAlwaysAnswersItsClass) {
  TransitionClassifier c;
  c.kind = ClassifierKind::constant;
  c.constant_class = 2;
  c.features = {0};
  c.mean = vec({0.0});
  c.scale = vec({1.0});
  DecisionScratch scratch;
  scratch.reserve(c);
  for (double v : {-1e6, 0.0, 3.5}) {
    const double x[1] = {v};
    EXPECT_EQ(decide(c, x, scratch), 2);
  }
  EXPECT_EQ(num_decision_values(c), 0);
}

TEST(DecisionTest, TrainedConstantClassifierAnswersItsClass) {
  const Samples s = make_blobs(6, kFeatures3, {vec({0, 0, 0})}, {1}, 50, 1.0, 61);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::svm), 1);
  ASSERT_EQ(c.kind, ClassifierKind::constant);
  DecisionScratch scratch;
  scratch.reserve(c);
  EXPECT_EQ(decide(c, s.X.col(0).data(), scratch), 1);
}

// Stay + two successors, well separated: both kinds must classify fresh points correctly.
TEST(DecisionTest, SeparatesWellSeparatedBlobsOnHeldOutPoints) {
  const std::vector<int> features = {2, 0};
  const std::vector<Eigen::VectorXd> centres = {vec({0, 0}), vec({6, 0}), vec({0, 6})};
  const Samples train = make_blobs(4, features, centres, {0, 1, 2}, 150, 1.0, 71);
  const Samples held_out = make_blobs(4, features, centres, {0, 1, 2}, 200, 1.0, 72);
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr}) {
    const TransitionClassifier c = train_classifier(train.X, train.y, features, small_config(type), 3);
    EXPECT_EQ(c.num_classes(), 3);
    EXPECT_GT(accuracy(c, held_out), 0.95) << "type " << static_cast<int>(type);
    EXPECT_GT(c.cv_accuracy, 0.95);
  }
}

// One scratch serves several classifiers: reserve only grows, and evaluation never
// reallocates the buffers it was given.
TEST(DecisionTest, ScratchGrowsToLargestAndEvaluationKeepsBuffers) {
  const Samples big = make_blobs(6, kFeatures3, kThreeCentres, {0, 1, 2}, 100, 1.0, 81);
  const std::vector<int> one_feature = {5};
  const Samples small = make_blobs(6, one_feature, {vec({0}), vec({4})}, {0, 1}, 30, 1.0, 82);
  const TransitionClassifier c_big = train_classifier(big.X, big.y, kFeatures3, small_config(ClassifierType::svm), 2);
  const TransitionClassifier c_small =
      train_classifier(small.X, small.y, one_feature, small_config(ClassifierType::svm), 2);
  ASSERT_GT(c_big.sv.rows(), c_small.sv.rows());

  DecisionScratch scratch;
  scratch.reserve(c_big);
  scratch.reserve(c_small);
  EXPECT_GE(scratch.z.size(), 3);
  EXPECT_GE(scratch.kernel.size(), c_big.sv.rows());
  EXPECT_GE(scratch.dec.size(), 3);
  EXPECT_GE(scratch.votes.size(), 3);

  const double* z = scratch.z.data();
  const double* kernel = scratch.kernel.data();
  const double* dec = scratch.dec.data();
  const int* votes = scratch.votes.data();
  DecisionScratch fresh;
  fresh.reserve(c_small);
  for (Eigen::Index i = 0; i < small.X.cols(); ++i) {
    const double* x = small.X.col(i).data();
    EXPECT_EQ(decide(c_small, x, scratch), decide(c_small, x, fresh));
    decide(c_big, big.X.col(i).data(), scratch);
  }
  EXPECT_EQ(scratch.z.data(), z);
  EXPECT_EQ(scratch.kernel.data(), kernel);
  EXPECT_EQ(scratch.dec.data(), dec);
  EXPECT_EQ(scratch.votes.data(), votes);
}

// Hand-built models pin the tie rules: libsvm gives a pair with dec == 0 to class j, and a vote
// tie to the first class; liblinear gives dec == 0 to label[1] for two classes.
TEST(DecisionTest, TieBreakingFollowsTheLibraries) {
  TransitionClassifier svm;
  svm.kind = ClassifierKind::svm;
  svm.features = {0};
  svm.mean = vec({0.0});
  svm.scale = vec({1.0});
  svm.labels = {1, 0, 2};
  svm.n_sv = {0, 0, 0};
  svm.gamma = 1.0;
  svm.sv.resize(0, 1);
  svm.sv_coef.resize(2, 0);
  // No SVs: dec = -rho. Pairs (0,1), (0,2), (1,2).
  svm.rho = vec({-1.0, 1.0, -1.0});  // votes: class 0, class 2, class 1 -> tie, first wins
  DecisionScratch scratch;
  scratch.reserve(svm);
  const double x[1] = {0.0};
  EXPECT_EQ(decide(svm, x, scratch), 1);
  svm.rho = vec({0.0, 0.0, 0.0});  // every pair goes to j: votes 0, 1, 2
  EXPECT_EQ(decide(svm, x, scratch), 2);

  TransitionClassifier lr;
  lr.kind = ClassifierKind::sparse_lr;
  lr.features = {0};
  lr.mean = vec({0.0});
  lr.scale = vec({1.0});
  lr.labels = {3, 0};
  lr.w = Eigen::MatrixXd::Zero(1, 1);
  lr.bias_w = vec({0.0});
  scratch.reserve(lr);
  EXPECT_EQ(decide(lr, x, scratch), 0);
  lr.bias_w = vec({1e-3});
  EXPECT_EQ(decide(lr, x, scratch), 3);

  lr.labels = {0, 1, 2};
  lr.w = Eigen::MatrixXd::Zero(3, 1);
  lr.bias_w = vec({0.5, 0.7, 0.7});  // first maximum wins
  scratch.reserve(lr);
  EXPECT_EQ(decide(lr, x, scratch), 1);
}

// The switch margin (learn/switch_score.hpp) of a two-class classifier against its decision: its
// sign is the choice of decide() (libsvm's and liblinear's, checked above), and the score is its
// logistic. Returns how many points switch and stay, so callers can check both occur.
std::pair<int, int> expect_margin_agrees(const TransitionClassifier& c, const Eigen::MatrixXd& Q) {
  DecisionScratch scratch;
  scratch.reserve(c);
  int switching = 0, staying = 0;
  for (Eigen::Index q = 0; q < Q.cols(); ++q) {
    const double* x = Q.col(q).data();
    const double margin = switch_margin(c, x, scratch);
    const bool switches = decide(c, x, scratch) != kStay;
    EXPECT_EQ(margin > 0, switches) << "query " << q << " margin " << margin;
    const double score = switch_score(c, x, scratch);
    EXPECT_NEAR(score, 1.0 / (1.0 + std::exp(-margin)), 1e-15);
    (switches ? switching : staying)++;
  }
  return {switching, staying};
}

TEST(SwitchScoreTest, SvmTwoClassMarginSignIsTheDecision) {
  for (const std::vector<int>& labels : {std::vector<int>{0, 1}, std::vector<int>{1, 0}}) {  // stay first, second
    const Samples s = make_blobs(6, kFeatures3, kTwoCentres, labels, 120, 1.0, 61);
    const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::svm), 5);
    ASSERT_EQ(c.kind, ClassifierKind::svm);
    const auto [switching, staying] = expect_margin_agrees(c, make_queries(6, kFeatures3, 3.0, 300, 62));
    EXPECT_GT(switching, 20);
    EXPECT_GT(staying, 20);
  }
}

// For two classes the logistic of the margin is liblinear's own probability of switching.
TEST(SwitchScoreTest, SparseLrTwoClassScoreIsLiblinearsProbability) {
  for (const std::vector<int>& labels : {std::vector<int>{0, 1}, std::vector<int>{1, 0}}) {
    const Samples s = make_blobs(6, kFeatures3, kTwoCentres, labels, 120, 1.0, 71);
    const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::sparse_lr), 8);
    ASSERT_EQ(c.kind, ClassifierKind::sparse_lr);
    const Eigen::MatrixXd Q = make_queries(6, kFeatures3, 3.0, 300, 72);
    const auto [switching, staying] = expect_margin_agrees(c, Q);
    EXPECT_GT(switching, 20);
    EXPECT_GT(staying, 20);
    const LiblinearModel lib(c);
    DecisionScratch scratch;
    scratch.reserve(c);
    const int stay_row = c.labels[0] == kStay ? 0 : 1;
    for (Eigen::Index q = 0; q < Q.cols(); ++q) {
      const std::vector<feature_node> node = linear_query(standardised(c, Q.col(q).data()));
      double prob[2];
      predict_probability(lib.get(), node.data(), prob);
      EXPECT_NEAR(switch_score(c, Q.col(q).data(), scratch), 1.0 - prob[stay_row], 1e-12) << "query " << q;
    }
  }
}

// Three classes: the margin is negative exactly where staying wins every one of its pairs in
// libsvm's vote (then decide() stays; a stay by the tie-break alone has a positive margin).
TEST(SwitchScoreTest, SvmThreeClassNegativeMarginIsStayWinningEveryPair) {
  const Samples s = make_blobs(6, kFeatures3, kThreeCentres, {2, 0, 1}, 100, 1.0, 81);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::svm), 6);
  ASSERT_EQ(c.num_classes(), 3);
  const int stay = static_cast<int>(std::find(c.labels.begin(), c.labels.end(), kStay) - c.labels.begin());
  DecisionScratch scratch;
  scratch.reserve(c);
  const Eigen::MatrixXd Q = make_queries(6, kFeatures3, 3.0, 300, 82);
  int won_all = 0;
  for (Eigen::Index q = 0; q < Q.cols(); ++q) {
    const double* x = Q.col(q).data();
    const double margin = switch_margin(c, x, scratch);
    const int label = decide(c, x, scratch);  // leaves libsvm's votes in scratch.votes
    const bool stay_won_all = scratch.votes[stay] == c.num_classes() - 1;
    if (margin != 0.0) {
      EXPECT_EQ(margin < 0, stay_won_all) << "query " << q << " margin " << margin;
    }
    if (stay_won_all) {
      EXPECT_EQ(label, kStay);
    }
    won_all += stay_won_all ? 1 : 0;
  }
  EXPECT_GT(won_all, 20);
  EXPECT_LT(won_all, 280);
}

TEST(SwitchScoreTest, ProgressMarginSignIsTheDecision) {
  const Samples s = make_blobs(6, kFeatures3, kTwoCentres, {0, 1}, 120, 1.0, 91);
  const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures3, small_config(ClassifierType::progress), 9);
  ASSERT_EQ(c.kind, ClassifierKind::progress);
  DecisionScratch scratch;
  scratch.reserve(c);
  const Eigen::MatrixXd Q = make_queries(6, kFeatures3, 3.0, 300, 92);
  int switching = 0;
  for (Eigen::Index q = 0; q < Q.cols(); ++q) {
    const double* x = Q.col(q).data();
    const double margin = switch_margin(c, x, scratch);
    const bool switches = decide(c, x, scratch) != kStay;
    EXPECT_EQ(margin >= 0, switches) << "query " << q;  // progress switches once it reaches its threshold
    switching += switches ? 1 : 0;
  }
  EXPECT_GT(switching, 5);
}

TEST(SwitchScoreTest, TerminalAndConstantScores) {
  TransitionClassifier terminal;
  DecisionScratch scratch;
  scratch.reserve(terminal);
  const double x[1] = {0.5};
  EXPECT_EQ(switch_score(terminal, x, scratch), 0.0);
  TransitionClassifier constant;
  constant.kind = ClassifierKind::constant;
  constant.constant_class = 1;
  EXPECT_EQ(switch_score(constant, x, scratch), 1.0);
  constant.constant_class = kStay;
  EXPECT_EQ(switch_score(constant, x, scratch), 0.0);
}

}  // namespace
}  // namespace seqsync
