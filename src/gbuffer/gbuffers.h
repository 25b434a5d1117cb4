// The geometric buffers (thesis 6.1.2, after Saito and Takahashi 1990): what the ray through each pixel hit.
// All images have the camera's size; pixels with no hit are marked empty (label 0), not zero.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "image/image.h"

namespace siv {

inline constexpr std::uint8_t kCutNear = 1, kCutFace = 2;

struct GBuffers {
  Image<float> depth_mm;             // mm along the ray from the eye (plane) to the hit; +inf = no hit
  Image<Eigen::Vector3f> normal;     // unit outward surface normal, world LPS; (0, 0, 0) = no hit
  Image<Eigen::Vector3f> world_mm;   // hit position, world LPS mm; NaN = no hit
  Image<std::uint8_t> label;         // interest label of the hit segment, 1..255; 0 = no hit
  Image<std::uint16_t> segment;      // segment id at the hit; 0 = no hit
  Image<float> value;                // the volume's value at the hit (trilinear), volume units; NaN = no hit
  // The largest value of the drawn-segment mask met along the ray, 0..1 (the smoothed, trilinearly
  // interpolated mask in sub-voxel mode; the binary mask in nearest mode). Hits have >= 0.5: it is the
  // smooth field whose 0.5 level line is the silhouette, for sub-pixel outlines and clip paths.
  Image<float> coverage;
  // Cut faces: where the drawn surface is the volume's border cutting a segment (the scan's end), not the
  // anatomy's own surface. kCutNear where the hit lies within a voxel of a border face that the segment's
  // voxels reach, kCutFace where it lies on that face (the cut face itself, seen; its normal is then the
  // face's); 0 elsewhere. Empty: no cut information (nothing counts as cut).
  Image<std::uint8_t> cut;

  int width() const { return label.width(); }
  int height() const { return label.height(); }
  bool is_hit(int x, int y) const { return label(x, y) != 0; }
};

// Empty buffers of the given size (every pixel "no hit").
GBuffers make_empty_gbuffers(int width, int height);

}  // namespace siv
