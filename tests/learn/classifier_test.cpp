// Tests of classifier training: config checks, input checks, determinism (also under concurrent
// training, where liblinear's global rand() would otherwise leak between threads), subsampling,
// standardisation, the hyper-parameter tie rule and silence on stdout.
#include "seqsync/learn/classifier.hpp"

#include <gtest/gtest.h>
#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "seqsync/data/random.hpp"

namespace seqsync {
namespace {

struct Samples {
  Eigen::MatrixXd X;
  std::vector<int> y;
};

// Gaussian blobs in the selected rows (the others are noise): class labels[c] around
// centres[c], in blocks of per_class samples.
Samples make_blobs(int P, const std::vector<int>& features, const std::vector<std::vector<double>>& centres,
                   const std::vector<int>& labels, int per_class, double sd, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = per_class * static_cast<int>(centres.size());
  Samples s;
  s.X.resize(P, n);
  for (int i = 0; i < n; ++i) {
    const int c = i / per_class;
    for (int r = 0; r < P; ++r) s.X(r, i) = normal(rng);
    for (std::size_t j = 0; j < features.size(); ++j) {
      s.X(features[j], i) = 3.0 + 2.0 * (centres[c][j] + sd * normal(rng));
    }
    s.y.push_back(labels[c]);
  }
  return s;
}

// Overlapping three-class problem (stay + two successors): the solvers must work for it.
Samples three_class(std::uint64_t seed, int per_class = 80) {
  return make_blobs(5, {0, 2, 3}, {{0, 0, 0}, {1.5, 0, 0.5}, {0, 1.5, -0.5}}, {0, 1, 2}, per_class, 1.0, seed);
}

ClassifierConfig config_for(ClassifierType type) {
  ClassifierConfig config;
  config.type = type;
  config.max_samples_per_class = 60;
  return config;
}

// Every field equal, matrices bit for bit.
void expect_identical(const TransitionClassifier& a, const TransitionClassifier& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.constant_class, b.constant_class);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.n_sv, b.n_sv);
  EXPECT_EQ(a.C, b.C);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.cv_accuracy, b.cv_accuracy);
  const auto same = [](const auto& m1, const auto& m2) {
    return m1.rows() == m2.rows() && m1.cols() == m2.cols() && (m1.array() == m2.array()).all();
  };
  EXPECT_TRUE(same(a.mean, b.mean));
  EXPECT_TRUE(same(a.scale, b.scale));
  EXPECT_TRUE(same(a.sv, b.sv));
  EXPECT_TRUE(same(a.sv_coef, b.sv_coef));
  EXPECT_TRUE(same(a.rho, b.rho));
  EXPECT_TRUE(same(a.w, b.w));
  EXPECT_TRUE(same(a.bias_w, b.bias_w));
}

const std::vector<int> kFeatures = {0, 2, 3};

// ---- check(config) ----

TEST(ClassifierConfigTest, DefaultIsValid) { EXPECT_EQ(check(ClassifierConfig{}), ""); }

TEST(ClassifierConfigTest, ReportsWhatIsWrong) {
  const auto message = [](void (*edit)(ClassifierConfig&)) {
    ClassifierConfig config;
    edit(config);
    return check(config);
  };
  EXPECT_EQ(message([](ClassifierConfig& c) { c.svm_C.clear(); }), "svm_C must not be empty");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.svm_gamma_scale.clear(); }), "svm_gamma_scale must not be empty");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.lr_C.clear(); }), "lr_C must not be empty");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.svm_C = {1.0, 0.0}; }), "svm_C values must be positive");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.svm_gamma_scale = {-1.0}; }),
            "svm_gamma_scale values must be positive");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.lr_C = {NAN}; }), "lr_C values must be positive");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.folds = 1; }), "folds must be at least 2");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.max_samples_per_class = 1; }),
            "max_samples_per_class must be at least 2");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.eps = 0.0; }), "eps must be positive");
  EXPECT_EQ(message([](ClassifierConfig& c) { c.eps = INFINITY; }), "eps must be positive");
}

// ---- input checks ----

