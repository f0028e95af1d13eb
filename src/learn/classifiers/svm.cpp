// The svm row: RBF C-SVC trained with libsvm (one-vs-one), grid search over (C, gamma) by
// seeded cross-validation, evaluated by seqsync's allocation-free copy of svm_predict_values.
#include <libsvm/svm.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cross_validation.hpp"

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

svm_parameter svm_params(double C, double gamma, double eps) {
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = RBF;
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

// Trains a C-SVC on the samples `idx`. The model's SV rows point into `rows`, which must outlive
// it. svm_train draws no random numbers with probability off, so no lock is needed.
SvmModelPtr fit_svm(const SvmRows& rows, const std::vector<int>& y, const std::vector<int>& idx, double C, double gamma,
                    double eps) {
  std::vector<svm_node*> x;
  std::vector<double> labels;
  x.reserve(idx.size());
  labels.reserve(idx.size());
  for (int i : idx) {
    x.push_back(rows.rows[i]);
    labels.push_back(static_cast<double>(y[i]));
  }
  svm_problem prob{static_cast<int>(idx.size()), labels.data(), x.data()};
  svm_parameter param = svm_params(C, gamma, eps);
  if (const char* error = svm_check_parameter(&prob, &param)) {
    svm_destroy_param(&param);
    throw std::runtime_error(std::string("libsvm rejected the parameters: ") + error);
  }
  SvmModelPtr model(svm_train(&prob, &param));
  svm_destroy_param(&param);
  if (!model) throw std::runtime_error("libsvm: svm_train returned no model");
  return model;
}

// Copies a trained libsvm model into the classifier (dense SVs, sv_coef, rho, labels, nSV).
void copy_svm_model(const svm_model& model, int p, TransitionClassifier& c) {
  const int nr_class = model.nr_class;
  const int l = model.l;
  c.labels.assign(model.label, model.label + nr_class);
  c.n_sv.assign(model.nSV, model.nSV + nr_class);
  const int pairs = nr_class * (nr_class - 1) / 2;
  c.rho.resize(pairs);
  for (int k = 0; k < pairs; ++k) c.rho[k] = model.rho[k];
  c.sv = Eigen::MatrixXd::Zero(l, p);
  for (int i = 0; i < l; ++i) {
    for (const svm_node* node = model.SV[i]; node->index != -1; ++node) {
      c.sv(i, node->index - 1) = node->value;
    }
  }
  c.sv_coef.resize(nr_class - 1, l);
  for (int r = 0; r < nr_class - 1; ++r) {
    for (int i = 0; i < l; ++i) c.sv_coef(r, i) = model.sv_coef[r][i];
  }
}

// Grid search over (C, gamma) by cross-validation, then the final model on all kept samples.
// Grid order: C ascending (outer), gamma scale ascending (inner), whatever order the config
// lists them in; a point replaces the best only with strictly more correct CV predictions, so a
// tie keeps the smaller C, then the smaller gamma (the smoother model).
void train(const TrainingSet& set, const std::vector<int>& fold, const ClassifierConfig& config, std::uint64_t,
           TransitionClassifier& c) {
  const SvmRows rows(set);
  const std::vector<double> Cs = sorted_copy(config.svm_C);
  const std::vector<double> scales = sorted_copy(config.svm_gamma_scale);
  int best_correct = -1;
  double best_C = Cs.front();
  double best_gamma = scales.front() / set.p;
  for (double C : Cs) {
    for (double scale : scales) {
      const double gamma = scale / set.p;
      const int correct = count_cv_correct(
          set, fold, config.folds, [&](const std::vector<int>& train_idx, const std::vector<int>& test_idx, int) {
            const SvmModelPtr model = fit_svm(rows, set.y, train_idx, C, gamma, config.eps);
            int hits = 0;
            for (int i : test_idx) {
              const double predicted = svm_predict(model.get(), rows.rows[i]);
              hits += static_cast<int>(predicted) == set.y[i] ? 1 : 0;
            }
            return hits;
          });
      if (correct > best_correct) {
        best_correct = correct;
        best_C = C;
        best_gamma = gamma;
      }
    }
  }
  const SvmModelPtr model = fit_svm(rows, set.y, all_indices(set.size()), best_C, best_gamma, config.eps);
  c.kind = ClassifierKind::svm;
  c.C = best_C;
  c.gamma = best_gamma;
  c.cv_accuracy = static_cast<double>(best_correct) / set.size();
  copy_svm_model(*model, set.p, c);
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
  const int nr_class = c.num_classes();
  int pair = 0;
  int start_i = 0;
  for (int i = 0; i < nr_class; ++i) {
    int start_j = start_i + c.n_sv[i];
    for (int j = i + 1; j < nr_class; ++j) {
      double sum = 0.0;
      for (int k = 0; k < c.n_sv[i]; ++k) sum += c.sv_coef(j - 1, start_i + k) * s.kernel[start_i + k];
      for (int k = 0; k < c.n_sv[j]; ++k) sum += c.sv_coef(i, start_j + k) * s.kernel[start_j + k];
      sum -= c.rho[pair];
      s.dec[pair++] = sum;
      start_j += c.n_sv[j];
    }
    start_i += c.n_sv[i];
  }
}

// libsvm's vote: once per pair (dec > 0 -> class i, else class j), the first class with most votes.
int choose(const TransitionClassifier& c, DecisionScratch& s) noexcept {
  const int nr_class = c.num_classes();
  for (int i = 0; i < nr_class; ++i) s.votes[i] = 0;
  int pair = 0;
  for (int i = 0; i < nr_class; ++i) {
    for (int j = i + 1; j < nr_class; ++j) ++s.votes[s.dec[pair++] > 0 ? i : j];
  }
  return c.labels[static_cast<std::size_t>(first_argmax(s.votes, nr_class))];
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
                                 {"gamma", "n_sv", "rho", "sv", "sv_coef"},
                                 &write,
                                 &read};
  return row;
}

}  // namespace seqsync
