// Sub-pixel Canny edge chains (Canny 1986; thesis 6.5.1): Gaussian smoothing, the gradient (Di Zenzo's
// structure tensor for three channels), non-maximum suppression, Devernay's (1995) parabola fit across the
// edge, hysteresis that links points into ordered chains, and closing of the gaps Canny leaves at Y-junctions.
#include "lines/canny.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "core/checks.h"
#include "core/error.h"

namespace siv {

void check_canny_params(const CannyParams& params, const std::filesystem::path& file, const std::string& where) {
  require_in(params.sigma_px, 0, 10, file, where + ".sigma_px");
  require_in(params.low, 0, std::numeric_limits<double>::max(), file, where + ".low");
  require_above(params.high, params.low, std::numeric_limits<double>::max(), file, where + ".high");
  require_in(params.min_length_px, 0, std::numeric_limits<double>::max(), file, where + ".min_length_px");
  require_in(params.junction_gap_px, 0, 20, file, where + ".junction_gap_px");
}

namespace {

// A float plane of the image's size, row-major like Image<T>.
struct Plane {
  int width = 0, height = 0;
  std::vector<float> v;
  Plane(int w, int h) : width(w), height(h), v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f) {}
  float* row(int y) { return v.data() + static_cast<std::ptrdiff_t>(y) * width; }
  const float* row(int y) const { return v.data() + static_cast<std::ptrdiff_t>(y) * width; }
};

// Normalised Gaussian taps w[0..2r], radius r = ceil(3 sigma); sigma 0 gives the single tap 1.
std::vector<float> gaussian_taps(double sigma_px) {
  if (sigma_px <= 0) return {1.0f};
  const int r = static_cast<int>(std::ceil(3 * sigma_px));
  std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += w[static_cast<std::size_t>(k + r)] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  std::vector<float> taps(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) taps[i] = static_cast<float>(w[i] / sum);
  return taps;
}

// Separable Gaussian smoothing in place, edges clamped (the border pixel repeats).
void smooth(Plane& p, const std::vector<float>& taps) {
  if (taps.size() == 1 || p.v.empty()) return;
  const int r = static_cast<int>(taps.size() / 2), w = p.width, h = p.height;
  // Along x: each row padded with r clamped values each side, then taps outer, pixels inner (vectorises).
  std::vector<float> pad(static_cast<std::size_t>(w + 2 * r)), out(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    float* row = p.row(y);
    for (int i = 0; i < w + 2 * r; ++i) pad[static_cast<std::size_t>(i)] = row[std::clamp(i - r, 0, w - 1)];
    std::fill(out.begin(), out.end(), 0.0f);
    for (int k = 0; k <= 2 * r; ++k) {
      const float t = taps[static_cast<std::size_t>(k)];
      const float* src = pad.data() + k;
      for (int x = 0; x < w; ++x) out[static_cast<std::size_t>(x)] += t * src[x];
    }
    std::copy(out.begin(), out.end(), row);
  }
  // Along y: each output row a weighted sum of clamped input rows.
  Plane in = p;
  for (int y = 0; y < h; ++y) {
    float* dst = p.row(y);
    std::fill(dst, dst + w, 0.0f);
    for (int k = 0; k <= 2 * r; ++k) {
      const float t = taps[static_cast<std::size_t>(k)];
      const float* src = in.row(std::clamp(y + k - r, 0, h - 1));
      for (int x = 0; x < w; ++x) dst[x] += t * src[x];
    }
  }
}

// Central differences of a plane (clamped at the edges), image units per px, into gx and gy.
void central_differences(const Plane& p, Plane& gx, Plane& gy) {
  const int w = p.width, h = p.height;
  for (int y = 0; y < h; ++y) {
    const float* up = p.row(std::max(y - 1, 0));
    const float* mid = p.row(y);
    const float* down = p.row(std::min(y + 1, h - 1));
    float* ox = gx.row(y);
    float* oy = gy.row(y);
    for (int x = 0; x < w; ++x) oy[x] = 0.5f * (down[x] - up[x]);
    if (w == 1) {
      ox[0] = 0;
      continue;
    }
    ox[0] = 0.5f * (mid[1] - mid[0]);
    for (int x = 1; x < w - 1; ++x) ox[x] = 0.5f * (mid[x + 1] - mid[x - 1]);
    ox[w - 1] = 0.5f * (mid[w - 1] - mid[w - 2]);
  }
}

// The detector's gradient field: magnitude, and a direction vector of that length (gx, gy). For three
// channels the direction is the principal eigenvector of the structure tensor, so its sign is arbitrary.
struct Gradient {
  Plane mag, gx, gy;
  bool is_signed = true;  // scalar images: the direction's sign is meaningful (edge polarity)
  Gradient(int w, int h) : mag(w, h), gx(w, h), gy(w, h) {}
};

Gradient scalar_gradient(const Image<float>& image, double sigma_px) {
  const int w = image.width(), h = image.height();
  Gradient g(w, h);
  Plane p(w, h);
  const auto px = image.pixels();
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!std::isfinite(px[i]))
      throw Error("canny: pixel (" + std::to_string(i % static_cast<std::size_t>(w)) + ", " +
                  std::to_string(i / static_cast<std::size_t>(w)) + ") is not finite");
    p.v[i] = px[i];
  }
  smooth(p, gaussian_taps(sigma_px));
  central_differences(p, g.gx, g.gy);
  for (std::size_t i = 0; i < p.v.size(); ++i) g.mag.v[i] = std::sqrt(g.gx.v[i] * g.gx.v[i] + g.gy.v[i] * g.gy.v[i]);
  return g;
}

