#include "armkin/manipulability.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <limits>

#include "armkin/error.hpp"

namespace armkin {

namespace {

struct Measures {
  Eigen::VectorXd singular_values;
  double product = 0.0;
  double condition = std::numeric_limits<double>::infinity();
  int rank = 0;
  bool singular = true;
};

Measures measure(const Eigen::MatrixXd& A) {
  Measures m;
  const Eigen::Index n = std::min(A.rows(), A.cols());
  if (n == 0) {
    m.singular_values.resize(0);
    return m;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  m.singular_values = svd.singularValues().head(n);
  const double largest = m.singular_values[0];
  const double smallest = m.singular_values[n - 1];
  m.product = m.singular_values.prod();
  if (smallest > 0.0) m.condition = largest / smallest;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (m.singular_values[i] > kSingularRelativeTolerance * largest) ++m.rank;
  }
  m.singular = m.rank < n;
  return m;
}

}  // namespace

Manipulability manipulability(const Eigen::Ref<const Jacobian>& J) {
  if (!J.allFinite()) {
    throw Error(
        fmt::format("manipulability: the 6 x {} Jacobian holds a non-finite value", J.cols()));
  }
  const Measures full = measure(J);
  const Measures position = measure(J.topRows<3>());
  Manipulability out;
  out.singular_values = full.singular_values;
  out.position_singular_values = position.singular_values;
  out.yoshikawa = full.product;
  out.position_yoshikawa = position.product;
  out.condition = full.condition;
  out.position_condition = position.condition;
  out.rank = full.rank;
  out.position_rank = position.rank;
  out.singular = full.singular;
  out.position_singular = position.singular;
  return out;
}

Manipulability manipulability(const Model& model, const Data& data, int frame) {
  return manipulability(frame_jacobian(model, data, frame, JacobianFrame::root));
}

}  // namespace armkin
