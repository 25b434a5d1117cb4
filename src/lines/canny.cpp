// Sub-pixel Canny edge chains (Canny 1986; thesis 6.5.1): Gaussian smoothing, the gradient (Di Zenzo's
// structure tensor for three channels), non-maximum suppression, Devernay's (1995) parabola fit across the
// edge, hysteresis that links points into ordered chains, and closing of the gaps Canny leaves at Y-junctions.
#include "lines/canny.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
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

// A few image rows kept in a ring, each tagged with the row it holds (rows are asked for in rising order).
struct RowRing {
  int width = 0;
  std::vector<float> v;
  std::vector<int> tag;
  RowRing(int w, int slots) : width(w), v(static_cast<std::size_t>(w) * static_cast<std::size_t>(slots)), tag(static_cast<std::size_t>(slots), -1) {}
  float* slot(int y) { return v.data() + static_cast<std::ptrdiff_t>(y % static_cast<int>(tag.size())) * width; }
  bool holds(int y) const { return tag[static_cast<std::size_t>(y % static_cast<int>(tag.size()))] == y; }
  void mark(int y) { tag[static_cast<std::size_t>(y % static_cast<int>(tag.size()))] = y; }
};

// out[x] = sum over k of taps[k] * rows[k][x], k = 0 .. n - 1, summed from 0 in the order of k: the same
// operations for every x however the loop is blocked, so the result does not depend on the blocking. Blocks
// of 16 pixels keep their sums in four SSE registers across the taps (taps outer over whole rows loaded and
// stored the sums once per tap).
void convolve(const float* const* rows, const float* taps, int n, int w, float* out) {
  using Block = Eigen::Array<float, 16, 1>;
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    Block sum = Block::Zero();
    for (int k = 0; k < n; ++k) sum += taps[k] * Eigen::Map<const Block>(rows[k] + x);
    Eigen::Map<Block>(out + x) = sum;
  }
  for (; x < w; ++x) {
    float sum = 0.0f;
    for (int k = 0; k < n; ++k) sum += taps[k] * rows[k][x];
    out[x] = sum;
  }
}

// One channel of the image, Gaussian-smoothed row by row (separable, edges clamped: the border pixel
// repeats), streamed so that only 2r + 3 rows are held: no image-sized buffers (fresh memory costs more
// than the arithmetic here: 16 MB of new pages took 17 ms on the 2-core test machine).
class SmoothedChannel {
 public:
  SmoothedChannel(const float* base, int stride, int w, int h, const std::vector<float>& taps)
      : base_(base), stride_(stride), w_(w), h_(h), r_(static_cast<int>(taps.size() / 2)), taps_(taps),
        across_(w, 2 * r_ + 3), smoothed_(w, 4), pad_(stride == 1 ? 0 : static_cast<std::size_t>(w)),
        ends_(static_cast<std::size_t>(std::min(w, 2 * r_ + 1) + 2 * r_)), rows_(taps.size()), rows_x_(taps.size()) {}

  // The smoothed row clamp(y).
  const float* row(int y) {
    y = std::clamp(y, 0, h_ - 1);
    float* out = smoothed_.slot(y);
    if (smoothed_.holds(y)) return out;
    for (int k = 0; k <= 2 * r_; ++k) rows_[static_cast<std::size_t>(k)] = along_x(std::clamp(y + k - r_, 0, h_ - 1));
    convolve(rows_.data(), taps_.data(), 2 * r_ + 1, w_, out);
    smoothed_.mark(y);
    return out;
  }

 private:
  // Source row y smoothed along x, edges clamped. One channel reads the interior straight from the image and
  // pads only the r pixels at each end (copying whole rows into a padded one took 15 % of the time).
  const float* along_x(int y) {
    float* out = across_.slot(y);
    if (across_.holds(y)) return out;
    const float* src = base_ + static_cast<std::ptrdiff_t>(y) * w_ * stride_;
    const float* row = src;
    if (stride_ != 1) {
      float* gathered = pad_.data();
      for (int x = 0; x < w_; ++x) gathered[x] = src[static_cast<std::ptrdiff_t>(x) * stride_];
      row = gathered;
    }
    // Not finite: all exponent bits set. An or over the row vectorises; the pixel is looked for only then.
    std::uint32_t is_bad = 0;
    for (int x = 0; x < w_; ++x) is_bad |= (std::bit_cast<std::uint32_t>(row[x]) & 0x7f800000u) == 0x7f800000u;
    if (is_bad) {
      const int x = static_cast<int>(std::find_if(row, row + w_, [](float v) { return !std::isfinite(v); }) - row);
      throw Error("canny: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is not finite");
    }
    if (w_ > 2 * r_) {
      for (int k = 0; k <= 2 * r_; ++k) rows_x_[static_cast<std::size_t>(k)] = row + k;
      convolve(rows_x_.data(), taps_.data(), 2 * r_ + 1, w_ - 2 * r_, out + r_);
      clamped_span(row, 0, r_, out);
      clamped_span(row, w_ - r_, r_, out);
    } else {
      clamped_span(row, 0, w_, out);
    }
    across_.mark(y);
    return out;
  }