TEST(TrainClassifierTest, RejectsBadInputs) {
  const Samples s = three_class(1, 10);
  const ClassifierConfig config = config_for(ClassifierType::svm);
  EXPECT_THROW(train_classifier(Eigen::MatrixXd(5, 0), {}, kFeatures, config, 0), std::invalid_argument);
  std::vector<int> short_y(s.y.begin(), s.y.end() - 1);
  EXPECT_THROW(train_classifier(s.X, short_y, kFeatures, config, 0), std::invalid_argument);
  EXPECT_THROW(train_classifier(s.X, s.y, {0, 5}, config, 0), std::invalid_argument);
  EXPECT_THROW(train_classifier(s.X, s.y, {}, config, 0), std::invalid_argument);
  std::vector<int> negative = s.y;
  negative[3] = -1;
  EXPECT_THROW(train_classifier(s.X, negative, kFeatures, config, 0), std::invalid_argument);
  Eigen::MatrixXd nan_X = s.X;
  nan_X(2, 4) = NAN;
  EXPECT_THROW(train_classifier(nan_X, s.y, kFeatures, config, 0), std::invalid_argument);
  ClassifierConfig bad = config;
  bad.folds = 0;
  EXPECT_THROW(train_classifier(s.X, s.y, kFeatures, bad, 0), std::invalid_argument);
}

TEST(TrainClassifierTest, EmptyInputMessageSaysSo) {
  try {
    train_classifier(Eigen::MatrixXd(3, 0), {}, {0}, ClassifierConfig{}, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no samples"), std::string::npos) << e.what();
  }
}

// ---- constant kind, subsampling, standardisation ----

TEST(TrainClassifierTest, SingleClassGivesConstant) {
  Samples s = three_class(2, 30);
  for (int& label : s.y) label = 2;
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr}) {
    const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures, config_for(type), 0);
    EXPECT_EQ(c.kind, ClassifierKind::constant);
    EXPECT_EQ(c.constant_class, 2);
    EXPECT_EQ(c.features, kFeatures);
    EXPECT_EQ(c.mean.size(), 3);
    EXPECT_EQ(c.scale.size(), 3);
    EXPECT_TRUE(c.labels.empty());
    EXPECT_EQ(c.sv.rows(), 0);
    EXPECT_EQ(c.w.rows(), 0);
  }
}

// A time ramp x_i = i in one class of 1000 samples capped at 20 keeps samples 0, 50, ..., 950:
// mean 475 and population std 50 * sqrt((20^2 - 1) / 12). A constant feature gets scale 1.
TEST(TrainClassifierTest, SubsamplesEvenlyAndStandardisesOverKeptSamples) {
  Eigen::MatrixXd X(2, 1000);
  for (int i = 0; i < 1000; ++i) {
    X(0, i) = i;
    X(1, i) = 7.0;
  }
  ClassifierConfig config;
  config.max_samples_per_class = 20;
  const TransitionClassifier c = train_classifier(X, std::vector<int>(1000, 0), {0, 1}, config, 0);
  ASSERT_EQ(c.kind, ClassifierKind::constant);
  EXPECT_DOUBLE_EQ(c.mean[0], 475.0);
  EXPECT_NEAR(c.scale[0], 50.0 * std::sqrt(399.0 / 12.0), 1e-9);
  EXPECT_DOUBLE_EQ(c.mean[1], 7.0);
  EXPECT_EQ(c.scale[1], 1.0);
}

TEST(TrainClassifierTest, SubsamplingCapsSupportVectors) {
  // Heavily overlapping classes: without the cap most of the 2000 samples would be SVs.
  const Samples s = make_blobs(3, {0, 1}, {{0, 0}, {0.5, 0}}, {0, 1}, 1000, 1.0, 3);
  ClassifierConfig config = config_for(ClassifierType::svm);
  config.max_samples_per_class = 20;
  const TransitionClassifier c = train_classifier(s.X, s.y, {0, 1}, config, 4);
  ASSERT_EQ(c.kind, ClassifierKind::svm);
  EXPECT_LE(c.sv.rows(), 40);
  EXPECT_GT(c.sv.rows(), 0);
  EXPECT_EQ(c.n_sv[0] + c.n_sv[1], c.sv.rows());
  EXPECT_EQ(c.sv_coef.rows(), 1);
  EXPECT_EQ(c.sv_coef.cols(), c.sv.rows());
  EXPECT_EQ(c.rho.size(), 1);
}