Gradient tensor_gradient(const Image<Eigen::Vector3f>& image, double sigma_px) {
  const int w = image.width(), h = image.height();
  Gradient g(w, h);
  g.is_signed = false;
  const std::vector<float> taps = gaussian_taps(sigma_px);
  // Structure tensor summed over channels (Di Zenzo 1986): jxx, jxy, jyy held in mag, gx, gy until the end.
  Plane& jxx = g.mag;
  Plane& jxy = g.gx;
  Plane& jyy = g.gy;
  Plane p(w, h), cx(w, h), cy(w, h);
  const auto px = image.pixels();
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < px.size(); ++i) {
      const float value = px[i][c];
      if (!std::isfinite(value))
        throw Error("canny: pixel (" + std::to_string(i % static_cast<std::size_t>(w)) + ", " +
                    std::to_string(i / static_cast<std::size_t>(w)) + ") is not finite");
      p.v[i] = value;
    }
    smooth(p, taps);
    central_differences(p, cx, cy);
    for (std::size_t i = 0; i < p.v.size(); ++i) {
      jxx.v[i] += cx.v[i] * cx.v[i];
      jxy.v[i] += cx.v[i] * cy.v[i];
      jyy.v[i] += cy.v[i] * cy.v[i];
    }
  }
  // Largest eigenvalue and its eigenvector: sqrt(lambda) is the magnitude, the eigenvector the direction.
  for (std::size_t i = 0; i < p.v.size(); ++i) {
    const float a = jxx.v[i], b = jxy.v[i], d = jyy.v[i];
    const float half_diff = 0.5f * (a - d);
    const float lambda = 0.5f * (a + d) + std::sqrt(half_diff * half_diff + b * b);
    const float m = std::sqrt(std::max(lambda, 0.0f));
    // (b, lambda - a) and (lambda - d, b) are both eigenvectors; the longer one is the better conditioned.
    float ex = b, ey = lambda - a;
    if (std::abs(lambda - d) + std::abs(b) > std::abs(ex) + std::abs(ey)) {
      ex = lambda - d;
      ey = b;
    }
    const float n = std::sqrt(ex * ex + ey * ey);
    g.mag.v[i] = m;
    if (n > 0) {
      g.gx.v[i] = m * ex / n;
      g.gy.v[i] = m * ey / n;
    } else {
      g.gx.v[i] = m;
      g.gy.v[i] = 0;
    }
  }
  return g;
}

Image<float> to_image(const Plane& p) {
  Image<float> out(p.width, p.height);
  std::copy(p.v.begin(), p.v.end(), out.pixels().begin());
  return out;
}