  // out[x0 .. x0 + n) of the row smoothed along x, from a copy of row[clamp(x0 - r .. x0 + n + r)].
  void clamped_span(const float* row, int x0, int n, float* out) {
    float* pad = ends_.data();
    for (int j = 0; j < n + 2 * r_; ++j) pad[j] = row[std::clamp(x0 + j - r_, 0, w_ - 1)];
    for (int k = 0; k <= 2 * r_; ++k) rows_x_[static_cast<std::size_t>(k)] = pad + k;
    convolve(rows_x_.data(), taps_.data(), 2 * r_ + 1, n, out + x0);
  }

  const float* base_;
  int stride_, w_, h_, r_;
  std::vector<float> taps_;
  RowRing across_, smoothed_;
  std::vector<float> pad_;   // the channel's row gathered (three channels)
  std::vector<float> ends_;  // a clamped copy of a row's end
  std::vector<const float*> rows_, rows_x_;  // the convolutions' input rows: along y, along x
};

// The detector's gradient, row by row: squared magnitude m2 per pixel and what gives the direction. One
// channel: central differences (gx, gy) of the smoothed image, image units per px, m2 = gx^2 + gy^2. Three
// channels: the structure tensor [a b; b d] summed over channels (Di Zenzo 1986), m2 its largest eigenvalue;
// the direction, that eigenvector, is computed by `direction` only where NMS asks (a few pixels in a hundred;
// computed on every pixel, the gradient step was 40 % of the three-channel time under perf).
class GradientRows {
 public:
  GradientRows(const float* base, int channels, int w, int h, double sigma_px)
      : w_(w), h_(h), is_signed_(channels == 1), taps_(gaussian_taps(sigma_px)), m2_(w, 4), p_(w, 4), q_(w, 4),
        s_(is_signed_ ? 0 : w, 4), cx_(static_cast<std::size_t>(channels), std::vector<float>(static_cast<std::size_t>(w))),
        cy_(cx_), root_(static_cast<std::size_t>(w)) {
    for (int c = 0; c < channels; ++c) channels_.emplace_back(base + c, channels, w, h, taps_);
  }
  int width() const { return w_; }
  int height() const { return h_; }
  bool is_signed() const { return is_signed_; }

  // Row clamp(y): m2, and (gx, gy) in (p, q) for one channel, the tensor's (a, b, d) in (p, q, s) for three.
  struct Row {
    const float *m2, *p, *q, *s;
  };
  Row row(int y) {
    y = std::clamp(y, 0, h_ - 1);
    if (!m2_.holds(y)) compute(y);
    return {m2_.slot(y), p_.slot(y), q_.slot(y), is_signed_ ? nullptr : s_.slot(y)};
  }

  // The gradient direction (gx, gy) at pixel x of `r`, not normalised; for three channels the eigenvector of
  // the largest eigenvalue (its sign is arbitrary).
  std::array<float, 2> direction(const Row& r, int x) const {
    if (is_signed_) return {r.p[x], r.q[x]};
    const float a = r.p[x], b = r.q[x], d = r.s[x], lambda = r.m2[x];
    // (b, lambda - a) and (lambda - d, b) are both eigenvectors; the longer one is the better conditioned.
    float ex = b, ey = lambda - a;
    if (std::abs(lambda - d) + std::abs(b) > std::abs(ex) + std::abs(ey)) {
      ex = lambda - d;
      ey = b;
    }
    if (ex == 0 && ey == 0) ex = 1;
    return {ex, ey};
  }

