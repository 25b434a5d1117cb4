// Ray casting the G-buffers (thesis 6.1.1) with sub-voxel surfaces and empty-space skipping; see raycast.h.
//
// The stages: (1) which segment ids are drawn; (2) the drawn mask on the part of the grid that holds drawn
// voxels (plus a margin), smoothed by a separable Gaussian; (3) a coarse grid of 8^3-voxel bricks that may
// hold mask > 0; (4) per pixel, march the ray through occupied bricks, jump over empty ones, and bisect the
// 0.5 crossing of the trilinear mask; (5) at the hit, the gradient gives the normal.
#include "gbuffer/raycast.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "core/error.h"

namespace siv {
namespace {

constexpr int kBrick = 8;             // brick edge, voxels
constexpr float kEmpty = 1e-4f;       // mask values at or below this count as empty space
constexpr int kTileRows = 8;          // rows per work item (fixed tiles: the result never depends on threads)
constexpr int kBisections = 14;       // bisection steps: the crossing to step / 16384
constexpr double kPeakSearchVoxels = 2;  // after a hit, look this far on for the mask's peak (coverage)
constexpr double kCutVoxels = 1.0;  // a hit this close to a border face the segment reaches is on its cut
constexpr double kCutOnFace = 0.01;  // ... and on the cut face itself this close to it (the ray entered there)
// Isosurface mode (measured on partial-volume spheres, 0.8 x 0.8 x 2 mm voxels, raycast_test.cpp):
constexpr float kLimiterGain = 3;  // F = min(E, clamp(gain N)): a cut lies at N = 1/6, ~0.58 voxel out; gain 2
                                   // clipped E on the dome's top treads (0.51 mm off, against 0.18 with 3)
constexpr float kRampWidthFactor = 3;  // w = factor |median in - median out|: E unclamped across the crossing cells
constexpr double kShapeSliceRatio = 1.25;  // slices this much coarser than the finest axis are shape-interpolated
constexpr double kShapeWidthSlices = 4;    // ... for treads up to this many slice spacings wide (surfaces > 14 deg off the slices)

// Integer voxel box [lo, hi] (inclusive).
struct VoxelBox {
  Eigen::Vector3i lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return (hi.array() < lo.array()).any(); }
};

// Per segment id: the interest label if the segment is drawn, else 0.
std::vector<std::uint8_t> drawn_label_table(const Segmentation& seg, const std::vector<int>& drawn_labels) {
  std::vector<std::uint8_t> table(65536, 0);
  for (const Segment& s : seg.segments) {
    const bool drawn = drawn_labels.empty() ||
                       std::find(drawn_labels.begin(), drawn_labels.end(), s.interest_label) != drawn_labels.end();
    if (drawn) table[s.id] = static_cast<std::uint8_t>(std::clamp(s.interest_label, 1, 255));
  }
  return table;
}

VoxelBox drawn_voxel_box(const Segmentation& seg, const std::vector<std::uint8_t>& table) {
  const Size3 n = seg.labels.size();
  VoxelBox box{{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()},
               {-1, -1, -1}};
  const auto labels = seg.labels.data();
  std::size_t i = 0;
  for (std::int64_t z = 0; z < n.z; ++z)
    for (std::int64_t y = 0; y < n.y; ++y)
      for (std::int64_t x = 0; x < n.x; ++x, ++i) {
        if (!table[labels[i]]) continue;
        const Eigen::Vector3i v(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        box.lo = box.lo.cwiseMin(v);
        box.hi = box.hi.cwiseMax(v);
      }
  if (box.hi.x() < 0) return {};
  return box;
}

// One 1D Gaussian pass along `axis` of a float grid, in place (a row buffer per line).
void blur_axis(Array3<float>& a, int axis, const std::vector<float>& kernel) {
  const Size3 n = a.size();
  const int r = static_cast<int>(kernel.size() / 2);
  const std::int64_t len = axis == 0 ? n.x : axis == 1 ? n.y : n.z;
  const std::int64_t stride = axis == 0 ? 1 : axis == 1 ? n.x : n.x * n.y;
  const std::int64_t lines_a = axis == 0 ? n.y : n.x, lines_b = axis == 2 ? n.y : n.z;
  std::vector<float> line(static_cast<std::size_t>(len));
  auto data = a.data();
  for (std::int64_t b = 0; b < lines_b; ++b)
    for (std::int64_t l = 0; l < lines_a; ++l) {
      const std::int64_t start = axis == 0 ? n.x * (l + n.y * b) : axis == 1 ? l + n.x * n.y * b : l + n.x * b;
      for (std::int64_t i = 0; i < len; ++i) line[static_cast<std::size_t>(i)] = data[static_cast<std::size_t>(start + i * stride)];
      for (std::int64_t i = 0; i < len; ++i) {
        float s = 0;
        for (int k = -r; k <= r; ++k) {
          const std::int64_t j = std::clamp<std::int64_t>(i + k, 0, len - 1);
          s += kernel[static_cast<std::size_t>(k + r)] * line[static_cast<std::size_t>(j)];
        }
        data[static_cast<std::size_t>(start + i * stride)] = s;
      }
    }
}

std::vector<float> gaussian_kernel(double sigma) {
  if (sigma <= 0) return {1.0f};
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<float> k(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[static_cast<std::size_t>(i + r)] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& v : k) v = static_cast<float>(v / sum);
  return k;
}

// Shape-based interpolation across coarse slices (Raya and Udupa 1990). Trilinear interpolation between two
// slices whose contours lie apart in the slice plane puts the 0.5 crossing halfway between the slices over
// the whole gap: flat treads, one per slice, which the light shows as bands. Here each slice of `f` along
// `axis` becomes a clamped signed distance to its own 0.5 contour, 0.5 + d / (2 width) inside and
// 0.5 - d / (2 width) outside (d in mm, in the slice plane, to the contour's sub-voxel crossings on the grid
// edges). The contour on each slice stays where it was; between slices the interpolated crossing now moves
// linearly from one slice's contour to the next: a ruled surface where there were treads no wider than `width`.
void shape_interpolate_slices(Array3<float>& f, int axis, const Eigen::Vector3d& spacing, double width_mm) {
  const Size3 n = f.size();
  const int ua = axis == 0 ? 1 : 0, va = axis == 2 ? 1 : 2;  // the slice plane's axes
  const std::int64_t dims[3] = {n.x, n.y, n.z};
  const int nu = static_cast<int>(dims[ua]), nv = static_cast<int>(dims[va]);
  const double su = spacing[ua], sv = spacing[va];
  const std::size_t count = static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv);
  std::vector<float> slice(count);
  std::vector<float> cu(count), cv(count), d2(count);  // nearest contour point (slice px) and its squared mm distance
  const float inf = std::numeric_limits<float>::infinity();
  const auto at = [&](int u, int v, std::int64_t w) -> float& {
    std::int64_t c[3];
    c[ua] = u;
    c[va] = v;
    c[axis] = w;
    return f(c[0], c[1], c[2]);
  };
  for (std::int64_t w = 0; w < dims[axis]; ++w) {
    for (int v = 0; v < nv; ++v)
      for (int u = 0; u < nu; ++u) slice[static_cast<std::size_t>(v * nu + u)] = at(u, v, w);
    std::fill(d2.begin(), d2.end(), inf);
    const auto offer = [&](std::size_t i, int u, int v, float pu, float pv) {
      const double du = (pu - static_cast<float>(u)) * su, dv = (pv - static_cast<float>(v)) * sv;
      const auto d = static_cast<float>(du * du + dv * dv);
      if (d < d2[i]) d2[i] = d, cu[i] = pu, cv[i] = pv;
    };
    // Seeds: the crossings on edges whose ends lie on either side of 0.5, offered to both ends.
    bool any = false;
    for (int v = 0; v < nv; ++v)
      for (int u = 0; u < nu; ++u) {
        const std::size_t i = static_cast<std::size_t>(v * nu + u);
        const float a = slice[i];
        for (int e = 0; e < 2; ++e) {
          const int u1 = u + (e == 0), v1 = v + (e == 1);
          if (u1 >= nu || v1 >= nv) continue;
          const std::size_t j = static_cast<std::size_t>(v1 * nu + u1);
          const float b = slice[j];
          if ((a >= 0.5f) == (b >= 0.5f)) continue;
          any = true;
          const float t = std::clamp((0.5f - a) / (b - a), 0.0f, 1.0f);
          const float pu = static_cast<float>(u) + t * static_cast<float>(u1 - u), pv = static_cast<float>(v) + t * static_cast<float>(v1 - v);
          offer(i, u, v, pu, pv);
          offer(j, u1, v1, pu, pv);
        }
      }
    if (!any) {  // all inside or all outside
      for (int v = 0; v < nv; ++v)
        for (int u = 0; u < nu; ++u) at(u, v, w) = slice[static_cast<std::size_t>(v * nu + u)] >= 0.5f ? 1.0f : 0.0f;
      continue;
    }
    // Two raster passes hand each pixel its neighbours' nearest points (vector propagation, 8 neighbours).
    for (int pass = 0; pass < 2; ++pass) {
      const int step = pass == 0 ? 1 : -1;
      const int nbu[4] = {-1, 0, 1, -1}, nbv[4] = {-1, -1, -1, 0};
      for (int vi = 0; vi < nv; ++vi) {
        const int v = pass == 0 ? vi : nv - 1 - vi;
        for (int ui = 0; ui < nu; ++ui) {
          const int u = pass == 0 ? ui : nu - 1 - ui;
          const std::size_t i = static_cast<std::size_t>(v * nu + u);
          for (int k = 0; k < 4; ++k) {
            const int u2 = u + step * nbu[k], v2 = v + step * nbv[k];
            if (u2 < 0 || v2 < 0 || u2 >= nu || v2 >= nv) continue;
            const std::size_t j = static_cast<std::size_t>(v2 * nu + u2);
            if (d2[j] < inf) offer(i, u, v, cu[j], cv[j]);
          }
        }
      }
    }
    const auto inv = static_cast<float>(0.5 / width_mm);
    for (int v = 0; v < nv; ++v)
      for (int u = 0; u < nu; ++u) {
        const std::size_t i = static_cast<std::size_t>(v * nu + u);
        const float d = std::min(std::sqrt(d2[i]) * inv, 0.5f);
        at(u, v, w) = slice[i] >= 0.5f ? 0.5f + d : 0.5f - d;
      }
  }
}

// The drawn mask on a sub-grid: mask(i, j, k) for volume voxel lo + (i, j, k), 1 for drawn voxels, smoothed.
struct MaskGrid {
  Array3<float> mask;        // on the sub-grid
  Array3<float> binary;      // unsmoothed (nearest mode only; empty otherwise)
  Array3<float> for_normals;  // smoothed by normal_sigma_voxels (empty when that equals the mask's sigma)
  Eigen::Vector3i lo{0, 0, 0};  // volume voxel of sub-grid voxel (0, 0, 0)
  Eigen::Vector3i size{0, 0, 0};
  // Brick occupancy: brick (bx, by, bz) covers sub-grid voxels [8 b, 8 b + 8).
  Eigen::Vector3i bricks{0, 0, 0};
  std::vector<std::uint8_t> occupied;
  bool brick_occupied(const Eigen::Vector3i& b) const {
    return occupied[static_cast<std::size_t>(b.x() + bricks.x() * (b.y() + bricks.y() * b.z()))] != 0;
  }
};

// The volume's values on the mask's sub-grid as floats (for NormalSource::Volume gradients).
Array3<float> volume_on_subgrid(const Volume& volume, const MaskGrid& g) {
  Array3<float> out(Size3{g.size.x(), g.size.y(), g.size.z()});
  visit_voxels(volume, [&](const auto& a) {
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y)
        for (int x = 0; x < g.size.x(); ++x) out(x, y, z) = static_cast<float>(a(x + g.lo.x(), y + g.lo.y(), z + g.lo.z()));
  });
  return out;
}

