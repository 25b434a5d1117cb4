// place_drawing: one affine map for every point, one scale for every size.
#include "drawing/compose.h"

#include <cmath>

#include "core/error.h"

namespace siv {

void place_drawing(Drawing& sheet, const Drawing& cell, const Affine2& placement, const std::string& prefix) {
  const double det = placement.determinant();
  const double sx = std::hypot(placement.xx, placement.yx), sy = std::hypot(placement.xy, placement.yy);
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det) || std::abs(sx - sy) > 1e-9 * std::max(sx, sy) ||
      std::abs(placement.xx * placement.xy + placement.yx * placement.yy) > 1e-9 * sx * sy)
    throw Error("place_drawing: the placement " + to_string(placement) + " is not a uniform scale");
  const Affine2 t = placement * cell.page_from_image;  // sheet image px from cell image px
  // Sizes are in pt on the page: the cell's page shrinks by sx into sheet image px, which the sheet's page maps
  // by its own scale.
  const double sheet_mm_per_px = std::hypot(sheet.page_from_image.xx, sheet.page_from_image.yx);
  const double size_scale = sx * sheet_mm_per_px;
  for (const Layer& layer : cell.layers) {
    Layer out;
    out.name = prefix + layer.name;
    if (layer.raster) {
      Raster r = *layer.raster;
      r.image_from_raster = t * r.image_from_raster;
      if (r.clip)
        for (ClipSubpath& s : r.clip->subpaths)
          for (Eigen::Vector2d& p : s.points) p = t.apply(p);
      out.raster = std::move(r);
    }
    for (Stroke s : layer.strokes) {
      for (StrokeNode& n : s.nodes) n.p = t.apply(n.p), n.width_pt *= size_scale;
      for (Eigen::Vector2d& c : s.controls) c = t.apply(c);
      out.strokes.push_back(std::move(s));
    }
    for (Dot d : layer.dots) {
      d.centre = t.apply(d.centre);
      d.radius_pt *= size_scale;
      out.dots.push_back(d);
    }
    for (Text x : layer.texts) {
      x.origin = t.apply(x.origin);
      x.size_pt *= size_scale;
      out.texts.push_back(std::move(x));
    }
    sheet.layers.push_back(std::move(out));
  }
}

}  // namespace siv
