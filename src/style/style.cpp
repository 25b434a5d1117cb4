// Style files (JSON): strict reading (every error names the file and the key path, unknown keys refused),
// writing every key, merging a label's entry over "labels.default", and finding presets by name.
#include "style/style.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

#include "core/checks.h"
#include "core/error.h"
#include "io/json_reader.h"
#include "io/file_io.h"

namespace siv {
namespace {

using json = nlohmann::json;

constexpr const char* kFormat = "siv-style";
constexpr int kVersion = 1;
constexpr int kMaxLabel = 255;

// ---------------------------------------------------------------------------------------------------------
// Reading helpers: every failure names the file and the key path.

struct Reader : JsonReader {
  static std::string quoted_list(std::initializer_list<const char*> names) {
    std::string list;
    for (const char* n : names) list += (list.empty() ? "\"" : ", \"") + std::string(n) + "\"";
    return list;
  }

  // Sets `field` from obj[key] when the key is present.
  void read_number(const json& obj, const std::string& path, const char* key, double& field) const {
    if (const json* v = optional(obj, key)) field = number(*v, join(path, key));
  }

  // An enum written as one of its names: `from_name` maps a name to the value or nullopt.
  template <typename E, typename FromName>
  E name(const json& v, const std::string& path, FromName from_name,
         std::initializer_list<const char*> names) const {
    const std::string s = string(v, path);
    if (const std::optional<E> e = from_name(s)) return *e;
    fail(path, "must be one of " + quoted_list(names) + ", found \"" + s + "\"");
  }
};

// A number as a person writes it (70, 0.25), not std::to_string's 70.000000.
std::string number_text(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

// "labels" keys other than "default": a label number 1..255 in plain decimal (no sign, no leading zeros).
std::optional<int> label_number(const std::string& key) {
  if (key.empty() || key.size() > 3 || key[0] == '0') return std::nullopt;
  int n = 0;
  for (const char c : key) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + (c - '0');
  }
  if (n < 1 || n > kMaxLabel) return std::nullopt;
  return n;
}

// ---------------------------------------------------------------------------------------------------------
// The sections

PageStyle read_page(const Reader& r, const json& v) {
  r.expect_object(v, "page");
  r.only_keys(v, "page", {"width_mm", "height_mm", "margin_mm", "raster_dpi", "fit"});
  PageStyle p;
  r.read_number(v, "page", "width_mm", p.width_mm);
  r.read_number(v, "page", "height_mm", p.height_mm);
  r.read_number(v, "page", "margin_mm", p.margin_mm);
  r.read_number(v, "page", "raster_dpi", p.raster_dpi);
  require_above(p.width_mm, 0, 2000, r.file, "page.width_mm");
  require_above(p.height_mm, 0, 2000, r.file, "page.height_mm");
  require_in(p.margin_mm, 0, 1000, r.file, "page.margin_mm");
  if (2 * p.margin_mm >= std::min(p.width_mm, p.height_mm))
    r.fail("page.margin_mm", "a margin of " + number_text(p.margin_mm) + " mm leaves no drawing area on a " +
                                 number_text(p.width_mm) + " x " + number_text(p.height_mm) +
                                 " mm page (twice the margin must be less than the width and the height)");
  require_in(p.raster_dpi, 10, 4800, r.file, "page.raster_dpi");
  if (const json* f = Reader::optional(v, "fit")) p.fit = r.boolean(*f, "page.fit");
  return p;
}

GBufferStyle read_gbuffer(const Reader& r, const json& v) {
  r.expect_object(v, "gbuffer");
  r.only_keys(v, "gbuffer",
              {"size_px", "surface", "mask_sigma_voxels", "normal_sigma_voxels", "step_voxels", "gradient", "normals",
               "slice_interpolation", "fill_holes_mm"});
  GBufferStyle g;
  r.read_number(v, "gbuffer", "fill_holes_mm", g.fill_holes_mm);
  require_in(g.fill_holes_mm, 0, 20, r.file, "gbuffer.fill_holes_mm");
  if (const json* s = Reader::optional(v, "size_px"))
    g.size_px = static_cast<int>(r.integer(*s, "gbuffer.size_px", 16, 16384));
  if (const json* s = Reader::optional(v, "surface"))
    g.surface = r.name<SurfaceMode>(*s, "gbuffer.surface", surface_mode_from_name, {"isosurface", "subvoxel", "nearest"});
  r.read_number(v, "gbuffer", "mask_sigma_voxels", g.mask_sigma_voxels);
  r.read_number(v, "gbuffer", "normal_sigma_voxels", g.normal_sigma_voxels);
  r.read_number(v, "gbuffer", "step_voxels", g.step_voxels);
  if (const json* s = Reader::optional(v, "gradient"))
    g.gradient = r.name<GradientMethod>(*s, "gbuffer.gradient", gradient_method_from_name,
                                        {"regression", "central_difference"});
  if (const json* s = Reader::optional(v, "normals"))
    g.normals = r.name<NormalSource>(*s, "gbuffer.normals", normal_source_from_name, {"mask", "volume"});
  if (const json* s = Reader::optional(v, "slice_interpolation"))
    g.shape_slices = r.name<bool>(*s, "gbuffer.slice_interpolation", [](std::string_view n) -> std::optional<bool> {
      if (n == "shape") return true;
      if (n == "linear") return false;
      return std::nullopt;
    }, {"shape", "linear"});
  // The ranges are the ray caster's own.
  RaycastParams check;
  check.mask_sigma_voxels = g.mask_sigma_voxels;
  check.normal_sigma_voxels = g.normal_sigma_voxels;
  check.step_voxels = g.step_voxels;
  check_raycast_params(check, r.file, "gbuffer");
  return g;
}

void read_light(const Reader& r, const json& v, Style& s) {
  r.expect_object(v, "light");
  r.only_keys(v, "light",
              {"theta_deg", "phi_deg", "ambient", "diffuse", "specular", "specular_exponent", "value_weight",
               "blur_sigma_mm", "wrap", "fill", "fill_theta_deg", "fill_phi_offset_deg", "blur_stops_at_edges",
               "ao_strength", "ao_radius_mm"});
  LightParams& l = s.light;
  const std::pair<const char*, double*> fields[] = {
      {"theta_deg", &l.theta_deg},       {"phi_deg", &l.phi_deg},
      {"ambient", &l.ambient},           {"diffuse", &l.diffuse},
      {"specular", &l.specular},         {"specular_exponent", &l.specular_exponent},
      {"value_weight", &l.value_weight}, {"blur_sigma_mm", &s.light_blur_sigma_mm},
      {"wrap", &l.wrap},                 {"fill", &l.fill},
      {"fill_theta_deg", &l.fill_theta_deg}, {"fill_phi_offset_deg", &l.fill_phi_offset_deg},
      {"ao_strength", &l.ao_strength},   {"ao_radius_mm", &s.light_ao_radius_mm}};
  for (const auto& [key, field] : fields) r.read_number(v, "light", key, *field);
  if (const json* b = Reader::optional(v, "blur_stops_at_edges"))
    l.blur_stops_at_edges = r.boolean(*b, "light.blur_stops_at_edges");
  check_light_params(l, r.file, "light");
  require_in(s.light_blur_sigma_mm, 0, 20, r.file, "light.blur_sigma_mm");
  require_in(s.light_ao_radius_mm, 0, 20, r.file, "light.ao_radius_mm");
}

// A technique's value: an object of its parameters (true), or false (off, returns false); anything else fails.
bool is_technique_object(const Reader& r, const json& v, const std::string& path) {
  if (v.is_boolean()) {
    if (!v.get<bool>()) return false;
    r.fail(path, "must be an object of parameters or false, found true (write {} for the default parameters)");
  }
  if (!v.is_object()) r.fail(path, std::string("must be an object of parameters or false, found ") + Reader::type_name(v));
  return true;
}

// A technique's "tone_curve" (issue 19): an object {"white", "black", "gamma", "ink_max"}, or false (none).
std::optional<ToneCurve> read_tone_curve(const Reader& r, const json& v, const std::string& path) {
  if (v.is_boolean() && !v.get<bool>()) return std::nullopt;
  if (!v.is_object()) r.fail(path, std::string("must be an object {white, black, gamma, ink_max} or false, found ") + Reader::type_name(v));
  r.only_keys(v, path, {"white", "black", "gamma", "ink_max"});
  ToneCurve c;
  r.read_number(v, path, "white", c.white);
  r.read_number(v, path, "black", c.black);
  r.read_number(v, path, "gamma", c.gamma);
  r.read_number(v, path, "ink_max", c.ink_max);
  check_tone_curve(c, r.file, path);
  return c;
}

json tone_curve_json(const std::optional<ToneCurve>& c) {
  if (!c) return false;
  return {{"white", c->white}, {"black", c->black}, {"gamma", c->gamma}, {"ink_max", c->ink_max}};
}

std::optional<ShadingLabelParams> read_shading_technique(const Reader& r, const json& v,
                                                         const std::string& path) {
  if (!is_technique_object(r, v, path)) return std::nullopt;
  r.only_keys(v, path, {"threshold"});
  ShadingLabelParams p;
  r.read_number(v, path, "threshold", p.threshold);
  check_shading_params(p, r.file, path);
  return p;
}

std::optional<HatchingParams> read_hatching_technique(const Reader& r, const json& v, const std::string& path) {
  if (!is_technique_object(r, v, path)) return std::nullopt;
  r.only_keys(v, path, {"spacing_mm", "jitter", "tone_high", "tone_low", "length_mm", "width_pt", "shade", "orientation",
                        "angle_a_deg", "angle_b_deg", "foreshorten", "foreshorten_min", "taper", "taper_end_width",
                        "cross_below", "tone_curve"});
  HatchingParams p;
  for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"spacing_mm", &p.spacing_mm}, {"jitter", &p.jitter}, {"tone_high", &p.tone_high}, {"tone_low", &p.tone_low},
           {"length_mm", &p.length_mm}, {"width_pt", &p.width_pt}, {"shade", &p.shade}, {"angle_a_deg", &p.angle_a_deg},
           {"angle_b_deg", &p.angle_b_deg}, {"foreshorten_min", &p.foreshorten_min}, {"taper", &p.taper},
           {"taper_end_width", &p.taper_end_width}, {"cross_below", &p.cross_below}})
    r.read_number(v, path, key, *field);
  if (const json* o = Reader::optional(v, "orientation"))
    p.orientation = r.name<HatchOrientation>(*o, path + ".orientation",
                                             [](std::string_view n) -> std::optional<HatchOrientation> {
                                               if (n == "static") return HatchOrientation::Static;
                                               if (n == "normal") return HatchOrientation::Normal;
                                               if (n == "curvature") return HatchOrientation::Curvature;
                                               return std::nullopt;
                                             },
                                             {"static", "normal", "curvature"});
  if (const json* b = Reader::optional(v, "foreshorten")) p.foreshorten = r.boolean(*b, path + ".foreshorten");
  if (const json* c = Reader::optional(v, "tone_curve")) p.tone_curve = read_tone_curve(r, *c, path + ".tone_curve");
  check_hatching_params(p, r.file, path);
  return p;
}