// Isosurface mode, per drawn segment: the boundary iso-value estimated from the volume (see raycast.h).
struct IsoParams {
  bool has_contrast = false;  // false: the segment's surface is its smoothed mask (no usable intensity edge)
  float t = 0;                // iso-value, volume units
  float sign = 1;             // +1: the inside is brighter than the outside
  float inv_w = 0;            // 1 / ramp width, per volume unit
};

// The boundary pairs of every drawn segment: face-adjacent voxels a (in the segment) and b (in no drawn
// segment). t is the midpoint of median v(a) and median v(b) (the median of the pair midpoints put the
// partial-volume sphere 3-10 % further off), the ramp width w = kRampWidthFactor |median v(a) - median v(b)|.
// A segment uses its iso-surface when the medians differ, at least half of its pairs straddle t the right way
// round (not a clip plane or a hand-painted blob in uniform tissue), and the boundary values carry partial-volume
// information: v(a) or v(b) spread over more than 1 % of the contrast between their quartiles (a binary
// volume's staircase is better served by the smoothed mask).
std::vector<IsoParams> iso_params(const Volume& volume, const Segmentation& seg, const std::vector<std::uint8_t>& table,
                                  const VoxelBox& drawn) {
  std::vector<IsoParams> out(65536);
  std::vector<std::vector<float>> in(65536), outside(65536);
  const Size3 n = seg.labels.size();
  visit_voxels(volume, [&](const auto& a) {
    for (int z = drawn.lo.z(); z <= drawn.hi.z(); ++z)
      for (int y = drawn.lo.y(); y <= drawn.hi.y(); ++y)
        for (int x = drawn.lo.x(); x <= drawn.hi.x(); ++x) {
          const std::uint16_t id = seg.labels(x, y, z);
          if (!table[id]) continue;
          const auto va = static_cast<float>(a(x, y, z));
          const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
          for (const auto& c : nb) {
            if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= n.x || c[1] >= n.y || c[2] >= n.z) continue;
            if (table[seg.labels(c[0], c[1], c[2])]) continue;
            const auto vb = static_cast<float>(a(c[0], c[1], c[2]));
            if (!std::isfinite(va) || !std::isfinite(vb)) continue;
            in[id].push_back(va);
            outside[id].push_back(vb);
          }
        }
  });
  const auto quantile = [](std::vector<float> v, double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[static_cast<std::size_t>(k)];
  };
  const auto median = [&](const std::vector<float>& v) { return quantile(v, 0.5); };
  const auto iqr = [&](const std::vector<float>& v) { return quantile(v, 0.75) - quantile(v, 0.25); };
  for (std::size_t id = 1; id < in.size(); ++id) {
    if (in[id].size() < 8) continue;
    const float m_in = median(in[id]), m_out = median(outside[id]);
    const float contrast = std::abs(m_in - m_out);
    if (!(contrast > 1e-4f * std::max({1.0f, std::abs(m_in), std::abs(m_out)}))) continue;
    IsoParams& p = out[id];
    p.sign = m_in > m_out ? 1.0f : -1.0f;
    p.t = 0.5f * (m_in + m_out);
    p.inv_w = 1.0f / (kRampWidthFactor * contrast);
    std::size_t straddle = 0;
    for (std::size_t i = 0; i < in[id].size(); ++i)
      straddle += p.sign * (in[id][i] - p.t) > 0 && p.sign * (outside[id][i] - p.t) < 0;
    const bool is_partial_volume = std::max(iqr(in[id]), iqr(outside[id])) > 0.01f * contrast;
    p.has_contrast = 2 * straddle >= in[id].size() && is_partial_volume;
  }
  return out;
}

