// The svm row: RBF C-SVC trained with libsvm (one-vs-one), grid search over (C, gamma) by
// seeded cross-validation, evaluated by seqsync's allocation-free copy of svm_predict_values.
//
// The grid search trains 3 folds x |C| x |gamma| SVMs on subsets of the same samples, and libsvm
// computes their RBF kernel afresh in every one (most of the learner's time). So for each gamma
// the kernel of every pair of kept samples is computed once, exactly as libsvm computes it, and
// handed to libsvm as a precomputed kernel; the cross-validation predictions read the kernel as
// svm_predict computes it, also precomputed. The solver sees the very same numbers, so the models
// (and the model file) are bit for bit those of the RBF kernel
// (TrainClassifierTest.SvmGridSearchIsPlainLibsvmBitForBit checks it against plain libsvm). That
// holds as long as neither this file nor libsvm is built to fuse multiply-adds (no -mfma/-march).
#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cross_validation.hpp"
#include "seqsync/data/page_buffer.hpp"

namespace seqsync {
namespace {

using namespace classifier_detail;

constexpr double kSvmCacheMb = 100.0;

struct SvmModelDeleter {
  void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
};
using SvmModelPtr = std::unique_ptr<svm_model, SvmModelDeleter>;

// The kept samples as libsvm rows: every one of the p features (zeros too, so the support
// vectors read back densely), indices 1..p, terminated by index -1.
struct SvmRows {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;

  explicit SvmRows(const TrainingSet& set) {
    const int p = set.p;
    nodes.resize(static_cast<std::size_t>(set.size()) * (p + 1));
    rows.resize(set.size());
    for (int i = 0; i < set.size(); ++i) {
      svm_node* row = nodes.data() + static_cast<std::size_t>(i) * (p + 1);
      for (int j = 0; j < p; ++j) row[j] = svm_node{j + 1, set.row(i)[j]};
      row[p] = svm_node{-1, 0.0};
      rows[i] = row;
    }
  }
};

// The most kept samples for which the kernels are precomputed: 24 bytes per pair of samples
// (54 MB at 1500); beyond it (more than 5 classes of 300 samples) libsvm computes them itself.
constexpr int kMaxPrecomputedSamples = 1500;

// The RBF kernels of the kept samples, as libsvm computes them, for the grid search:
//   training (Kernel::kernel_rbf): exp(-gamma * (|x_i|^2 + |x_j|^2 - 2 x_i . x_j)) for every pair,
//     as the rows of libsvm's PRECOMPUTED kernel: row i is {0, i + 1}, then {j + 1, K(i, j)} for
//     every j; set_gamma fills them for one gamma (the fits of all C and folds then share them);
//   prediction (Kernel::k_function): exp(-gamma * sum_f (x_if - x_jf)^2), the exp taken only for
//     the pairs a prediction needs.
// What does not depend on gamma (the bracket of the first, the sum of the second) is computed once.
// Every sum adds its terms in feature order and each product or difference is rounded alone, as
// libsvm's loops over a row's nodes do (every feature is a node, zeros included), so each value is
// bit for bit libsvm's; the sums of one sample against all others run side by side over the
// features (a transposed copy of the samples), which vectorises without changing any one sum's
// order. Both kernels are symmetric in i and j (the same terms in the same order).
// The three tables (about 9 MB at 600 samples) live in one PageBuffer: filled once per
// classifier, they would otherwise cost more in page faults than in arithmetic.
struct PrecomputedKernel {
  const int m;
  const std::size_t stride;  // nodes per row, m + 2
  PageBuffer memory;
  svm_node* nodes;
  std::vector<svm_node*> rows;
  // The lower triangles (j <= i, at i (i + 1) / 2 + j) of what does not depend on gamma:
  double* bracket;   // |x_i|^2 + |x_j|^2 - 2 x_i . x_j, as kernel_rbf computes it
  double* distance;  // sum_f (x_if - x_jf)^2, as k_function computes it

  static std::size_t at(int i, int j) {  // j <= i
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(i + 1) / 2 + static_cast<std::size_t>(j);
  }