 private:
  // Central differences of channel c at row y into cx_[c], cy_[c] (one-sided, halved, at the row's ends).
  void differences(int c, int y) {
    SmoothedChannel& ch = channels_[static_cast<std::size_t>(c)];
    const float* up = ch.row(y - 1);
    const float* down = ch.row(y + 1);
    const float* mid = ch.row(y);
    float* cx = cx_[static_cast<std::size_t>(c)].data();
    float* cy = cy_[static_cast<std::size_t>(c)].data();
    for (int x = 0; x < w_; ++x) cy[x] = 0.5f * (down[x] - up[x]);
    if (w_ == 1) {
      cx[0] = 0;
      return;
    }
    cx[0] = 0.5f * (mid[1] - mid[0]);
    for (int x = 1; x < w_ - 1; ++x) cx[x] = 0.5f * (mid[x + 1] - mid[x - 1]);
    cx[w_ - 1] = 0.5f * (mid[w_ - 1] - mid[w_ - 2]);
  }

  void compute(int y) {
    float* m2 = m2_.slot(y);
    float* p = p_.slot(y);
    float* q = q_.slot(y);
    if (is_signed_) {
      differences(0, y);
      const float* cx = cx_[0].data();
      const float* cy = cy_[0].data();
      for (int x = 0; x < w_; ++x) {
        const float gx = cx[x], gy = cy[x];
        p[x] = gx;
        q[x] = gy;
        m2[x] = gx * gx + gy * gy;
      }
    } else {
      float* s = s_.slot(y);
      for (int c = 0; c < 3; ++c) differences(c, y);
      const float *x0 = cx_[0].data(), *x1 = cx_[1].data(), *x2 = cx_[2].data();
      const float *y0 = cy_[0].data(), *y1 = cy_[1].data(), *y2 = cy_[2].data();
      float* root = root_.data();
      for (int x = 0; x < w_; ++x) {
        const float a = ((0.0f + x0[x] * x0[x]) + x1[x] * x1[x]) + x2[x] * x2[x];
        const float b = ((0.0f + x0[x] * y0[x]) + x1[x] * y1[x]) + x2[x] * y2[x];
        const float d = ((0.0f + y0[x] * y0[x]) + y1[x] * y1[x]) + y2[x] * y2[x];
        const float half_diff = 0.5f * (a - d);
        p[x] = a;
        q[x] = b;
        s[x] = d;
        root[x] = half_diff * half_diff + b * b;
      }
      // Largest eigenvalue (a + d) / 2 + sqrt(((a - d) / 2)^2 + b^2); the root through Eigen's packet sqrt.
      Eigen::Map<Eigen::ArrayXf> r(root, w_);
      r = r.sqrt();
      for (int x = 0; x < w_; ++x) m2[x] = std::max(0.5f * (p[x] + s[x]) + root[x], 0.0f);
    }
    m2_.mark(y);
  }

  int w_, h_;
  bool is_signed_;
  std::vector<float> taps_;
  std::vector<SmoothedChannel> channels_;
  RowRing m2_, p_, q_, s_;
  std::vector<std::vector<float>> cx_, cy_;  // per channel, the differences of the row being computed
  std::vector<float> root_;
};

Image<float> magnitude_image(GradientRows& g) {
  Image<float> out(g.width(), g.height());
  for (int y = 0; y < g.height(); ++y) {
    const float* m2 = g.row(y).m2;
    auto dst = out.row(y);
    for (int x = 0; x < g.width(); ++x) dst[static_cast<std::size_t>(x)] = std::sqrt(m2[x]);
  }
  return out;
}

// One edge point per pixel at most (the pixel where the magnitude peaks across the edge).
struct EdgePoint {
  Eigen::Vector2d p;  // sub-pixel position, image px
  float mag;          // gradient magnitude at the pixel
  float dx, dy;       // unit gradient direction
  int x, y;           // the pixel
};

// The edge points in scan order, found by pixel through per-row ranges.
struct EdgePoints {
  std::vector<EdgePoint> pts;
  std::vector<int> row_start;  // points of row y: [row_start[y], row_start[y + 1])
  // The point at pixel (x, y), or -1.
  int find(int x, int y) const {
    const auto b = pts.begin() + row_start[static_cast<std::size_t>(y)];
    const auto e = pts.begin() + row_start[static_cast<std::size_t>(y) + 1];
    const auto it = std::lower_bound(b, e, x, [](const EdgePoint& p, int v) { return p.x < v; });
    return it != e && it->x == x ? static_cast<int>(it - pts.begin()) : -1;
  }
};

// Whether one of the 16 values from m is >= t (a count: compares and adds in SSE registers).
bool is_any_at_least(const float* m, float t) {
  int count = 0;
  for (int j = 0; j < 16; ++j) count += m[j] >= t;
  return count != 0;
}

