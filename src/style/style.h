// A style file (JSON): how an illustration looks. Page and raster settings, the G-buffer, lighting, the
// parameters that are global by nature (the thesis's grey fields, e.g. the shade maximum), and for each
// interest label the techniques it gets with their own parameters (its pink fields). Read strictly: unknown
// keys, wrong types, NaN and out-of-range values are InputErrors naming the file and the key path.
// Later technique issues add their own sections beside "shading".
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drawing/drawing.h"
#include "gbuffer/gradient.h"
#include "gbuffer/raycast.h"
#include "light/light_map.h"
#include "npr/copperplate.h"
#include "npr/hatching.h"
#include "npr/outline.h"
#include "npr/shading.h"
#include "npr/stipple.h"

namespace siv {

struct PageStyle {
  double width_mm = 120, height_mm = 120;  // the page; each in (0, 2000]
  double margin_mm = 5;                    // blank border on every side; >= 0, leaves a positive drawing area
  double raster_dpi = 300;                 // PNG output resolution, pixels per inch; 10..4800
  bool fit = false;  // after drawing, the page becomes the ink plus the margin (drawing_bounds.h)
  friend bool operator==(const PageStyle&, const PageStyle&) = default;
};

struct GBufferStyle {
  int size_px = 1024;  // the G-buffer's longer side, px, 16..16384; the other side follows the drawing area's aspect
  SurfaceMode surface = SurfaceMode::Isosurface;
  double mask_sigma_voxels = 0.6;  // RaycastParams::mask_sigma_voxels
  double normal_sigma_voxels = 1.2;  // RaycastParams::normal_sigma_voxels
  double step_voxels = 0.5;        // RaycastParams::step_voxels
  GradientMethod gradient = GradientMethod::Regression;
  NormalSource normals = NormalSource::Mask;
  bool shape_slices = false;  // "slice_interpolation": "shape" (RaycastParams::shape_slices) or "linear"
  double fill_holes_mm = 0;   // holes in the figure less than this across (page mm) take the surface around
                              // them (gbuffer/fill_holes.h); 0..20, 0 = off
  friend bool operator==(const GBufferStyle&, const GBufferStyle&) = default;
};

// The techniques of one interest label. In the file a technique is an object of its parameters, or false
// (off). A label entry overrides "default" technique by technique; "draw": false leaves the label out.
// A "labels.N" entry can also leave a technique out, to inherit the default's: inherits_shading says so
// (and shading is then nullopt). label_style() returns merged styles, whose inherits_* are always false.
// "draw" is not inherited: it belongs to the entry it is written in (absent = true).
struct LabelStyle {
  std::string name;  // for layer names ("skull/shading"); empty = "label N"; always empty in "labels.default"
  bool draw = true;
  std::optional<ShadingLabelParams> shading;
  bool inherits_shading = false;  // "labels.N" only: "shading" was absent, take the default's
  std::optional<OutlineLabelParams> outline;
  bool inherits_outline = false;  // "labels.N" only: "outline" was absent, take the default's
  std::optional<CopperplateParams> copperplate;  // its seed is not read from the file: illustrate() sets Style::seed
  bool inherits_copperplate = false;
  std::optional<HatchingParams> hatching;  // its seed is not read from the file: illustrate() sets Style::seed
  bool inherits_hatching = false;
  std::optional<StippleParams> stipple;    // likewise
  bool inherits_stipple = false;
  // Meaningful on label_style()'s result.
  bool is_drawn() const {
    return draw && (shading.has_value() || outline.has_value() || copperplate.has_value() || hatching.has_value() ||
                    stipple.has_value());
  }
  friend bool operator==(const LabelStyle&, const LabelStyle&) = default;
};

struct Style {
  PageStyle page;
  Polarity background = Polarity::BlackOnWhite;  // "white" (black ink on white paper) or "black" (white on black)
  std::uint64_t seed = 1;  // every seeded technique's noise (waviness, hatching, stippling); 0..2^53 - 1
  GBufferStyle gbuffer;
  LightParams light = illustrators_light();  // its blur_sigma_px and ao_radius_px are not read from the file:
                                             // see light_blur_sigma_mm and light_ao_radius_mm
  double light_blur_sigma_mm = 0.2;  // light-map blur on the page, mm (resolution independent); 0..20
  double light_ao_radius_mm = 5;     // ambient occlusion's radius on the page, mm ("light.ao_radius_mm"); 0..20
  ShadingGlobalParams shading;
  OutlineGlobalParams outline;
  std::optional<LabelStyle> default_label;  // "labels.default": for every label not listed
  std::map<int, LabelStyle> labels;         // "labels.N", N in 1..255

  // The label's effective style: its entry merged over the default, or the default, or not drawn
  // (draw false, no technique). Labels outside 1..255 are never drawn.
  LabelStyle label_style(int label) const;
  // The labels 1..label_count that have at least one technique.
  std::vector<int> drawn_labels(int label_count) const;
  friend bool operator==(const Style&, const Style&) = default;
};

// JSON: {"format": "siv-style", "version": 1, "page": {...}, "background": "white", "gbuffer": {...},
// "light": {..., "blur_sigma_mm": s}, "shading": {"shade_maximum": m},
// "labels": {"default": {"shading": {"threshold": t}}, "1": {"name": "skull", "draw": true, "shading": false}}}.
// Every key is optional except "format"; missing keys take the defaults above. Errors name `file` and the
// key path ("labels.3.shading.threshold").
Style parse_style(const nlohmann::json& json, const std::filesystem::path& file = {});
Style read_style(const std::filesystem::path& path);  // IoError if unreadable, InputError for bad JSON
nlohmann::json style_to_json(const Style& style);    // every key written; parse_style(style_to_json(s)) == s

// A style named on the command line: an existing file path, or a preset's bare name ("copperplate") looked
// up as NAME.json in each of `preset_dirs` in turn. Throws InputError (field "style") naming the presets
// found when neither exists.
std::filesystem::path resolve_style_path(std::string_view name_or_path, const std::vector<std::filesystem::path>& preset_dirs);
std::vector<std::string> preset_names(const std::vector<std::filesystem::path>& preset_dirs);  // sorted
// Where presets are looked up, in order: $SIV_PRESETS, share/siv/presets beside the installed program
// (../share/siv/presets from the executable's folder), and the source tree's share/presets.
std::vector<std::filesystem::path> preset_search_dirs();

}  // namespace siv