MaskGrid build_mask(const Volume& volume, const Segmentation& seg, const std::vector<std::uint8_t>& table,
                    const VoxelBox& drawn, const RaycastParams& params) {
  const Size3 n = seg.labels.size();
  const int margin = static_cast<int>(std::ceil(3 * std::max(params.mask_sigma_voxels, params.normal_sigma_voxels))) + 2;
  MaskGrid g;
  g.lo = (drawn.lo.array() - margin).max(0);
  const Eigen::Vector3i hi = (drawn.hi.array() + margin).min(Eigen::Array3i(static_cast<int>(n.x) - 1, static_cast<int>(n.y) - 1, static_cast<int>(n.z) - 1));
  g.size = hi - g.lo + Eigen::Vector3i::Ones();
  g.mask = Array3<float>(Size3{g.size.x(), g.size.y(), g.size.z()}, 0.0f);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x)
        g.mask(x, y, z) = table[seg.labels(x + g.lo.x(), y + g.lo.y(), z + g.lo.z())] ? 1.0f : 0.0f;
  if (params.surface == SurfaceMode::Nearest) g.binary = g.mask;
  if (params.normal_sigma_voxels != params.mask_sigma_voxels && params.surface != SurfaceMode::Isosurface) {
    g.for_normals = g.mask;
    const std::vector<float> kernel = gaussian_kernel(params.normal_sigma_voxels);
    if (kernel.size() > 1)
      for (int axis = 0; axis < 3; ++axis) blur_axis(g.for_normals, axis, kernel);
  }
  float occupied_above = kEmpty;  // bricks hold a voxel above this (see below)
  // Isosurface mode: each voxel's owner, itself if drawn, else a drawn segment within a few face steps.
  std::vector<IsoParams> iso;
  Array3<std::uint16_t> owner;
  if (params.surface == SurfaceMode::Isosurface) {
    iso = iso_params(volume, seg, table, drawn);
    owner = Array3<std::uint16_t>(Size3{g.size.x(), g.size.y(), g.size.z()}, 0);
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y)
        for (int x = 0; x < g.size.x(); ++x) {
          const std::uint16_t id = seg.labels(x + g.lo.x(), y + g.lo.y(), z + g.lo.z());
          if (table[id]) owner(x, y, z) = id;
        }
    const int passes = std::max(2, static_cast<int>(std::ceil(3 * params.mask_sigma_voxels)));
    for (int pass = 0; pass < passes; ++pass) {
      const Array3<std::uint16_t> before = owner;
      for (int z = 0; z < g.size.z(); ++z)
        for (int y = 0; y < g.size.y(); ++y)
          for (int x = 0; x < g.size.x(); ++x) {
            if (before(x, y, z)) continue;
            const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
            for (const auto& c : nb) {
              if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= g.size.x() || c[1] >= g.size.y() || c[2] >= g.size.z()) continue;
              if (const std::uint16_t id = before(c[0], c[1], c[2])) {
                owner(x, y, z) = id;
                break;
              }
            }
          }
    }
  }

  const std::vector<float> kernel = gaussian_kernel(params.mask_sigma_voxels);
  if (kernel.size() > 1)
    for (int axis = 0; axis < 3; ++axis) blur_axis(g.mask, axis, kernel);

  // Isosurface mode: the surface field F = min(E, clamp(2 N)), E the owner's ramp of the (equally smoothed)
  // volume, N the smoothed mask; segments without contrast keep N.
  if (params.surface == SurfaceMode::Isosurface) {
    const Array3<float> v = volume_on_subgrid(volume, g);
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y)
        for (int x = 0; x < g.size.x(); ++x) {
          const std::uint16_t id = owner(x, y, z);
          float& f = g.mask(x, y, z);
          if (!id) {
            f = 0;
            continue;
          }
          const IsoParams& p = iso[id];
          if (!p.has_contrast) continue;
          const float e = std::clamp(0.5f + p.sign * (v(x, y, z) - p.t) * p.inv_w, 0.0f, 1.0f);
          f = std::min(e, std::clamp(kLimiterGain * f, 0.0f, 1.0f));
        }
    // Coarse slices, on request: F shape-interpolated between the slices (see shape_interpolate_slices).
    const Eigen::Vector3d sp = volume.spacing_mm;
    int slice_axis = 0;
    sp.maxCoeff(&slice_axis);
    if (params.shape_slices && sp[slice_axis] >= kShapeSliceRatio * sp.minCoeff()) {
      shape_interpolate_slices(g.mask, slice_axis, sp, kShapeWidthSlices * sp[slice_axis]);
      // The field now falls off over kShapeWidthSlices slices: bricks only within a slice spacing of the
      // surface (plus the voxel of reach below) can hold a crossing or a near miss's coverage that matters.
      occupied_above = 0.5f - 0.5f / static_cast<float>(kShapeWidthSlices);
    }
    // Normals: the gradient of F itself (its level set is the surface: the mask's normals keep the slices'
    // terraces, 22 deg off on the partial-volume sphere against 5 from F), smoothed on to normal_sigma in all.
    const double extra = params.normal_sigma_voxels > params.mask_sigma_voxels
                             ? std::sqrt(params.normal_sigma_voxels * params.normal_sigma_voxels -
                                         params.mask_sigma_voxels * params.mask_sigma_voxels)
                             : 0.0;
    const std::vector<float> normal_kernel = gaussian_kernel(extra);
    if (normal_kernel.size() > 1) {
      g.for_normals = g.mask;
      for (int axis = 0; axis < 3; ++axis) blur_axis(g.for_normals, axis, normal_kernel);
    }
  }

  // Bricks that hold any mask above occupied_above, or whose neighbour voxel one step outside does (trilinear
  // interpolation inside a brick reads one voxel beyond it).
  g.bricks = (g.size.array() + kBrick - 1) / kBrick;
  g.occupied.assign(static_cast<std::size_t>(g.bricks.prod()), 0);
  for (int z = 0; z < g.size.z(); ++z)
    for (int y = 0; y < g.size.y(); ++y)
      for (int x = 0; x < g.size.x(); ++x) {
        if (g.mask(x, y, z) <= occupied_above) continue;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const Eigen::Vector3i v(x + dx, y + dy, z + dz);
              if ((v.array() < 0).any() || (v.array() >= g.size.array()).any()) continue;
              const Eigen::Vector3i b = v / kBrick;
              g.occupied[static_cast<std::size_t>(b.x() + g.bricks.x() * (b.y() + g.bricks.y() * b.z()))] = 1;
            }
      }
  return g;
}

