#pragma once
// Invariants of a loaded Model and of what the solvers make of it, for the loader fuzz targets.
#include "armkin/model.hpp"

namespace armkin::fuzz {

/// A model as the loaders promise it: frames and joints consistent, unit axes, ordered limits,
/// q indices in order. Then FK at the default seed, detect_rrp (its result must be accepted by
/// RrpIk and reach the tool position at that seed) and, when `numeric`, a short NumericIk solve
/// of that pose.
void check_model(const Model& model, bool numeric);

}  // namespace armkin::fuzz
