#include "svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/pose.hpp"
#include "output.hpp"
#include "skeleton.hpp"
#include "xml_escape.hpp"

namespace armkin::cli {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

/// Screen axes of a view in world coordinates; right x up = toward (the viewer).
struct ViewBasis {
  Vector3d right, up, toward;
};

ViewBasis view_basis(SvgView view) {
  switch (view) {
    case SvgView::front:
      return {Vector3d::UnitX(), Vector3d::UnitZ(), -Vector3d::UnitY()};
    case SvgView::side:
      return {Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitX()};
    case SvgView::top:
      return {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
    case SvgView::iso:
      break;
  }
  const Vector3d toward = Vector3d(1, -1, 1).normalized();
  const Vector3d right = Vector3d(1, 1, 0).normalized();
  return {right, toward.cross(right), toward};
}

/// Orthographic projection to SVG pixels (y down).
struct Projector {
  ViewBasis basis;
  double px_per_m = 1.0;
  Vector2d offset = Vector2d::Zero();

  Vector2d raw(const Vector3d& p) const { return {p.dot(basis.right), -p.dot(basis.up)}; }
  Vector2d px(const Vector3d& p) const { return raw(p) * px_per_m + offset; }
  double depth(const Vector3d& p) const { return p.dot(basis.toward); }
};

/// A shape of the robot and how near the viewer it is (drawn far to near).
struct Item {
  double depth = 0.0;
  std::string svg;
};

/// 1, 2 or 5 times a power of ten, the largest not above `x` (x > 0).
double nice_floor(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= x * (1 + 1e-12)) return m * p;
  }
  return p;
}

std::string n2(double v) {
  return fixed(v, 2);
}

std::string line(const Vector2d& a, const Vector2d& b, std::string_view attributes) {
  return fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>", n2(a.x()), n2(a.y()),
                     n2(b.x()), n2(b.y()), attributes);
}

std::string text(const Vector2d& at, std::string_view content, std::string_view attributes) {
  return fmt::format("<text x=\"{}\" y=\"{}\" {}>{}</text>", n2(at.x()), n2(at.y()), attributes,
                     xml_escape(content));
}

/// Names at screen spots; spots closer than 6 px are merged into one "a, b" label.
std::vector<std::pair<Vector2d, std::string>> group_spots(
    const std::vector<std::pair<Vector2d, std::string>>& spots) {
  std::vector<std::pair<Vector2d, std::string>> groups;
  for (const auto& [at, name] : spots) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&spot = at](const auto& g) { return (g.first - spot).norm() < 6.0; });
    if (it == groups.end())
      groups.push_back({at, name});
    else
      it->second += ", " + name;
  }
  return groups;
}

/// Places text labels next to points so that they overlap neither each other nor the marks
/// reserved before, and stay inside the figure (sizes estimated from the character count).
class LabelPlacer {
 public:
  LabelPlacer(double width, double height) : width_(width), height_(height) {}

  /// Keeps a square of half-size `r` px around `at` free of labels (a joint, the tool).
  void reserve(const Vector2d& at, double r) {
    taken_.push_back({at.x() - r, at.y() - r, at.x() + r, at.y() + r});
  }

