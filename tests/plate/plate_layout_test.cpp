// The plate's page: exactly the asked width, one scale for every figure, a row or a grid, nothing
// overlapping.
#include "plate/plate_layout.h"

#include <catch2/catch.hpp>

#include "core/error.h"

using namespace siv;

namespace {

std::vector<PanelSize> three_panels() {
  std::vector<PanelSize> p(3);
  p[0].figure_world_mm = {140, 180}, p[0].left_text_mm = 8, p[0].left_stack_mm = 6;
  p[1].figure_world_mm = {190, 180}, p[1].right_text_mm = 10, p[1].right_stack_mm = 3;
  p[2].figure_world_mm = {150, 190}, p[2].left_text_mm = 7, p[2].right_text_mm = 7;
  for (PanelSize& s : p) s.figure_fixed_mm = {1.8, 1.8};
  return p;
}

void check_layout(const PlateLayout& l, const std::vector<PanelSize>& sizes,
                  const PlateLayoutParams& params) {
  CHECK(l.width_mm == params.width_mm);
  REQUIRE(l.panels.size() == sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const PanelPlacement& p = l.panels[i];
    // One scale: each figure is its world size times the plate's scale, plus its fixed part.
    CHECK(p.figure.width() == Approx(sizes[i].figure_fixed_mm.x() + l.scale * sizes[i].figure_world_mm.x()));
    CHECK(p.figure.height() == Approx(sizes[i].figure_fixed_mm.y() + l.scale * sizes[i].figure_world_mm.y()));
    CHECK(p.panel.x0 >= params.margin_mm - 1e-9);
    CHECK(p.panel.x1 <= l.width_mm - params.margin_mm + 1e-9);
    CHECK(p.panel.y1 <= l.height_mm - params.margin_mm + 1e-9);
    CHECK(p.figure.x0 >= p.panel.x0 - 1e-9);
    CHECK(p.figure.x1 <= p.panel.x1 + 1e-9);
    CHECK(p.figure.y0 >= p.panel.y0 + params.header_mm - 1e-9);  // below the letter strip
    for (std::size_t j = 0; j < i; ++j) CHECK_FALSE(boxes_overlap(p.panel, l.panels[j].panel));
    if (params.footer_mm > 0) CHECK(l.footer.y0 >= p.panel.y1);
  }
}

}  // namespace

TEST_CASE("A row at 175 mm: the scale fills the width exactly", "[plate][layout]") {
  PlateLayoutParams params;
  params.width_mm = 175;
  params.footer_mm = 3;
  const std::vector<PanelSize> sizes = three_panels();
  const PlateLayout l = layout_plate(sizes, params);
  INFO(to_string(l));
  CHECK(l.columns == 3);
  CHECK(l.rows == 1);
  check_layout(l, sizes, params);
  // The panels span the page less its margins (the widest row is full).
  CHECK(l.panels.back().panel.x1 - l.panels.front().panel.x0 ==
        Approx(175 - 2 * params.margin_mm).epsilon(1e-9));
  CHECK(l.footer.height() == 3);
}

TEST_CASE("A narrow column gets a grid, at a larger common scale than a row would have", "[plate][layout]") {
  PlateLayoutParams params;
  params.width_mm = 85;
  params.min_figure_mm = 15;  // a row would give 7.7 mm figures, two columns 17.4 mm
  const std::vector<PanelSize> sizes = three_panels();
  const PlateLayout l = layout_plate(sizes, params);
  INFO(to_string(l));
  CHECK(l.columns == 2);
  CHECK(l.rows == 2);
  check_layout(l, sizes, params);
  CHECK(l.scale > plate_scale(sizes, 3, params));
  params.columns = 1;
  const PlateLayout one = layout_plate(sizes, params);
  CHECK(one.columns == 1);
  CHECK(one.scale > l.scale);
  check_layout(one, sizes, params);
}

TEST_CASE("A given scale is kept, and refused when the panels would not fit", "[plate][layout]") {
  PlateLayoutParams params;
  const std::vector<PanelSize> sizes = three_panels();
  const double k = plate_scale(sizes, 3, params);
  params.columns = 3;
  const PlateLayout l = layout_plate(sizes, params, 0.9 * k);
  CHECK(l.scale == 0.9 * k);
  check_layout(l, sizes, params);
  CHECK_THROWS_AS(layout_plate(sizes, params, 1.01 * k), Error);
  // Labels wider than the page.
  std::vector<PanelSize> wide = sizes;
  wide[0].left_text_mm = 200;
  CHECK_THROWS_AS(plate_scale(wide, 3, params), Error);
  CHECK_THROWS_AS(layout_plate({}, params), Error);
}