// One edge point per pixel at most (the pixel where the magnitude peaks across the edge).
struct EdgePoint {
  Eigen::Vector2d p;  // sub-pixel position, image px
  float mag;          // gradient magnitude at the pixel
  float dx, dy;       // unit gradient direction
  int pixel;          // y * width + x
};

// Non-maximum suppression and Devernay's sub-pixel fit along the gradient's dominant axis (Devernay 1995, as
// in von Gioi and Randall's 2017 Canny/Devernay): a pixel is an edge point when its magnitude is a maximum
// among its two neighbours along x (|gx| >= |gy|) or along y, and the point moves along that axis to the
// vertex of the parabola through the three magnitudes (at most half a pixel). The axis, not the gradient
// direction, because the three values are then exact samples: on a straight step at 0.35, 1.1 and 2.4 rad
// the points lie within 0.025 px of the line, where NMS on interpolated neighbours along the gradient
// (fit along the axis) gave 0.23 px and a fit along the gradient on interpolated values 0.12 px
// (tests/lines/canny_test.cpp). Fills index (pixel -> point or -1).
std::vector<EdgePoint> edge_points(const Gradient& g, float low, std::vector<int>& index) {
  const int w = g.mag.width, h = g.mag.height;
  std::vector<EdgePoint> points;
  index.assign(g.mag.v.size(), -1);
  for (int y = 0; y < h; ++y) {
    const float* mrow = g.mag.row(y);
    const float* up = g.mag.row(std::max(y - 1, 0));
    const float* down = g.mag.row(std::min(y + 1, h - 1));
    for (int x = 0; x < w; ++x) {
      const float m = mrow[x];
      if (!(m >= low) || m <= 0) continue;
      const float gx = g.gx.row(y)[x], gy = g.gy.row(y)[x];
      const bool is_along_x = std::abs(gx) >= std::abs(gy);
      // Neighbours before (a) and after (c) along the axis; a strict maximum on one side so that a
      // plateau of two equal pixels gives one point.
      const float a = is_along_x ? mrow[std::max(x - 1, 0)] : up[x];
      const float c = is_along_x ? mrow[std::min(x + 1, w - 1)] : down[x];
      if (!(m > c && m >= a)) continue;
      const double curvature = static_cast<double>(a) - 2.0 * m + c;
      const double offset = curvature < 0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
      Eigen::Vector2d p(x + 0.5, y + 0.5);
      (is_along_x ? p.x() : p.y()) += offset;
      index[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          static_cast<int>(points.size());
      points.push_back({p, m, gx / m, gy / m, y * w + x});
    }
  }
  return points;
}

// A chain under construction: point indices into the edge points, in order.
struct RawChain {
  std::vector<int> ids;
  bool closed = false;
};

constexpr std::array<std::array<int, 2>, 8> kNeighbours = {
    {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}}};

