#include "armkin/dynamics/payload.hpp"

#include <fmt/format.h>

#include "armkin/error.hpp"

namespace armkin {

Model with_payload(const Model& model, const Inertia& payload, int frame) {
  const int f = frame < 0 ? model.tool_frame() : frame;
  if (f >= static_cast<int>(model.frames().size())) {
    throw Error(fmt::format("payload: frame {} of model '{}': expected an index below {}", f,
                            model.name(), model.frames().size()));
  }
  const std::string name = model.frames()[static_cast<size_t>(f)].name;
  ModelBuilder builder(model);
  builder.add_inertia(name, payload);
  return std::move(builder).build();
}

}  // namespace armkin
