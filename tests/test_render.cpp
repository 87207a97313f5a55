// SVG figures of a pose (cli/svg.hpp and `armkin render`): well-formed XML, the expected elements,
// a projection that puts the tool where FK says, for every view and every built-in robot.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "armkin/data.hpp"
#include "armkin/error.hpp"
#include "armkin/kinematics.hpp"
#include "armkin/robots/registry.hpp"
#include "armkin/robots/rrp.hpp"
#include "output.hpp"
#include "svg.hpp"

namespace armkin::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// One XML element: name, attributes (entities decoded), children, text.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<Element>> children;
  std::string text;
};

/// A small strict XML parser: enough to prove a document well-formed (balanced tags, quoted
/// attributes, known entities, one root); throws std::runtime_error saying where it fails.
class XmlParser {
 public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}

  std::unique_ptr<Element> parse() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) i_ = find("?>") + 2;
    skip_space();
    auto root = element();
    skip_space();
    if (i_ != s_.size()) fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(what + " at offset " + std::to_string(i_) + ": '" + s_.substr(i_, 40) +
                             "'");
  }
  size_t find(const char* token) const {
    const size_t at = s_.find(token, i_);
    if (at == std::string::npos) fail(std::string("no closing ") + token);
    return at;
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string name() {
    const size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' ||
                              s_[i_] == '_' || s_[i_] == ':'))
      ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  std::string decode(const std::string& raw) const {
    std::string out;
    for (size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') throw std::runtime_error("'<' inside text or an attribute");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const size_t end = raw.find(';', k);
      if (end == std::string::npos)
        throw std::runtime_error("unterminated entity in '" + raw + "'");
      const std::string entity = raw.substr(k + 1, end - k - 1);
      static const std::map<std::string, char> known = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      if (known.count(entity))
        out += known.at(entity);
      else if (!entity.empty() && entity[0] == '#')
        out += '?';
      else
        throw std::runtime_error("unknown entity &" + entity + ";");
      k = end;
    }
    return out;
  }
  std::unique_ptr<Element> element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("expected '<'");
    ++i_;
    auto e = std::make_unique<Element>();
    e->name = name();
    while (true) {
      skip_space();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return e;
      }
      if (i_ < s_.size() && s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '=') fail("expected '=' after attribute " + key);
      ++i_;
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '"') fail("expected a quoted value for " + key);
      const size_t end = s_.find('"', i_ + 1);
      if (end == std::string::npos) fail("unterminated attribute " + key);
      if (e->attributes.count(key)) fail("attribute " + key + " given twice");
      e->attributes[key] = decode(s_.substr(i_ + 1, end - i_ - 1));
      i_ = end + 1;
    }
    while (true) {
      const size_t lt = find("<");
      e->text += decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e->name) fail("closing tag does not match <" + e->name + ">");
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '>') fail("expected '>'");
        ++i_;
        return e;
      }
      e->children.push_back(element());
    }
  }
  std::string s_;
  size_t i_ = 0;
};

void collect(const Element& e, std::vector<const Element*>& out) {
  out.push_back(&e);
  for (const auto& c : e.children) collect(*c, out);
}

struct Figure {
  std::unique_ptr<Element> root;
  std::vector<const Element*> all;

  explicit Figure(const std::string& svg) : root(XmlParser(svg).parse()) { collect(*root, all); }
  std::vector<const Element*> with(const std::string& key, const std::string& value) const {
    std::vector<const Element*> out;
    for (const Element* e : all) {
      auto it = e->attributes.find(key);
      if (it != e->attributes.end() && it->second == value) out.push_back(e);
    }
    return out;
  }
  const Element* by_id(const std::string& id) const {
    auto found = with("id", id);
    return found.empty() ? nullptr : found.front();
  }
  /// The start point (x1, y1) of frame `frame`'s x axis: the frame origin in pixels.
  Eigen::Vector2d origin_px(const std::string& frame) const {
    for (const Element* g : with("data-frame", frame)) {
      if (g->attributes.at("data-axis") == "x") {
        const Element& l = *g->children.at(0);
        return {std::stod(l.attributes.at("x1")), std::stod(l.attributes.at("y1"))};
      }
    }
    throw std::runtime_error("no axes for frame " + frame);
  }
};