// Hysteresis with linking: from each unvisited point >= high (scan order), follow points >= low forwards
// and then backwards along the edge (perpendicular to the gradient), taking at each step the nearest
// 8-neighbour ahead. A walk that comes back to its seed closes the chain.
std::vector<RawChain> link_chains(const std::vector<EdgePoint>& pts, const std::vector<int>& index, int w, int h,
                                  bool is_signed, float high) {
  std::vector<char> visited(pts.size(), 0);
  std::vector<RawChain> chains;
  // The next point from `from` heading along tangent (tx, ty); -1 if none. `seed` may be re-entered
  // (closing the loop) once the chain has three points.
  auto next = [&](int from, double tx, double ty, int seed, bool may_close) {
    const EdgePoint& e = pts[static_cast<std::size_t>(from)];
    const int x = e.pixel % w, y = e.pixel / w;
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (const auto& o : kNeighbours) {
      const int nx = x + o[0], ny = y + o[1];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      if (o[0] * tx + o[1] * ty <= 0) continue;  // not ahead
      const int id = index[static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx)];
      if (id < 0) continue;
      if (visited[static_cast<std::size_t>(id)] && !(may_close && id == seed)) continue;
      const EdgePoint& n = pts[static_cast<std::size_t>(id)];
      if (is_signed && e.dx * n.dx + e.dy * n.dy <= 0) continue;  // opposite polarity: another edge
      const double d2 = (n.p - e.p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = id;
      }
    }
    return best;
  };
  // Walk from the seed along (tx, ty), appending to ids; returns true if the walk came back to the seed.
  auto walk = [&](int seed, double tx, double ty, std::vector<int>& ids, bool may_close) {
    int cur = seed;
    while (true) {
      const int n = next(cur, tx, ty, seed, may_close && ids.size() >= 3);
      if (n < 0) return false;
      if (n == seed) return true;
      visited[static_cast<std::size_t>(n)] = 1;
      ids.push_back(n);
      // The new tangent, oriented like the old one (the eigenvector's sign is arbitrary).
      const EdgePoint& p = pts[static_cast<std::size_t>(n)];
      double ntx = -p.dy, nty = p.dx;
      if (ntx * tx + nty * ty < 0) {
        ntx = -ntx;
        nty = -nty;
      }
      tx = ntx;
      ty = nty;
      cur = n;
    }
  };
  for (std::size_t s = 0; s < pts.size(); ++s) {
    if (visited[s] || pts[s].mag < high) continue;
    visited[s] = 1;
    const int seed = static_cast<int>(s);
    RawChain chain;
    std::vector<int> forward{seed};
    chain.closed = walk(seed, -pts[s].dy, pts[s].dx, forward, true);
    std::vector<int> backward;
    if (!chain.closed) {
      backward.push_back(seed);
      walk(seed, pts[s].dy, -pts[s].dx, backward, false);
    }
    chain.ids.reserve(forward.size() + backward.size());
    for (std::size_t i = backward.size(); i-- > 1;) chain.ids.push_back(backward[i]);
    chain.ids.insert(chain.ids.end(), forward.begin(), forward.end());
    // Ends that are 8-neighbours close the loop too (the walk took another way round the seed).
    if (!chain.closed && chain.ids.size() >= 4) {
      const int a = pts[static_cast<std::size_t>(chain.ids.front())].pixel;
      const int b = pts[static_cast<std::size_t>(chain.ids.back())].pixel;
      chain.closed = std::abs(a % w - b % w) <= 1 && std::abs(a / w - b / w) <= 1;
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

// Y-junction gap closing: an open chain end gets the nearest point ahead of it, within `gap` px, of another
// chain (or of a part of itself more than 2 gap + 1 px away along the chain) appended, so the lines meet.
void close_junction_gaps(std::vector<EdgeChain>& chains, const std::vector<std::vector<int>>& pixels, int w, int h,
                         double gap) {
  struct Owner {
    int chain, point;
  };
  std::vector<Owner> owner(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), Owner{-1, -1});
  std::vector<std::vector<double>> arc(chains.size());
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const auto& pts = chains[c].points;
    arc[c].resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      owner[static_cast<std::size_t>(pixels[c][i])] = {static_cast<int>(c), static_cast<int>(i)};
      arc[c][i] = i == 0 ? 0 : arc[c][i - 1] + (pts[i] - pts[i - 1]).norm();
    }
  }
  // met[c][end]: that end already meets another chain (some end was joined onto it).
  std::vector<std::array<bool, 2>> met(chains.size(), {false, false});
  const int reach = static_cast<int>(std::ceil(gap)) + 1;
  std::vector<std::pair<Eigen::Vector2d, double>> append_front(chains.size()), append_back(chains.size());
  std::vector<std::array<bool, 2>> has_append(chains.size(), {false, false});
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const EdgeChain& chain = chains[c];
    const std::size_t n = chain.points.size();
    if (chain.closed || n < 2) continue;
    for (int end = 0; end < 2; ++end) {
      if (met[c][static_cast<std::size_t>(end)]) continue;
      const std::size_t ei = end == 0 ? 0 : n - 1;
      const std::size_t bi = end == 0 ? std::min<std::size_t>(3, n - 1) : n - 1 - std::min<std::size_t>(3, n - 1);
      const Eigen::Vector2d e = chain.points[ei];
      const Eigen::Vector2d t = (e - chain.points[bi]).normalized();
      const int px = pixels[c][ei] % w, py = pixels[c][ei] / w;
      double best_d = gap;
      Owner best{-1, -1};
      for (int y = std::max(py - reach, 0); y <= std::min(py + reach, h - 1); ++y)
        for (int x = std::max(px - reach, 0); x <= std::min(px + reach, w - 1); ++x) {
          const Owner o = owner[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          if (o.chain < 0) continue;
          if (o.chain == static_cast<int>(c) &&
              std::abs(arc[c][static_cast<std::size_t>(o.point)] - arc[c][ei]) <= 2 * gap + 1)
            continue;
          const Eigen::Vector2d q = chains[static_cast<std::size_t>(o.chain)].points[static_cast<std::size_t>(o.point)];
          const Eigen::Vector2d v = q - e;
          const double d = v.norm();
          if (d > best_d || d < 1e-12 || v.dot(t) < 0.3 * d) continue;
          if (d == best_d && best.chain >= 0) continue;
          best_d = d;
          best = o;
        }
      if (best.chain < 0) continue;
      const EdgeChain& other = chains[static_cast<std::size_t>(best.chain)];
      const auto bp = static_cast<std::size_t>(best.point);
      auto& slot = end == 0 ? append_front[c] : append_back[c];
      slot = {other.points[bp], other.strength[bp]};
      has_append[c][static_cast<std::size_t>(end)] = true;
      // Joined onto another open chain's end: that end now meets this one and needs no join of its own.
      if (!other.closed && best.chain != static_cast<int>(c)) {
        if (bp == 0) met[static_cast<std::size_t>(best.chain)][0] = true;
        if (bp + 1 == other.points.size()) met[static_cast<std::size_t>(best.chain)][1] = true;
      }
    }
  }
  for (std::size_t c = 0; c < chains.size(); ++c) {
    EdgeChain& chain = chains[c];
    if (has_append[c][0]) {
      chain.points.insert(chain.points.begin(), append_front[c].first);
      chain.strength.insert(chain.strength.begin(), append_front[c].second);
    }
    if (has_append[c][1]) {
      chain.points.push_back(append_back[c].first);
      chain.strength.push_back(append_back[c].second);
    }
  }
}

