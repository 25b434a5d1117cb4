// Stippling: a stratified grid thinned by the tone (the density), then density-adaptive repulsion on a bucket
// grid to turn the thinned grid's white noise into blue noise, inside the label's region polygon.
#include "npr/stipple.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/error.h"
#include "core/rng.h"
#include "npr/label_region.h"
#include "npr/placement_checks.h"

namespace siv {

namespace {

using V2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinFraction = 0.02;     // floor of f in the repulsion radius (bounds the search)
constexpr double kHexSpacing = 1.0746;    // sqrt(2 / sqrt(3)): neighbour distance of a hexagonal lattice of density 1

// Dots bucketed by cell, CSR layout.
struct DotGrid {
  double cell_px = 1;
  int cells_x = 1, cells_y = 1;
  std::vector<std::uint32_t> start, items;

  int cx(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_px)), 0, cells_x - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_px)), 0, cells_y - 1); }
  void build(const std::vector<V2>& p) {
    const std::size_t cells = static_cast<std::size_t>(cells_x) * static_cast<std::size_t>(cells_y);
    start.assign(cells + 1, 0);
    auto cell = [&](const V2& q) {
      return static_cast<std::size_t>(cy(q.y())) * static_cast<std::size_t>(cells_x) + static_cast<std::size_t>(cx(q.x()));
    };
    for (const V2& q : p) ++start[cell(q) + 1];
    for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    items.resize(p.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < p.size(); ++i) items[fill[cell(p[i])]++] = static_cast<std::uint32_t>(i);
  }
};

}  // namespace

double stipple_density_fraction(const StippleParams& p, double light) {
  const double l = std::isnan(light) ? 1.0 : std::clamp(light, 0.0, 1.0);
  if (p.tone_high <= p.tone_low) return l <= p.tone_low ? 1.0 : 0.0;
  return std::clamp((p.tone_high - l) / (p.tone_high - p.tone_low), 0.0, 1.0);
}

StippleTone stipple_tone(const StippleParams& p, double light) {
  if (!p.tone_curve) {
    const double f = stipple_density_fraction(p, light);
    return {f, p.radius_from_tone ? p.radius_min_pt + f * (p.radius_max_pt - p.radius_min_pt) : p.radius_pt};
  }
  // Ink of non-overlapping dots (the relaxation spreads them): f pi r^2 / spacing^2.
  constexpr double kMmPerPt = 25.4 / 72;
  const double t = tone_ink(*p.tone_curve, light);
  const double r0_mm = p.radius_pt * kMmPerPt;
  const double full = kPi * r0_mm * r0_mm / (p.spacing_mm * p.spacing_mm);
  if (t <= full) return {t / full, p.radius_pt};
  const double r_mm = std::min(0.6 * p.spacing_mm, p.spacing_mm * std::sqrt(t / kPi));
  return {1.0, std::max(p.radius_pt, r_mm / kMmPerPt)};
}

