// Model-file field helpers shared by the classifier rows. The messages are those the model-file
// reader has always given ("expected 3 values, found 4"), now prefixed by the field's path.
#include <cmath>
#include <string>

#include "cross_validation.hpp"

namespace seqsync::classifier_detail {

double read_number(const JsonField& f) {
  if (!f.value().is_number()) f.fail("expected a number");
  const double v = f.value().get<double>();
  if (!std::isfinite(v)) f.fail("expected a finite number");
  return v;
}

namespace {
void require_array(const JsonField& f) {
  if (!f.value().is_array()) f.fail("expected an array");
}
}  // namespace

Eigen::VectorXd read_vector(const JsonField& f, long long n) {
  require_array(f);
  if (n >= 0 && static_cast<long long>(f.value().size()) != n)
    f.fail("expected " + std::to_string(n) + " values, found " + std::to_string(f.value().size()));
  const std::vector<JsonField> items = f.items();
  Eigen::VectorXd v(static_cast<Eigen::Index>(items.size()));
  for (size_t i = 0; i < items.size(); ++i) v[static_cast<Eigen::Index>(i)] = read_number(items[i]);
  return v;
}

Eigen::MatrixXd read_matrix(const JsonField& f, long long rows, long long cols) {
  require_array(f);
  if (static_cast<long long>(f.value().size()) != rows)
    f.fail("expected " + std::to_string(rows) + " rows, found " + std::to_string(f.value().size()));
  const std::vector<JsonField> items = f.items();
  Eigen::MatrixXd m(rows, cols);
  for (long long r = 0; r < rows; ++r) m.row(r) = read_vector(items[static_cast<size_t>(r)], cols).transpose();
  return m;
}

int read_int(const JsonField& f, long long lo, long long hi) {
  const nlohmann::json& j = f.value();
  if (!j.is_number_integer() && !j.is_number_unsigned()) f.fail("expected an integer");
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    f.fail("out of range");
  const long long v = j.get<long long>();
  if (v < lo || v > hi) f.fail("out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

std::vector<int> read_ints(const JsonField& f, long long lo, long long hi) {
  require_array(f);
  std::vector<int> out;
  for (const JsonField& item : f.items()) out.push_back(read_int(item, lo, hi));
  return out;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vector_json(m.row(r).transpose()));
  return a;
}

}  // namespace seqsync::classifier_detail