  /// The <text> of `content` near `at`: the first of the `preferred` spots (0 upper right,
  /// 1 lower left, then the others around the point) that is free, else the least crowded one.
  std::string place(const Vector2d& at, std::string_view content,
                    std::initializer_list<int> preferred, std::string_view attributes) {
    static constexpr struct {
      double dx, dy;
      int anchor;
    } spots[] = {{14, -12, 0}, {-14, 22, 2}, {14, 22, 0}, {-14, -12, 2},
                 {18, 5, 0},   {-18, 5, 2},  {0, -18, 1}, {0, 30, 1}};
    const double w = 0.62 * kFont * static_cast<double>(content.size());
    std::vector<int> order(preferred);
    for (int k = 0; k < 8; ++k) {
      if (std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
    }
    double best_cost = 1e300;
    Box best{};
    Vector2d best_at;
    int best_anchor = 0;
    for (int k : order) {
      const auto& spot = spots[k];
      Vector2d p = at + Vector2d(spot.dx, spot.dy);
      const double left = p.x() - w * 0.5 * spot.anchor;
      const Box box{left, p.y() - 0.8 * kFont, left + w, p.y() + 0.25 * kFont};
      double cost = outside(box) * 10;
      for (const Box& t : taken_) cost += overlap(box, t);
      if (cost < best_cost - 1e-9)
        best_cost = cost, best = box, best_at = p, best_anchor = spot.anchor;
      if (cost == 0) break;
    }
    taken_.push_back(best);
    static constexpr const char* anchors[] = {"start", "middle", "end"};
    return text(best_at, content,
                fmt::format("text-anchor=\"{}\" {}", anchors[best_anchor], attributes));
  }

 private:
  static constexpr double kFont = 13;
  struct Box {
    double x0, y0, x1, y1;
  };
  static double overlap(const Box& a, const Box& b) {
    const double dx = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
    const double dy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
    return dx > 0 && dy > 0 ? dx * dy : 0.0;
  }
  double outside(const Box& b) const {
    const Box inner{8, 8, width_ - 8, height_ - 8};
    return (b.x1 - b.x0) * (b.y1 - b.y0) - overlap(b, inner);
  }
  double width_, height_;
  std::vector<Box> taken_;
};

const char* axis_color(int axis) {
  static const char* colors[] = {"#d62728", "#2ca02c", "#1f77b4"};
  return colors[axis];
}

}  // namespace

std::string_view to_string(SvgView view) {
  switch (view) {
    case SvgView::iso:
      return "iso";
    case SvgView::front:
      return "front";
    case SvgView::top:
      return "top";
    case SvgView::side:
      return "side";
  }
  return "iso";
}

SvgView parse_svg_view(std::string_view name) {
  for (SvgView v : {SvgView::iso, SvgView::front, SvgView::top, SvgView::side}) {
    if (to_string(v) == name) return v;
  }
  throw Error(fmt::format("--view: expected iso, front, top or side, got '{}'", name));
}