Layer stipple_layer(const GBuffers& g, const Camera& /*camera*/, const LightMap& light, std::uint8_t label,
                    const StippleParams& p, double page_mm_per_px, std::string name) {
  check_stipple_params(p);
  check_placement_inputs(g, light, label, page_mm_per_px, "stipple_layer", "stippling");
  const int w = g.width(), h = g.height();
  Layer layer;
  layer.name = std::move(name);
  const auto labels = g.label.pixels();
  if (std::find(labels.begin(), labels.end(), label) == labels.end()) return layer;

  const double s_px = p.spacing_mm / page_mm_per_px;
  check_grid_size(w, h, p.spacing_mm, s_px, "stipple.spacing_mm");
  const double nx = std::ceil(w / s_px), ny = std::ceil(h / s_px);
  const LabelRegion region(g, label, std::clamp(s_px, 2.0, 64.0));
  if (region.is_empty()) return layer;
  auto fraction_at = [&](const V2& q) {
    return stipple_tone(p, light.blurred(static_cast<int>(q.x()), static_cast<int>(q.y()))).fraction;
  };

  // Placement: one point uniformly in each grid cell, kept with probability f (three draws per cell).
  Pcg32 rng = derive_stream(p.seed, kStippleStage, label);
  std::vector<V2> pos;
  for (int j = 0; j < static_cast<int>(ny); ++j)
    for (int i = 0; i < static_cast<int>(nx); ++i) {
      const double u = rng.uniform(), v = rng.uniform(), keep = rng.uniform();
      const V2 q((i + u) * s_px, (j + v) * s_px);
      if (!region.contains(q) || keep >= fraction_at(q)) continue;
      pos.push_back(q);
    }

  // Relaxation: Jacobi repulsion steps. Dots i and j repel when nearer than min(r_i, r_j), r = 1.075 s /
  // sqrt(f), so each dot searches only its own radius and the interaction is symmetric.
  DotGrid grid;
  grid.cell_px = 2 * s_px;
  grid.cells_x = std::max(1, static_cast<int>(std::ceil(w / grid.cell_px)));
  grid.cells_y = std::max(1, static_cast<int>(std::ceil(h / grid.cell_px)));
  std::vector<double> radius(pos.size());
  std::vector<V2> next(pos.size());
  for (int it = 0; it < p.relaxation_iterations && pos.size() > 1; ++it) {
    grid.build(pos);
    for (std::size_t i = 0; i < pos.size(); ++i)
      radius[i] = kHexSpacing * s_px / std::sqrt(std::max(kMinFraction, fraction_at(pos[i])));
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const V2 q = pos[i];
      const double r = radius[i];
      V2 push = V2::Zero();
      const int cx0 = grid.cx(q.x() - r), cx1 = grid.cx(q.x() + r), cy0 = grid.cy(q.y() - r), cy1 = grid.cy(q.y() + r);
      for (int cy = cy0; cy <= cy1; ++cy)
        for (int cx = cx0; cx <= cx1; ++cx) {
          const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid.cells_x) + static_cast<std::size_t>(cx);
          for (std::uint32_t k = grid.start[c]; k < grid.start[c + 1]; ++k) {
            const std::uint32_t jdx = grid.items[k];
            if (jdx == i) continue;
            const V2 d = q - pos[jdx];
            const double dist = d.norm(), reach = std::min(r, radius[jdx]);
            if (dist >= reach || dist == 0) continue;
            push += d * (0.5 * (reach - dist) / dist);
          }
        }
      // At most half the dot's radius per step, for stability where many neighbours push at once.
      const double len = push.norm();
      if (len > 0.5 * r) push *= 0.5 * r / len;
      const V2 moved = q + push;
      next[i] = region.contains(moved) ? moved : q;
    }
    pos.swap(next);
  }

  // The dots, radius by the tone at the final place.
  layer.dots.reserve(pos.size());
  for (const V2& q : pos) {
    const double r_pt = stipple_tone(p, light.blurred(static_cast<int>(q.x()), static_cast<int>(q.y()))).radius_pt;
    layer.dots.push_back(Dot{q, r_pt, p.shade});
  }
  return layer;
}

void check_stipple_params(const StippleParams& p, const std::filesystem::path& file, const std::string& where) {
  require_above(p.spacing_mm, 0, 1000, file, where + ".spacing_mm");
  require_in(p.tone_high, 0, 1, file, where + ".tone_high");
  require_in(p.tone_low, 0, 1, file, where + ".tone_low");
  if (p.tone_low > p.tone_high) throw InputError(file, where + ".tone_low", "must not exceed tone_high");
  require_above(p.radius_pt, 0, 50, file, where + ".radius_pt");
  require_above(p.radius_min_pt, 0, 50, file, where + ".radius_min_pt");
  require_above(p.radius_max_pt, 0, 50, file, where + ".radius_max_pt");
  if (p.radius_min_pt > p.radius_max_pt) throw InputError(file, where + ".radius_min_pt", "must not exceed radius_max_pt");
  require_in(p.shade, 0, 1, file, where + ".shade");
  require_int_in(p.relaxation_iterations, 0, 100, file, where + ".relaxation_iterations");
  if (p.tone_curve) check_tone_curve(*p.tone_curve, file, where + ".tone_curve");
}

}  // namespace siv
