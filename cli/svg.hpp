#pragma once
// SVG figures of one pose of a robot, for reports: links, joints, frames with axes, the tool
// point, labels and a scale bar, seen in an orthographic view (isometric, front, top or side).
#include <Eigen/Core>
#include <string>
#include <string_view>

#include "armkin/model.hpp"
#include "units.hpp"

namespace armkin::cli {

/// Where the figure is seen from. front: from -y (x right, z up); side: from +x (y right, z up);
/// top: from +z (x right, y up); iso: from (1, -1, 1) (x to the lower right, y to the upper right).
enum class SvgView { iso, front, top, side };

/// "iso", "front", "top" or "side".
std::string_view to_string(SvgView view);
/// The view named `name`; throws Error naming the four views.
SvgView parse_svg_view(std::string_view name);

/// Layout of a figure.
struct SvgOptions {
  SvgView view = SvgView::iso;
  int width = 900;     ///< px
  int height = 700;    ///< px
  std::string title;   ///< empty: "<model>, <view> view"
  bool labels = true;  ///< frame, joint and tool labels
  /// Every frame; otherwise only the root, the tool and the links moved by a joint (not the
  /// helper frames of fixed joints, such as DH intermediate frames).
  bool all_frames = false;
};

/// The SVG document (UTF-8 text) of `model` at q (SI: rad, m), the tool frame `tool_frame` marked.
/// Lengths in labels and the scale bar are in `units`. Throws Error for a bad q or frame index.
std::string render_pose_svg(const Model& model, const Eigen::VectorXd& q, int tool_frame,
                            const Units& units, const SvgOptions& options);

}  // namespace armkin::cli