std::optional<StippleParams> read_stipple_technique(const Reader& r, const json& v, const std::string& path) {
  if (!is_technique_object(r, v, path)) return std::nullopt;
  r.only_keys(v, path, {"spacing_mm", "tone_high", "tone_low", "radius_pt", "radius_from_tone", "radius_min_pt",
                        "radius_max_pt", "shade", "relaxation_iterations", "tone_curve"});
  StippleParams p;
  for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"spacing_mm", &p.spacing_mm}, {"tone_high", &p.tone_high}, {"tone_low", &p.tone_low}, {"radius_pt", &p.radius_pt},
           {"radius_min_pt", &p.radius_min_pt}, {"radius_max_pt", &p.radius_max_pt}, {"shade", &p.shade}})
    r.read_number(v, path, key, *field);
  if (const json* b = Reader::optional(v, "radius_from_tone")) p.radius_from_tone = r.boolean(*b, path + ".radius_from_tone");
  if (const json* i = Reader::optional(v, "relaxation_iterations"))
    p.relaxation_iterations = static_cast<int>(r.integer(*i, path + ".relaxation_iterations", 0, 100));
  if (const json* c = Reader::optional(v, "tone_curve")) p.tone_curve = read_tone_curve(r, *c, path + ".tone_curve");
  check_stipple_params(p, r.file, path);
  return p;
}