TEST(TrainClassifierTest, ConstantFeatureDoesNotBreakTraining) {
  Samples s = three_class(5, 40);
  s.X.row(2).setConstant(4.0);
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr}) {
    const TransitionClassifier c = train_classifier(s.X, s.y, kFeatures, config_for(type), 0);
    EXPECT_EQ(c.scale[1], 1.0);
    EXPECT_TRUE(c.sv.allFinite());
    EXPECT_TRUE(c.w.allFinite());
    EXPECT_EQ(c.sv.size() > 0 ? c.sv.col(1).cwiseAbs().maxCoeff() : 0.0, 0.0);
  }
}

// ---- recorded hyper-parameters and tie rule ----

TEST(TrainClassifierTest, RecordsChosenHyperParameters) {
  const Samples s = three_class(6);
  const ClassifierConfig svm_config = config_for(ClassifierType::svm);
  const TransitionClassifier svm = train_classifier(s.X, s.y, kFeatures, svm_config, 1);
  ASSERT_EQ(svm.kind, ClassifierKind::svm);
  EXPECT_NE(std::find(svm_config.svm_C.begin(), svm_config.svm_C.end(), svm.C), svm_config.svm_C.end());
  bool gamma_in_grid = false;
  for (double scale : svm_config.svm_gamma_scale) gamma_in_grid |= svm.gamma == scale / 3.0;
  EXPECT_TRUE(gamma_in_grid) << svm.gamma;
  EXPECT_GT(svm.cv_accuracy, 0.5);
  EXPECT_LE(svm.cv_accuracy, 1.0);

  const ClassifierConfig lr_config = config_for(ClassifierType::sparse_lr);
  const TransitionClassifier lr = train_classifier(s.X, s.y, kFeatures, lr_config, 1);
  ASSERT_EQ(lr.kind, ClassifierKind::sparse_lr);
  EXPECT_NE(std::find(lr_config.lr_C.begin(), lr_config.lr_C.end(), lr.C), lr_config.lr_C.end());
  EXPECT_EQ(lr.gamma, 0.0);
  EXPECT_GT(lr.cv_accuracy, 0.5);
  EXPECT_LE(lr.cv_accuracy, 1.0);
}

// Far-apart blobs: every grid point cross-validates perfectly, so the tie rule decides:
// smallest C, then smallest gamma, whatever order the grids are listed in.
TEST(TrainClassifierTest, TiesPreferSmallestCThenSmallestGamma) {
  const Samples s = make_blobs(3, {0, 1}, {{0, 0}, {12, 0}, {0, 12}}, {0, 1, 2}, 50, 1.0, 7);
  ClassifierConfig config = config_for(ClassifierType::svm);
  config.svm_C = {100.0, 1.0, 10.0};
  config.svm_gamma_scale = {3.0, 0.3, 1.0};
  config.lr_C = {10.0, 1.0};
  const TransitionClassifier svm = train_classifier(s.X, s.y, {0, 1}, config, 2);
  EXPECT_EQ(svm.cv_accuracy, 1.0);
  EXPECT_EQ(svm.C, 1.0);
  EXPECT_EQ(svm.gamma, 0.3 / 2.0);
  config.type = ClassifierType::sparse_lr;
  const TransitionClassifier lr = train_classifier(s.X, s.y, {0, 1}, config, 2);
  EXPECT_EQ(lr.cv_accuracy, 1.0);
  EXPECT_EQ(lr.C, 1.0);
}

// ---- the SVM grid search against plain libsvm ----

// The SVM row precomputes its kernels for the grid search (issue 17). Here the grid search is done
// again the plain way: libsvm's own RBF kernel, svm_predict for the held-out folds, the folds
// dealt as documented (train_classifier: per class, a seeded Fisher-Yates shuffle, dealt round
// robin across classes), C ascending then gamma ascending, strictly better replaces. C, gamma,
// the CV accuracy and the final model must be the row's bit for bit.
struct PlainSvm {
  double C = 0.0, gamma = 0.0, cv_accuracy = 0.0;
  TransitionClassifier model;
};