// Chains of fewer than two points are dropped with the short ones.
std::vector<EdgeChain> chains_of(const Gradient& g, const CannyParams& params) {
  const int w = g.mag.width, h = g.mag.height;
  if (w == 0 || h == 0) return {};
  std::vector<int> index;
  const std::vector<EdgePoint> pts = edge_points(g, static_cast<float>(params.low), index);
  const std::vector<RawChain> raw = link_chains(pts, index, w, h, g.is_signed, static_cast<float>(params.high));
  // Chains of points, the short ones dropped.
  std::vector<EdgeChain> chains;
  std::vector<std::vector<int>> pixels;
  for (const RawChain& r : raw) {
    EdgeChain chain;
    chain.closed = r.closed;
    std::vector<int> px;
    for (int id : r.ids) {
      const EdgePoint& p = pts[static_cast<std::size_t>(id)];
      chain.points.push_back(p.p);
      chain.strength.push_back(p.mag);
      px.push_back(p.pixel);
    }
    if (chain.points.size() < 2 || chain_length(chain) < params.min_length_px) continue;
    chains.push_back(std::move(chain));
    pixels.push_back(std::move(px));
  }
  if (params.junction_gap_px > 0) close_junction_gaps(chains, pixels, w, h, params.junction_gap_px);
  return chains;
}

}  // namespace

std::vector<EdgeChain> canny_chains(const Image<float>& image, const CannyParams& params) {
  check_canny_params(params);
  return chains_of(scalar_gradient(image, params.sigma_px), params);
}

std::vector<EdgeChain> canny_chains(const Image<Eigen::Vector3f>& image, const CannyParams& params) {
  check_canny_params(params);
  return chains_of(tensor_gradient(image, params.sigma_px), params);
}

Image<float> canny_gradient_magnitude(const Image<float>& image, double sigma_px) {
  require_in(sigma_px, 0, 10, {}, "canny.sigma_px");
  return to_image(scalar_gradient(image, sigma_px).mag);
}

Image<float> canny_gradient_magnitude(const Image<Eigen::Vector3f>& image, double sigma_px) {
  require_in(sigma_px, 0, 10, {}, "canny.sigma_px");
  return to_image(tensor_gradient(image, sigma_px).mag);
}

}  // namespace siv
