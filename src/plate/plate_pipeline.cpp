// The two passes: estimate (buffers only) and draw (at the chosen scale).
#include "plate/plate_pipeline.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "illustrate/illustrate.h"

namespace siv {
namespace {

// The box of the hit pixels, image px (pixel edges).
struct PixelBox {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
};

PixelBox hit_box(const GBuffers& g) {
  PixelBox b;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.is_hit(x, y)) {
        b.x0 = std::min<double>(b.x0, x), b.y0 = std::min<double>(b.y0, y);
        b.x1 = std::max<double>(b.x1, x + 1), b.y1 = std::max<double>(b.y1, y + 1);
      }
  return b;
}

// The style drawn at `px_scale` page mm per image px with no margin.
Style view_style(const Style& base, const Camera& camera, double px_scale) {
  Style s = base;
  s.page.margin_mm = 0;
  s.page.fit = false;
  s.page.width_mm = px_scale * camera.width_px;
  s.page.height_mm = px_scale * camera.height_px;
  if (s.page.width_mm > 2000 || s.page.height_mm > 2000)
    throw InputError({}, "--width-mm", "makes a view's page over 2000 mm");
  return s;
}

}  // namespace

PlateResult plate_from_views(std::vector<PlateView> views, const Segmentation& seg, const Style& style,
                             const PlatePipelineParams& params, const MeasureText& measure) {
  if (views.empty()) throw Error("plate: no views");
  PlateResult out;
  out.world_mm_per_px = mm_per_px(views[0].camera);
  for (const PlateView& v : views)
    if (std::abs(mm_per_px(v.camera) - out.world_mm_per_px) > 1e-9 * out.world_mm_per_px)
      throw Error("plate: the views' cameras do not share one mm per px (" + to_string(v.camera) + ")");

  // Pass 1: anchors, sides and the estimated panels.
  std::vector<std::vector<PlateLabel>> labels;
  std::vector<PanelSize> estimates;
  for (const PlateView& v : views) {
    const PixelBox hb = hit_box(v.gbuffers);
    if (!(hb.x1 > hb.x0)) throw Error("plate: a view has no hit pixel");
    std::vector<PlateLabel> view_labels;
    std::vector<SegmentAnchor> view_anchors;
    if (params.labels) {
      std::int64_t hits = 0;
      for (const std::uint8_t l : v.gbuffers.label.pixels()) hits += l != 0;
      const auto min_px = std::max<std::int64_t>(
          params.min_label_px,
          static_cast<std::int64_t>(std::ceil(params.min_label_fraction * static_cast<double>(hits))));
      for (const SegmentAnchor& an : segment_anchors(v.gbuffers.segment, min_px)) {
        const Segment* s = find_segment(seg, an.segment);
        if (!s) continue;
        const auto t = params.label_texts.find(an.segment);
        PlateLabel l;
        l.text = t != params.label_texts.end() ? t->second : s->name;
        l.side = an.image_px.x() < 0.5 * (hb.x0 + hb.x1) ? Side::Left : Side::Right;
        view_labels.push_back(l);
        view_anchors.push_back(an);
      }
    }
    // The figure per world mm: the hit box and a pixel each side; fixed: lines' half widths and the pad.
    const Eigen::Vector2d world((hb.x1 - hb.x0 + 2) * out.world_mm_per_px,
                                (hb.y1 - hb.y0 + 2) * out.world_mm_per_px);
    const Eigen::Vector2d fixed = Eigen::Vector2d::Constant(2 * (params.plate.ink_pad_mm + 0.5));
    estimates.push_back(panel_size(world, fixed, view_labels, params.plate, measure));
    labels.push_back(std::move(view_labels));
    out.anchors.push_back(std::move(view_anchors));
  }
  PlateParams plate_params = params.plate;
  const PlateLayout estimate = layout_plate(estimates, layout_params(plate_params, measure));
  plate_params.layout.columns = estimate.columns;
  const double scale = estimate.scale;
  const double px_scale = scale * out.world_mm_per_px;

  // Pass 2: every view drawn at the scale.
  std::vector<PlatePanel> panels;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Camera camera = views[i].camera;
    Illustration ill =
        illustrate(std::move(views[i].gbuffers), seg, camera, view_style(style, camera, px_scale));
    PlatePanel panel{std::move(ill.drawing), labels[i]};
    for (std::size_t k = 0; k < panel.labels.size(); ++k)
      panel.labels[k].anchor_mm = panel.drawing.page_from_image.apply(out.anchors[i][k].image_px);
    panels.push_back(std::move(panel));
  }
  out.plate = make_plate(panels, scale, plate_params, measure);
  return out;
}

}  // namespace siv