PlainSvm plain_libsvm_grid_search(const Eigen::MatrixXd& X, const std::vector<int>& y, const std::vector<int>& features,
                                  const ClassifierConfig& config, const Eigen::VectorXd& mean,
                                  const Eigen::VectorXd& scale, std::uint64_t seed) {
  const int n = static_cast<int>(y.size()), p = static_cast<int>(features.size());
  std::vector<svm_node> nodes(static_cast<size_t>(n) * (p + 1));
  std::vector<svm_node*> rows(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    svm_node* row = nodes.data() + static_cast<size_t>(i) * (p + 1);
    for (int j = 0; j < p; ++j) row[j] = svm_node{j + 1, (X(features[j], i) - mean[j]) / scale[j]};
    row[p] = svm_node{-1, 0.0};
    rows[static_cast<size_t>(i)] = row;
  }
  std::vector<int> classes(y);
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  std::mt19937_64 rng(derive_seed(seed, 1));
  std::vector<int> fold(static_cast<size_t>(n));
  std::uint64_t dealt = 0;
  for (int cls : classes) {
    std::vector<int> members;
    for (int i = 0; i < n; ++i)
      if (y[static_cast<size_t>(i)] == cls) members.push_back(i);
    for (size_t i = members.size(); i > 1; --i) std::swap(members[i - 1], members[rng() % i]);
    for (int i : members) fold[static_cast<size_t>(i)] = static_cast<int>(dealt++ % config.folds);
  }
  auto fit = [&](const std::vector<int>& idx, double C, double gamma, std::vector<double>& labels,
                 std::vector<svm_node*>& x) {
    labels.clear();
    x.clear();
    for (int i : idx) {
      x.push_back(rows[static_cast<size_t>(i)]);
      labels.push_back(y[static_cast<size_t>(i)]);
    }
    svm_problem prob{static_cast<int>(idx.size()), labels.data(), x.data()};
    svm_parameter param{};
    param.svm_type = C_SVC;
    param.kernel_type = RBF;
    param.gamma = gamma;
    param.cache_size = 100;
    param.eps = config.eps;
    param.C = C;
    param.shrinking = 1;
    return svm_train(&prob, &param);
  };
  std::vector<double> Cs = config.svm_C, scales = config.svm_gamma_scale;
  std::sort(Cs.begin(), Cs.end());
  std::sort(scales.begin(), scales.end());
  PlainSvm out;
  int best = -1;
  std::vector<double> labels;
  std::vector<svm_node*> x;
  for (double C : Cs) {
    for (double scale : scales) {
      const double gamma = scale / p;
      int correct = 0;
      for (int f = 0; f < config.folds; ++f) {
        std::vector<int> train, test;
        for (int i = 0; i < n; ++i) (fold[static_cast<size_t>(i)] == f ? test : train).push_back(i);
        bool one_class = true;
        for (int i : train) one_class &= y[static_cast<size_t>(i)] == y[static_cast<size_t>(train.front())];
        if (one_class) {
          for (int i : test) correct += y[static_cast<size_t>(i)] == y[static_cast<size_t>(train.front())] ? 1 : 0;
          continue;
        }
        svm_model* model = fit(train, C, gamma, labels, x);
        for (int i : test)
          correct += static_cast<int>(svm_predict(model, rows[static_cast<size_t>(i)])) == y[static_cast<size_t>(i)];
        svm_free_and_destroy_model(&model);
      }
      if (correct > best) {
        best = correct;
        out.C = C;
        out.gamma = gamma;
      }
    }
  }
  out.cv_accuracy = static_cast<double>(best) / n;
  std::vector<int> all(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<size_t>(i)] = i;
  svm_model* model = fit(all, out.C, out.gamma, labels, x);
  TransitionClassifier& c = out.model;
  c.labels.assign(model->label, model->label + model->nr_class);
  c.n_sv.assign(model->nSV, model->nSV + model->nr_class);
  const int pairs = model->nr_class * (model->nr_class - 1) / 2;
  c.rho = Eigen::Map<const Eigen::VectorXd>(model->rho, pairs);
  c.sv = Eigen::MatrixXd::Zero(model->l, p);
  c.sv_coef.resize(model->nr_class - 1, model->l);
  for (int i = 0; i < model->l; ++i) {
    for (const svm_node* node = model->SV[i]; node->index != -1; ++node) c.sv(i, node->index - 1) = node->value;
    for (int r = 0; r < model->nr_class - 1; ++r) c.sv_coef(r, i) = model->sv_coef[r][i];
  }
  svm_free_and_destroy_model(&model);
  return out;
}