const char* orientation_name(HatchOrientation o) {
  switch (o) {
    case HatchOrientation::Static: return "static";
    case HatchOrientation::Normal: return "normal";
    case HatchOrientation::Curvature: return "curvature";
  }
  return "static";
}

json hatching_json(const HatchingParams& p) {
  return {{"spacing_mm", p.spacing_mm},   {"jitter", p.jitter},
          {"tone_high", p.tone_high},     {"tone_low", p.tone_low},
          {"length_mm", p.length_mm},     {"width_pt", p.width_pt},
          {"shade", p.shade},             {"orientation", orientation_name(p.orientation)},
          {"angle_a_deg", p.angle_a_deg}, {"angle_b_deg", p.angle_b_deg},
          {"foreshorten", p.foreshorten}, {"foreshorten_min", p.foreshorten_min},
          {"taper", p.taper},             {"taper_end_width", p.taper_end_width},
          {"cross_below", p.cross_below},   {"tone_curve", tone_curve_json(p.tone_curve)}};
}

json plane_family_json(const PlaneFamily& f) {
  const char* axis = f.axis == PlaneAxis::X ? "x" : f.axis == PlaneAxis::Y ? "y" : f.axis == PlaneAxis::Z ? "z" : "view";
  return {{"axis", axis},
          {"tilt_deg", f.tilt_deg},
          {"azimuth_deg", f.azimuth_deg},
          {"rotation_wxyz", {f.rotation.w(), f.rotation.x(), f.rotation.y(), f.rotation.z()}}};
}

json stipple_json(const StippleParams& p) {
  return {{"spacing_mm", p.spacing_mm},         {"tone_high", p.tone_high},         {"tone_low", p.tone_low},
          {"radius_pt", p.radius_pt},           {"radius_from_tone", p.radius_from_tone},
          {"radius_min_pt", p.radius_min_pt},   {"radius_max_pt", p.radius_max_pt}, {"shade", p.shade},
          {"relaxation_iterations", p.relaxation_iterations}, {"tone_curve", tone_curve_json(p.tone_curve)}};
}

// A line style (outlines, and the copper-plate lines' "line"), missing keys taking `p`'s values.
std::optional<OutlineLabelParams> read_outline_technique(const Reader& r, const json& v, const std::string& path,
                                                         OutlineLabelParams p = {}) {
  if (!is_technique_object(r, v, path)) return std::nullopt;
  r.only_keys(v, path, {"width_pt", "width_from_light", "width_from_depth", "width_min_pt", "width_max_pt", "shade",
                        "shade_from_light", "shade_min", "shade_max", "wave_amplitude_mm", "wave_length_mm",
                        "weight_by_role", "silhouette_width_pt", "contour_width_pt", "crease_width_pt", "light_swell",
                        "taper_mm", "taper_end", "cut", "cut_width_pt", "cut_shade", "cut_hatch_spacing_mm"});
  r.read_number(v, path, "silhouette_width_pt", p.silhouette_width_pt);
  if (const json* c = Reader::optional(v, "cut"))
    p.cut = r.name<CutStyle>(*c, path + ".cut",
                             [](std::string_view n) -> std::optional<CutStyle> {
                               if (n == "none") return CutStyle::None;
                               if (n == "line") return CutStyle::Line;
                               if (n == "hatch") return CutStyle::Hatch;
                               return std::nullopt;
                             },
                             {"none", "line", "hatch"});
  r.read_number(v, path, "cut_width_pt", p.cut_width_pt);
  r.read_number(v, path, "cut_shade", p.cut_shade);
  r.read_number(v, path, "cut_hatch_spacing_mm", p.cut_hatch_spacing_mm);
  r.read_number(v, path, "contour_width_pt", p.contour_width_pt);
  r.read_number(v, path, "crease_width_pt", p.crease_width_pt);
  r.read_number(v, path, "light_swell", p.light_swell);
  r.read_number(v, path, "taper_mm", p.taper_mm);
  r.read_number(v, path, "taper_end", p.taper_end);
  if (const json* b = Reader::optional(v, "weight_by_role")) p.weight_by_role = r.boolean(*b, path + ".weight_by_role");
  r.read_number(v, path, "width_pt", p.width_pt);
  r.read_number(v, path, "width_min_pt", p.width_min_pt);
  r.read_number(v, path, "width_max_pt", p.width_max_pt);
  r.read_number(v, path, "shade", p.shade);
  r.read_number(v, path, "shade_min", p.shade_min);
  r.read_number(v, path, "shade_max", p.shade_max);
  r.read_number(v, path, "wave_amplitude_mm", p.wave_amplitude_mm);
  r.read_number(v, path, "wave_length_mm", p.wave_length_mm);
  if (const json* b = Reader::optional(v, "width_from_light")) p.width_from_light = r.boolean(*b, path + ".width_from_light");
  if (const json* b = Reader::optional(v, "width_from_depth")) p.width_from_depth = r.boolean(*b, path + ".width_from_depth");
  if (const json* b = Reader::optional(v, "shade_from_light")) p.shade_from_light = r.boolean(*b, path + ".shade_from_light");
  check_outline_params(p, r.file, path);
  return p;
}