// Trilinear volume value at continuous voxel position p (clamped).
double volume_value(const Volume& volume, const Eigen::Vector3d& p) {
  return visit_voxels(volume, [&](const auto& a) -> double {
    const Size3 n = a.size();
    const double px = std::clamp(p.x(), 0.0, static_cast<double>(n.x - 1));
    const double py = std::clamp(p.y(), 0.0, static_cast<double>(n.y - 1));
    const double pz = std::clamp(p.z(), 0.0, static_cast<double>(n.z - 1));
    const auto x0 = static_cast<std::int64_t>(std::floor(px)), y0 = static_cast<std::int64_t>(std::floor(py)),
               z0 = static_cast<std::int64_t>(std::floor(pz));
    const std::int64_t x1 = std::min(x0 + 1, n.x - 1), y1 = std::min(y0 + 1, n.y - 1), z1 = std::min(z0 + 1, n.z - 1);
    const double fx = px - static_cast<double>(x0), fy = py - static_cast<double>(y0), fz = pz - static_cast<double>(z0);
    const auto v = [&](std::int64_t x, std::int64_t y, std::int64_t z) { return static_cast<double>(a(x, y, z)); };
    const double c00 = v(x0, y0, z0) * (1 - fx) + v(x1, y0, z0) * fx, c10 = v(x0, y1, z0) * (1 - fx) + v(x1, y1, z0) * fx;
    const double c01 = v(x0, y0, z1) * (1 - fx) + v(x1, y0, z1) * fx, c11 = v(x0, y1, z1) * (1 - fx) + v(x1, y1, z1) * fx;
    return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
  });
}

