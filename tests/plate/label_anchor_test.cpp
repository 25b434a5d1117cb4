// Anchors: the distance transform against brute force, and anchors deep inside regions of known shape.
#include "plate/label_anchor.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.h"

using namespace siv;

TEST_CASE("The squared distance transform equals brute force on random masks", "[plate][anchor]") {
  Pcg32 rng = derive_stream(11, 2);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 5 + static_cast<int>(rng.next_u32() % 30), h = 5 + static_cast<int>(rng.next_u32() % 30);
    const double fill = rng.uniform(0.3, 0.95);
    Image<std::uint8_t> mask(w, h, 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) mask(x, y) = rng.uniform() < fill;
    const Image<double> d2 = squared_distance_to_outside(mask);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double best = INFINITY;
        // The border counts as outside: the pixels just beyond the image.
        for (int v = -1; v <= h; ++v)
          for (int u = -1; u <= w; ++u) {
            const bool outside = u < 0 || v < 0 || u >= w || v >= h || !mask(u, v);
            if (outside) best = std::min(best, double((u - x) * (u - x) + (v - y) * (v - y)));
          }
        INFO("trial " << trial << " pixel " << x << ", " << y);
        REQUIRE(d2(x, y) == (mask(x, y) ? best : 0));
      }
  }
}

TEST_CASE("A disc's anchor is its centre, a ring's and an L's lie deep inside, not on an edge",
          "[plate][anchor]") {
  Image<std::uint16_t> seg(120, 100, 0);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 120; ++x) {
      const double dx = x + 0.5 - 30, dy = y + 0.5 - 50;
      if (dx * dx + dy * dy < 20 * 20) seg(x, y) = 3;  // a disc of radius 20 at (30, 50)
      const double rx = x + 0.5 - 85, ry = y + 0.5 - 30, r = std::hypot(rx, ry);
      if (r > 12 && r < 24) seg(x, y) = 7;  // a ring, 12 px wide, around (85, 30)
      if ((x >= 60 && x < 116 && y >= 80 && y < 96) || (x >= 100 && x < 116 && y >= 60 && y < 96))
        seg(x, y) = 9;
    }
  const std::vector<SegmentAnchor> anchors = segment_anchors(seg, 1);
  REQUIRE(anchors.size() == 3);
  CHECK(anchors[0].segment == 3);
  CHECK((anchors[0].image_px - Eigen::Vector2d(30, 50)).norm() <= 1.5);
  CHECK(anchors[0].depth_px >= 19);
  const SegmentAnchor& ring = anchors[1];
  CHECK(ring.segment == 7);
  const double r = (ring.image_px - Eigen::Vector2d(85, 30)).norm();
  CHECK(r > 16);  // mid-ring: 18 px out, 6 px from either edge
  CHECK(r < 20);
  CHECK(ring.depth_px >= 5);
  const SegmentAnchor& ell = anchors[2];
  CHECK(ell.segment == 9);
  CHECK(seg(static_cast<int>(ell.image_px.x()), static_cast<int>(ell.image_px.y())) == 9);
  CHECK(ell.depth_px >= 7.5);  // the arms are 16 px thick: the centre line of an arm
  // A minimum size leaves small regions out.
  CHECK(segment_anchors(seg, 1300).size() == 1);
}
