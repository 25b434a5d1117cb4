// Seeded region growing (thesis 4.2.1, 5.3.1), the thesis's queue flood done a row of voxels at a time.
// Each row (y, z) gets two bit strings: which voxels pass the test (computed once, when the flood first
// reaches the row) and which have joined. A row on the stack is looked at whole: its passing voxels next to a
// member of a neighbour row seed it, and the runs through the seeds join, 64 voxels per word (carry and
// Kogge-Stone fills); then the neighbour rows that now have a seed go on the stack. Only rows the region
// reaches are read, each once, so a grow costs in proportion to the region's rows, not to the volume.
// Measured with bench/region_grow_bench.cpp on the sample CT (shared 2-core machine, ratios within one run):
// ITK's ConnectedThresholdImageFilter takes 30-40x as long on the air around the head, 13x on the brain and
// 6x on the skull; the air (4.3 M voxels, every row) takes 1.5-2.8x one count-in-range pass over the volume.
#include "segment/region_grow.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/error.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace siv {

namespace {

// The shortest text that reads back as v ("200", "0.2500001", "-inf", "nan").
std::string format_number(double v) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

// The acceptance interval [lo, hi] in the voxel type. Integer types: rounded inwards and clamped to the
// type's range; floating types: the nearest representable values inside [lo, hi] (so comparing in T gives
// exactly the answer of comparing in double). `empty` when no value of T lies in the interval.
template <class T>
struct Interval {
  T lo{}, hi{};
  bool empty = false;
  bool contains(T v) const { return lo <= v && v <= hi; }
};

template <class T>
Interval<T> typed_interval(double lo, double hi) {
  Interval<T> iv;
  if (!(lo <= hi)) {
    iv.empty = true;
    return iv;
  }
  if constexpr (std::is_integral_v<T>) {
    const double tmin = static_cast<double>(std::numeric_limits<T>::min());
    const double tmax = static_cast<double>(std::numeric_limits<T>::max());
    const double l = std::max(std::ceil(lo), tmin);
    const double h = std::min(std::floor(hi), tmax);
    if (l > h) {
      iv.empty = true;
      return iv;
    }
    iv.lo = static_cast<T>(l);
    iv.hi = static_cast<T>(h);
  } else if constexpr (std::is_same_v<T, float>) {
    constexpr double fmax = std::numeric_limits<float>::max();
    constexpr float inf = std::numeric_limits<float>::infinity();
    // Smallest float >= lo.
    float l = lo > fmax    ? inf
              : lo < -fmax ? (std::isinf(lo) ? -inf : -std::numeric_limits<float>::max())
                           : static_cast<float>(lo);
    if (static_cast<double>(l) < lo) l = std::nextafter(l, inf);
    // Largest float <= hi.
    float h = hi < -fmax  ? -inf
              : hi > fmax ? (std::isinf(hi) ? inf : std::numeric_limits<float>::max())
                          : static_cast<float>(hi);
    if (static_cast<double>(h) > hi) h = std::nextafter(h, -inf);
    if (!(l <= h)) {
      iv.empty = true;
      return iv;
    }
    iv.lo = l;
    iv.hi = h;
  } else {
    iv.lo = lo;
    iv.hi = hi;
  }
  return iv;
}

// The clip predicate, evaluated exactly as documented in the header.
bool clip_allows(const ClipPlane& c, std::int64_t x, std::int64_t y, std::int64_t z) {
  return c.normal.x() * static_cast<double>(x) + c.normal.y() * static_cast<double>(y) +
             c.normal.z() * static_cast<double>(z) <=
         c.d;
}

// The neighbour rows of a row, as (dy, dz): the first 4 share a face with it, the last 4 only an edge.
constexpr int kRowOffsets[8][2] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};

// kSpreadBits[b] has byte k = bit k of b, for k = 0..7 (bytes in memory order on a little-endian machine).
constexpr std::array<std::uint64_t, 256> kSpreadBits = [] {
  std::array<std::uint64_t, 256> t{};
  for (std::uint64_t b = 0; b < 256; ++b)
    for (int k = 0; k < 8; ++k) t[b] |= ((b >> k) & 1u) << (8 * k);
  return t;
}();