// Non-maximum suppression and Devernay's sub-pixel fit along the gradient's dominant axis (Devernay 1995, as
// in von Gioi and Randall's 2017 Canny/Devernay): a pixel is an edge point when its magnitude is a maximum
// among its two neighbours along x (|gx| >= |gy|) or along y, and the point moves along that axis to the
// vertex of the parabola through the three magnitudes (at most half a pixel). The axis, not the gradient
// direction, because the three values are then exact samples: on a straight step at 0.35, 1.1 and 2.4 rad
// the points lie within 0.025 px of the line, where NMS on interpolated neighbours along the gradient
// (fit along the axis) gave 0.23 px and a fit along the gradient on interpolated values 0.12 px
// (tests/lines/canny_test.cpp). Squared magnitudes are compared (same order), roots taken at points only.
EdgePoints edge_points(GradientRows& g, float low) {
  const int w = g.width(), h = g.height();
  const float low2 = low * low;
  // m >= low^2 and m > 0 (a zero gradient has no direction) in one test.
  const float threshold = std::max(low2, std::numeric_limits<float>::denorm_min());
  EdgePoints out;
  out.row_start.reserve(static_cast<std::size_t>(h) + 1);
  for (int y = 0; y < h; ++y) {
    out.row_start.push_back(static_cast<int>(out.pts.size()));
    const float* up = g.row(y - 1).m2;
    const GradientRows::Row mid = g.row(y);
    const float* down = g.row(y + 1).m2;
    const float* m2 = mid.m2;
    for (int x = 0; x < w; ++x) {
      // Whole blocks below the threshold are skipped by a count that vectorises.
      if ((x & 15) == 0 && x + 16 <= w && !is_any_at_least(m2 + x, threshold)) {
        x += 15;
        continue;
      }
      const float m = m2[x];
      if (!(m >= threshold)) continue;
      const auto [gx, gy] = g.direction(mid, x);
      const bool is_along_x = std::abs(gx) >= std::abs(gy);
      // Neighbours before (a) and after (c) along the axis; a strict maximum on one side so that a
      // plateau of two equal pixels gives one point.
      const float a2 = is_along_x ? m2[std::max(x - 1, 0)] : up[x];
      const float c2 = is_along_x ? m2[std::min(x + 1, w - 1)] : down[x];
      if (!(m > c2 && m >= a2)) continue;
      const double a = std::sqrt(static_cast<double>(a2)), b = std::sqrt(static_cast<double>(m)),
                   c = std::sqrt(static_cast<double>(c2));
      const double curvature = a - 2.0 * b + c;
      const double offset = curvature < 0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
      Eigen::Vector2d p(x + 0.5, y + 0.5);
      (is_along_x ? p.x() : p.y()) += offset;
      const double n = std::sqrt(static_cast<double>(gx) * gx + static_cast<double>(gy) * gy);
      out.pts.push_back({p, static_cast<float>(b), static_cast<float>(gx / n), static_cast<float>(gy / n), x, y});
    }
  }
  out.row_start.push_back(static_cast<int>(out.pts.size()));
  return out;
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
std::vector<RawChain> link_chains(const EdgePoints& edges, int w, int h, bool is_signed, float high) {
  const std::vector<EdgePoint>& pts = edges.pts;
  std::vector<char> visited(pts.size(), 0);
  std::vector<RawChain> chains;
  // The next point from `from` heading along tangent (tx, ty); -1 if none. `seed` may be re-entered
  // (closing the loop) once the chain has three points.
  auto next = [&](int from, double tx, double ty, int seed, bool may_close) {
    const EdgePoint& e = pts[static_cast<std::size_t>(from)];
    const int x = e.x, y = e.y;
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (const auto& o : kNeighbours) {
      const int nx = x + o[0], ny = y + o[1];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      if (o[0] * tx + o[1] * ty <= 0) continue;  // not ahead
      const int id = edges.find(nx, ny);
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
      const EdgePoint& a = pts[static_cast<std::size_t>(chain.ids.front())];
      const EdgePoint& b = pts[static_cast<std::size_t>(chain.ids.back())];
      chain.closed = std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

// Y-junction gap closing: an open chain end gets the nearest point ahead of it, within `gap` px, of another
// chain (or of a part of itself more than 2 gap + 1 px away along the chain) appended, so the lines meet.
void close_junction_gaps(std::vector<EdgeChain>& chains, const std::vector<std::vector<int>>& ids,
                         const EdgePoints& edges, int w, int h, double gap) {
  struct Owner {
    int chain, point;
  };
  std::vector<Owner> owner(edges.pts.size(), Owner{-1, -1});  // edge point -> (chain, index in it)
  std::vector<std::vector<double>> arc(chains.size());
  for (std::size_t c = 0; c < chains.size(); ++c) {
    const auto& pts = chains[c].points;
    arc[c].resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      owner[static_cast<std::size_t>(ids[c][i])] = {static_cast<int>(c), static_cast<int>(i)};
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
      const EdgePoint& ep = edges.pts[static_cast<std::size_t>(ids[c][ei])];
      double best_d = gap;
      Owner best{-1, -1};
      for (int y = std::max(ep.y - reach, 0); y <= std::min(ep.y + reach, h - 1); ++y) {
        const auto row_end = edges.pts.begin() + edges.row_start[static_cast<std::size_t>(y) + 1];
        auto it = std::lower_bound(edges.pts.begin() + edges.row_start[static_cast<std::size_t>(y)], row_end,
                                   std::max(ep.x - reach, 0), [](const EdgePoint& p, int v) { return p.x < v; });
        for (; it != row_end && it->x <= std::min(ep.x + reach, w - 1); ++it) {
          const Owner o = owner[static_cast<std::size_t>(it - edges.pts.begin())];
          if (o.chain < 0) continue;
          if (o.chain == static_cast<int>(c) &&
              std::abs(arc[c][static_cast<std::size_t>(o.point)] - arc[c][ei]) <= 2 * gap + 1)
            continue;
          const Eigen::Vector2d v = it->p - e;
          const double d = v.norm();
          if (d > best_d || d < 1e-12 || v.dot(t) < 0.3 * d) continue;
          if (d == best_d && best.chain >= 0) continue;
          best_d = d;
          best = o;
        }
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
std::vector<EdgeChain> chains_of(GradientRows& g, const CannyParams& params) {
  const int w = g.width(), h = g.height();
  if (w == 0 || h == 0) return {};
  const EdgePoints edges = edge_points(g, static_cast<float>(params.low));
  const std::vector<RawChain> raw = link_chains(edges, w, h, g.is_signed(), static_cast<float>(params.high));
  // Chains of points, the short ones dropped.
  std::vector<EdgeChain> chains;
  std::vector<std::vector<int>> ids;
  for (const RawChain& r : raw) {
    EdgeChain chain;
    chain.closed = r.closed;
    for (int id : r.ids) {
      const EdgePoint& p = edges.pts[static_cast<std::size_t>(id)];
      chain.points.push_back(p.p);
      chain.strength.push_back(p.mag);
    }
    if (chain.points.size() < 2 || chain_length(chain) < params.min_length_px) continue;
    chains.push_back(std::move(chain));
    ids.push_back(r.ids);
  }
  if (params.junction_gap_px > 0) close_junction_gaps(chains, ids, edges, w, h, params.junction_gap_px);
  return chains;
}

GradientRows scalar_rows(const Image<float>& image, double sigma_px) {
  return GradientRows(image.pixels().data(), 1, image.width(), image.height(), sigma_px);
}

// Eigen::Vector3f is three packed floats: the channels are interleaved with stride 3.
GradientRows tensor_rows(const Image<Eigen::Vector3f>& image, double sigma_px) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  return GradientRows(image.pixels().empty() ? nullptr : image.pixels().data()->data(), 3, image.width(),
                      image.height(), sigma_px);
}

}  // namespace

std::vector<EdgeChain> canny_chains(const Image<float>& image, const CannyParams& params) {
  check_canny_params(params);
  GradientRows g = scalar_rows(image, params.sigma_px);
  return chains_of(g, params);
}

std::vector<EdgeChain> canny_chains(const Image<Eigen::Vector3f>& image, const CannyParams& params) {
  check_canny_params(params);
  GradientRows g = tensor_rows(image, params.sigma_px);
  return chains_of(g, params);
}

Image<float> canny_gradient_magnitude(const Image<float>& image, double sigma_px) {
  require_in(sigma_px, 0, 10, {}, "canny.sigma_px");
  GradientRows g = scalar_rows(image, sigma_px);
  return magnitude_image(g);
}

Image<float> canny_gradient_magnitude(const Image<Eigen::Vector3f>& image, double sigma_px) {
  require_in(sigma_px, 0, 10, {}, "canny.sigma_px");
  GradientRows g = tensor_rows(image, sigma_px);
  return magnitude_image(g);
}

}  // namespace siv
