// Label columns over many random layouts (issue 23): no two leaders cross, no two texts overlap, no text
// overlaps the figure, and every text stays in its column on its side.
#include "plate/label_layout.h"

#include <catch2/catch.hpp>

#include "core/rng.h"

using namespace siv;
using Vec2 = Eigen::Vector2d;

namespace {

struct RandomLayout {
  Box figure;
  std::vector<LabelRequest> requests;
  std::vector<Side> sides;
};

// A figure of random size and `n` anchors inside it, some bunched together (several small segments close by).
RandomLayout random_layout(Pcg32& rng, int n, double grid_mm = 0) {
  RandomLayout l;
  const double w = rng.uniform(10, 80), h = rng.uniform(8, 80);
  l.figure = {20, 10, 20 + w, 10 + h};
  // Within the figure, the cluster's anchors too (distinct segments never share an anchor).
  const Vec2 cluster(rng.uniform(22, 18 + w), rng.uniform(12, 8 + h));
  for (int i = 0; i < n; ++i) {
    Vec2 a(rng.uniform(20, 20 + w), rng.uniform(10, 10 + h));
    if (rng.uniform() < 0.4) a = cluster + Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2));
    // Anchors are pixel centres: many share a row or a column.
    if (grid_mm > 0) a = ((a / grid_mm).array().floor() + 0.5).matrix() * grid_mm;
    // Distinct segments never share an anchor pixel.
    bool taken = false;
    for (const LabelRequest& r : l.requests) taken = taken || (r.anchor_mm - a).norm() < 1e-9;
    if (taken) continue;
    const double size_mm = rng.uniform(1.8, 3.5);
    l.requests.push_back({a, {rng.uniform(3, 25), 0.93 * size_mm, 0.24 * size_mm}});
    l.sides.push_back(label_side(a, l.figure));
  }
  return l;
}

}  // namespace

TEST_CASE("Random label layouts: no leaders cross, no texts overlap each other or the figure",
          "[plate][labels]") {
  Pcg32 rng = derive_stream(23, 3);
  const LabelColumnParams params;
  int placed = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    // Half the layouts on a coarse pixel grid.
    const RandomLayout l =
        random_layout(rng, 1 + static_cast<int>(rng.next_u32() % 14), trial % 2 ? 0.0 : 0.7);
    const int n = static_cast<int>(l.requests.size());
    std::vector<PlacedLabel> all;
    for (const Side side : {Side::Left, Side::Right}) {
      std::vector<LabelRequest> r;
      for (int i = 0; i < n; ++i)
        if (l.sides[static_cast<std::size_t>(i)] == side)
          r.push_back(l.requests[static_cast<std::size_t>(i)]);
      const double run = 3;
      const LabelColumn column{side, side == Side::Left ? l.figure.x0 - run : l.figure.x1 + run, l.figure.y0,
                               l.figure.y1};
      const std::vector<PlacedLabel> p = place_label_column(r, column, params);
      REQUIRE(p.size() == r.size());
      for (std::size_t k = 0; k < p.size(); ++k) {
        CHECK(p[k].anchor_mm == r[k].anchor_mm);  // in request order, each keeps its anchor
        CHECK(p[k].leader_end_mm.x() == column.edge_x_mm);
        if (side == Side::Left)
          CHECK(p[k].text_box.x1 <= column.edge_x_mm - params.leader_gap_mm + 1e-9);
        else
          CHECK(p[k].text_box.x0 >= column.edge_x_mm + params.leader_gap_mm - 1e-9);
        CHECK(p[k].text_box.width() == Approx(r[k].text.width_mm));
        // The stack stays within the figure's height when it fits there.
        if (column_stack_height_mm(r, params) <= l.figure.height()) {
          CHECK(p[k].text_box.y0 >= l.figure.y0 - 1e-9);
          CHECK(p[k].text_box.y1 <= l.figure.y1 + 1e-9);
        }
      }
      all.insert(all.end(), p.begin(), p.end());
    }
    placed += n;
    const auto conflict = first_label_conflict(all, {l.figure}, 0);

    INFO("trial " << trial << ", " << n << " labels: " << conflict.value_or(""));
    REQUIRE_FALSE(conflict);
  }
  CHECK(placed > 40000);
}

TEST_CASE("The checker sees crossing leaders and overlapping texts", "[plate][labels]") {
  // Two leaders to the left column, swapped on purpose: they cross.
  PlacedLabel a{0, {30, 10}, {10, 20}, {0, 21}, {0, 18, 8, 22}};
  PlacedLabel b{1, {15, 20}, {10, 10}, {0, 11}, {0, 8, 8, 12}};
  REQUIRE(first_label_conflict({a, b}, {}));
  CHECK(first_label_conflict({a, b}, {})->find("cross") != std::string::npos);
  // place_label_column hands out the slots so they do not.
  const std::vector<PlacedLabel> fixed =
      place_label_column({{{30, 10}, {8, 3, 1}}, {{15, 20}, {8, 3, 1}}}, {Side::Left, 10.8, 0, 40});
  CHECK_FALSE(first_label_conflict(fixed, {}));
  // Overlapping texts, and a text on the figure.
  PlacedLabel c = b;
  c.anchor_mm = {40, 40}, c.leader_end_mm = {10, 40}, c.text_box = {1, 9, 9, 13};
  CHECK(first_label_conflict({b, c}, {}));
  CHECK(first_label_conflict({b}, {Box{5, 5, 50, 50}}));
}

TEST_CASE("A stack taller than the figure is centred on it, the texts in the anchors' order",
          "[plate][labels]") {
  std::vector<LabelRequest> r;
  for (int i = 0; i < 10; ++i) r.push_back({{50, 20 + 0.1 * i}, {10, 2.3, 0.6}});
  const std::vector<PlacedLabel> p = place_label_column(r, {Side::Right, 60, 15, 25});
  const double stack = column_stack_height_mm(r, {});
  CHECK(stack > 10);
  double top = INFINITY, bottom = -INFINITY;
  for (std::size_t k = 0; k < p.size(); ++k) {
    top = std::min(top, p[k].text_box.y0), bottom = std::max(bottom, p[k].text_box.y1);
    if (k) CHECK(p[k].text_box.y0 > p[k - 1].text_box.y1);  // anchors in order: texts in the same order
  }
  CHECK(bottom - top == Approx(stack));
  CHECK(0.5 * (top + bottom) == Approx(20));
  CHECK_FALSE(first_label_conflict(p, {Box{20, 15, 57, 25}}));
}
