// Boxes and segments on a plate's page (mm, origin top-left, y down), and the two tests the label placer
// must pass: leaders that do not cross, texts that do not overlap.
#pragma once

#include <Eigen/Core>
#include <string>

namespace siv {

// An axis-aligned box on the page, mm; x0 <= x1, y0 <= y1.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  Eigen::Vector2d centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  friend bool operator==(const Box&, const Box&) = default;
};

std::string to_string(const Box& b);  // "[x0, x1] x [y0, y1] mm"

// True when the boxes share interior area after growing each by `clearance_mm` / 2 on every side
// (touching edges do not overlap at clearance 0).
bool boxes_overlap(const Box& a, const Box& b, double clearance_mm = 0);

// True when segment a0-a1 and segment b0-b1 share a point, endpoints and collinear overlaps included.
bool segments_cross(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                    const Eigen::Vector2d& b1);

// True when the segment p0-p1 meets the box (inside or on its edge).
bool segment_meets_box(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Box& box);

}  // namespace siv
