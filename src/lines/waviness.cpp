// Waviness: exact subdivision, then a smooth seeded displacement of nodes and handles.
#include "lines/waviness.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace siv {
namespace {

double polygon_length(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  return (b - a).norm() + (c - b).norm() + (d - c).norm();
}

// C1 interpolation of lattice values (smoothstep weights), periodic over values.size() when `periodic`.
double noise_at(const std::vector<double>& values, double u, bool periodic) {
  const auto n = static_cast<long long>(values.size());
  const double f = std::floor(u);
  const double t = u - f, w = t * t * (3 - 2 * t);
  long long i = static_cast<long long>(f), j = i + 1;
  if (periodic) {
    i = ((i % n) + n) % n, j = ((j % n) + n) % n;
  } else {
    i = std::clamp(i, 0LL, n - 1), j = std::clamp(j, 0LL, n - 1);
  }
  return values[static_cast<std::size_t>(i)] * (1 - w) + values[static_cast<std::size_t>(j)] * w;
}

}  // namespace

BezierChain subdivide(const BezierChain& chain, double max_length_px) {
  if (!(max_length_px > 0) || !std::isfinite(max_length_px))
    throw std::invalid_argument("subdivide: max_length_px must be positive and finite");
  if (chain.nodes.size() < 2) return chain;
  BezierChain out;
  out.nodes.push_back(chain.nodes[0]);
  if (!chain.source.empty()) out.source.push_back(chain.source[0]);
  struct Piece {
    Eigen::Vector2d a, b, c, d;
    int depth;
  };
  for (std::size_t i = 0; i + 1 < chain.nodes.size(); ++i) {
    // Halve (de Casteljau at t = 1/2) until each piece's control polygon is short enough; a stack keeps the
    // pieces in order (the second half is pushed first). 40 halvings reach any finite length's precision.
    std::vector<Piece> stack{{chain.nodes[i], chain.controls[2 * i], chain.controls[2 * i + 1], chain.nodes[i + 1], 0}};
    while (!stack.empty()) {
      const Piece q = stack.back();
      stack.pop_back();
      if (polygon_length(q.a, q.b, q.c, q.d) <= max_length_px || q.depth >= 40) {
        out.controls.push_back(q.b), out.controls.push_back(q.c), out.nodes.push_back(q.d);
        if (!chain.source.empty()) out.source.push_back(stack.empty() ? chain.source[i + 1] : chain.source[i]);
        continue;
      }
      const Eigen::Vector2d ab = 0.5 * (q.a + q.b), bc = 0.5 * (q.b + q.c), cd = 0.5 * (q.c + q.d);
      const Eigen::Vector2d abc = 0.5 * (ab + bc), bcd = 0.5 * (bc + cd), m = 0.5 * (abc + bcd);
      stack.push_back({m, bcd, cd, q.d, q.depth + 1});
      stack.push_back({q.a, ab, abc, m, q.depth + 1});
    }
  }
  return out;
}

BezierChain make_wavy(const BezierChain& chain, const WaveParams& params, Pcg32& rng) {
  if (!(params.amplitude_px >= 0) || !std::isfinite(params.amplitude_px))
    throw std::invalid_argument("make_wavy: amplitude_px must be >= 0 and finite");
  if (!(params.wavelength_px > 0) || !std::isfinite(params.wavelength_px))
    throw std::invalid_argument("make_wavy: wavelength_px must be positive and finite");
  if (chain.nodes.size() < 2 || params.amplitude_px == 0) return chain;

  BezierChain out = subdivide(chain, params.wavelength_px / 6);
  const std::size_t n = out.nodes.size();
  const bool closed = (out.nodes.front() - out.nodes.back()).norm() < 1e-9;

  // Arc length at each node: per segment the mean of chord and control polygon, close enough for a noise
  // coordinate.
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d a = out.nodes[i], b = out.controls[2 * i], c = out.controls[2 * i + 1], d = out.nodes[i + 1];
    s[i + 1] = s[i] + 0.5 * ((d - a).norm() + polygon_length(a, b, c, d));
  }
  const double total = s[n - 1];
  // Lattice: a whole number of wavelengths around a closed chain, so the noise joins up.
  const double cells = std::max(1.0, std::round(total / params.wavelength_px));
  const double per_cell = closed ? total / cells : params.wavelength_px;
  const std::size_t count = closed ? static_cast<std::size_t>(cells) : static_cast<std::size_t>(std::ceil(total / per_cell)) + 2;
  std::vector<double> values(count);
  for (double& v : values) v = rng.uniform(-1.0, 1.0);

  for (std::size_t i = 0; i < n; ++i) {
    // The node's tangent from its handles (or the neighbouring node where a handle coincides with it).
    const bool has_in = i > 0, has_out = i + 1 < n;
    Eigen::Vector2d tangent = Eigen::Vector2d::Zero();
    if (has_out) tangent += out.controls[2 * i] - out.nodes[i];
    if (has_in) tangent += out.nodes[i] - out.controls[2 * i - 1];
    if (closed && (i == 0 || i + 1 == n))
      tangent = (out.controls[0] - out.nodes[0]) + (out.nodes[n - 1] - out.controls[2 * n - 3]);
    if (tangent.norm() < 1e-12) tangent = out.nodes[has_out ? i + 1 : i] - out.nodes[has_out ? i : i - 1];
    if (tangent.norm() < 1e-12) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-tangent.y(), tangent.x()).normalized();
    const double u = (closed && i + 1 == n) ? 0.0 : s[i] / per_cell;
    const Eigen::Vector2d shift = normal * (params.amplitude_px * noise_at(values, u, closed));
    out.nodes[i] += shift;
    if (has_out) out.controls[2 * i] += shift;
    if (has_in) out.controls[2 * i - 1] += shift;
  }
  return out;
}

}  // namespace siv