std::string render_pose_svg(const Model& model, const Eigen::VectorXd& q, int tool_frame,
                            const Units& units, const SvgOptions& options) {
  if (tool_frame < 0 || tool_frame >= static_cast<int>(model.frames().size())) {
    throw Error(fmt::format("render: tool frame index {} is not one of the model's {} frames",
                            tool_frame, model.frames().size()));
  }
  if (options.width < 200 || options.height < 150) {
    throw Error(fmt::format("render: the figure must be at least 200 x 150 px, got {} x {}",
                            options.width, options.height));
  }
  Data data(model);
  forward_kinematics(model, data, q);
  const auto origin = [&](int f) {
    return Vector3d(data.T_root_frame[static_cast<size_t>(f)].translation());
  };

  // The robot as segments and joint anchors, in the root frame (the viewer draws the same).
  const Skeleton skeleton = skeleton_at(model, data);
  std::vector<Vector3d> points;
  for (const Joint& joint : model.joints()) {
    points.push_back(
        (data.T_root_frame[static_cast<size_t>(joint.parent_frame)] * joint.origin).translation());
    points.push_back(origin(joint.child_frame));
  }
  points.push_back(origin(0));
  double extent = 0.0;
  for (const Vector3d& p : points) extent = std::max(extent, p.norm());
  if (!(extent > 1e-6)) extent = 0.1;
  const double axis_length = 0.12 * extent;

  // The ground grid, on z = 0 under the robot.
  double horizontal = 0.0;
  for (const Vector3d& p : points)
    horizontal = std::max({horizontal, std::abs(p.x()), std::abs(p.y())});
  horizontal = std::max(horizontal, 0.25 * extent);
  const double grid_step = nice_floor(horizontal / 2.5);
  const double grid_half = std::ceil(horizontal * 1.1 / grid_step) * grid_step;

  // The frames drawn: the root, the tool and every link moved by a joint; the helper frames of
  // fixed joints (DH intermediate frames, flanges) only with all_frames.
  std::vector<int> shown_frames;
  for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
    const int via = model.frames()[static_cast<size_t>(f)].parent_joint;
    if (options.all_frames || f == 0 || f == tool_frame ||
        model.joints()[static_cast<size_t>(via)].moves()) {
      shown_frames.push_back(f);
    }
  }

  // Fit everything in the drawing area.
  Projector proj{view_basis(options.view)};
  std::vector<Vector3d> fit = points;
  for (int f : shown_frames) {
    for (int a = 0; a < 3; ++a) {
      fit.push_back(origin(f) +
                    axis_length * data.T_root_frame[static_cast<size_t>(f)].linear().col(a));
    }
  }
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) fit.push_back(Vector3d(sx * grid_half, sy * grid_half, 0));
  }
  Vector2d lo = proj.raw(fit.front()), hi = lo;
  for (const Vector3d& p : fit) {
    lo = lo.cwiseMin(proj.raw(p));
    hi = hi.cwiseMax(proj.raw(p));
  }
  const double W = options.width, H = options.height;
  const double left = 40, right = 40, top = 78, bottom = 92;
  const Vector2d size = (hi - lo).cwiseMax(Vector2d::Constant(1e-6));
  proj.px_per_m = std::min((W - left - right) / size.x(), (H - top - bottom) / size.y());
  const Vector2d centre((left + W - right) / 2, (top + H - bottom) / 2);
  proj.offset = centre - proj.px_per_m * (lo + hi) / 2;

  std::string out;
  out += fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Liberation Sans, Arial, sans-serif\">\n",
      options.width, options.height);
  const std::string title = options.title.empty()
                                ? fmt::format("{}, {} view", model.name(), to_string(options.view))
                                : options.title;
  out += fmt::format("<title>{}</title>\n", xml_escape(title));
  out += fmt::format(
      "<rect id=\"background\" x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n",
      options.width, options.height);

  out += "<g id=\"ground\" stroke=\"#d5d9de\" stroke-width=\"1\">\n";
  for (double t = -grid_half; t <= grid_half + 1e-9 * grid_half; t += grid_step) {
    out += line(proj.px({t, -grid_half, 0}), proj.px({t, grid_half, 0}), "") + "\n";
    out += line(proj.px({-grid_half, t, 0}), proj.px({grid_half, t, 0}), "") + "\n";
  }
  out += "</g>\n";

  std::vector<Item> items;
  for (const SkeletonSegment& s : skeleton.segments) {
    if ((s.to - s.from).norm() <= kSkeletonMinLinkLength) continue;  // a rod drawn in
    const Vector2d a = proj.px(s.from), b = proj.px(s.to);
    const double depth = (proj.depth(s.from) + proj.depth(s.to)) / 2;
    std::string svg = fmt::format("<g class=\"link\" data-joint=\"{}\">",
                                  xml_escape(model.joints()[static_cast<size_t>(s.joint)].name));
    if (s.rod) {
      svg += line(a, b, "stroke=\"#7a5a1e\" stroke-width=\"8\" stroke-linecap=\"round\"");
      svg += line(a, b, "stroke=\"#e0a43a\" stroke-width=\"5\" stroke-linecap=\"round\"");
    } else {
      svg += line(a, b, "stroke=\"#2f3b4a\" stroke-width=\"14\" stroke-linecap=\"round\"");
      svg += line(a, b, "stroke=\"#7d8fa5\" stroke-width=\"10\" stroke-linecap=\"round\"");
    }
    items.push_back({depth, svg + "</g>"});
  }
  for (const SkeletonJoint& m : skeleton.joints) {
    const Joint* joint = &model.joints()[static_cast<size_t>(m.joint)];
    const Vector2d c = proj.px(m.anchor);
    Vector2d dir = proj.raw(m.axis);
    const double shown = dir.norm();  // how much of the axis lies in the picture plane
    dir = shown > 1e-6 ? Vector2d(dir / shown) : Vector2d(1, 0);
    std::string svg = fmt::format("<g class=\"joint\" data-joint=\"{}\">", xml_escape(joint->name));
    if (shown > 0.05) {
      const double half = 0.09 * extent * proj.px_per_m * shown;
      svg += line(c - half * dir, c + half * dir,
                  "stroke=\"#555555\" stroke-width=\"1.2\" stroke-dasharray=\"5 3\"");
    }
    if (joint->type == JointType::prismatic) {
      const double angle = std::atan2(dir.y(), dir.x()) * 180.0 / std::numbers::pi;
      svg += fmt::format(
          "<rect x=\"-14\" y=\"-9\" width=\"28\" height=\"18\" rx=\"2\" fill=\"#f4efe4\" "
          "stroke=\"#2f3b4a\" stroke-width=\"2\" transform=\"translate({} {}) rotate({})\"/>",
          n2(c.x()), n2(c.y()), n2(angle));
    } else {
      svg += fmt::format(
          "<circle cx=\"{}\" cy=\"{}\" r=\"9\" fill=\"#ffffff\" stroke=\"#2f3b4a\" "
          "stroke-width=\"2.5\"/>",
          n2(c.x()), n2(c.y()));
      svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"#2f3b4a\"/>", n2(c.x()),
                         n2(c.y()));
    }
    items.push_back({proj.depth(m.anchor) + 0.01 * extent, svg + "</g>"});
  }
  // Frame axes go above the robot, so that no link hides them.
  std::vector<Item> axes;
  for (int f : shown_frames) {
    const Vector3d o = origin(f);
    for (int a = 0; a < 3; ++a) {
      const Vector3d tip =
          o + axis_length * data.T_root_frame[static_cast<size_t>(f)].linear().col(a);
      axes.push_back(
          {(proj.depth(o) + proj.depth(tip)) / 2,
           fmt::format("<g class=\"frame-axis\" data-frame=\"{}\" data-axis=\"{}\">{}</g>",
                       xml_escape(model.frames()[static_cast<size_t>(f)].name), "xyz"[a],
                       line(proj.px(o), proj.px(tip),
                            fmt::format("stroke=\"{}\" stroke-width=\"2.5\" "
                                        "stroke-linecap=\"round\"",
                                        axis_color(a))))});
    }
  }
  const auto far_to_near = [](const Item& a, const Item& b) { return a.depth < b.depth; };
  std::stable_sort(items.begin(), items.end(), far_to_near);
  std::stable_sort(axes.begin(), axes.end(), far_to_near);
  out += "<g id=\"robot\">\n";
  if (options.view != SvgView::top) {  // the ground under the root: a bar with hatching
    const Vector2d r = proj.px(origin(0));
    out += "<g id=\"base\" stroke=\"#2f3b4a\" stroke-width=\"1.5\">";
    out += line(r + Vector2d(-26, 0), r + Vector2d(26, 0), "stroke-width=\"3\"");
    for (int k = 0; k < 6; ++k) {
      const Vector2d a = r + Vector2d(-22 + 9 * k, 0);
      out += line(a, a + Vector2d(-7, 8), "");
    }
    out += "</g>\n";
  }
  for (const Item& item : items) out += item.svg + "\n";
  for (const Item& item : axes) out += item.svg + "\n";
  const Vector2d tool_px = proj.px(origin(tool_frame));
  out += fmt::format(
      "<g id=\"tool\" class=\"tool\"><circle cx=\"{0}\" cy=\"{1}\" r=\"7\" fill=\"#e4572e\" "
      "stroke=\"#7a1f0b\" stroke-width=\"2\"/><circle cx=\"{0}\" cy=\"{1}\" r=\"2\" "
      "fill=\"#ffffff\"/></g>\n",
      n2(tool_px.x()), n2(tool_px.y()));
  out += "</g>\n";

  const Eigen::Isometry3d T_root_tool = data.T_root_frame[static_cast<size_t>(tool_frame)];
  const Vector3d p_tool = T_root_tool.translation();
  const int ld = units.length_decimals(1);
  const std::string L(units.length_name());
  if (options.labels) {
    // A white halo under every label keeps it readable over links and grid lines.
    out +=
        "<g id=\"labels\" font-size=\"13\" fill=\"#1d2733\" stroke=\"#ffffff\" "
        "stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\">\n";
    // The tool first, then joints, then frames; things drawn at the same spot share a label.
    LabelPlacer placer(W, H);
    placer.reserve(tool_px, 9);
    for (const SkeletonJoint& m : skeleton.joints) placer.reserve(proj.px(m.anchor), 9);
    const std::string tool_text = fmt::format(
        "{} ({}, {}, {}) {}", model.frames()[static_cast<size_t>(tool_frame)].name,
        fixed(units.length_from_si(p_tool.x()), ld), fixed(units.length_from_si(p_tool.y()), ld),
        fixed(units.length_from_si(p_tool.z()), ld), L);
    out += placer.place(tool_px, tool_text, {0, 3, 2, 1},
                        "class=\"tool-label\" fill=\"#b33a17\" font-weight=\"bold\"") +
           "\n";
    std::vector<std::pair<Vector2d, std::string>> frame_spots, joint_spots;
    for (int f : shown_frames) {
      if (f != tool_frame)
        frame_spots.push_back({proj.px(origin(f)), model.frames()[static_cast<size_t>(f)].name});
    }
    for (const SkeletonJoint& m : skeleton.joints) {
      joint_spots.push_back({proj.px(m.anchor), model.joints()[static_cast<size_t>(m.joint)].name});
    }
    for (const auto& [at, names] : group_spots(joint_spots)) {
      out += placer.place(at, names, {0, 2}, "class=\"joint-label\" font-weight=\"bold\"") + "\n";
    }
    for (const auto& [at, names] : group_spots(frame_spots)) {
      out += placer.place(at, names, {1, 3}, "class=\"frame-label\" font-style=\"italic\"") + "\n";
    }
    out += "</g>\n";
  }

  // Title, pose caption, scale bar and the view's axes.
  out +=
      text({24, 34}, title, "id=\"title\" font-size=\"20\" font-weight=\"bold\" fill=\"#1d2733\"") +
      "\n";
  out += text({24, 58}, joints_text(model, q, units, 2),
              "id=\"joints\" font-size=\"13\" fill=\"#44505e\"") +
         "\n";
  const Vector3d rpy = rpy_from_rotation(T_root_tool.linear());
  const int ad = units.angle_decimals(1);
  out += text({24, H - 20},
              fmt::format("tool in {}: x {} y {} z {} {}, roll {} pitch {} yaw {} {}",
                          model.frames()[0].name, fixed(units.length_from_si(p_tool.x()), ld),
                          fixed(units.length_from_si(p_tool.y()), ld),
                          fixed(units.length_from_si(p_tool.z()), ld), L,
                          fixed(units.angle_from_si(rpy.x()), ad),
                          fixed(units.angle_from_si(rpy.y()), ad),
                          fixed(units.angle_from_si(rpy.z()), ad), units.angle_name()),
              "id=\"caption\" font-size=\"13\" fill=\"#44505e\"") +
         "\n";
  const double bar_m = nice_floor(0.22 * (W - left - right) / proj.px_per_m);
  const double bar_px = bar_m * proj.px_per_m;
  const Vector2d bar0(24, H - 52);
  const Vector2d bar1 = bar0 + Vector2d(bar_px, 0);
  out += "<g id=\"scale-bar\" stroke=\"#1d2733\" stroke-width=\"2\">";
  out += line(bar0, bar1, "") + line(bar0 - Vector2d(0, 6), bar0 + Vector2d(0, 6), "") +
         line(bar1 - Vector2d(0, 6), bar1 + Vector2d(0, 6), "");
  out += text(bar0 + Vector2d(bar_px / 2, -10),
              fmt::format("{} {}", csv_number(units.length_from_si(bar_m)), L),
              "text-anchor=\"middle\" font-size=\"13\" stroke=\"none\" fill=\"#1d2733\"");
  out += "</g>\n";
  const Vector2d triad(W - 70, H - 62);
  out += "<g id=\"view-axes\" font-size=\"12\">";
  for (int a = 0; a < 3; ++a) {
    const Vector2d d = proj.raw(Vector3d::Unit(a));
    if (d.norm() < 1e-6) {  // seen end on: a dot (toward the viewer) or a cross (away)
      const bool toward = Vector3d::Unit(a).dot(proj.basis.toward) > 0;
      out += toward
                 ? fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", n2(triad.x()),
                               n2(triad.y()), axis_color(a))
                 : fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"5\" fill=\"none\" stroke=\"{}\"/>",
                               n2(triad.x()), n2(triad.y()), axis_color(a));
      out += text(triad + Vector2d(6, 14), std::string(1, "xyz"[a]),
                  fmt::format("fill=\"{}\"", axis_color(a)));
      continue;
    }
    const Vector2d tip = triad + 30 * d;
    out += line(triad, tip, fmt::format("stroke=\"{}\" stroke-width=\"2\"", axis_color(a)));
    out += text(tip + 9 * d.normalized() + Vector2d(-4, 4), std::string(1, "xyz"[a]),
                fmt::format("fill=\"{}\"", axis_color(a)));
  }
  out += text(triad + Vector2d(0, 46), fmt::format("{} view", to_string(options.view)),
              "text-anchor=\"middle\" fill=\"#44505e\"");
  out += "</g>\n</svg>\n";
  return out;
}

}  // namespace armkin::cli
