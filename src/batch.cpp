#include "armkin/batch.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/ik/serial_chain.hpp"
#include "armkin/kinematics.hpp"

namespace armkin {

namespace {

/// Rows per worker below which starting a thread costs more than it saves (FK: ~0.2 us a row).
constexpr ParallelGrain kFkGrain{256, 1};

void check_frame(const Model& model, int frame, const char* what, const char* role) {
  const int frames = static_cast<int>(model.frames().size());
  if (frame < 0 || frame >= frames) {
    throw Error(fmt::format("{}: {} frame index {} is out of range (model '{}' has frames 0 to {})",
                            what, role, frame, model.name(), frames - 1));
  }
}

/// Checks the sizes and calls pose(i, T) for every row, a Data per worker.
template <class Store>
void fk_rows(const Model& model, int frame, int relative_to, std::span<const double> q,
             std::size_t n, const BatchOptions& options, const char* what, Store&& store) {
  check_frame(model, frame, what, "target");
  check_frame(model, relative_to, what, "relative_to");
  const std::size_t dof = static_cast<std::size_t>(model.dof());
  if (q.size() != n * dof) {
    throw Error(fmt::format("{}: expected {} x {} = {} joint values (row-major), got {}", what, n,
                            dof, n * dof, q.size()));
  }
  parallel_for(n, options, kFkGrain, [&](std::size_t begin, std::size_t end, int) {
    Data data(model);
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Map<const Eigen::VectorXd> qi(q.data() + i * dof,
                                                 static_cast<Eigen::Index>(dof));
      if (!qi.allFinite()) {
        throw Error(fmt::format("{}: row {} of q is not finite: [{}]", what, i,
                                fmt::join(qi.data(), qi.data() + qi.size(), ", ")));
      }
      forward_kinematics(model, data, qi);
      store(i, relative_pose(data, relative_to, frame));
    }
  });
}

}  // namespace

void fk_batch(const Model& model, int frame, std::span<const double> q,
              std::span<Eigen::Isometry3d> T_out, const BatchOptions& options, int relative_to) {
  fk_rows(model, frame, relative_to, q, T_out.size(), options, "fk_batch",
          [&](std::size_t i, const Eigen::Isometry3d& T) { T_out[i] = T; });
}

void fk_position_batch(const Model& model, int frame, std::span<const double> q,
                       std::span<double> p_out, const BatchOptions& options, int relative_to) {
  if (p_out.size() % 3 != 0) {
    throw Error(
        fmt::format("fk_position_batch: expected an output of n x 3 values, got {}", p_out.size()));
  }
  fk_rows(model, frame, relative_to, q, p_out.size() / 3, options, "fk_position_batch",
          [&](std::size_t i, const Eigen::Isometry3d& T) {
            for (int k = 0; k < 3; ++k)
              p_out[3 * i + static_cast<std::size_t>(k)] = T.translation()[k];
          });
}

}  // namespace armkin
