#pragma once
// Batch kernels over row-major (N, k) arrays for the bindings: they run without the GIL, so they
// see plain pointers only. The RRP ones feed the structure-of-arrays rrp_*_batch in cache-sized
// blocks, so no (N, 3) array is ever transposed as a whole.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "armkin/ik/rrp.hpp"

namespace armkin::python {

/// Read-only view of an (rows, cols) array of doubles with any strides (in elements).
struct ConstRows {
  const double* data = nullptr;
  std::ptrdiff_t rows = 0;
  std::ptrdiff_t cols = 0;
  std::ptrdiff_t row_stride = 0;
  std::ptrdiff_t col_stride = 0;

  double operator()(std::ptrdiff_t i, std::ptrdiff_t j) const {
    return data[i * row_stride + j * col_stride];
  }
  /// Rows [begin, begin + n).
  ConstRows slice(std::ptrdiff_t begin, std::ptrdiff_t n) const {
    return {data + begin * row_stride, n, cols, row_stride, col_stride};
  }
};

/// Writable view of a C-contiguous (rows, cols) array of doubles.
struct Rows {
  double* data = nullptr;
  std::ptrdiff_t rows = 0;
  std::ptrdiff_t cols = 0;

  double& operator()(std::ptrdiff_t i, std::ptrdiff_t j) const { return data[i * cols + j]; }
  /// Rows [begin, begin + n).
  Rows slice(std::ptrdiff_t begin, std::ptrdiff_t n) const {
    return {data + begin * cols, n, cols};
  }
};

/// True when m is a finite rigid transform: orthonormal rotation with determinant +1 and last row
/// (0, 0, 0, 1), within 1e-6.
bool is_rigid_transform(const Eigen::Matrix4d& m);

/// Preferred RRP IK solution of each row (x, y, z in m, root frame) of `points` into the same row
/// of `q` (N x 3: theta1 rad, theta2 rad, d m) and its IkStatus code into status[i]: the answer of
/// rrp_ik_batch, with NaN rows where the status is not solved or singular. points.cols and q.cols
/// must be 3 and the row counts equal.
void rrp_ik_rows(const RrpIk& ik, const ConstRows& points, const Rows& q, std::int8_t* status);

/// Tool positions (N x 3, m) of RRP configurations (N x 3: theta1 rad, theta2 rad, d m), as
/// rrp_fk_batch computes them; NaN rows for rows of q with a non-finite value.
void rrp_fk_rows(const RrpParameters& parameters, const ConstRows& q, const Rows& points);

}  // namespace armkin::python