std::string rrp_svg(SvgView view, const Eigen::Vector3d& q, std::string title = "") {
  SvgOptions options;
  options.view = view;
  options.title = std::move(title);
  const Model model = make_rrp_model();
  return render_pose_svg(model, q, model.tool_frame(), Units{}, options);
}

TEST(RenderSvg, RrpFigureHasEveryPart) {
  const Figure f(rrp_svg(SvgView::iso, {130 * kDeg, 10 * kDeg, 0.020}));
  EXPECT_EQ(f.root->name, "svg");
  EXPECT_EQ(f.root->attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(f.root->attributes.at("width"), "900");
  for (const char* id : {"ground", "robot", "base", "tool", "labels", "title", "joints", "caption",
                         "scale-bar", "view-axes"}) {
    EXPECT_NE(f.by_id(id), nullptr) << id;
  }
  EXPECT_EQ(f.with("class", "joint").size(), 3u);        // theta1, theta2, d
  EXPECT_EQ(f.with("class", "link").size(), 3u);         // column, boom, extension rod
  EXPECT_EQ(f.with("class", "frame-axis").size(), 12u);  // 4 frames x 3 axes
  EXPECT_EQ(f.by_id("title")->text, "rrp, iso view");
  EXPECT_NE(f.by_id("joints")->text.find("theta1 = 130.00 deg"), std::string::npos);
  // The tool label and caption carry the FK position, to 0.1 mm.
  const Eigen::Vector3d p = 1e3 * rrp_tool_position({}, {130 * kDeg, 10 * kDeg, 0.020});
  const std::string expected =
      "(" + fixed(p.x(), 1) + ", " + fixed(p.y(), 1) + ", " + fixed(p.z(), 1) + ") mm";
  ASSERT_EQ(f.with("class", "tool-label").size(), 1u);
  EXPECT_NE(f.with("class", "tool-label")[0]->text.find(expected), std::string::npos);
  const std::string caption = f.by_id("caption")->text;
  EXPECT_NE(caption.find("z " + fixed(p.z(), 1) + " mm"), std::string::npos) << caption;
}

TEST(RenderSvg, ProjectionPutsTheToolWhereFkSays) {
  const Eigen::Vector3d q(130 * kDeg, 10 * kDeg, 0.120);
  const Eigen::Vector3d p = rrp_tool_position({}, q);  // m, base frame
  struct Case {
    SvgView view;
    Eigen::Vector3d right, up;
  };
  const Eigen::Vector3d iso_toward = Eigen::Vector3d(1, -1, 1).normalized();
  const Eigen::Vector3d iso_right = Eigen::Vector3d(1, 1, 0).normalized();
  const Case cases[] = {{SvgView::front, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
                        {SvgView::side, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
                        {SvgView::top, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()},
                        {SvgView::iso, iso_right, iso_toward.cross(iso_right)}};
  for (const Case& c : cases) {
    const Figure f(rrp_svg(c.view, q));
    const Eigen::Vector2d d = f.origin_px("tool") - f.origin_px("base");
    // One scale for both screen axes (orthographic, no distortion), y pointing down.
    const Eigen::Vector2d world(p.dot(c.right), -p.dot(c.up));
    const double scale = d.norm() / world.norm();
    EXPECT_GT(scale, 100.0) << to_string(c.view);  // px per m: the arm fills the figure
    EXPECT_NEAR(d.x(), scale * world.x(), 0.02) << to_string(c.view);
    EXPECT_NEAR(d.y(), scale * world.y(), 0.02) << to_string(c.view);
  }
}

TEST(RenderSvg, TextIsEscapedAndBadOptionsThrow) {
  const Figure f(rrp_svg(SvgView::front, Eigen::Vector3d::Zero(), "pose <1> & \"2\""));
  EXPECT_EQ(f.by_id("title")->text, "pose <1> & \"2\"");
  EXPECT_EQ(parse_svg_view("side"), SvgView::side);
  EXPECT_THROW(parse_svg_view("back"), Error);
  const Model model = make_rrp_model();
  SvgOptions tiny;
  tiny.width = 10;
  EXPECT_THROW(render_pose_svg(model, Eigen::Vector3d::Zero(), model.tool_frame(), Units{}, tiny),
               Error);
  EXPECT_THROW(render_pose_svg(model, Eigen::Vector2d::Zero(), model.tool_frame(), Units{}, {}),
               Error);
  EXPECT_THROW(render_pose_svg(model, Eigen::Vector3d::Zero(), 99, Units{}, {}), Error);
}

TEST(RenderSvg, EveryBuiltInRobotInEveryViewIsWellFormed) {
  for (const BuiltinRobot& robot : builtin_robots()) {
    const Model model = robot.build({});
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      const Joint& j = model.joints()[static_cast<size_t>(model.dof_joint(i))];
      const double lo = std::isfinite(j.lower) ? j.lower : -1.0,
                   hi = std::isfinite(j.upper) ? j.upper : 1.0;
      q[i] = lo + 0.37 * (hi - lo);  // an ordinary pose, away from zero
    }
    for (SvgView view : {SvgView::iso, SvgView::front, SvgView::top, SvgView::side}) {
      SvgOptions options;
      options.view = view;
      const std::string svg = render_pose_svg(model, q, model.tool_frame(), Units{}, options);
      SCOPED_TRACE(robot.name + " " + std::string(to_string(view)));
      std::unique_ptr<Figure> f;
      ASSERT_NO_THROW(f = std::make_unique<Figure>(svg));
      // The root, the tool and every link moved by a joint get their axes; helper frames not.
      size_t shown = 0;
      for (size_t k = 0; k < model.frames().size(); ++k) {
        const int via = model.frames()[k].parent_joint;
        shown += k == 0 || static_cast<int>(k) == model.tool_frame() ||
                 model.joints()[static_cast<size_t>(via)].moves();
      }
      EXPECT_EQ(f->with("class", "frame-axis").size(), 3 * shown);
      options.all_frames = true;
      const Figure all(render_pose_svg(model, q, model.tool_frame(), Units{}, options));
      EXPECT_EQ(all.with("class", "frame-axis").size(), 3 * model.frames().size());
      EXPECT_EQ(f->with("class", "joint").size(),
                static_cast<size_t>(std::count_if(model.joints().begin(), model.joints().end(),
                                                  [](const Joint& j) { return j.moves(); })));
      EXPECT_EQ(svg.find("nan"), std::string::npos);
      EXPECT_EQ(svg.find("inf"), std::string::npos);
    }
  }
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RenderCli, WritesAFigureThatPythonParses) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("armkin_render_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cli = std::string("'") + ARMKIN_CLI + "'";
  const std::string file = (dir / "pose.svg").string();
  ASSERT_EQ(run(cli + " render --view front -o '" + file + "' 130 10 20 2>/dev/null"), 0);
  const Figure f(slurp(file));
  EXPECT_EQ(f.by_id("title")->text, "rrp, front view");
  EXPECT_EQ(f.with("class", "joint").size(), 3u);
  // An independent parser, when the system has one: Python's ElementTree.
  if (std::filesystem::exists("/usr/bin/python3")) {
    const std::string count = (dir / "count.txt").string();
    ASSERT_EQ(run("/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; "
                  "r = E.parse(sys.argv[1]).getroot(); "
                  "print(r.tag, sum(1 for e in r.iter() if e.get('class') == 'frame-axis'))\" '" +
                  file + "' > '" + count + "'"),
              0);
    EXPECT_EQ(slurp(count), "{http://www.w3.org/2000/svg}svg 12\n");
  }
  // To stdout, in metres and radians; a title and no labels.
  const std::string out = (dir / "out.svg").string();
  ASSERT_EQ(
      run(cli + " render --length m --angle rad --no-labels --title T 2.2689 0.1745 0.02 > '" +
          out + "'"),
      0);
  const Figure g(slurp(out));
  EXPECT_EQ(g.by_id("labels"), nullptr);
  EXPECT_EQ(g.by_id("title")->text, "T");
  EXPECT_NE(g.by_id("caption")->text.find(" m, roll"), std::string::npos);
  // Bad input: exit 2, no file.
  EXPECT_EQ(run(cli + " render --view back 0 0 0 >/dev/null 2>&1"), 2);
  EXPECT_EQ(run(cli + " render 1 2 >/dev/null 2>&1"), 2);
  EXPECT_EQ(run(cli + " render -o '" + dir.string() + "' 0 0 0 >/dev/null 2>&1"), 2);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace
}  // namespace armkin::cli