// The ray's parameter interval inside the axis-aligned box [lo, hi] (voxel space; t in the ray's units).
bool clip_to_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 double& t0, double& t1) {
  t0 = 0;
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

struct Caster {
  const Volume& volume;
  const Segmentation& seg;
  const Camera& camera;
  const RaycastParams& params;
  const std::vector<std::uint8_t>& table;
  const MaskGrid& grid;
  const Array3<float>* volume_field;  // sub-grid values, for NormalSource::Volume
  Eigen::Affine3d voxel_from_world;
  Eigen::Matrix3d world_from_axis;   // direction matrix: gradients along i, j, k (per mm) to world
  Eigen::Vector3d spacing;
  double step_mm;
  bool nearest;

  // Mask value at sub-grid position q (continuous, voxel centres at integers).
  float mask_at(const Eigen::Vector3d& q) const {
    if (nearest) {
      const Eigen::Vector3i v = q.array().round().cast<int>();
      if ((v.array() < 0).any() || (v.array() >= grid.size.array()).any()) return 0;
      return grid.binary(v.x(), v.y(), v.z());
    }
    if ((q.array() < -0.5).any() || (q.array() > grid.size.cast<double>().array() - 0.5).any()) return 0;
    return trilinear(grid.mask, q);
  }

  bool brick_empty(const Eigen::Vector3d& q, Eigen::Vector3i& brick) const {
    const Eigen::Vector3i v = q.array().round().cast<int>().max(0).min(grid.size.array() - 1);
    brick = v / kBrick;
    return !grid.brick_occupied(brick);
  }

  void cast(int px, int py, GBuffers& out) const {
    const Ray ray = camera_ray(camera, px + 0.5, py + 0.5);
    // The ray in sub-grid voxel coordinates: q(t) = qo + t qd, t in mm along the world ray.
    const Eigen::Vector3d lo_offset = grid.lo.cast<double>();
    const Eigen::Vector3d qo = voxel_from_world * ray.origin_mm - lo_offset;
    const Eigen::Vector3d qd = voxel_from_world.linear() * ray.direction;
    double t0 = 0, t1 = 0;
    const Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(-0.5);
    Eigen::Vector3d box_hi = grid.size.cast<double>() - Eigen::Vector3d::Constant(0.5);
    if (!params.skip_empty_space) {  // the whole volume's box, sampled everywhere
      const Size3 n = seg.labels.size();
      const Eigen::Vector3d full_lo = box_lo - lo_offset;
      const Eigen::Vector3d full_hi = Eigen::Vector3d(static_cast<double>(n.x), static_cast<double>(n.y), static_cast<double>(n.z)) - Eigen::Vector3d::Constant(0.5) - lo_offset;
      if (!clip_to_box(qo, qd, full_lo, full_hi, t0, t1)) return;
    } else if (!clip_to_box(qo, qd, box_lo, box_hi, t0, t1)) {
      return;
    }

    float peak = 0;
    double t = t0, t_prev = t0;
    float m_prev = 0;
    bool hit = false;
    while (t <= t1) {
      const Eigen::Vector3d q = qo + t * qd;
      if (params.skip_empty_space) {
        Eigen::Vector3i b;
        if (brick_empty(q, b)) {
          // Jump to where the ray leaves this brick.
          const Eigen::Vector3d blo = (b * kBrick).cast<double>() - Eigen::Vector3d::Constant(0.5);
          const Eigen::Vector3d bhi = blo + Eigen::Vector3d::Constant(kBrick);
          double e0 = 0, e1 = 0;
          if (clip_to_box(qo + t * qd, qd, blo, bhi, e0, e1)) t += e1;
          t += 1e-6 * step_mm;
          t_prev = t;
          m_prev = 0;
          continue;
        }
      }
      const float m = mask_at(q);
      peak = std::max(peak, m);
      if (m >= 0.5f) {
        hit = true;
        break;
      }
      t_prev = t;
      m_prev = m;
      t += step_mm;
    }
    if (!hit) {
      out.coverage(px, py) = peak;
      return;
    }

    // Refine: bisect the 0.5 crossing between t_prev (outside) and t (inside). A ray that starts inside
    // (the surface is cut by the volume's edge) keeps its entry point.
    double t_hit = t;
    if (!nearest && t > t0 && m_prev < 0.5f) {
      double a = t_prev, b = t;
      for (int i = 0; i < kBisections; ++i) {
        const double c = 0.5 * (a + b);
        (mask_at(qo + c * qd) >= 0.5f ? b : a) = c;
      }
      t_hit = 0.5 * (a + b);
    }
    // Coverage: the mask's peak a little further on, so the silhouette field is smooth across the edge.
    const double peak_end = t + kPeakSearchVoxels * step_mm / params.step_voxels;
    for (double s = t; s <= std::min(peak_end, t1); s += step_mm) peak = std::max(peak, mask_at(qo + s * qd));

    const Eigen::Vector3d q = qo + t_hit * qd;
    const Eigen::Vector3d p_world = ray.origin_mm + t_hit * ray.direction;

    // The segment at the hit: the drawn voxel nearest to it among the cell's eight corners.
    std::uint16_t segment = 0;
    double best = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d pv = q + lo_offset;
    const Eigen::Vector3i base = pv.array().floor().cast<int>();
    const Size3 n = seg.labels.size();
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3i v = base + Eigen::Vector3i(c & 1, (c >> 1) & 1, (c >> 2) & 1);
      if (v.x() < 0 || v.y() < 0 || v.z() < 0 || v.x() >= n.x || v.y() >= n.y || v.z() >= n.z) continue;
      const std::uint16_t id = seg.labels(v.x(), v.y(), v.z());
      if (!table[id]) continue;
      const double d = (v.cast<double>() - pv).squaredNorm();
      if (d < best) best = d, segment = id;
    }
    if (segment == 0) {  // the smoothed surface can lie just beyond the cell's voxels: look one voxel wider
      for (int dz = -1; dz <= 2; ++dz)
        for (int dy = -1; dy <= 2; ++dy)
          for (int dx = -1; dx <= 2; ++dx) {
            const Eigen::Vector3i v = base + Eigen::Vector3i(dx, dy, dz);
            if (v.x() < 0 || v.y() < 0 || v.z() < 0 || v.x() >= n.x || v.y() >= n.y || v.z() >= n.z) continue;
            const std::uint16_t id = seg.labels(v.x(), v.y(), v.z());
            if (!table[id]) continue;
            const double d = (v.cast<double>() - pv).squaredNorm();
            if (d < best) best = d, segment = id;
          }
    }
    if (segment == 0) {  // no drawn voxel near the crossing: count it as a miss
      out.coverage(px, py) = std::min(peak, 0.499f);
      return;
    }

    // The normal: outward, from the mask's gradient (or the volume's, oriented by the mask's).
    const Array3<float>& normal_field = grid.for_normals.empty() ? grid.mask : grid.for_normals;
    const Eigen::Vector3d g_mask = world_from_axis * gradient_at(normal_field, spacing, q, params.gradient);
    Eigen::Vector3d normal = -g_mask;
    if (params.normals == NormalSource::Volume) {
      const Eigen::Vector3d g_vol = world_from_axis * gradient_at(*volume_field, spacing, q, params.gradient);
      const Eigen::Vector3d outward = g_mask.squaredNorm() > 0 ? Eigen::Vector3d(-g_mask) : Eigen::Vector3d(-ray.direction);
      normal = g_vol.dot(outward) >= 0 ? g_vol : Eigen::Vector3d(-g_vol);
    }
    if (!(normal.squaredNorm() > 1e-20)) normal = -ray.direction;

    // On a cut face (the ray enters the segment through the grid's border) the surface is the flat face.
    Eigen::Vector3d face_normal;
    const std::uint8_t cut = cut_class(pv, face_normal);
    if (cut == kCutFace) normal = face_normal;
    out.cut(px, py) = cut;

    out.depth_mm(px, py) = static_cast<float>(t_hit);
    out.normal(px, py) = normal.normalized().cast<float>();
    out.world_mm(px, py) = p_world.cast<float>();
    out.label(px, py) = table[segment];
    out.segment(px, py) = segment;
    out.value(px, py) = static_cast<float>(volume_value(volume, pv));
    out.coverage(px, py) = std::max(peak, 0.5f);
  }

  // The hit at full-grid voxel position pv against the grid's border faces (at -0.5 and n - 0.5): kCutNear
  // (gbuffers.h) when it lies within kCutVoxels of a face and a drawn voxel of the border layer lies beside it
  // (the segment reaches the border there: it was cut), kCutFace when it lies on that face itself (the ray
  // entered the segment through it), with the face's outward world normal in `face_normal`; else 0.
  std::uint8_t cut_class(const Eigen::Vector3d& pv, Eigen::Vector3d& face_normal) const {
    const Size3 n = seg.labels.size();
    const Eigen::Vector3d size(static_cast<double>(n.x), static_cast<double>(n.y), static_cast<double>(n.z));
    std::uint8_t best = 0;
    for (int a = 0; a < 3; ++a)
      for (const int side : {-1, 1}) {
        const double to_face = side < 0 ? pv[a] + 0.5 : size[a] - 0.5 - pv[a];
        if (!(to_face < kCutVoxels)) continue;
        // A drawn voxel in the border layer within one voxel of the hit, across the face.
        Eigen::Vector3i c = pv.array().round().cast<int>();
        c = c.cwiseMax(0).cwiseMin(Eigen::Vector3i(static_cast<int>(n.x) - 1, static_cast<int>(n.y) - 1, static_cast<int>(n.z) - 1));
        c[a] = side < 0 ? 0 : static_cast<int>(size[a]) - 1;
        bool reaches = false;
        for (int du = -1; du <= 1 && !reaches; ++du)
          for (int dv = -1; dv <= 1 && !reaches; ++dv) {
            Eigen::Vector3i v = c;
            v[(a + 1) % 3] += du;
            v[(a + 2) % 3] += dv;
            if ((v.array() < 0).any() || v.x() >= n.x || v.y() >= n.y || v.z() >= n.z) continue;
            reaches = table[seg.labels(v.x(), v.y(), v.z())] != 0;
          }
        if (!reaches) continue;
        const std::uint8_t c_class = to_face < kCutOnFace ? kCutFace : kCutNear;
        if (c_class > best) {
          Eigen::Vector3d axis = Eigen::Vector3d::Zero();
          axis[a] = side;
          face_normal = (world_from_axis * axis).normalized();
          best = c_class;
        }
      }
    return best;
  }
};

}  // namespace

