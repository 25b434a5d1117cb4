// Style variations, dispersion selection and the contact sheet.
#include "illustrate/gallery.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "core/error.h"
#include "drawing/compose.h"

namespace siv {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Applies `edit` to the technique `member` of every label entry and of the default that has it; true if any.
template <typename T>
bool edit_all(Style& s, std::optional<T> LabelStyle::*member, const std::function<void(T&)>& edit) {
  bool any = false;
  if (s.default_label && (*s.default_label.*member)) edit(*(*s.default_label.*member)), any = true;
  for (auto& [label, entry] : s.labels)
    if (entry.*member) edit(*(entry.*member)), any = true;
  return any;
}

}  // namespace

std::vector<StyleVariant> style_variants(const Style& base, int label_count) {
  std::vector<StyleVariant> out{{"as given", base}};
  const std::vector<int> drawn = base.drawn_labels(label_count);
  const auto uses = [&](auto LabelStyle::*member) {
    return std::any_of(drawn.begin(), drawn.end(), [&](int l) { return (base.label_style(l).*member).has_value(); });
  };
  const auto add = [&](const std::string& caption, const std::function<void(Style&)>& change) {
    StyleVariant v{caption, base};
    change(v.style);
    if (!(v.style == base)) out.push_back(std::move(v));
  };

  // The light: from the other side, more frontal, more raking.
  const LightParams& l = base.light;
  add("light from the other side (phi " + number(l.phi_deg + 180 > 360 ? l.phi_deg - 180 : l.phi_deg + 180) + ")",
      [](Style& s) { s.light.phi_deg = s.light.phi_deg + 180 > 360 ? s.light.phi_deg - 180 : s.light.phi_deg + 180; });
  add("light more frontal (theta " + number(std::max(0.0, l.theta_deg - 30)) + ")",
      [](Style& s) { s.light.theta_deg = std::max(0.0, s.light.theta_deg - 30); });
  add("light more raking (theta " + number(std::min(90.0, l.theta_deg + 30)) + ")",
      [](Style& s) { s.light.theta_deg = std::min(90.0, s.light.theta_deg + 30); });

  if (uses(&LabelStyle::shading)) {
    add("shading darkest " + number(std::max(0.3, base.shading.shade_maximum - 0.3)),
        [](Style& s) { s.shading.shade_maximum = std::max(0.3, s.shading.shade_maximum - 0.3); });
    add("shading threshold 0.35", [](Style& s) {
      edit_all<ShadingLabelParams>(s, &LabelStyle::shading, [](ShadingLabelParams& p) { p.threshold = 0.35; });
    });
  }
  if (uses(&LabelStyle::outline)) {
    for (const double f : {0.6, 1.7})
      add("outline widths x" + number(f), [f](Style& s) {
        edit_all<OutlineLabelParams>(s, &LabelStyle::outline, [f](OutlineLabelParams& p) {
          p.width_pt = std::min(50.0, p.width_pt * f);
          p.width_min_pt = std::min(50.0, p.width_min_pt * f);
          p.width_max_pt = std::min(50.0, p.width_max_pt * f);
        });
      });
    add("outlines wavy 0.2 mm", [](Style& s) {
      edit_all<OutlineLabelParams>(s, &LabelStyle::outline, [](OutlineLabelParams& p) { p.wave_amplitude_mm = 0.2; });
    });
  }
  if (uses(&LabelStyle::copperplate)) {
    for (const double f : {0.7, 1.4})
      add("copper plate spacing x" + number(f), [f](Style& s) {
        edit_all<CopperplateParams>(s, &LabelStyle::copperplate, [f](CopperplateParams& p) { p.spacing_mm *= f; });
      });
    for (const double d : {-35.0, 35.0})
      add("copper plate tilt " + std::string(d > 0 ? "+" : "") + number(d) + " deg", [d](Style& s) {
        edit_all<CopperplateParams>(s, &LabelStyle::copperplate,
                                    [d](CopperplateParams& p) { p.family.tilt_deg = std::clamp(p.family.tilt_deg + d, -180.0, 180.0); });
      });
    add("copper plate highlight cutoff 0.65", [](Style& s) {
      edit_all<CopperplateParams>(s, &LabelStyle::copperplate, [](CopperplateParams& p) { p.highlight_cutoff = 0.65; });
    });
  }
  if (uses(&LabelStyle::hatching)) {
    for (const double f : {0.7, 1.4})
      add("hatching spacing x" + number(f), [f](Style& s) {
        edit_all<HatchingParams>(s, &LabelStyle::hatching, [f](HatchingParams& p) { p.spacing_mm *= f; });
      });
    add("hatching in lighter tones (tone_high +0.15)", [](Style& s) {
      edit_all<HatchingParams>(s, &LabelStyle::hatching, [](HatchingParams& p) { p.tone_high = std::min(1.0, p.tone_high + 0.15); });
    });
    add("hatching along the normals", [](Style& s) {
      edit_all<HatchingParams>(s, &LabelStyle::hatching, [](HatchingParams& p) {
        p.orientation = p.orientation == HatchOrientation::Normal ? HatchOrientation::Static : HatchOrientation::Normal;
      });
    });
  }
  if (uses(&LabelStyle::stipple)) {
    for (const double f : {0.75, 1.4})
      add("stipple spacing x" + number(f), [f](Style& s) {
        edit_all<StippleParams>(s, &LabelStyle::stipple, [f](StippleParams& p) { p.spacing_mm *= f; });
      });
    add("stipple radius by tone", [](Style& s) {
      edit_all<StippleParams>(s, &LabelStyle::stipple, [](StippleParams& p) { p.radius_from_tone = !p.radius_from_tone; });
    });
  }
  return out;
}

