// Slots by order-keeping least-squares packing (pool adjacent violators over blocks of texts), leaders by
// uncrossing swaps.
#include "plate/label_layout.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace siv {
namespace {

using Vec2 = Eigen::Vector2d;

double text_height(const LabelRequest& r) {
  return r.text.ascent_mm + r.text.descent_mm;
}

// A run of texts packed edge to edge: the first's top at `top`, each next one a text height and gap lower.
struct Block {
  std::size_t first = 0, count = 0;  // into the sorted order
  double top = 0;
  double wish_sum = 0;  // sum over members of (wished top - offset within the block)
  double height = 0;    // from the first's top to the last's bottom
};

}  // namespace

Side label_side(const Vec2& anchor, const Box& figure) {
  return anchor.x() < figure.centre().x() ? Side::Left : Side::Right;
}

double column_stack_height_mm(const std::vector<LabelRequest>& requests, const LabelColumnParams& p) {
  // Every slot is as tall as the tallest text (a slot may carry any of them after the uncrossing swaps).
  double slot = 0;
  for (const LabelRequest& r : requests) slot = std::max(slot, text_height(r));
  if (requests.empty()) return 0;
  return static_cast<double>(requests.size()) * (slot + p.line_gap_mm) - p.line_gap_mm;
}

std::vector<PlacedLabel> place_label_column(const std::vector<LabelRequest>& requests,
                                            const LabelColumn& column, const LabelColumnParams& p) {
  if (!(p.leader_gap_mm >= 0) || !(p.line_gap_mm >= 0) || !std::isfinite(p.leader_gap_mm) ||
      !std::isfinite(p.line_gap_mm))
    throw Error("label column: gaps must be finite and >= 0");
  if (!(column.y_max_mm >= column.y_min_mm)) throw Error("label column: y_max_mm < y_min_mm");
  const std::size_t n = requests.size();
  if (n == 0) return {};
  for (const LabelRequest& r : requests)
    if (!r.anchor_mm.allFinite() || !(r.text.width_mm >= 0) || !(text_height(r) > 0))
      throw Error("label column: a label with a bad anchor or text size");

  // Order by anchor height (ties by x, then index): the slots keep this order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Vec2 &pa = requests[a].anchor_mm, &pb = requests[b].anchor_mm;
    if (pa.y() != pb.y()) return pa.y() < pb.y();
    if (pa.x() != pb.x()) return pa.x() < pb.x();
    return a < b;
  });
  // The range: the column's, or the stack centred on it when the stack is taller.
  const double stack = column_stack_height_mm(requests, p);
  double lo = column.y_min_mm, hi = column.y_max_mm;
  if (hi - lo < stack) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * stack, hi = mid + 0.5 * stack;
  }

  // Slots: each text wishes its box centred on its anchor's height; blocks merge while they overlap
  // (pool adjacent violators: a block's top is the mean of its members' wishes), clamped into [lo, hi].
  // The slot heights are those of the texts in anchor order; after swaps below a slot may carry another
  // text, so every slot is as tall as the tallest text.
  double slot_h = 0;
  for (const LabelRequest& r : requests) slot_h = std::max(slot_h, text_height(r));
  const double pitch = slot_h + p.line_gap_mm;
  if (hi - lo < pitch * static_cast<double>(n) - p.line_gap_mm) {
    const double need = pitch * static_cast<double>(n) - p.line_gap_mm, mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * need, hi = mid + 0.5 * need;
  }
  std::vector<Block> blocks;
  const auto clamp_top = [&](Block& b) { b.top = std::clamp(b.wish_sum / b.count, lo, hi - b.height); };
  for (std::size_t k = 0; k < n; ++k) {
    Block b{k, 1, 0, requests[order[k]].anchor_mm.y() - 0.5 * slot_h, slot_h};
    clamp_top(b);
    blocks.push_back(b);
    while (blocks.size() > 1) {
      Block& prev = blocks[blocks.size() - 2];
      Block& last = blocks.back();
      if (prev.top + prev.height + p.line_gap_mm <= last.top + 1e-12) break;
      // Merge: the last block's members sit prev.count pitches lower within the merged block.
      prev.wish_sum +=
          last.wish_sum - pitch * static_cast<double>(prev.count) * static_cast<double>(last.count);
      prev.count += last.count;
      prev.height = pitch * static_cast<double>(prev.count) - p.line_gap_mm;
      blocks.pop_back();
      clamp_top(blocks.back());
    }
  }
  std::vector<double> slot_top(n);
  for (const Block& b : blocks)
    for (std::size_t j = 0; j < b.count; ++j) slot_top[b.first + j] = b.top + pitch * static_cast<double>(j);

  // Leader ends: on the column's edge at each slot's middle height.
  std::vector<Vec2> ends(n);
  for (std::size_t k = 0; k < n; ++k) ends[k] = {column.edge_x_mm, slot_top[k] + 0.5 * slot_h};
  // slot_of[k]: the slot of the k-th label in anchor order. Swap the slots of any two crossing leaders: the
  // total length falls strictly each time, so this ends; the bound only guards against rounding.
  std::vector<std::size_t> slot_of(n);
  std::iota(slot_of.begin(), slot_of.end(), std::size_t{0});
  for (std::size_t round = 0; round < 64 * n * n * n + 64; ++round) {
    bool swapped = false;
    for (std::size_t a = 0; a < n && !swapped; ++a)
      for (std::size_t b = a + 1; b < n && !swapped; ++b) {
        const Vec2 &pa = requests[order[a]].anchor_mm, &pb = requests[order[b]].anchor_mm;
        if (!segments_cross(pa, ends[slot_of[a]], pb, ends[slot_of[b]])) continue;
        const double now = (pa - ends[slot_of[a]]).norm() + (pb - ends[slot_of[b]]).norm();
        const double then = (pa - ends[slot_of[b]]).norm() + (pb - ends[slot_of[a]]).norm();
        if (then < now - 1e-12) std::swap(slot_of[a], slot_of[b]), swapped = true;
      }
    if (!swapped) break;
  }

  std::vector<PlacedLabel> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const LabelRequest& r = requests[order[k]];
    const std::size_t s = slot_of[k];
    PlacedLabel& l = out[order[k]];
    l.request = order[k];
    l.anchor_mm = r.anchor_mm;
    l.leader_end_mm = ends[s];
    // The text's box centred in its slot.
    const double top = slot_top[s] + 0.5 * (slot_h - text_height(r));
    const double x0 = column.side == Side::Left ? column.edge_x_mm - p.leader_gap_mm - r.text.width_mm
                                                : column.edge_x_mm + p.leader_gap_mm;
    l.text_box = {x0, top, x0 + r.text.width_mm, top + text_height(r)};
    l.text_origin_mm = {x0, top + r.text.ascent_mm};
  }
  return out;
}

