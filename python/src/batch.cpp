#include "batch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "armkin/ik/rrp_batch.hpp"
#include "arrays.hpp"

namespace armkin::python {

namespace {

/// Points per block: the six columns and the status of one block stay in the L1 cache.
constexpr std::ptrdiff_t kBlock = 256;

struct Block {
  std::array<double, kBlock> a, b, c;
};

/// Copies rows [begin, begin + n) of a (N, 3) view into three columns.
void gather(const ConstRows& in, std::ptrdiff_t begin, std::ptrdiff_t n, Block& out) {
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    out.a[k] = in(begin + k, 0);
    out.b[k] = in(begin + k, 1);
    out.c[k] = in(begin + k, 2);
  }
}

/// Copies three columns back into rows [begin, begin + n) of a (N, 3) view.
void scatter(const Block& in, std::ptrdiff_t begin, std::ptrdiff_t n, const Rows& out) {
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    out(begin + k, 0) = in.a[k];
    out(begin + k, 1) = in.b[k];
    out(begin + k, 2) = in.c[k];
  }
}

std::span<double> head(std::array<double, kBlock>& a, std::ptrdiff_t n) {
  return {a.data(), static_cast<std::size_t>(n)};
}

}  // namespace

bool is_rigid_transform(const Eigen::Matrix4d& m) {
  constexpr double kTolerance = 1e-6;
  if (!m.allFinite()) return false;
  if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) return false;
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kTolerance &&
         std::abs(R.determinant() - 1.0) <= kTolerance;
}

void rrp_ik_rows(const RrpIk& ik, const ConstRows& points, const Rows& q, std::int8_t* status) {
  Block in, out;
  std::array<IkStatus, kBlock> codes;
  for (std::ptrdiff_t begin = 0; begin < points.rows; begin += kBlock) {
    const std::ptrdiff_t n = std::min(kBlock, points.rows - begin);
    gather(points, begin, n, in);
    rrp_ik_batch(ik, {head(in.a, n), head(in.b, n), head(in.c, n)},
                 {head(out.a, n), head(out.b, n), head(out.c, n)},
                 std::span<IkStatus>(codes.data(), static_cast<std::size_t>(n)));
    scatter(out, begin, n, q);
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      status[begin + k] = static_cast<std::int8_t>(codes[static_cast<std::size_t>(k)]);
    }
  }
  nan_failed_rows(q, status);
}

void rrp_fk_rows(const RrpParameters& parameters, const ConstRows& q, const Rows& points) {
  Block in, out;
  for (std::ptrdiff_t begin = 0; begin < q.rows; begin += kBlock) {
    const std::ptrdiff_t n = std::min(kBlock, q.rows - begin);
    gather(q, begin, n, in);
    rrp_fk_batch(parameters, {head(in.a, n), head(in.b, n), head(in.c, n)},
                 {head(out.a, n), head(out.b, n), head(out.c, n)});
    scatter(out, begin, n, points);
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      if (!(std::isfinite(in.a[k]) && std::isfinite(in.b[k]) && std::isfinite(in.c[k]))) {
        nan_row(points, begin + k);  // inf in q could give an infinite position: NaN instead
      }
    }
  }
}

}  // namespace armkin::python