std::vector<std::size_t> pick_most_different(const std::vector<std::vector<std::uint8_t>>& images, std::size_t count) {
  const std::size_t n = images.size();
  count = std::min(count, n);
  if (count == 0) return {};
  for (const auto& img : images)
    if (img.size() != images[0].size()) throw Error("pick_most_different: the images differ in size");
  const auto distance = [&](std::size_t a, std::size_t b) {
    double sum = 0;
    for (std::size_t k = 0; k < images[a].size(); ++k) sum += std::abs(int(images[a][k]) - int(images[b][k]));
    return images[a].empty() ? 0.0 : sum / static_cast<double>(images[a].size());
  };
  std::vector<std::size_t> taken{0};
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  while (taken.size() < count) {
    for (std::size_t i = 0; i < n; ++i) nearest[i] = std::min(nearest[i], distance(i, taken.back()));
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (std::find(taken.begin(), taken.end(), i) == taken.end() && (best == n || nearest[i] > nearest[best])) best = i;
    taken.push_back(best);
  }
  return taken;
}

Drawing contact_sheet(const std::vector<Drawing>& cells, const std::vector<std::vector<std::string>>& captions,
                      const SheetLayout& layout) {
  if (cells.empty()) throw Error("contact_sheet: no cells");
  if (!(layout.cell_mm > 0) || !(layout.gap_mm >= 0) || !(layout.margin_mm >= 0) || !(layout.caption_pt > 0))
    throw Error("contact_sheet: bad layout");
  const int n = static_cast<int>(cells.size());
  const int columns = layout.columns > 0 ? layout.columns : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  std::size_t most_lines = 0;
  for (const auto& c : captions) most_lines = std::max(most_lines, c.size());
  const double line_mm = layout.caption_pt * 1.3 * 25.4 / 72;
  double aspect = 0;  // the tallest cell's height over its width
  for (const Drawing& d : cells) {
    if (d.polarity != cells[0].polarity) throw Error("contact_sheet: the cells differ in polarity");
    aspect = std::max(aspect, d.height_mm / d.width_mm);
  }
  const double cell_h = layout.cell_mm * aspect, caption_h = line_mm * static_cast<double>(most_lines) + 1.5;

  Drawing sheet;
  sheet.polarity = cells[0].polarity;
  sheet.width_mm = 2 * layout.margin_mm + columns * layout.cell_mm + (columns - 1) * layout.gap_mm;
  sheet.height_mm = 2 * layout.margin_mm + rows * (cell_h + caption_h) + (rows - 1) * layout.gap_mm;
  sheet.page_from_image = Affine2{};  // sheet image px = sheet mm
  for (int i = 0; i < n; ++i) {
    const Drawing& c = cells[static_cast<std::size_t>(i)];
    const int col = i % columns, row = i / columns;
    const double x0 = layout.margin_mm + col * (layout.cell_mm + layout.gap_mm);
    const double y0 = layout.margin_mm + row * (cell_h + caption_h + layout.gap_mm);
    const double s = std::min(layout.cell_mm / c.width_mm, cell_h / c.height_mm);
    const double ox = x0 + 0.5 * (layout.cell_mm - s * c.width_mm), oy = y0 + 0.5 * (cell_h - s * c.height_mm);
    place_drawing(sheet, c, Affine2{s, 0, 0, s, ox, oy}, std::to_string(i + 1) + ": ");
    Layer caption;
    caption.name = std::to_string(i + 1) + ": caption";
    const std::vector<std::string>& lines = static_cast<std::size_t>(i) < captions.size() ? captions[static_cast<std::size_t>(i)] : std::vector<std::string>{};
    for (std::size_t k = 0; k < lines.size(); ++k)
      caption.texts.push_back({{x0, y0 + cell_h + 1.0 + line_mm * static_cast<double>(k + 1) - 0.3 * line_mm}, layout.caption_pt, 1.0, lines[k]});
    if (!caption.texts.empty()) sheet.layers.push_back(std::move(caption));
  }
  return sheet;
}

}  // namespace siv