PlaneFamily read_plane_family(const Reader& r, const json& v, const std::string& path) {
  r.expect_object(v, path);
  r.only_keys(v, path, {"axis", "tilt_deg", "azimuth_deg", "rotation_wxyz"});
  PlaneFamily f;
  if (const json* a = Reader::optional(v, "axis"))
    f.axis = r.name<PlaneAxis>(*a, path + ".axis",
                               [](std::string_view n) -> std::optional<PlaneAxis> {
                                 if (n == "x") return PlaneAxis::X;
                                 if (n == "y") return PlaneAxis::Y;
                                 if (n == "z") return PlaneAxis::Z;
                                 if (n == "view") return PlaneAxis::View;
                                 return std::nullopt;
                               },
                               {"x", "y", "z", "view"});
  r.read_number(v, path, "tilt_deg", f.tilt_deg);
  r.read_number(v, path, "azimuth_deg", f.azimuth_deg);
  if (const json* q = Reader::optional(v, "rotation_wxyz")) {
    const auto wxyz = r.numbers<4>(*q, path + ".rotation_wxyz");
    f.rotation = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    if (std::abs(f.rotation.norm() - 1) > 1e-6)
      r.fail(path + ".rotation_wxyz", "must be a unit quaternion (w, x, y, z), its length is " + std::to_string(f.rotation.norm()));
  }
  return f;
}

std::optional<CopperplateParams> read_copperplate_technique(const Reader& r, const json& v, const std::string& path) {
  if (!is_technique_object(r, v, path)) return std::nullopt;
  r.only_keys(v, path, {"family", "spacing_mode", "spacing_mm", "phase", "depth_jump_px", "highlight_cutoff",
                        "depth_cutoff", "depth_fade", "half_level_below", "tone_blur_mm", "cross_below", "min_gap_mm",
                        "cross_family", "cross_turn_deg", "fit_bezier", "fit_tolerance_px", "min_length_px", "line",
                        "tone_curve"});
  CopperplateParams p;
  if (const json* f = Reader::optional(v, "family")) p.family = read_plane_family(r, *f, path + ".family");
  if (const json* m = Reader::optional(v, "spacing_mode"))
    p.spacing_mode = r.name<SpacingMode>(*m, path + ".spacing_mode",
                                         [](std::string_view n) -> std::optional<SpacingMode> {
                                           if (n == "world") return SpacingMode::World;
                                           if (n == "page") return SpacingMode::Page;
                                           return std::nullopt;
                                         },
                                         {"world", "page"});
  for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"spacing_mm", &p.spacing_mm}, {"phase", &p.phase}, {"depth_jump_px", &p.depth_jump_px},
           {"highlight_cutoff", &p.highlight_cutoff}, {"depth_cutoff", &p.depth_cutoff}, {"depth_fade", &p.depth_fade},
           {"half_level_below", &p.half_level_below}, {"tone_blur_mm", &p.tone_blur_mm}, {"cross_below", &p.cross_below},
           {"min_gap_mm", &p.min_gap_mm}, {"cross_turn_deg", &p.cross_turn_deg}, {"fit_tolerance_px", &p.fit_tolerance_px},
           {"min_length_px", &p.min_length_px}})
    r.read_number(v, path, key, *field);
  if (const json* f = Reader::optional(v, "cross_family"); f && !f->is_null())
    p.cross_family = read_plane_family(r, *f, path + ".cross_family");
  if (const json* b = Reader::optional(v, "fit_bezier")) p.fit_bezier = r.boolean(*b, path + ".fit_bezier");
  if (const json* c = Reader::optional(v, "tone_curve")) p.tone_curve = read_tone_curve(r, *c, path + ".tone_curve");
  if (const json* l = Reader::optional(v, "line")) {
    if (!l->is_object()) r.fail(path + ".line", std::string("must be an object of line parameters, found ") + Reader::type_name(*l));
    p.line = *read_outline_technique(r, *l, path + ".line", p.line);
  }
  check_copperplate_params(p, r.file, path);
  return p;
}

// One of a pair of keys (a G-buffer px form and a page mm form): at most one may be given.
void read_px_or_mm(const Reader& r, const json& v, const std::string& path, const char* px_key, double& px_field,
                   const char* mm_key, std::optional<double>& mm_field) {
  if (Reader::optional(v, px_key) && Reader::optional(v, mm_key))
    throw InputError(r.file, path + "." + mm_key, std::string("give ") + px_key + " or " + mm_key + ", not both");
  r.read_number(v, path, px_key, px_field);
  if (const json* m = Reader::optional(v, mm_key)) mm_field = r.number(*m, path + "." + mm_key);
}

