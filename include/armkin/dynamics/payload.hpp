#pragma once
// A payload at the tool: the model with one more rigid body fixed to a frame.
#include "armkin/dynamics/inertia.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// `model` with `payload` (given in the frame's axes, centre relative to its origin) fixed to
/// frame `frame` (default: the tool frame, Model::tool_frame()). Throws Error for a bad inertia.
Model with_payload(const Model& model, const Inertia& payload, int frame = -1);

}  // namespace armkin