TEST(TrainClassifierTest, SvmGridSearchIsPlainLibsvmBitForBit) {
  svm_set_print_string_function([](const char*) {});
  struct Case {
    Samples samples;
    std::vector<int> features;
  };
  // The last case keeps 1520 samples, more than the row precomputes kernels for: libsvm's own path.
  const std::vector<Case> cases = {
      {three_class(21, 50), kFeatures},
      {three_class(22, 90), kFeatures},
      {make_blobs(4, {0, 1, 2, 3}, {{0, 0, 0, 0}, {0.8, 0.3, 0, 0}}, {0, 3}, 70, 1.0, 23), {0, 1, 2, 3}},
      {make_blobs(6, {1, 4}, {{0, 0}, {1, 1}, {1, -1}, {-1, 0}}, {0, 1, 2, 4}, 40, 0.8, 24), {1, 3, 4}},
      {make_blobs(3, {0, 1}, {{0, 0}, {4, 0}}, {0, 1}, 760, 1.0, 25), {0, 1}}};
  for (size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE("case " + std::to_string(k));
    const Samples& s = cases[k].samples;
    ClassifierConfig config;
    config.type = ClassifierType::svm;
    config.max_samples_per_class = 1000;
    const TransitionClassifier c = train_classifier(s.X, s.y, cases[k].features, config, 5 + k);
    ASSERT_EQ(c.kind, ClassifierKind::svm);
    const PlainSvm plain = plain_libsvm_grid_search(s.X, s.y, cases[k].features, config, c.mean, c.scale, 5 + k);
    EXPECT_EQ(c.C, plain.C);
    EXPECT_EQ(c.gamma, plain.gamma);
    EXPECT_EQ(c.cv_accuracy, plain.cv_accuracy);
    EXPECT_EQ(c.labels, plain.model.labels);
    EXPECT_EQ(c.n_sv, plain.model.n_sv);
    EXPECT_TRUE(c.sv.rows() == plain.model.sv.rows() && (c.sv.array() == plain.model.sv.array()).all());
    EXPECT_TRUE(c.sv_coef.rows() == plain.model.sv_coef.rows() && c.sv_coef.cols() == plain.model.sv_coef.cols() &&
                (c.sv_coef.array() == plain.model.sv_coef.array()).all());
    EXPECT_TRUE((c.rho.array() == plain.model.rho.array()).all());
  }
}

// ---- determinism ----

TEST(TrainClassifierTest, SameInputsAndSeedGiveIdenticalResults) {
  const Samples s = three_class(8);
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr}) {
    const TransitionClassifier a = train_classifier(s.X, s.y, kFeatures, config_for(type), 42);
    const TransitionClassifier b = train_classifier(s.X, s.y, kFeatures, config_for(type), 42);
    expect_identical(a, b);
  }
}