constexpr std::uint64_t kAll = ~std::uint64_t{0};

// Bits lo..hi set (0 <= lo <= hi <= 63).
std::uint64_t bit_range(std::int64_t lo, std::int64_t hi) {
  return (kAll >> (63 - hi)) & (kAll << lo);
}

// The bits of `through` reachable from `seeds` (a subset of it) by steps towards bit 63 inside `through`:
// the carries of through + seeds run up each run of ones from its lowest seed.
std::uint64_t fill_up(std::uint64_t seeds, std::uint64_t through) {
  return (((through + seeds) ^ through ^ seeds) & through) | seeds;
}
// The same towards bit 0 (Kogge-Stone: reach doubles each step).
std::uint64_t fill_down(std::uint64_t seeds, std::uint64_t through) {
  seeds |= through & (seeds >> 1);
  through &= through >> 1;
  seeds |= through & (seeds >> 2);
  through &= through >> 2;
  seeds |= through & (seeds >> 4);
  through &= through >> 4;
  seeds |= through & (seeds >> 8);
  through &= through >> 8;
  seeds |= through & (seeds >> 16);
  through &= through >> 16;
  return seeds | (through & (seeds >> 32));
}

// Ones in a word, branch-free and without needing the POPCNT instruction (not in baseline x86-64).
std::int64_t popcount(std::uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555u;
  x = (x & 0x3333333333333333u) + ((x >> 2) & 0x3333333333333333u);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fu;
  return static_cast<std::int64_t>((x * 0x0101010101010101u) >> 56);
}

// One grow as a flood over bit rows (the file's opening comment). Rows live in the workspace as
// [passes: ceil(nx / 64) words][members: as many], and are numbered r = y + ny * z, so voxel (x, y, z) is
// x + nx * r in the volume and the mask. All the bits of the sample CT (64 bytes a row, 1.8 MB) stay in
// cache.
template <class T>
class RowFlood {
 public:
  using Row = GrowWorkspace::Row;

  RowFlood(const Array3<T>& voxels, Interval<T> iv, const GrowParams& params, GrowWorkspace& ws,
           std::uint64_t* bits)
      : v_(voxels.data().data()),
        nx_(voxels.size().x),
        ny_(voxels.size().y),
        nz_(voxels.size().z),
        words_((nx_ + 63) / 64),
        iv_(iv),
        clip_(params.clip),
        is_full_(params.connectivity == Connectivity::Full26),
        bits_(bits),
        gained_(ws.gained.data()),
        state_(ws.row_state.data()),
        touched_rows_(ws.touched_rows),
        queue_(ws.queue) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<T, std::int16_t>) {
      lo_ = _mm_set1_epi16(iv.lo);
      hi_ = _mm_set1_epi16(iv.hi);
    } else if constexpr (std::is_same_v<T, std::uint16_t>) {
      lo_ = _mm_set1_epi16(static_cast<std::int16_t>(iv.lo ^ 0x8000u));
      hi_ = _mm_set1_epi16(static_cast<std::int16_t>(iv.hi ^ 0x8000u));
    } else if constexpr (std::is_same_v<T, std::int8_t>) {
      lo_ = _mm_set1_epi8(iv.lo);
      hi_ = _mm_set1_epi8(iv.hi);
    } else if constexpr (std::is_same_v<T, std::uint8_t>) {
      lo_ = _mm_set1_epi8(static_cast<char>(iv.lo ^ 0x80u));
      hi_ = _mm_set1_epi8(static_cast<char>(iv.hi ^ 0x80u));
    }