  explicit PrecomputedKernel(const TrainingSet& set)
      : m(set.size()),
        stride(static_cast<std::size_t>(m) + 2),
        memory(static_cast<std::size_t>(m) * stride * sizeof(svm_node) + 2 * at(m, 0) * sizeof(double)),
        nodes(static_cast<svm_node*>(memory.data())),
        rows(static_cast<std::size_t>(m)),
        bracket(reinterpret_cast<double*>(nodes + static_cast<std::size_t>(m) * stride)),
        distance(bracket + at(m, 0)) {
    const int p = set.p;
    const auto M = static_cast<std::size_t>(m);
    std::vector<double> features(static_cast<std::size_t>(p) * M);  // p x m: feature f of sample j at f * m + j
    std::vector<double> square(M, 0.0);
    for (int j = 0; j < m; ++j) {
      const double* x = set.row(j);
      for (int f = 0; f < p; ++f) {
        features[static_cast<std::size_t>(f) * M + j] = x[f];
        square[static_cast<std::size_t>(j)] += x[f] * x[f];
      }
    }
    std::vector<double> dot(M), dist(M);
    for (int i = 0; i < m; ++i) {
      svm_node* row = nodes + static_cast<std::size_t>(i) * stride;
      rows[static_cast<std::size_t>(i)] = row;
      row[0] = svm_node{0, static_cast<double>(i + 1)};
      for (int j = 0; j < m; ++j) row[j + 1] = svm_node{j + 1, 0.0};
      row[m + 1] = svm_node{-1, 0.0};
      const double* xi = set.row(i);
      const int n = i + 1;  // j <= i; the rest by symmetry
      std::fill(dot.begin(), dot.begin() + n, 0.0);
      std::fill(dist.begin(), dist.begin() + n, 0.0);
      for (int f = 0; f < p; ++f) {
        const double a = xi[f];
        const double* column = features.data() + static_cast<std::size_t>(f) * M;
        for (int j = 0; j < n; ++j) {
          dot[static_cast<std::size_t>(j)] += a * column[j];
          const double d = a - column[j];
          dist[static_cast<std::size_t>(j)] += d * d;
        }
      }
      double* const b = bracket + at(i, 0);
      double* const q = distance + at(i, 0);
      for (int j = 0; j < n; ++j) {
        b[j] = square[static_cast<std::size_t>(i)] + square[static_cast<std::size_t>(j)] - 2 * dot[j];
        q[j] = dist[j];
      }
    }
  }

  // The training kernel's rows for `gamma`: each value of the lower triangle computed once and
  // written to both places, tile by tile, so the rows written across stay in the cache.
  void set_gamma(double gamma) {
    constexpr int kTile = 32;
    for (int i0 = 0; i0 < m; i0 += kTile) {
      const int i1 = std::min(i0 + kTile, m);
      for (int j0 = 0; j0 <= i0; j0 += kTile) {
        for (int i = i0; i < i1; ++i) {
          const double* const b = bracket + at(i, 0);
          svm_node* const row = rows[static_cast<std::size_t>(i)] + 1;
          const int j1 = std::min(j0 + kTile, i + 1);
          for (int j = j0; j < j1; ++j) {
            const double k = std::exp(-gamma * b[j]);
            row[j].value = k;
            rows[static_cast<std::size_t>(j)][i + 1].value = k;
          }
        }
      }
    }
  }

