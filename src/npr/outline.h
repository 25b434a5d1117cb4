// Outlines (thesis 6.5): the edges of the depth buffer (C0 discontinuities) and of the normal buffer (C1),
// found once for the whole image by sub-pixel Canny, plus the exact silhouette of every label region; edges
// that duplicate a more dominant one are removed (Hausdorff, 6.5.2), each remaining piece is given to the
// label in front of it, fitted with cubic Béziers (6.5.3) and drawn in the label's line style (6.5.4):
// constant, or width and/or shade following the light map, or width following depth.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "lines/bezier_fit.h"
#include "lines/canny.h"
#include "lines/edge_chain.h"
#include "light/light_map.h"

namespace siv {

enum class EdgeDominance { Depth, Normal };  // which of two duplicate edges is kept

struct OutlineGlobalParams {  // for the whole image (edge detection runs once over all labels)
  bool silhouettes = true;    // the exact outline of each label region (from the coverage field)
  bool depth_edges = true;
  bool normal_edges = true;
  CannyParams depth{1.0, 2.0, 0.8, 4, 2.5};    // on depth in px (depth mm / mm per px): slope units
  CannyParams normal{1.0, 0.25, 0.1, 4, 2.5};  // on unit normals: change per px
  // A depth edge point is an occlusion (and kept) only where the surface behind it lies deeper than this
  // behind the one in front, measured along the hidden surface's own normal, in percent of the view's width in
  // mm (the same at every G-buffer size and object size): real occlusions, not the steep slope of a surface
  // turning away nor the bumps of a surface at its horizon (see is_occlusion in outline.cpp); 0 = keep every
  // depth edge; 0..100.
  double depth_jump_percent = 0.75;
  double hausdorff_px = 2.0;        // an edge within this of a more dominant one is a duplicate; 0..20
  EdgeDominance dominance = EdgeDominance::Depth;  // silhouettes always dominate both
  BezierFitParams fit{0.5, 50, 4};  // tolerance in G-buffer px
  double min_length_px = 4;         // shorter pieces are dropped; >= 0
  // A draughtsman's clean-up (lines/line_cleanup.h), every distance in page mm so that a preview, an export and
  // a poster clean alike: lines within ghost_mm of a more dominant one are trimmed (0..5); ends whose strokes'
  // edges are closer than join_gap_mm are joined or snapped onto the line ahead (0..5); open pieces shorter than
  // min_piece_mm are dropped unless they reach another line (0..50); closed contours less than min_loop_mm
  // across are dropped (0..50). 0 turns a step off.
  double ghost_mm = 0.5;
  double join_gap_mm = 0.4;
  double min_piece_mm = 2.0;
  double min_loop_mm = 3.0;
  // Smoothing of every line on the page before fitting (lines/curve_smoothing.h): a Gaussian of smooth_mm
  // along the line (0..10, 0 = off), moving no point more than smooth_tolerance_mm from where it was traced
  // (0..1): the stated tolerance against the traced surface outline. Corners sharper than corner_angle_deg stay.
  double smooth_mm = 1.0;
  double smooth_tolerance_mm = 0.05;
  // The page-millimetre forms of the G-buffer pixel parameters above. A style that gives them finds the same
  // lines at every G-buffer size (a 1024 px preview, a 2048 px export, a 4096 px poster): in_pixels() turns
  // them into the px fields for one size. Unset: the px field holds as given. The normal edges' thresholds
  // are then a change of the unit normal per page mm (the depth edges' thresholds are slopes, the same in
  // any unit).
  struct PageUnits {
    std::optional<double> depth_sigma_mm, depth_min_length_mm, depth_junction_gap_mm;
    std::optional<double> normal_sigma_mm, normal_high_per_mm, normal_low_per_mm, normal_min_length_mm,
        normal_junction_gap_mm;
    std::optional<double> hausdorff_mm, fit_tolerance_mm, min_length_mm;
    friend bool operator==(const PageUnits&, const PageUnits&) = default;
  } page;
  friend bool operator==(const OutlineGlobalParams& a, const OutlineGlobalParams& b);
};

// The parameters for a G-buffer of `page_mm_per_px`: every page-mm parameter turned into the px field it
// stands for (sigmas capped at the detector's 10 px), `page` cleared. Throws InputError for a page scale
// that is not positive and finite.
OutlineGlobalParams in_pixels(const OutlineGlobalParams& params, double page_mm_per_px);

// How a label draws its cut faces (GBuffers::cut: where the volume's border cuts the segment).
enum class CutStyle {
  None,   // the line stops short of the cut
  Line,   // a light line along the cut (cut_width_pt, cut_shade)
  Hatch,  // that line, and the cut face where it is seen hatched as a section (an anatomical cut-away)
};

struct OutlineLabelParams {  // per interest label
  double width_pt = 0.6;                     // constant width, pt; > 0
  bool width_from_light = false;             // darker light -> wider, mapped into [width_min_pt, width_max_pt]
  bool width_from_depth = false;             // nearer -> wider (atmospheric perspective), same range
  double width_min_pt = 0.3, width_max_pt = 1.4;
  double shade = 1.0;                        // constant ink 0..1
  bool shade_from_light = false;             // darker light -> more ink, mapped into [shade_min, shade_max]
  double shade_min = 0.35, shade_max = 1.0;
  double wave_amplitude_mm = 0;              // hand-drawn waviness across the line, page mm; 0 = none; 0..5
  double wave_length_mm = 8;                 // its wavelength along the line, page mm; 0.5..500
  // Weight by role (outlines only; the copper-plate "line" ignores these): with weight_by_role the width is the
  // role's width, the outline against the paper heaviest, occluding contours (depth edges, outlines between two
  // labels) next, creases (normal edges) thinnest; width_from_light swells it by up to +light_swell in shadow
  // (x (1 + light_swell darkness): a lit line keeps its role's width, so the roles never cross), width_from_depth
  // by +-light_swell (nearer wider); width_pt, width_min_pt, width_max_pt are then unused.
  bool weight_by_role = true;
  double silhouette_width_pt = 1.25, contour_width_pt = 0.7, crease_width_pt = 0.4;  // > 0
  double light_swell = 0.15;
  // Every open stroke tapers over taper_mm at each end (page mm, 0..20, at most half its length; 0 = off) to
  // taper_end times its width (0.05..1).
  double taper_mm = 1.2;
  double taper_end = 0.25;
  // Cut faces: the style, the line's width (pt, > 0) and ink (0..1), the section hatching's spacing (page mm,
  // 0.1..10) at 45 degrees.
  CutStyle cut = CutStyle::None;
  double cut_width_pt = 0.3, cut_shade = 0.6, cut_hatch_spacing_mm = 0.6;
  friend bool operator==(const OutlineLabelParams&, const OutlineLabelParams&) = default;
};

// Throw InputError naming `file` and the field (where + ".hausdorff_px").
void check_outline_params(const OutlineGlobalParams& p, const std::filesystem::path& file = {}, const std::string& where = "outline");
void check_outline_params(const OutlineLabelParams& p, const std::filesystem::path& file = {}, const std::string& where = "outline");

// The edges of one image, for all labels, and the images they came from (for --dump-buffers).
struct OutlineEdges {
  std::vector<EdgeChain> silhouettes;  // closed region outlines, one set per label (see silhouette_label)
  std::vector<std::uint8_t> silhouette_label;
  std::vector<EdgeChain> depth, normal;  // after de-duplication
  std::vector<EdgeChain> depth_raw, normal_raw;  // as Canny found them
  Image<float> depth_gradient, normal_gradient;  // the magnitudes Canny thresholded
};

OutlineEdges detect_outline_edges(const GBuffers& gbuffers, const Camera& camera, const OutlineGlobalParams& params);

// The label's outline strokes as a layer named `name`: its silhouettes and the depth and normal edge pieces
// whose front side belongs to it, fitted, made wavy (`page_mm_per_px` converts the waviness to px; the noise
// comes from derive_stream(seed, kOutlineWaveStage, label)) and styled. No strokes: an empty layer.
constexpr std::uint64_t kOutlineWaveStage = 0x6f75746c696e6577ULL;  // "outlinew"
Layer outline_layer(const OutlineEdges& edges, const GBuffers& gbuffers, const LightMap& light, std::uint8_t label,
                    const OutlineLabelParams& label_params, const OutlineGlobalParams& global, double page_mm_per_px,
                    std::uint64_t seed, std::string name);

// An image of chains for --dump-buffers: ink 1 along each chain (1 px wide lines), 0 elsewhere.
Image<float> draw_chains(const std::vector<EdgeChain>& chains, int width, int height);

}  // namespace siv