#endif
  }

  // Floods from the seed (which passes: the caller checked); returns the voxel count.
  std::int64_t run(const Index3& seed) {
    // The seed's run
    const std::int64_t r0 = touch(seed.y, seed.z);
    std::fill(gained_, gained_ + words_, 0);
    gained_[seed.x >> 6] = std::uint64_t{1} << (seed.x & 63);
    join_runs(r0);
    grew(seed.y, seed.z);
    queue_neighbours(seed.y, seed.z);

    // Look at queued rows until none is left (last in, first out: the flood stays local, in cache)
    const int row_count = is_full_ ? 8 : 4;
    const std::uint64_t* neighbours[8];
    while (!queue_.empty()) {
      const Row row = queue_.back();
      queue_.pop_back();
      const std::int64_t r = touch(row.y, row.z);
      state_[r] &= static_cast<std::uint8_t>(~GrowWorkspace::kQueued);
      int n = 0;
      for (int k = 0; k < row_count; ++k) {
        const std::int64_t y = row.y + kRowOffsets[k][0], z = row.z + kRowOffsets[k][1];
        if (y >= 0 && y < ny_ && z >= 0 && z < nz_) neighbours[n++] = members(y + ny_ * z);
      }
      // Seeds: candidates next to a member of a neighbour row (26-connected: also one voxel to either side)
      for (std::int64_t w = 0; w < words_; ++w) {
        std::uint64_t near = 0;
        for (int k = 0; k < n; ++k) near |= neighbours[k][w];
        if (is_full_) {
          std::uint64_t below = 0, above = 0;
          for (int k = 0; k < n; ++k) {
            if (w > 0) below |= neighbours[k][w - 1];
            if (w + 1 < words_) above |= neighbours[k][w + 1];
          }
          near |= (near << 1) | (near >> 1) | (below >> 63) | (above << 63);
        }
        gained_[w] = candidates(r, w) & near;
      }
      if (join_runs(r)) {
        grew(row.y, row.z);
        queue_neighbours(row.y, row.z);
      }
    }
    return count_;
  }

  // Writes the members into `mask` (which must be 0 wherever they lie), returns their bounding box and puts
  // every touched row back to untouched.
  Box3 write_and_reset(Array3<std::uint8_t>& mask) {
    std::uint8_t* m = mask.data().data();
    std::int64_t min_x = nx_, max_x = -1;
    for (const std::int32_t r : touched_rows_) {
      const std::uint64_t* row_members = members(r);
      std::uint8_t* out_row = m + nx_ * std::int64_t{r};  // mask index x + nx * (y + ny * z) = x + nx * r
      for (std::int64_t w = 0; w < words_; ++w) {
        const std::uint64_t word = row_members[w];
        if (!word) continue;
        min_x = std::min<std::int64_t>(min_x, 64 * w + std::countr_zero(word));
        max_x = std::max<std::int64_t>(max_x, 64 * w + 63 - std::countl_zero(word));
        std::uint8_t* out = out_row + 64 * w;
        if (word == kAll && 64 * w + 64 <= nx_) {
          std::memset(out, 1, 64);
        } else if (64 * w + 64 <= nx_ && std::endian::native == std::endian::little) {
          for (int b = 0; b < 8; ++b) std::memcpy(out + 8 * b, &kSpreadBits[(word >> (8 * b)) & 0xffu], 8);
        } else {
          for (std::int64_t k = 0; k < 64 && 64 * w + k < nx_; ++k)
            out[k] = static_cast<std::uint8_t>((word >> k) & 1u);
        }
      }
      // The whole buffer is 0 between grows, so a later grid of another shape finds no stale bits
      std::fill(passes(r), passes(r) + 2 * words_, 0);
      state_[r] = 0;
    }
    touched_rows_.clear();
    return Box3{{min_x, min_y_, min_z_}, {max_x + 1, max_y_ + 1, max_z_ + 1}};
  }

 private:
  std::uint64_t* passes(std::int64_t r) const {
    return bits_ + 2 * words_ * r;
  }
  std::uint64_t* members(std::int64_t r) const {
    return bits_ + 2 * words_ * r + words_;
  }

  // Word w of row r's candidates: passing and not yet joined.
  std::uint64_t candidates(std::int64_t r, std::int64_t w) const {
    return passes(r)[w] & ~members(r)[w];
  }

  // Row index y + ny * z, its passes computed on the first visit, with those of the rows next to it in
  // memory: rows y0 .. y0 + 7 of slice z, y0 = y rounded down to a multiple of 8. The flood reaches rows in
  // no order a hardware prefetcher foresees; 8 rows at once (4 KB of the sample CT) stream, and the region
  // usually needs the others soon. Measured on the sample CT: 25 % faster on all three regions than one row
  // at a time (and than explicit prefetching of the rows about to be needed).
  static constexpr std::int64_t kRowGroup = 8;
  std::int64_t touch(std::int64_t y, std::int64_t z) {
    const std::int64_t r = y + ny_ * z;
    if (!(state_[r] & GrowWorkspace::kTouched)) {
      const std::int64_t y0 = y - y % kRowGroup;
      for (std::int64_t gy = y0; gy < std::min(ny_, y0 + kRowGroup); ++gy) {
        const std::int64_t q = gy + ny_ * z;
        if (!(state_[q] & GrowWorkspace::kTouched)) compute_passes(q, gy, z);
      }
    }
    return r;
  }

  void compute_passes(std::int64_t r, std::int64_t y, std::int64_t z) {
    const T* v = v_ + nx_ * r;
    std::uint64_t* p = passes(r);
    for (std::int64_t w = 0; w < words_; ++w) {
      const std::int64_t x = 64 * w, n = std::min<std::int64_t>(64, nx_ - x);
      std::uint64_t word = 0;
#if defined(__SSE2__)
      if (kSimd && n == 64) {
        for (int b = 0; b < 4; ++b) word |= std::uint64_t{simd_passes(v + x + 16 * b)} << (16 * b);
        p[w] = word;
        continue;
      }
#endif
      for (std::int64_t k = 0; k < n; ++k) word |= static_cast<std::uint64_t>(iv_.contains(v[x + k])) << k;
      p[w] = word;
    }
    if (clip_) {  // keep the allowed x range only
      const auto [a0, a1] = allowed(y, z);
      for (std::int64_t w = 0; w < words_; ++w) {
        const std::int64_t lo = std::max<std::int64_t>(a0 - 64 * w, 0),
                           hi = std::min<std::int64_t>(a1 - 64 * w, 63);
        p[w] &= lo > hi ? 0 : bit_range(lo, hi);
      }
    }
    state_[r] |= GrowWorkspace::kTouched;
    touched_rows_.push_back(static_cast<std::int32_t>(r));
  }

  // The x range of row (y, z) that the clip plane allows, inside [0, nx - 1]; first > second when none.
  std::pair<std::int64_t, std::int64_t> allowed(std::int64_t y, std::int64_t z) const {
    const ClipPlane& c = *clip_;
    const double nxn = c.normal.x();
    if (nxn == 0)
      return clip_allows(c, 0, y, z) ? std::pair<std::int64_t, std::int64_t>{0, nx_ - 1}
                                     : std::pair<std::int64_t, std::int64_t>{0, -1};
    // The predicate is monotone in x (so is every rounding step), so estimate the boundary and step to it
    const double estimate =
        (c.d - c.normal.y() * static_cast<double>(y) - c.normal.z() * static_cast<double>(z)) / nxn;
    const double clamped =
        std::isnan(estimate) ? 0.0 : std::clamp(estimate, 0.0, static_cast<double>(nx_ - 1));
    std::int64_t b = static_cast<std::int64_t>(clamped);
    if (nxn > 0) {  // allowed: x <= b
      while (b >= 0 && !clip_allows(c, b, y, z)) --b;
      while (b + 1 < nx_ && clip_allows(c, b + 1, y, z)) ++b;
      return {0, b};
    }
    while (b < nx_ && !clip_allows(c, b, y, z)) ++b;  // allowed: x >= b
    while (b - 1 >= 0 && clip_allows(c, b - 1, y, z)) --b;
    return {b, nx_ - 1};
  }

  // The runs of candidates of row r through the seeds in gained_ (a subset of the candidates) join; gained_
  // becomes those runs. Whole words at a time: each word is filled up and down from its seeds, then runs
  // that cross a word boundary carry on into the next word up (first pass) and down (second pass).
  // Returns whether anything joined.
  bool join_runs(std::int64_t r) {
    std::uint64_t carry = 0;  // the run at the top of the word below reaches its bit 63
    for (std::int64_t w = 0; w < words_; ++w) {
      const std::uint64_t c = candidates(r, w);
      const std::uint64_t seeds = gained_[w] | (carry & c & 1u);
      gained_[w] = seeds ? fill_up(seeds, c) | fill_down(seeds, c) : 0;
      carry = gained_[w] >> 63;
    }
    std::uint64_t any = 0;
    std::uint64_t* m = members(r);
    for (std::int64_t w = words_ - 1; w >= 0; --w) {
      std::uint64_t g = gained_[w];
      if (w + 1 < words_ && (gained_[w + 1] & 1u) && !(g >> 63)) {
        const std::uint64_t c = candidates(r, w);
        if (c >> 63) g = gained_[w] = g | fill_down(std::uint64_t{1} << 63, c);
      }
      if (!g) continue;
      m[w] |= g;
      count_ += popcount(g);
      any |= g;
    }
    return any != 0;
  }

  // Row (y, z) has gained members: it is inside the bounds.
  void grew(std::int64_t y, std::int64_t z) {
    min_y_ = std::min(min_y_, y);
    max_y_ = std::max(max_y_, y);
    min_z_ = std::min(min_z_, z);
    max_z_ = std::max(max_z_, z);
  }

  // Queues the neighbour rows of row (y, z) that have a candidate next to a voxel it has just gained: only
  // those can grow now (the others have no seed from it, and had none left before).
  void queue_neighbours(std::int64_t y, std::int64_t z) {
    const int row_count = is_full_ ? 8 : 4;
    for (int k = 0; k < row_count; ++k) {
      const std::int64_t ny = y + kRowOffsets[k][0], nz = z + kRowOffsets[k][1];
      if (ny < 0 || ny >= ny_ || nz < 0 || nz >= nz_) continue;
      const std::int64_t q = touch(ny, nz);
      if (state_[q] & GrowWorkspace::kQueued) continue;
      std::uint64_t seeds = 0;
      for (std::int64_t w = 0; w < words_ && !seeds; ++w) {
        std::uint64_t near = gained_[w];
        if (is_full_) {
          near |= (near << 1) | (near >> 1);
          if (w > 0) near |= gained_[w - 1] >> 63;
          if (w + 1 < words_) near |= gained_[w + 1] << 63;
        }
        seeds = candidates(q, w) & near;
      }
      if (!seeds) continue;
      state_[q] |= GrowWorkspace::kQueued;
      queue_.push_back(Row{static_cast<std::int32_t>(ny), static_cast<std::int32_t>(nz)});
    }
  }

  static constexpr bool kSimd = std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t> ||
                                std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::uint8_t>;