// An edge detector's block; `normal` blocks may give their thresholds per page mm (high_per_mm, low_per_mm).
CannyParams read_canny(const Reader& r, const json& v, const std::string& path, CannyParams p, bool normal,
                       OutlineGlobalParams::PageUnits& u) {
  r.expect_object(v, path);
  if (normal)
    r.only_keys(v, path, {"sigma_px", "sigma_mm", "high", "low", "high_per_mm", "low_per_mm", "min_length_px",
                          "min_length_mm", "junction_gap_px", "junction_gap_mm"});
  else
    r.only_keys(v, path, {"sigma_px", "sigma_mm", "high", "low", "min_length_px", "min_length_mm", "junction_gap_px",
                          "junction_gap_mm"});
  read_px_or_mm(r, v, path, "sigma_px", p.sigma_px, "sigma_mm", normal ? u.normal_sigma_mm : u.depth_sigma_mm);
  read_px_or_mm(r, v, path, "min_length_px", p.min_length_px, "min_length_mm",
                normal ? u.normal_min_length_mm : u.depth_min_length_mm);
  read_px_or_mm(r, v, path, "junction_gap_px", p.junction_gap_px, "junction_gap_mm",
                normal ? u.normal_junction_gap_mm : u.depth_junction_gap_mm);
  if (normal) {
    read_px_or_mm(r, v, path, "high", p.high, "high_per_mm", u.normal_high_per_mm);
    read_px_or_mm(r, v, path, "low", p.low, "low_per_mm", u.normal_low_per_mm);
  } else {
    r.read_number(v, path, "high", p.high);
    r.read_number(v, path, "low", p.low);
  }
  return p;
}

OutlineGlobalParams read_outline_global(const Reader& r, const json& v) {
  r.expect_object(v, "outline");
  r.only_keys(v, "outline", {"silhouettes", "depth_edges", "normal_edges", "depth", "normal", "depth_jump_percent", "hausdorff_px",
                             "hausdorff_mm", "dominance", "fit_tolerance_px", "fit_tolerance_mm", "corner_angle_deg",
                             "fit_iterations", "min_length_px", "min_length_mm",
                             "ghost_mm", "join_gap_mm", "min_piece_mm", "min_loop_mm", "smooth_mm", "smooth_tolerance_mm"});
  OutlineGlobalParams p;
  if (const json* b = Reader::optional(v, "silhouettes")) p.silhouettes = r.boolean(*b, "outline.silhouettes");
  if (const json* b = Reader::optional(v, "depth_edges")) p.depth_edges = r.boolean(*b, "outline.depth_edges");
  if (const json* b = Reader::optional(v, "normal_edges")) p.normal_edges = r.boolean(*b, "outline.normal_edges");
  if (const json* c = Reader::optional(v, "depth")) p.depth = read_canny(r, *c, "outline.depth", p.depth, false, p.page);
  if (const json* c = Reader::optional(v, "normal")) p.normal = read_canny(r, *c, "outline.normal", p.normal, true, p.page);
  r.read_number(v, "outline", "depth_jump_percent", p.depth_jump_percent);
  read_px_or_mm(r, v, "outline", "hausdorff_px", p.hausdorff_px, "hausdorff_mm", p.page.hausdorff_mm);
  if (const json* d = Reader::optional(v, "dominance"))
    p.dominance = r.name<EdgeDominance>(*d, "outline.dominance",
                                        [](std::string_view n) -> std::optional<EdgeDominance> {
                                          if (n == "depth") return EdgeDominance::Depth;
                                          if (n == "normal") return EdgeDominance::Normal;
                                          return std::nullopt;
                                        },
                                        {"depth", "normal"});
  read_px_or_mm(r, v, "outline", "fit_tolerance_px", p.fit.tolerance_px, "fit_tolerance_mm", p.page.fit_tolerance_mm);
  r.read_number(v, "outline", "corner_angle_deg", p.fit.corner_angle_deg);
  if (const json* i = Reader::optional(v, "fit_iterations"))
    p.fit.max_iterations = static_cast<int>(r.integer(*i, "outline.fit_iterations", 0, 100));
  read_px_or_mm(r, v, "outline", "min_length_px", p.min_length_px, "min_length_mm", p.page.min_length_mm);
  for (const auto& [key, field] : {std::pair{"ghost_mm", &p.ghost_mm}, {"join_gap_mm", &p.join_gap_mm},
                                   {"min_piece_mm", &p.min_piece_mm}, {"min_loop_mm", &p.min_loop_mm},
                                   {"smooth_mm", &p.smooth_mm}, {"smooth_tolerance_mm", &p.smooth_tolerance_mm}})
    r.read_number(v, "outline", key, *field);
  check_outline_params(p, r.file, "outline");
  return p;
}

// A px field, or its page mm form where the style gave that.
void put_px_or_mm(json& j, const char* px_key, double px, const char* mm_key, const std::optional<double>& mm) {
  if (mm)
    j[mm_key] = *mm;
  else
    j[px_key] = px;
}

json canny_json(const CannyParams& c, bool normal, const OutlineGlobalParams::PageUnits& u) {
  json j = json::object();
  put_px_or_mm(j, "sigma_px", c.sigma_px, "sigma_mm", normal ? u.normal_sigma_mm : u.depth_sigma_mm);
  put_px_or_mm(j, "high", c.high, "high_per_mm", normal ? u.normal_high_per_mm : std::nullopt);
  put_px_or_mm(j, "low", c.low, "low_per_mm", normal ? u.normal_low_per_mm : std::nullopt);
  put_px_or_mm(j, "min_length_px", c.min_length_px, "min_length_mm", normal ? u.normal_min_length_mm : u.depth_min_length_mm);
  put_px_or_mm(j, "junction_gap_px", c.junction_gap_px, "junction_gap_mm",
               normal ? u.normal_junction_gap_mm : u.depth_junction_gap_mm);
  return j;
}