// Threads training different and identical problems at once each get exactly the
// single-threaded result.
TEST(TrainClassifierTest, ConcurrentTrainingMatchesSingleThreaded) {
  struct Job {
    Samples samples;
    ClassifierType type;
    std::uint64_t seed;
  };
  const std::vector<Job> jobs = {{three_class(9), ClassifierType::sparse_lr, 1},
                                 {three_class(10), ClassifierType::sparse_lr, 2},
                                 {three_class(9), ClassifierType::sparse_lr, 1},
                                 {three_class(11), ClassifierType::svm, 3}};
  std::vector<TransitionClassifier> expected;
  for (const Job& job : jobs) {
    expected.push_back(train_classifier(job.samples.X, job.samples.y, kFeatures, config_for(job.type), job.seed));
  }
  constexpr int kRepeats = 3;
  std::vector<std::vector<TransitionClassifier>> results(jobs.size());
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < jobs.size(); ++t) {
    threads.emplace_back([&, t] {
      const Job& job = jobs[t];
      for (int r = 0; r < kRepeats; ++r) {
        results[t].push_back(train_classifier(job.samples.X, job.samples.y, kFeatures, config_for(job.type), job.seed));
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t t = 0; t < jobs.size(); ++t) {
    ASSERT_EQ(results[t].size(), static_cast<std::size_t>(kRepeats));
    for (const TransitionClassifier& result : results[t]) {
      SCOPED_TRACE("job " + std::to_string(t));
      expect_identical(result, expected[t]);
    }
  }
  expect_identical(expected[0], expected[2]);
}

// ---- silence ----

// The set's scaling is fitted over the demonstrations in place (fit_feature_scaling over blocks):
// bit for bit what Eigen's row reductions give on the demonstrations copied into one matrix, for
// blocks of any sizes (empty ones too), and close to a long-double two-pass computation.
TEST(FitFeatureScalingTest, OverBlocksEqualsOneConcatenatedMatrixBitForBit) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> value(3.0, 7.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Index P = 1 + static_cast<Eigen::Index>(rng() % 12);
    std::vector<Eigen::MatrixXd> blocks;
    Eigen::Index n = 0;
    for (int b = 0; b < 1 + static_cast<int>(rng() % 6); ++b) {
      const Eigen::Index cols = static_cast<Eigen::Index>(rng() % 300);  // 0 sometimes
      Eigen::MatrixXd B(P, cols);
      for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = value(rng) * (i % 5 == 0 ? 1e6 : 1.0);
      if (trial == 3 && cols > 0) B.row(0).setConstant(2.5);  // a constant feature: scale 1
      blocks.push_back(B);
      n += cols;
    }
    Eigen::MatrixXd all(P, n);
    Eigen::Index col = 0;
    std::vector<const Eigen::MatrixXd*> pointers;
    for (const auto& B : blocks) {
      all.middleCols(col, B.cols()) = B;
      col += B.cols();
      pointers.push_back(&B);
    }
    const FeatureScaling got = fit_feature_scaling(pointers, P);
    for (Eigen::Index f = 0; f < P; ++f) {
      if (n == 0) {
        EXPECT_EQ(got.mean[f], 0.0);
        EXPECT_EQ(got.scale[f], 1.0);
        continue;
      }
      const double mu = all.row(f).mean();
      const double sd = std::sqrt((all.row(f).array() - mu).square().sum() / static_cast<double>(n));
      EXPECT_EQ(got.mean[f], mu) << "trial " << trial << " feature " << f;
      EXPECT_EQ(got.scale[f], sd < 1e-12 ? 1.0 : sd) << "trial " << trial << " feature " << f;
      long double m = 0.0L, v = 0.0L;
      for (Eigen::Index i = 0; i < n; ++i) m += all(f, i);
      m /= n;
      for (Eigen::Index i = 0; i < n; ++i) v += (all(f, i) - m) * (all(f, i) - m);
      EXPECT_NEAR(got.mean[f], static_cast<double>(m), 1e-9 * (1.0 + std::abs(static_cast<double>(m))));
      if (sd >= 1e-12) {
        EXPECT_NEAR(got.scale[f], std::sqrt(static_cast<double>(v / n)), 1e-9 * got.scale[f]);
      }
    }
    EXPECT_EQ(fit_feature_scaling(all).mean, got.mean);
    EXPECT_EQ(fit_feature_scaling(all).scale, got.scale);
  }
  const Eigen::MatrixXd three = Eigen::MatrixXd::Ones(3, 4), two = Eigen::MatrixXd::Ones(2, 4);
  EXPECT_THROW(fit_feature_scaling({&three, &two}, 3), std::invalid_argument);
}

TEST(TrainClassifierTest, PrintsNothingToStdout) {
  const Samples s = three_class(12, 40);
  testing::internal::CaptureStdout();
  train_classifier(s.X, s.y, kFeatures, config_for(ClassifierType::svm), 0);
  train_classifier(s.X, s.y, kFeatures, config_for(ClassifierType::sparse_lr), 0);
  silence_libraries();  // idempotent
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

}  // namespace
}  // namespace seqsync