#if defined(__SSE2__)
  // Pass bits of 16 voxels of 8 or 16 bits: SSE2 signed compares (unsigned types biased by the sign bit).
  std::uint32_t simd_passes(const T* v) const {
    __m128i outside;
    if constexpr (sizeof(T) == 2) {
      __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
      __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v + 8));
      if constexpr (std::is_unsigned_v<T>) {
        const __m128i bias = _mm_set1_epi16(static_cast<std::int16_t>(-32768));
        a = _mm_xor_si128(a, bias);
        b = _mm_xor_si128(b, bias);
      }
      const __m128i oa = _mm_or_si128(_mm_cmplt_epi16(a, lo_), _mm_cmpgt_epi16(a, hi_));
      const __m128i ob = _mm_or_si128(_mm_cmplt_epi16(b, lo_), _mm_cmpgt_epi16(b, hi_));
      outside = _mm_packs_epi16(oa, ob);
    } else {
      __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
      if constexpr (std::is_unsigned_v<T>) a = _mm_xor_si128(a, _mm_set1_epi8(static_cast<char>(-128)));
      outside = _mm_or_si128(_mm_cmplt_epi8(a, lo_), _mm_cmpgt_epi8(a, hi_));
    }
    return ~static_cast<std::uint32_t>(_mm_movemask_epi8(outside)) & 0xffffu;
  }
  __m128i lo_{}, hi_{};
