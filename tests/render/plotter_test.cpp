// Plotter mode (render/plot_svg.h), read back as a plotter's software would (vpype is not in Debian): pen
// layers, open centre lines with stroke-width and fill:none, taps for dots, no paper, no raster, no closed
// ribbon; on the sample CT's hatching the pen-up travel is at most a third of the Drawing order's.
#include <catch2/catch.hpp>
#include <cmath>
#include <pugixml.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "core/error.h"
#include "io/file_io.h"
#include "render/plot_svg.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/sample_ct_drawings.h"

namespace {

using Vec2 = Eigen::Vector2d;

// One <path> as read back: its points (M, L, C; Cairo writes absolute commands), closed or not, its style.
struct ReadPath {
  std::vector<Vec2> points;  // every on-curve point, in order
  double length = 0;         // along lines and Bézier chords (16 per curve), pt
  bool closed = false;
  std::string style;
};

ReadPath read_path(const pugi::xml_node& node) {
  ReadPath p;
  p.style = node.attribute("style").value();
  std::istringstream in(node.attribute("d").value());
  std::string cmd;
  Vec2 at(0, 0);
  auto num = [&] {
    double v = 0;
    in >> v;
    return v;
  };
  while (in >> cmd) {
    if (cmd == "M" || cmd == "L") {
      const double x = num(), y = num();
      const Vec2 q(x, y);
      if (cmd == "L") p.length += (q - at).norm();
      at = q;
      p.points.push_back(q);
    } else if (cmd == "C") {
      Vec2 c[3];
      for (Vec2& v : c) {
        const double x = num(), y = num();
        v = Vec2(x, y);
      }
      Vec2 prev = at;
      for (int k = 1; k <= 16; ++k) {
        const double t = k / 16.0, u = 1 - t;
        const Vec2 q = u * u * u * at + 3 * u * u * t * c[0] + 3 * u * t * t * c[1] + t * t * t * c[2];
        p.length += (q - prev).norm();
        prev = q;
      }
      at = c[2];
      p.points.push_back(at);
    } else if (cmd == "Z" || cmd == "z") {
      p.closed = true;
    } else {
      FAIL("unexpected path command " << cmd);
    }
  }
  return p;
}

struct ReadLayer {
  std::string label;
  std::vector<ReadPath> paths;
};

// The pen layers of a plotter SVG; fails on anything but layers of paths (and empty defs).
std::vector<ReadLayer> read_plotter_svg(const std::string& svg) {
  pugi::xml_document doc;
  REQUIRE(doc.load_string(svg.c_str()));
  std::vector<ReadLayer> layers;
  for (pugi::xml_node n : doc.child("svg").children()) {
    const std::string name = n.name();
    INFO("top-level <" << name << ">");
    REQUIRE(name == "g");  // no paper <rect>, no <image>, nothing else
    CHECK(std::string(n.attribute("inkscape:groupmode").value()) == "layer");
    ReadLayer layer{n.attribute("inkscape:label").value(), {}};
    for (pugi::xml_node c : n.children()) {
      REQUIRE(std::string(c.name()) == "path");
      layer.paths.push_back(read_path(c));
    }
    layers.push_back(std::move(layer));
  }
  CHECK(doc.select_nodes("//*[local-name()='image' or local-name()='use' or local-name()='rect']").empty());
  return layers;
}

double pen_up(const std::vector<ReadPath>& paths) {
  double up = 0;
  Vec2 at(0, 0);
  for (const ReadPath& p : paths) {
    up += (p.points.front() - at).norm();
    at = p.points.back();
  }
  return up;
}

std::string as_text(const std::vector<std::byte>& b) {
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

// Centre lines only: open, stroked, not filled, with a stroke width; layers named after their pen.
void check_centre_lines(const std::vector<ReadLayer>& layers) {
  const std::regex label_re("pen [0-9]+ \\([0-9]+\\.[0-9]{2} mm\\)");
  for (const ReadLayer& l : layers) {
    INFO(l.label);
    CHECK(std::regex_match(l.label, label_re));
    for (const ReadPath& p : l.paths) {
      CHECK_FALSE(p.closed);
      CHECK(p.style.find("fill:none") != std::string::npos);
      CHECK(std::regex_search(p.style, std::regex("stroke-width:[0-9.]+")));
      CHECK(p.style.find("stroke-linecap:round") != std::string::npos);
    }
  }
}

}  // namespace

TEST_CASE("Plotter SVG of the skull phantom: pen layers of open centre lines, dots as taps, no raster",
          "[render][plot]") {
  const siv::Drawing d = siv::test::skull_phantom();
  const siv::render::PlotFile file = siv::render::render_plotter_svg(d);
  CHECK(file.svg == siv::render::render_plotter_svg(d).svg);  // the same bytes on every run
  const std::vector<ReadLayer> layers = read_plotter_svg(as_text(file.svg));
  check_centre_lines(layers);
  REQUIRE(!layers.empty());
  std::size_t strokes = 0, dots = 0, one_node = 0, rasters = 0, taps = 0, paths = 0;
  for (const siv::Layer& l : d.layers) {
    strokes += l.strokes.size();
    dots += l.dots.size();
    rasters += l.raster.has_value();
    for (const siv::Stroke& s : l.strokes) one_node += s.nodes.size() == 1;
  }
  for (const ReadLayer& l : layers)
    for (const ReadPath& p : l.paths) {
      ++paths;
      taps += p.length == 0;
    }
  CHECK(dots > 0);
  CHECK(taps == dots + one_node);
  CHECK(paths == strokes + dots - file.report.joins);
  CHECK(file.report.skipped_raster_layers == rasters);
  CHECK(rasters == 1);
  CHECK(file.report.pens.size() == layers.size());
  // Thinnest pen first, widths as labelled.
  for (std::size_t i = 1; i < file.report.pens.size(); ++i)
    CHECK(file.report.pens[i].width_mm > file.report.pens[i - 1].width_mm);
  CHECK_THROWS_AS(siv::render::write_plotter_svg(d, siv::test::render_scratch("plot_png") / "x.png"),
                  siv::InputError);
  CHECK_FALSE(std::filesystem::exists(siv::test::render_scratch("plot_png") / "x.png"));
}

TEST_CASE("Plotter SVG of the sample CT's hatching: pen-up travel at most a third of the Drawing order's",
          "[render][plot]") {
  static const siv::Drawing d = siv::test::sample_ct_drawing("hatching", 256);  // once for both sections
  const auto dir = siv::test::render_scratch("plot_hatching");
  std::size_t strokes = 0;
  for (const siv::Layer& l : d.layers) strokes += l.strokes.size();
  REQUIRE(strokes > 1000);

  SECTION("as siv render --plotter writes it") {
    const siv::render::PlotReport report = siv::render::write_plotter_svg(d, dir / "hatching.svg");
    const std::vector<ReadLayer> layers = read_plotter_svg(as_text(siv::read_file(dir / "hatching.svg")));
    check_centre_lines(layers);
    REQUIRE(layers.size() == report.pens.size());
    double up = 0, down = 0;
    std::size_t paths = 0;
    for (const ReadLayer& l : layers) {
      up += pen_up(l.paths);
      paths += l.paths.size();
      for (const ReadPath& p : l.paths) down += p.length;
    }
    INFO(siv::render::to_string(report));
    CHECK(up / siv::kPtPerMm == Approx(report.pen_up_mm).epsilon(1e-3));
    CHECK(down / siv::kPtPerMm == Approx(report.pen_down_mm).epsilon(1e-3));
    CHECK(report.pen_up_mm <= report.pen_up_drawing_order_mm / 3);
    CHECK(paths + report.joins == strokes);
  }
  SECTION("with one pen, against the Drawing order computed here") {
    siv::render::PlotOptions one_pen;
    one_pen.width_class_mm = 10;
    const siv::render::PlotFile file = siv::render::render_plotter_svg(d, {}, one_pen);
    const std::vector<ReadLayer> layers = read_plotter_svg(as_text(file.svg));
    REQUIRE(layers.size() == 1);
    // Each stroke as given, from its first node to its last, in Drawing order.
    const siv::Affine2 pt = siv::page_pt_from_image(d);
    double drawing_order_up = 0;
    Vec2 at(0, 0);
    for (const siv::Layer& l : d.layers)
      for (const siv::Stroke& s : l.strokes) {
        drawing_order_up += (pt.apply(s.nodes.front().p) - at).norm();
        at = pt.apply(s.nodes.back().p);
      }
    const double up = pen_up(layers[0].paths);
    INFO("pen up " << up / siv::kPtPerMm << " mm, in Drawing order " << drawing_order_up / siv::kPtPerMm
                   << " mm");
    CHECK(up <= drawing_order_up / 3);
    CHECK(file.report.pen_up_drawing_order_mm * siv::kPtPerMm == Approx(drawing_order_up).epsilon(1e-6));
  }
}
