// The illustration pipeline (DESIGN.md "Data flow"): camera -> G-buffers -> light map -> each drawn label's
// techniques -> one Drawing on the style's page. Each stage is a call of its own; this file only wires them
// and keeps the intermediate images (the thesis's dialogs) for --dump-buffers and the viewer.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "gbuffer/gbuffers.h"
#include "gbuffer/raycast.h"
#include "light/light_map.h"
#include "npr/outline.h"
#include "segment/segmentation.h"
#include "style/style.h"
#include "volume/volume.h"

namespace siv {

// The G-buffer size for a style: the longer side gbuffer.size_px, the shorter one following the aspect of
// the page's drawing area (page minus margins).
struct PixelExtent {
  int width_px = 0, height_px = 0;
};
PixelExtent gbuffer_size(const Style& style);

// The camera a style gets when the user names only a view: framing the drawn segments' box (or the whole
// volume when nothing is drawn) at gbuffer_size(style), orthographic.
Camera default_camera(const Volume& volume, const Segmentation& segmentation, const Style& style,
                      ViewPreset view = ViewPreset::Anterior);

// page mm from image px: the image fitted inside the page's drawing area, centred, aspect kept.
Affine2 page_from_image(const Style& style, int width_px, int height_px);

// One technique's own image, as the thesis's dialogs show it (ink 0..1, G-buffer px).
struct TechniqueImage {
  std::string name;  // the layer's name ("skull/shading")
  Image<float> ink;
};

struct Illustration {
  Camera camera;
  GBuffers gbuffers;
  LightMap light;
  std::vector<TechniqueImage> techniques;
  OutlineEdges edges;  // empty unless a drawn label has outlines
  Drawing drawing;
};

// Progress of the whole pipeline, 0..1, with the stage's name ("ray casting", "lighting", "shading").
using StageProgressFn = std::function<void(const std::string& stage, double fraction)>;

// Runs the pipeline. The segmentation must match the volume. Throws InputError for bad parameters.
Illustration illustrate(const Volume& volume, const Segmentation& segmentation, const Camera& camera,
                        const Style& style, const StageProgressFn& progress = {});

// The two halves of it. Ray casting depends only on the camera, the segmentation, the style's "gbuffer"
// section and which labels are drawn; everything after it can run again on the same buffers when only the
// techniques' parameters or the light change (galleries, the viewer's live panels). `gbuffers` must be the
// camera's size (Error otherwise).
// `cancel` (optional): once it is true the cast stops and throws Cancelled.
GBuffers cast_gbuffers(const Volume& volume, const Segmentation& segmentation, const Camera& camera, const Style& style,
                       const StageProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr);
Illustration illustrate(GBuffers gbuffers, const Segmentation& segmentation, const Camera& camera, const Style& style,
                        const StageProgressFn& progress = {});

// A bound on the memory illustrate() needs, in bytes, from the sizes alone, to refuse before any work what
// exceeds the memory limit: 128 bytes a G-buffer pixel (the peak RSS of siv render on the sample CT grew by
// 105-110 bytes a pixel from 1024 to 2048 px in the default, engraving and stipple styles) and 12 bytes a
// voxel for the float fields the ray caster builds over the drawn segments.
std::uint64_t illustration_bytes_estimate(const Camera& camera, const Volume& volume);

// Throws InputError naming `file` (the segmentation's) when the buffers hold no hit: an empty picture is never
// drawn silently. It says why it may be empty (an empty segmentation, segments too small for a surface,
// a camera looking away, labels the style does not draw).
void require_some_hit(const GBuffers& gbuffers, const Segmentation& segmentation, const std::filesystem::path& file);

// The layer name of a label's technique: "<label name>/<technique>". The label's name is the style's, else
// the names of the segments that carry the label joined by "+" ("skull+jaw"), else "label N".
std::string layer_name(const Style& style, const Segmentation& segmentation, int label, const std::string& technique);

}  // namespace siv