#endif

  const T* v_;
  std::int64_t nx_, ny_, nz_, words_;
  Interval<T> iv_;
  const std::optional<ClipPlane>& clip_;
  bool is_full_;
  std::uint64_t* bits_;
  std::uint64_t* gained_;  // the bits of the row being looked at that have joined during this look
  std::uint8_t* state_;
  std::vector<std::int32_t>& touched_rows_;
  std::vector<Row>& queue_;
  std::int64_t count_ = 0;
  std::int64_t min_y_ = std::numeric_limits<std::int64_t>::max(), min_z_ = min_y_, max_y_ = -1, max_z_ = -1;
};

// Sizes the workspace for `size` and returns the 64-byte aligned start of its row bits, every row untouched.
std::uint64_t* prepare(GrowWorkspace& ws, const Size3& size) {
  const std::size_t rows = static_cast<std::size_t>(size.y * size.z);
  const std::size_t words = 2 * static_cast<std::size_t>((size.x + 63) / 64) * rows + 8;  // + 8: to align
  if (!ws.is_clean) {  // an earlier grow stopped half-way
    std::fill(ws.row_bits.begin(), ws.row_bits.end(), 0);
    std::fill(ws.row_state.begin(), ws.row_state.end(), 0);
    ws.touched_rows.clear();
    ws.is_clean = true;
  }
  if (ws.row_bits.size() < words) ws.row_bits.resize(words, 0);
  if (ws.row_state.size() < rows) ws.row_state.resize(rows, 0);
  const std::size_t row_words = static_cast<std::size_t>((size.x + 63) / 64);
  if (ws.gained.size() < row_words) ws.gained.resize(row_words);
  ws.queue.clear();
  std::uint64_t* p = ws.row_bits.data();
  while (reinterpret_cast<std::uintptr_t>(p) % 64 != 0) ++p;
  return p;
}

