#pragma once
// Batch FK of any model over many configurations or targets, threaded (parallel.hpp):
// row-major spans in, preallocated results out, in input order, the same bits for any thread count.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armkin/model.hpp"
#include "armkin/parallel.hpp"

namespace armkin {

/// Pose of `frame` in frame `relative_to` (T_relative_frame, m) for each of the n configurations
/// in q (row-major n x model.dof(): rad, m) into T_out[i], n = T_out.size(). Throws Error for a
/// frame out of range, q.size() != n * dof, or a row with a non-finite value (naming the first).
/// One Data per worker; nothing is allocated per row.
void fk_batch(const Model& model, int frame, std::span<const double> q,
              std::span<Eigen::Isometry3d> T_out, const BatchOptions& options = {},
              int relative_to = 0);

/// Position of `frame` in frame `relative_to` (m) for each row of q into p_out (row-major n x 3:
/// x, y, z), n = p_out.size() / 3. Errors as fk_batch.
void fk_position_batch(const Model& model, int frame, std::span<const double> q,
                       std::span<double> p_out, const BatchOptions& options = {},
                       int relative_to = 0);

}  // namespace armkin