std::optional<std::string> first_label_conflict(const std::vector<PlacedLabel>& labels,
                                                const std::vector<Box>& obstacles, double clearance) {
  const auto name = [](std::size_t i) { return "label " + std::to_string(i); };
  for (std::size_t a = 0; a < labels.size(); ++a) {
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      if (segments_cross(labels[a].anchor_mm, labels[a].leader_end_mm, labels[b].anchor_mm,
                         labels[b].leader_end_mm))
        return "the leaders of " + name(a) + " and " + name(b) + " cross";
      if (boxes_overlap(labels[a].text_box, labels[b].text_box, clearance))
        return "the texts of " + name(a) + " " + to_string(labels[a].text_box) + " and " + name(b) + " " +
               to_string(labels[b].text_box) + " overlap";
    }
    for (std::size_t o = 0; o < obstacles.size(); ++o)
      if (boxes_overlap(labels[a].text_box, obstacles[o]))
        return "the text of " + name(a) + " " + to_string(labels[a].text_box) + " overlaps obstacle " +
               std::to_string(o) + " " + to_string(obstacles[o]);
    for (std::size_t b = 0; b < labels.size(); ++b) {
      // A leader ends a gap away from its own text; it must not pass through any text.
      const Box& t = labels[b].text_box;
      const Box inner{t.x0 + 1e-9, t.y0 + 1e-9, t.x1 - 1e-9, t.y1 - 1e-9};
      if (inner.x1 > inner.x0 && segment_meets_box(labels[a].anchor_mm, labels[a].leader_end_mm, inner))
        return "the leader of " + name(a) + " passes through the text of " + name(b);
    }
  }
  return std::nullopt;
}

}  // namespace siv