// Zeroes the mask inside `box` (clamped to the grid).
void clear_box(Array3<std::uint8_t>& mask, const Box3& box) {
  const Size3 n = mask.size();
  const std::int64_t x0 = std::max<std::int64_t>(box.lo.x, 0), x1 = std::min(box.hi.x, n.x);
  const std::int64_t y0 = std::max<std::int64_t>(box.lo.y, 0), y1 = std::min(box.hi.y, n.y);
  const std::int64_t z0 = std::max<std::int64_t>(box.lo.z, 0), z1 = std::min(box.hi.z, n.z);
  if (x0 >= x1 || y0 >= y1 || z0 >= z1) return;
  std::uint8_t* m = mask.data().data();
  if (x0 == 0 && x1 == n.x) {  // whole rows: one memset per slice
    for (std::int64_t z = z0; z < z1; ++z)
      std::memset(m + mask.index(0, y0, z), 0, static_cast<std::size_t>(n.x * (y1 - y0)));
    return;
  }
  for (std::int64_t z = z0; z < z1; ++z)
    for (std::int64_t y = y0; y < y1; ++y)
      std::memset(m + mask.index(x0, y, z), 0, static_cast<std::size_t>(x1 - x0));
}

void validate(const GrowParams& p) {
  if (std::isnan(p.tolerance) || p.tolerance < 0)
    throw InputError({}, "tolerance", "must be a number >= 0, got " + format_number(p.tolerance));
  if (p.range) {
    const auto [lo, hi] = *p.range;
    if (std::isnan(lo) || std::isnan(hi) || lo > hi)
      throw InputError({}, "range",
                       "must be [lo, hi] with lo <= hi and neither NaN, got [" + format_number(lo) + ", " +
                           format_number(hi) + "]");
  }
  if (p.clip) {
    const ClipPlane& c = *p.clip;
    if (!c.normal.allFinite() || c.normal.isZero(0) || !std::isfinite(c.d))
      throw InputError({}, "clip",
                       "the plane needs a finite non-zero normal and a finite d, got normal (" +
                           format_number(c.normal.x()) + ", " + format_number(c.normal.y()) + ", " +
                           format_number(c.normal.z()) + "), d " + format_number(c.d));
  }
}

}  // namespace