std::optional<WorldBox> drawn_world_box(const Segmentation& segmentation, const std::vector<int>& drawn_labels) {
  const VoxelBox box = drawn_voxel_box(segmentation, drawn_label_table(segmentation, drawn_labels));
  if (box.empty()) return std::nullopt;
  const Eigen::Affine3d world_from_voxel_ = world_from_voxel(segmentation);
  WorldBox w{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
             Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d v((c & 1) ? box.hi.x() + 0.5 : box.lo.x() - 0.5, (c & 2) ? box.hi.y() + 0.5 : box.lo.y() - 0.5,
                            (c & 4) ? box.hi.z() + 0.5 : box.lo.z() - 0.5);
    const Eigen::Vector3d p = world_from_voxel_ * v;
    w.lo_mm = w.lo_mm.cwiseMin(p);
    w.hi_mm = w.hi_mm.cwiseMax(p);
  }
  return w;
}

GBuffers raycast(const Volume& volume, const Segmentation& segmentation, const Camera& camera, const RaycastParams& params) {
  check_raycast_params(params);
  check_camera(camera);
  check_matches(segmentation, volume, {});
  GBuffers out = make_empty_gbuffers(camera.width_px, camera.height_px);
  const std::vector<std::uint8_t> table = drawn_label_table(segmentation, params.drawn_labels);
  const VoxelBox drawn = drawn_voxel_box(segmentation, table);
  if (drawn.empty()) {
    if (params.progress) params.progress(1.0);
    return out;
  }
  const MaskGrid grid = build_mask(volume, segmentation, table, drawn, params);
  Array3<float> volume_field;
  if (params.normals == NormalSource::Volume) volume_field = volume_on_subgrid(volume, grid);

  const Caster caster{volume,
                      segmentation,
                      camera,
                      params,
                      table,
                      grid,
                      &volume_field,
                      volume.world_from_voxel().inverse(),
                      volume.direction,
                      volume.spacing_mm,
                      params.step_voxels * volume.spacing_mm.minCoeff(),
                      params.surface == SurfaceMode::Nearest};

  // Rows in fixed tiles, taken by every thread from a shared counter; the calling thread reports progress.
  const int tiles = (camera.height_px + kTileRows - 1) / kTileRows;
  std::atomic<int> next{0}, done{0};
  const auto cancelled = [&] { return params.cancel && params.cancel->load(std::memory_order_relaxed); };
  const auto run_tile = [&](int tile) {
    if (cancelled()) return;
    const int y_end = std::min(camera.height_px, (tile + 1) * kTileRows);
    for (int y = tile * kTileRows; y < y_end; ++y)
      for (int x = 0; x < camera.width_px; ++x) caster.cast(x, y, out);
    done.fetch_add(1);
  };
  const int threads = params.threads > 0 ? params.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i)
    pool.emplace_back([&] {
      for (int tile; (tile = next.fetch_add(1)) < tiles;) run_tile(tile);
    });
  for (int tile; (tile = next.fetch_add(1)) < tiles;) {
    run_tile(tile);
    if (params.progress) params.progress(static_cast<double>(done.load()) / tiles);
  }
  for (std::thread& t : pool) t.join();
  if (cancelled()) throw Cancelled();
  if (params.progress) params.progress(1.0);
  return out;
}

}  // namespace siv