json outline_label_json(const OutlineLabelParams& p) {
  return {{"width_pt", p.width_pt},         {"width_from_light", p.width_from_light}, {"width_from_depth", p.width_from_depth},
          {"width_min_pt", p.width_min_pt}, {"width_max_pt", p.width_max_pt},         {"shade", p.shade},
          {"shade_from_light", p.shade_from_light}, {"shade_min", p.shade_min},       {"shade_max", p.shade_max},
          {"wave_amplitude_mm", p.wave_amplitude_mm}, {"wave_length_mm", p.wave_length_mm},
          {"weight_by_role", p.weight_by_role}, {"silhouette_width_pt", p.silhouette_width_pt},
          {"contour_width_pt", p.contour_width_pt}, {"crease_width_pt", p.crease_width_pt},
          {"light_swell", p.light_swell}, {"taper_mm", p.taper_mm}, {"taper_end", p.taper_end},
          {"cut", p.cut == CutStyle::None ? "none" : p.cut == CutStyle::Line ? "line" : "hatch"},
          {"cut_width_pt", p.cut_width_pt}, {"cut_shade", p.cut_shade}, {"cut_hatch_spacing_mm", p.cut_hatch_spacing_mm}};
}

json copperplate_json(const CopperplateParams& p) {
  return {{"family", plane_family_json(p.family)},
          {"spacing_mode", p.spacing_mode == SpacingMode::World ? "world" : "page"},
          {"spacing_mm", p.spacing_mm},
          {"phase", p.phase},
          {"depth_jump_px", p.depth_jump_px},
          {"highlight_cutoff", p.highlight_cutoff},
          {"depth_cutoff", p.depth_cutoff},
          {"depth_fade", p.depth_fade},
          {"half_level_below", p.half_level_below},
          {"tone_blur_mm", p.tone_blur_mm},
          {"cross_below", p.cross_below},
          {"min_gap_mm", p.min_gap_mm},
          {"cross_family", p.cross_family ? plane_family_json(*p.cross_family) : json(nullptr)},
          {"cross_turn_deg", p.cross_turn_deg},
          {"fit_bezier", p.fit_bezier},
          {"fit_tolerance_px", p.fit_tolerance_px},
          {"min_length_px", p.min_length_px},
          {"line", outline_label_json(p.line)},
          {"tone_curve", tone_curve_json(p.tone_curve)}};
}

std::string read_label_name(const Reader& r, const json& v, const std::string& path) {
  const std::string name = r.string(v, path);
  if (name.empty()) r.fail(path, "a label name must not be empty (leave the key out for \"label N\")");
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      r.fail(path, "the label name \"" + name + "\" holds a control character (line break, tab, ...)");
  return name;
}

// One entry of "labels". In "labels.default" a missing technique is off; in "labels.N" it is inherited.
LabelStyle read_label(const Reader& r, const json& v, const std::string& path, bool is_default) {
  r.expect_object(v, path);
  if (is_default)
    r.only_keys(v, path, {"draw", "shading", "outline", "copperplate", "hatching", "stipple"});
  else
    r.only_keys(v, path, {"name", "draw", "shading", "outline", "copperplate", "hatching", "stipple"});
  LabelStyle l;
  if (const json* n = Reader::optional(v, "name")) l.name = read_label_name(r, *n, path + ".name");
  if (const json* d = Reader::optional(v, "draw")) l.draw = r.boolean(*d, path + ".draw");
  if (const json* t = Reader::optional(v, "shading"))
    l.shading = read_shading_technique(r, *t, path + ".shading");
  else
    l.inherits_shading = !is_default;
  if (const json* t = Reader::optional(v, "outline"))
    l.outline = read_outline_technique(r, *t, path + ".outline");
  else
    l.inherits_outline = !is_default;
  if (const json* t = Reader::optional(v, "copperplate"))
    l.copperplate = read_copperplate_technique(r, *t, path + ".copperplate");
  else
    l.inherits_copperplate = !is_default;
  if (const json* t = Reader::optional(v, "hatching"))
    l.hatching = read_hatching_technique(r, *t, path + ".hatching");
  else
    l.inherits_hatching = !is_default;
  if (const json* t = Reader::optional(v, "stipple"))
    l.stipple = read_stipple_technique(r, *t, path + ".stipple");
  else
    l.inherits_stipple = !is_default;
  return l;
}