  double predict(int i, int j, double gamma) const { return std::exp(-gamma * distance[i >= j ? at(i, j) : at(j, i)]); }
};

svm_parameter svm_params(double C, double gamma, double eps, int kernel_type) {
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = kernel_type;
  param.degree = 3;
  param.gamma = gamma;
  param.coef0 = 0.0;
  param.cache_size = kSvmCacheMb;
  param.eps = eps;
  param.C = C;
  param.nr_weight = 0;
  param.weight_label = nullptr;
  param.weight = nullptr;
  param.nu = 0.5;
  param.p = 0.1;
  param.shrinking = 1;
  param.probability = 0;
  return param;
}

// Trains a C-SVC on the samples `idx` of `rows` (libsvm rows of the kept samples: features for
// RBF, kernel values for PRECOMPUTED). The model's SV rows point into `rows`, which must outlive
// it. svm_train draws no random numbers with probability off, so no lock is needed.
SvmModelPtr fit_svm(const std::vector<svm_node*>& rows, int kernel_type, const std::vector<int>& y,
                    const std::vector<int>& idx, double C, double gamma, double eps) {
  std::vector<svm_node*> x;
  std::vector<double> labels;
  x.reserve(idx.size());
  labels.reserve(idx.size());
  for (int i : idx) {
    x.push_back(rows[i]);
    labels.push_back(static_cast<double>(y[i]));
  }
  svm_problem prob{static_cast<int>(idx.size()), labels.data(), x.data()};
  svm_parameter param = svm_params(C, gamma, eps, kernel_type);
  if (const char* error = svm_check_parameter(&prob, &param)) {
    svm_destroy_param(&param);
    throw std::runtime_error(std::string("libsvm rejected the parameters: ") + error);
  }
  SvmModelPtr model(svm_train(&prob, &param));
  svm_destroy_param(&param);
  if (!model) throw std::runtime_error("libsvm: svm_train returned no model");
  return model;
}

// Copies a trained libsvm model into the classifier (dense SVs, sv_coef, rho, labels, nSV). The SVs
// of a PRECOMPUTED model are kernel rows: their features are those of the sample they name.
void copy_svm_model(const svm_model& model, const TrainingSet& set, TransitionClassifier& c) {
  const int p = set.p;
  const int nr_class = model.nr_class;
  const int l = model.l;
  c.labels.assign(model.label, model.label + nr_class);
  c.n_sv.assign(model.nSV, model.nSV + nr_class);
  const int pairs = nr_class * (nr_class - 1) / 2;
  c.rho.resize(pairs);
  for (int k = 0; k < pairs; ++k) c.rho[k] = model.rho[k];
  c.sv = Eigen::MatrixXd::Zero(l, p);
  for (int i = 0; i < l; ++i) {
    if (model.param.kernel_type == PRECOMPUTED) {
      const double* x = set.row(static_cast<int>(model.SV[i][0].value) - 1);
      for (int j = 0; j < p; ++j) c.sv(i, j) = x[j];
      continue;
    }
    for (const svm_node* node = model.SV[i]; node->index != -1; ++node) {
      c.sv(i, node->index - 1) = node->value;
    }
  }
  c.sv_coef.resize(nr_class - 1, l);
  for (int r = 0; r < nr_class - 1; ++r) {
    for (int i = 0; i < l; ++i) c.sv_coef(r, i) = model.sv_coef[r][i];
  }
}

// libsvm's one-vs-one decision values (svm_predict_values) from the kernel values of the SVs,
// grouped by class (n_sv[i] of class i): for each class pair (i < j, row-major) the class-i SVs
// weighted by coef(j - 1, k) plus the class-j SVs weighted by coef(i, k), minus rho.
template <class Counts, class Coef>
void one_vs_one(int nr_class, const Counts& n_sv, const Coef& coef, const double* rho, const double* kernel,
                double* dec) noexcept {
  int pair = 0;
  int start_i = 0;
  for (int i = 0; i < nr_class; ++i) {
    int start_j = start_i + n_sv[i];
    for (int j = i + 1; j < nr_class; ++j) {
      double sum = 0.0;
      for (int k = 0; k < n_sv[i]; ++k) sum += coef(j - 1, start_i + k) * kernel[start_i + k];
      for (int k = 0; k < n_sv[j]; ++k) sum += coef(i, start_j + k) * kernel[start_j + k];
      sum -= rho[pair];
      dec[pair++] = sum;
      start_j += n_sv[j];
    }
    start_i += n_sv[i];
  }
}

// libsvm's vote: once per pair (dec > 0 -> class i, else class j); the index of the first class
// with most votes.
template <class Votes>
int vote(int nr_class, const double* dec, Votes& votes) noexcept {
  for (int i = 0; i < nr_class; ++i) votes[i] = 0;
  int pair = 0;
  for (int i = 0; i < nr_class; ++i) {
    for (int j = i + 1; j < nr_class; ++j) ++votes[dec[pair++] > 0 ? i : j];
  }
  return first_argmax(votes, nr_class);
}

// svm_predict of a model trained on `kernel`'s rows, for kept sample `i`: the same label from the
// same kernel values (svm_predict's own). kvalue, dec and votes are scratch.
int predict_precomputed(const svm_model& model, const PrecomputedKernel& kernel, double gamma, int i,
                        std::vector<double>& kvalue, std::vector<double>& dec, std::vector<int>& votes) {
  const int l = model.l;
  const int nr_class = model.nr_class;
  kvalue.resize(static_cast<std::size_t>(l));
  dec.resize(static_cast<std::size_t>(nr_class * (nr_class - 1) / 2));
  votes.resize(static_cast<std::size_t>(nr_class));
  for (int k = 0; k < l; ++k)
    kvalue[static_cast<std::size_t>(k)] = kernel.predict(i, static_cast<int>(model.SV[k][0].value) - 1, gamma);
  one_vs_one(
      nr_class, model.nSV, [&](int r, int k) { return model.sv_coef[r][k]; }, model.rho, kvalue.data(), dec.data());
  return model.label[vote(nr_class, dec.data(), votes)];
}

// Grid search over (C, gamma) by cross-validation, then the final model on all kept samples.
// Grid order: C ascending (outer), gamma scale ascending (inner), whatever order the config
// lists them in; a point replaces the best only with strictly more correct CV predictions, so a
// tie keeps the smaller C, then the smaller gamma (the smoother model).
void train(const TrainingSet& set, const std::vector<int>& fold, const ClassifierConfig& config, std::uint64_t,
           TransitionClassifier& c) {
  const std::vector<double> Cs = sorted_copy(config.svm_C);
  const std::vector<double> scales = sorted_copy(config.svm_gamma_scale);
  // correct[a][b]: correct CV predictions at Cs[a], scales[b].
  std::vector<std::vector<int>> correct(Cs.size(), std::vector<int>(scales.size(), 0));
  const bool precompute = set.size() <= kMaxPrecomputedSamples;
  std::optional<SvmRows> rbf_rows;
  std::optional<PrecomputedKernel> kernel;
  if (precompute)
    kernel.emplace(set);
  else
    rbf_rows.emplace(set);
  const std::vector<svm_node*>& rows = precompute ? kernel->rows : rbf_rows->rows;
  const int kernel_type = precompute ? PRECOMPUTED : RBF;
  std::vector<double> kvalue, dec;
  std::vector<int> votes;
  for (size_t b = 0; b < scales.size(); ++b) {
    const double gamma = scales[b] / set.p;
    if (precompute) kernel->set_gamma(gamma);
    for (size_t a = 0; a < Cs.size(); ++a) {
      correct[a][b] = count_cv_correct(
          set, fold, config.folds, [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int) {
            const SvmModelPtr model = fit_svm(rows, kernel_type, set.y, train_idx, Cs[a], gamma, config.eps);
            int hits = 0;
            for (int i : test_idx) {
              const int predicted = precompute ? predict_precomputed(*model, *kernel, gamma, i, kvalue, dec, votes)
                                               : static_cast<int>(svm_predict(model.get(), rows[i]));
              hits += predicted == set.y[i] ? 1 : 0;
            }
            return hits;
          });
    }
  }
  int best_correct = -1;
  double best_C = Cs.front();
  double best_gamma = scales.front() / set.p;
  for (size_t a = 0; a < Cs.size(); ++a) {
    for (size_t b = 0; b < scales.size(); ++b) {
      if (correct[a][b] > best_correct) {
        best_correct = correct[a][b];
        best_C = Cs[a];
        best_gamma = scales[b] / set.p;
      }
    }
  }
  if (precompute && best_gamma != scales.back() / set.p) kernel->set_gamma(best_gamma);
  const SvmModelPtr model = fit_svm(rows, kernel_type, set.y, all_indices(set.size()), best_C, best_gamma, config.eps);
  c.kind = ClassifierKind::svm;
  c.C = best_C;
  c.gamma = best_gamma;
  c.cv_accuracy = static_cast<double>(best_correct) / set.size();
  copy_svm_model(*model, set, c);
}

// ---- decision ----

int num_values(const TransitionClassifier& c) noexcept {
  const int nr_class = c.num_classes();
  return nr_class * (nr_class - 1) / 2;
}

Eigen::Index work_size(const TransitionClassifier& c) noexcept { return c.sv.rows(); }

// libsvm's one-vs-one decision values: RBF kernel against every SV, then for each class pair
// (i < j, row-major) the class-i SVs weighted by sv_coef row j-1 plus the class-j SVs weighted
// by sv_coef row i, minus rho.
// The squared distances are accumulated feature by feature over all SVs at once: sv is column
// major, so the inner loop runs over contiguous memory and vectorises, while each SV's sum still
// adds its terms in libsvm's order (feature 0 first), so the values stay bit for bit.
void values(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const Eigen::Index l = c.sv.rows();
  const Eigen::Index p = c.sv.cols();
  double* const dist = s.kernel.data();
  for (Eigen::Index i = 0; i < l; ++i) dist[i] = 0.0;
  for (Eigen::Index j = 0; j < p; ++j) {
    const double zj = s.z[j];
    const double* const column = c.sv.col(j).data();
    for (Eigen::Index i = 0; i < l; ++i) {
      const double d = zj - column[i];
      dist[i] += d * d;
    }
  }
  for (Eigen::Index i = 0; i < l; ++i) dist[i] = std::exp(-c.gamma * dist[i]);
  one_vs_one(
      c.num_classes(), c.n_sv, [&](int r, int k) { return c.sv_coef(r, k); }, c.rho.data(), s.kernel.data(),
      s.dec.data());
}

// libsvm's vote, the first class with most votes.
int choose(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  return c.labels[static_cast<std::size_t>(vote(c.num_classes(), s.dec.data(), s.votes))];
}

// The one-vs-one values between staying and each successor class, oriented towards the
// successor (libsvm's pair (i < j) votes for class i when its value is > 0): the largest. With two
// classes the sign is the vote (a value of exactly 0 votes for the second class). Without a stay
// class the classifier always switches: +infinity.
double switch_margin(const TransitionClassifier& c, const DecisionScratch& s) noexcept {
  const int nr_class = c.num_classes();
  int stay = -1;
  for (int i = 0; i < nr_class; ++i)
    if (c.labels[static_cast<std::size_t>(i)] == kStay) stay = i;
  if (stay < 0) return std::numeric_limits<double>::infinity();
  double best = -std::numeric_limits<double>::infinity();
  int pair = 0;
  for (int i = 0; i < nr_class; ++i) {
    for (int j = i + 1; j < nr_class; ++j, ++pair) {
      if (i == stay) best = std::max(best, -s.dec[pair]);
      if (j == stay) best = std::max(best, s.dec[pair]);
    }
  }
  return best;
}

// ---- model file ----

void write(const TransitionClassifier& c, nlohmann::json& j) {
  j["gamma"] = c.gamma;
  j["n_sv"] = c.n_sv;
  j["rho"] = vector_json(c.rho);
  j["sv"] = matrix_json(c.sv);
  j["sv_coef"] = matrix_json(c.sv_coef);
}

void read(const JsonField& j, TransitionClassifier& c) {
  const long long p = static_cast<long long>(c.features.size());
  const long long k = c.num_classes();
  const JsonField gamma = j["gamma"];
  c.gamma = read_number(gamma);
  if (!(c.gamma > 0.0)) gamma.fail("must be positive");
  const JsonField n_sv = j["n_sv"];
  c.n_sv = read_ints(n_sv, 0, 100000000);
  if (static_cast<long long>(c.n_sv.size()) != k) n_sv.fail("expected one count per class");
  long long l = 0;
  for (int n : c.n_sv) l += n;
  c.rho = read_vector(j["rho"], k * (k - 1) / 2);
  c.sv = read_matrix(j["sv"], l, p);
  c.sv_coef = read_matrix(j["sv_coef"], k - 1, l);
}

}  // namespace

const ClassifierRow& classifier_row_svm() {
  static const ClassifierRow row{ClassifierType::svm,
                                 "svm",
                                 "RBF SVM, libsvm",
                                 &train,
                                 &num_values,
                                 &work_size,
                                 &values,
                                 &choose,
                                 &switch_margin,
                                 {"gamma", "n_sv", "rho", "sv", "sv_coef"},
                                 &write,
                                 &read};
  return row;
}

}  // namespace seqsync