std::string to_string(Connectivity c) {
  return c == Connectivity::Face6 ? "6-connected" : "26-connected";
}

std::string to_string(const GrowParams& p) {
  std::string s = "seed " + to_string(p.seed);
  if (p.range)
    s += ", range [" + format_number(p.range->first) + ", " + format_number(p.range->second) + "]";
  else
    s += ", tolerance " + format_number(p.tolerance);
  s += ", " + to_string(p.connectivity);
  if (p.clip)
    s += ", clip (" + format_number(p.clip->normal.x()) + ", " + format_number(p.clip->normal.y()) + ", " +
         format_number(p.clip->normal.z()) + ") . (x, y, z) <= " + format_number(p.clip->d);
  return s;
}

void grow_region(const Volume& volume, const GrowParams& params, Region& out, GrowWorkspace& workspace) {
  // Check the parameters and the seed before touching `out`
  validate(params);
  const Size3 size = volume.size();
  const Index3& seed = params.seed;
  if (seed.x < 0 || seed.y < 0 || seed.z < 0 || seed.x >= size.x || seed.y >= size.y || seed.z >= size.z)
    throw InputError(
        {}, "seed",
        "voxel " + to_string(seed) + " lies outside the volume of " + to_string(size) + " voxels");
  if (size.y * size.z > std::numeric_limits<std::int32_t>::max())  // rows are numbered in 32 bits
    throw InputError({}, "volume",
                     "region growing supports at most 2^31 - 1 rows (y x z), got " + to_string(size));
  if (params.clip && !clip_allows(*params.clip, seed.x, seed.y, seed.z))
    throw InputError({}, "clip", "the seed " + to_string(seed) + " lies on the clipped side of the plane");
  const double seed_value = volume.value(seed.x, seed.y, seed.z);
  if (std::isnan(seed_value)) throw InputError({}, "seed", "the seed voxel " + to_string(seed) + " is NaN");
  double lo = 0, hi = 0;
  if (params.range) {
    std::tie(lo, hi) = *params.range;
    if (!(lo <= seed_value && seed_value <= hi))
      throw InputError({}, "range",
                       "the seed's value " + format_number(seed_value) + " lies outside [" +
                           format_number(lo) + ", " + format_number(hi) + "]");
  } else {
    lo = seed_value - params.tolerance;
    hi = seed_value + params.tolerance;
    if (std::isnan(lo)) lo = -std::numeric_limits<double>::infinity();  // inf - inf
    if (std::isnan(hi)) hi = std::numeric_limits<double>::infinity();
  }

  visit_voxels(volume, [&](const auto& voxels) {
    using T = std::remove_cvref_t<decltype(voxels.data()[0])>;
    const Interval<T> iv = typed_interval<T>(lo, hi);
    if (iv.empty || !iv.contains(voxels(seed.x, seed.y, seed.z)))
      throw InputError({}, params.range ? "range" : "tolerance",
                       "the seed's value " + format_number(seed_value) + " does not pass its own test");

    // Reuse the mask: clear only the previous region's box
    if (out.mask.size() == size)
      clear_box(out.mask, out.bounds);
    else
      out.mask = Array3<std::uint8_t>(size);
    out.bounds = Box3{};
    out.voxel_count = 0;
    out.seed_value = seed_value;

    // Flood over the bit rows, then write the members into the mask
    std::uint64_t* bits = prepare(workspace, size);
    workspace.is_clean = false;
    RowFlood<T> flood(voxels, iv, params, workspace, bits);
    out.voxel_count = flood.run(seed);
    out.bounds = flood.write_and_reset(out.mask);
    workspace.is_clean = true;
  });
}

Region grow_region(const Volume& volume, const GrowParams& params) {
  Region region;
  GrowWorkspace workspace;
  grow_region(volume, params, region, workspace);
  return region;
}

std::string grow_summary(const Region& region, const std::string& unit) {
  return "seed value " + format_number(region.seed_value) + (unit.empty() ? "" : " " + unit) + ", " +
         std::to_string(region.voxel_count) + (region.voxel_count == 1 ? " voxel" : " voxels");
}

}  // namespace siv