#include "core/checks.h"

namespace siv {

void check_raycast_params(const RaycastParams& p, const std::filesystem::path& file, const std::string& where) {
  for (std::size_t i = 0; i < p.drawn_labels.size(); ++i)
    require_int_in(p.drawn_labels[i], 1, 255, file, where + ".drawn_labels[" + std::to_string(i) + "]");
  require_in(p.mask_sigma_voxels, 0, 3, file, where + ".mask_sigma_voxels");
  require_in(p.normal_sigma_voxels, 0, 4, file, where + ".normal_sigma_voxels");
  // Below 1/20 voxel the march only costs time (the hit is refined by bisection): 1e-9 would never end.
  require_in(p.step_voxels, 0.05, 1, file, where + ".step_voxels");
  require_int_in(p.threads, 0, 1024, file, where + ".threads");
}

}  // namespace siv

namespace siv {

std::string_view surface_mode_name(SurfaceMode m) {
  switch (m) {
    case SurfaceMode::Isosurface: return "isosurface";
    case SurfaceMode::Subvoxel: return "subvoxel";
    case SurfaceMode::Nearest: return "nearest";
  }
  return "?";
}
std::optional<SurfaceMode> surface_mode_from_name(std::string_view name) {
  if (name == "isosurface") return SurfaceMode::Isosurface;
  if (name == "subvoxel") return SurfaceMode::Subvoxel;
  if (name == "nearest") return SurfaceMode::Nearest;
  return std::nullopt;
}

std::string_view normal_source_name(NormalSource s) { return s == NormalSource::Mask ? "mask" : "volume"; }
std::optional<NormalSource> normal_source_from_name(std::string_view name) {
  if (name == "mask") return NormalSource::Mask;
  if (name == "volume") return NormalSource::Volume;
  return std::nullopt;
}

}  // namespace siv