void read_labels(const Reader& r, const json& v, Style& s) {
  r.expect_object(v, "labels");
  for (const auto& item : v.items()) {
    const std::string path = "labels." + item.key();
    if (item.key() == "default") {
      s.default_label = read_label(r, item.value(), path, true);
    } else if (const std::optional<int> n = label_number(item.key())) {
      s.labels[*n] = read_label(r, item.value(), path, false);
    } else {
      r.fail(
          path,
          "not a label: the keys of \"labels\" are \"default\" or a label number 1..255 written in decimal "
          "without sign or leading zeros");
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// Writing

json label_json(const LabelStyle& l, bool is_default) {
  json j = json::object();
  if (!is_default && !l.name.empty()) j["name"] = l.name;
  j["draw"] = l.draw;
  if (is_default || !l.inherits_shading)
    j["shading"] = l.shading ? json{{"threshold", l.shading->threshold}} : json(false);
  if (is_default || !l.inherits_outline) j["outline"] = l.outline ? outline_label_json(*l.outline) : json(false);
  if (is_default || !l.inherits_copperplate)
    j["copperplate"] = l.copperplate ? copperplate_json(*l.copperplate) : json(false);
  if (is_default || !l.inherits_hatching) j["hatching"] = l.hatching ? hatching_json(*l.hatching) : json(false);
  if (is_default || !l.inherits_stipple) j["stipple"] = l.stipple ? stipple_json(*l.stipple) : json(false);
  return j;
}

std::string list_text(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------

LabelStyle Style::label_style(int label) const {
  LabelStyle off;
  off.draw = false;
  if (label < 1 || label > kMaxLabel) return off;
  // The default's technique, or none (a "labels.default" entry never inherits).
  const auto from_default = [&](auto LabelStyle::*technique, bool LabelStyle::*inherits) {
    using T = std::remove_reference_t<decltype(off.*technique)>;
    return default_label && !(*default_label.*inherits) ? *default_label.*technique : T{};
  };
  const auto merge = [&](LabelStyle& s, auto LabelStyle::*technique, bool LabelStyle::*inherits) {
    if (s.*inherits) s.*technique = from_default(technique, inherits);
    s.*inherits = false;
  };
  LabelStyle s;
  if (const auto it = labels.find(label); it != labels.end()) {
    s = it->second;
  } else {
    if (!default_label) return off;
    s.draw = default_label->draw;
    s.inherits_shading = s.inherits_outline = s.inherits_copperplate = s.inherits_hatching = s.inherits_stipple = true;
  }
  merge(s, &LabelStyle::shading, &LabelStyle::inherits_shading);
  merge(s, &LabelStyle::outline, &LabelStyle::inherits_outline);
  merge(s, &LabelStyle::copperplate, &LabelStyle::inherits_copperplate);
  merge(s, &LabelStyle::hatching, &LabelStyle::inherits_hatching);
  merge(s, &LabelStyle::stipple, &LabelStyle::inherits_stipple);
  return s;
}

std::vector<int> Style::drawn_labels(int label_count) const {
  std::vector<int> out;
  for (int label = 1; label <= std::min(label_count, kMaxLabel); ++label)
    if (label_style(label).is_drawn()) out.push_back(label);
  return out;
}

Style parse_style(const nlohmann::json& root, const std::filesystem::path& file) {
  const Reader r{{file}};
  if (!root.is_object())
    r.fail("", std::string("a style must be a JSON object, found ") + Reader::type_name(root));
  r.only_keys(root, "", {"format", "version", "page", "background", "seed", "gbuffer", "light", "shading", "outline", "labels"});

  // Format and version
  const json* format = Reader::optional(root, "format");
  if (!format)
    r.fail("format", "required key is missing (a style file starts with \"format\": \"siv-style\")");
  const std::string format_name = r.string(*format, "format");
  if (format_name != kFormat)
    r.fail("format", "must be \"" + std::string(kFormat) + "\", found \"" + format_name + "\"");
  if (const json* version = Reader::optional(root, "version")) {
    if (!version->is_number_integer())
      r.fail("version", std::string("must be an integer, found ") + Reader::type_name(*version));
    // JSON text gives non-negative integers as unsigned, so compare in the value's own signedness.
    const bool is_newer = version->is_number_unsigned()
                              ? version->get<std::uint64_t>() > static_cast<std::uint64_t>(kVersion)
                              : version->get<long long>() > kVersion;
    const bool is_older = !version->is_number_unsigned() && version->get<long long>() < kVersion;
    if (is_newer || is_older)
      r.fail("version", "SIV reads style version " + std::to_string(kVersion) + ", found " + version->dump() +
                            (is_newer ? " (written by a newer SIV?)" : ""));
  }

  // The sections
  Style s;
  if (const json* v = Reader::optional(root, "page")) s.page = read_page(r, *v);
  if (const json* v = Reader::optional(root, "background"))
    s.background = r.name<Polarity>(*v, "background",
                                    [](std::string_view n) -> std::optional<Polarity> {
                                      if (n == "white") return Polarity::BlackOnWhite;
                                      if (n == "black") return Polarity::WhiteOnBlack;
                                      return std::nullopt;
                                    },
                                    {"white", "black"});
  if (const json* v = Reader::optional(root, "seed"))
    s.seed = static_cast<std::uint64_t>(r.integer(*v, "seed", 0, (std::int64_t{1} << 53) - 1));
  if (const json* v = Reader::optional(root, "gbuffer")) s.gbuffer = read_gbuffer(r, *v);
  if (const json* v = Reader::optional(root, "light")) read_light(r, *v, s);
  if (const json* v = Reader::optional(root, "shading")) {
    r.expect_object(*v, "shading");
    r.only_keys(*v, "shading", {"shade_maximum", "cut_fade_mm"});
    r.read_number(*v, "shading", "shade_maximum", s.shading.shade_maximum);
    r.read_number(*v, "shading", "cut_fade_mm", s.shading.cut_fade_mm);
    check_shading_params(s.shading, file, "shading");
  }
  if (const json* v = Reader::optional(root, "outline")) s.outline = read_outline_global(r, *v);
  if (const json* v = Reader::optional(root, "labels")) read_labels(r, *v, s);
  return s;
}

Style read_style(const std::filesystem::path& path) {
  return parse_style(parse_json_strict(read_text_file(path, max_json_bytes(), "JSON"), path), path);
}

nlohmann::json style_to_json(const Style& s) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["page"] = {{"width_mm", s.page.width_mm},
               {"height_mm", s.page.height_mm},
               {"margin_mm", s.page.margin_mm},
               {"raster_dpi", s.page.raster_dpi},
               {"fit", s.page.fit}};
  j["background"] = s.background == Polarity::BlackOnWhite ? "white" : "black";
  j["seed"] = s.seed;
  j["gbuffer"] = {{"size_px", s.gbuffer.size_px},
                  {"surface", std::string(surface_mode_name(s.gbuffer.surface))},
                  {"mask_sigma_voxels", s.gbuffer.mask_sigma_voxels},
                  {"normal_sigma_voxels", s.gbuffer.normal_sigma_voxels},
                  {"step_voxels", s.gbuffer.step_voxels},
                  {"gradient", std::string(gradient_method_name(s.gbuffer.gradient))},
                  {"normals", std::string(normal_source_name(s.gbuffer.normals))},
                  {"slice_interpolation", s.gbuffer.shape_slices ? "shape" : "linear"},
                  {"fill_holes_mm", s.gbuffer.fill_holes_mm}};
  j["light"] = {{"theta_deg", s.light.theta_deg},       {"phi_deg", s.light.phi_deg},
                {"ambient", s.light.ambient},           {"diffuse", s.light.diffuse},
                {"specular", s.light.specular},         {"specular_exponent", s.light.specular_exponent},
                {"value_weight", s.light.value_weight}, {"blur_sigma_mm", s.light_blur_sigma_mm},
                {"wrap", s.light.wrap},                 {"fill", s.light.fill},
                {"fill_theta_deg", s.light.fill_theta_deg}, {"fill_phi_offset_deg", s.light.fill_phi_offset_deg},
                {"blur_stops_at_edges", s.light.blur_stops_at_edges},
                {"ao_strength", s.light.ao_strength},   {"ao_radius_mm", s.light_ao_radius_mm}};
  j["shading"] = {{"shade_maximum", s.shading.shade_maximum}, {"cut_fade_mm", s.shading.cut_fade_mm}};
  const OutlineGlobalParams& o = s.outline;
  j["outline"] = {{"silhouettes", o.silhouettes},
                  {"depth_edges", o.depth_edges},
                  {"normal_edges", o.normal_edges},
                  {"depth", canny_json(o.depth, false, o.page)},
                  {"normal", canny_json(o.normal, true, o.page)},
                  {"depth_jump_percent", o.depth_jump_percent},
                  {"dominance", o.dominance == EdgeDominance::Depth ? "depth" : "normal"},
                  {"corner_angle_deg", o.fit.corner_angle_deg},
                  {"fit_iterations", o.fit.max_iterations},
                  {"ghost_mm", o.ghost_mm},
                  {"join_gap_mm", o.join_gap_mm},
                  {"min_piece_mm", o.min_piece_mm},
                  {"min_loop_mm", o.min_loop_mm},
                  {"smooth_mm", o.smooth_mm},
                  {"smooth_tolerance_mm", o.smooth_tolerance_mm}};
  put_px_or_mm(j["outline"], "hausdorff_px", o.hausdorff_px, "hausdorff_mm", o.page.hausdorff_mm);
  put_px_or_mm(j["outline"], "fit_tolerance_px", o.fit.tolerance_px, "fit_tolerance_mm", o.page.fit_tolerance_mm);
  put_px_or_mm(j["outline"], "min_length_px", o.min_length_px, "min_length_mm", o.page.min_length_mm);
  json labels = json::object();
  if (s.default_label) labels["default"] = label_json(*s.default_label, true);
  for (const auto& [label, style] : s.labels) labels[std::to_string(label)] = label_json(style, false);
  j["labels"] = std::move(labels);
  return j;
}

std::vector<std::string> preset_names(const std::vector<std::filesystem::path>& preset_dirs) {
  std::set<std::string> names;
  for (const std::filesystem::path& dir : preset_dirs) {
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::filesystem::path& p = it->path();
      std::error_code file_ec;
      if (p.extension() == ".json" && it->is_regular_file(file_ec)) names.insert(p.stem().string());
    }
  }
  return {names.begin(), names.end()};
}

std::filesystem::path resolve_style_path(std::string_view name_or_path,
                                         const std::vector<std::filesystem::path>& preset_dirs) {
  const std::filesystem::path given{std::string(name_or_path)};
  std::error_code ec;
  if (!name_or_path.empty() && std::filesystem::is_regular_file(given, ec)) return given;

  // A bare name: one path component, not "." or "..", without the .json a file name would carry.
  const bool is_bare = !name_or_path.empty() && given.filename() == given && name_or_path != "." &&
                       name_or_path != ".." && given.extension() != ".json";
  if (is_bare)
    for (const std::filesystem::path& dir : preset_dirs) {
      const std::filesystem::path candidate = dir / (std::string(name_or_path) + ".json");
      if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    }

  // Neither: say what there is.
  std::vector<std::string> dirs;
  for (const std::filesystem::path& d : preset_dirs) dirs.push_back(d.string());
  const std::vector<std::string> presets = preset_names(preset_dirs);
  const std::string available =
      presets.empty() ? "no presets found in " + (dirs.empty() ? "(no preset folders)" : list_text(dirs))
                      : "the presets are " + list_text(presets) + " (in " + list_text(dirs) + ")";
  const std::string what = is_bare ? "no style file or preset named \"" + std::string(name_or_path) + "\""
                                   : "no style file \"" + std::string(name_or_path) + "\"";
  throw InputError("", "style", what + "; " + available);
}

std::vector<std::filesystem::path> preset_search_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("SIV_PRESETS"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "siv" / "presets");
  dirs.emplace_back(SIV_SOURCE_SHARE_DIR "/presets");
  return dirs;
}

}  // namespace siv
