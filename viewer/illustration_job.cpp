// The illustration worker and the panels' pictures.
#include "illustration_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "illustrate/gallery.h"
#include "render/render.h"

namespace siv::viewer {
namespace {

constexpr std::array<std::uint8_t, 3> kNoHit{34, 34, 40};  // pixels no ray hit, in the technical panels

RgbaImage blank(int w, int h) {
  RgbaImage img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 255);
  return img;
}

void put(RgbaImage& img, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4];
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
  p[3] = 255;
}

std::uint8_t byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

// A 0..1 field at hits as grey, the rest dark.
RgbaImage field_image(const Image<float>& v, const GBuffers& g) {
  RgbaImage img = blank(v.width(), v.height());
  for (int y = 0; y < v.height(); ++y)
    for (int x = 0; x < v.width(); ++x) {
      const std::uint8_t b = byte(v(x, y));
      put(img, x, y, g.is_hit(x, y) ? std::array<std::uint8_t, 3>{b, b, b} : kNoHit);
    }
  return img;
}

void draw_chains(RgbaImage& img, const std::vector<EdgeChain>& chains, std::array<std::uint8_t, 3> colour) {
  for (const EdgeChain& c : chains) {
    const std::size_t n = c.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 1 == n && !c.closed) {
        put(img, static_cast<int>(c.points[i].x()), static_cast<int>(c.points[i].y()), colour);
        break;
      }
      const Eigen::Vector2d a = c.points[i], b = c.points[(i + 1) % n];
      const int steps = std::max(1, static_cast<int>(std::ceil(2 * (b - a).norm())));
      for (int s = 0; s <= steps; ++s) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
        put(img, static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), colour);
      }
    }
  }
}

// The gradient magnitudes the detector thresholded (normalised by their 99th percentile, so one huge step
// does not blacken the rest), with the chains it kept drawn over them.
RgbaImage edges_image(const OutlineEdges& e, const GBuffers& g, bool depth, bool normal) {
  const int w = g.width(), h = g.height();
  RgbaImage img = blank(w, h);
  const auto scale_of = [](const Image<float>& m) {
    std::vector<float> v;
    for (float f : m.pixels())
      if (std::isfinite(f) && f > 0) v.push_back(f);
    if (v.empty()) return 1.0f;
    const auto k = v.begin() + static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), k, v.end());
    return std::max(*k, 1e-12f);
  };
  const bool has_d = depth && e.depth_gradient.width() == w, has_n = normal && e.normal_gradient.width() == w;
  const float sd = has_d ? scale_of(e.depth_gradient) : 1, sn = has_n ? scale_of(e.normal_gradient) : 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double m = 0;
      if (has_d && std::isfinite(e.depth_gradient(x, y))) m = std::max(m, static_cast<double>(e.depth_gradient(x, y) / sd));
      if (has_n && std::isfinite(e.normal_gradient(x, y))) m = std::max(m, static_cast<double>(e.normal_gradient(x, y) / sn));
      const std::uint8_t b = byte(0.6 * m);
      put(img, x, y, g.is_hit(x, y) || m > 0 ? std::array<std::uint8_t, 3>{b, b, b} : kNoHit);
    }
  if (depth && normal) draw_chains(img, e.silhouettes, {250, 250, 250});
  if (normal) draw_chains(img, e.normal, {70, 150, 255});
  if (depth) draw_chains(img, e.depth, {255, 80, 60});
  return img;
}

RgbaImage ink_image(const Image<float>& ink, Polarity polarity) {
  RgbaImage img = blank(ink.width(), ink.height());
  for (int y = 0; y < ink.height(); ++y)
    for (int x = 0; x < ink.width(); ++x) {
      const double v = std::clamp(static_cast<double>(ink(x, y)), 0.0, 1.0);
      const std::uint8_t b = byte(polarity == Polarity::BlackOnWhite ? 1 - v : v);
      put(img, x, y, {b, b, b});
    }
  return img;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::array<std::uint8_t, 3> label_colour(int label) {
  static const std::array<std::array<std::uint8_t, 3>, 8> palette{{{230, 159, 0},
                                                                   {86, 180, 233},
                                                                   {0, 158, 115},
                                                                   {240, 228, 66},
                                                                   {213, 94, 0},
                                                                   {204, 121, 167},
                                                                   {0, 114, 178},
                                                                   {170, 170, 170}}};
  return palette[static_cast<std::size_t>((std::max(label, 1) - 1) % 8)];
}

Camera illustration_camera(const Camera& view, const Style& style, int longest_px, const Segmentation* frame_on) {
  Style sized = style;
  sized.gbuffer.size_px = longest_px;
  const PixelExtent e = gbuffer_size(sized);
  if (frame_on)
    if (const auto box = drawn_world_box(*frame_on, style.drawn_labels(frame_on->label_count)))
      return frame_box(box->lo_mm, box->hi_mm, view.world_from_camera, view.projection, e.width_px, e.height_px, 0.03, view.fov_deg);
  Camera c = view;
  c.width_px = e.width_px;
  c.height_px = e.height_px;
  const double view_aspect = static_cast<double>(view.width_px) / std::max(1, view.height_px);
  const double aspect = static_cast<double>(e.width_px) / e.height_px;
  // The view's visible height h and width h * view_aspect must both fit: height' = max(h, h * va / a).
  const double grow = std::max(1.0, view_aspect / aspect);
  if (c.projection == Projection::Orthographic) {
    c.extent_mm = view.extent_mm * grow;
  } else {
    const double half = std::tan(0.5 * view.fov_deg * 3.14159265358979323846 / 180) * grow;
    c.fov_deg = std::min(169.0, 2 * std::atan(half) * 180 / 3.14159265358979323846);
  }
  return c;
}

RgbaImage drawing_image(const Drawing& drawing, int longest_px) {
  render::RenderOptions o;
  o.png_dpi = std::max(1.0, longest_px / (std::max(drawing.width_mm, drawing.height_mm) / 25.4));
  o.max_print_dpi = o.png_dpi;  // varying-width strokes flattened for this raster, not for print
  o.raster_threads = 2;         // the window thread is idle meanwhile
  const render::GreyImage g = render::render_grey(drawing, o);
  RgbaImage img = blank(g.width, g.height);
  for (std::size_t i = 0; i < g.grey.size(); ++i) {
    img.rgba[4 * i] = img.rgba[4 * i + 1] = img.rgba[4 * i + 2] = g.grey[i];
  }
  return img;
}

std::vector<PanelImage> panel_images(const Illustration& ill, int final_px, const Segmentation& segmentation,
                                     const Style& style, std::vector<LegendEntry>* legend,
                                     const std::vector<PanelImage>* previous, const CacheRunStats* run) {
  std::vector<PanelImage> out;
  const GBuffers& g = ill.gbuffers;
  // A picture of the run before, when its stage was not remade (and it has this run's size).
  const auto reuse = [&](const std::string& title, bool remade) -> const PanelImage* {
    // The panel at the same place (labels and techniques come in a fixed order; two layers may share a title).
    if (!previous || !run || remade || run->cast || out.size() >= previous->size()) return nullptr;
    const PanelImage& p = (*previous)[out.size()];
    if (p.title == title && p.image.width == g.width() && p.image.height == g.height()) return &p;
    return nullptr;
  };
  const auto add = [&](const std::string& title, bool remade, const auto& make) {
    if (const PanelImage* p = reuse(title, remade)) out.push_back(*p);
    else out.push_back({title, make()});
  };
  out.push_back({"Final", drawing_image(ill.drawing, final_px)});
  std::vector<int> seen;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const int l = g.label(x, y);
      if (l && std::find(seen.begin(), seen.end(), l) == seen.end()) seen.push_back(l);
    }
  std::sort(seen.begin(), seen.end());
  if (legend) {
    legend->clear();
    for (int l : seen) {
      std::string name = layer_name(style, segmentation, l, "");
      name.pop_back();  // layer_name ends in "/"
      legend->push_back({l, name, label_colour(l)});
    }
  }
  add("Labels", false, [&] {
    RgbaImage labels = blank(g.width(), g.height());
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) put(labels, x, y, g.label(x, y) ? label_colour(g.label(x, y)) : kNoHit);
    return labels;
  });
  const bool lit = run && run->lit;
  add("Light", lit, [&] { return field_image(ill.light.raw, g); });
  add("Blurred light", lit, [&] { return field_image(ill.light.blurred, g); });
  if (ill.edges.depth_gradient.width() == g.width()) {
    const bool edged = run && run->edges;
    add("Edges", edged, [&] { return edges_image(ill.edges, g, true, true); });
    add("Depth edges", edged, [&] { return edges_image(ill.edges, g, true, false); });
    add("Normal edges", edged, [&] { return edges_image(ill.edges, g, false, true); });
  }
  for (const TechniqueImage& t : ill.techniques) {
    const bool made = run && std::find(run->made.begin(), run->made.end(), t.name) != run->made.end();
    add(t.name, made, [&] { return ink_image(t.ink, ill.drawing.polarity); });
  }
  return out;
}

IllustrationWorker::IllustrationWorker(const Volume& volume) : volume_(volume), thread_([this] { loop(); }) {}

IllustrationWorker::~IllustrationWorker() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    queue_.clear();
  }
  cancel_ = true;
  wake_.notify_all();
  thread_.join();
}

std::uint64_t IllustrationWorker::submit(LiveRequest request) {
  std::lock_guard lock(mutex_);
  const std::uint64_t id = next_id_++;
  if (request.kind == LiveRequest::Kind::Preview)
    std::erase_if(queue_, [](const auto& q) { return q.second.kind == LiveRequest::Kind::Preview; });
  queue_.emplace_back(id, std::move(request));
  wake_.notify_all();
  return id;
}

void IllustrationWorker::cancel() {
  std::lock_guard lock(mutex_);
  for (const auto& [id, q] : queue_) {  // each dropped job says so, as the running one will
    LiveResult r;
    r.kind = q.kind;
    r.id = id;
    r.cancelled = true;
    results_.push_back(std::move(r));
  }
  queue_.clear();
  if (running_) cancel_ = true;
  idle_.notify_all();
}

std::vector<LiveResult> IllustrationWorker::take_results() {
  std::lock_guard lock(mutex_);
  std::vector<LiveResult> r = std::move(results_);
  results_.clear();
  return r;
}

JobProgress IllustrationWorker::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

bool IllustrationWorker::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || !queue_.empty();
}

void IllustrationWorker::wait_idle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return !running_ && queue_.empty(); });
}

void IllustrationWorker::loop() {
  while (true) {
    std::pair<std::uint64_t, LiveRequest> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || !queue_.empty(); });
      if (quit_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      running_ = true;
      cancel_ = false;
      progress_ = {true, job.second.kind, "starting", 0};
    }
    LiveResult r;
    try {
      r = run(job.second);
    } catch (const Cancelled&) {
      r = {};
      r.cancelled = true;
    } catch (const std::exception& e) {
      r = {};
      r.error = e.what();
    }
    r.kind = job.second.kind;
    r.id = job.first;
    std::lock_guard lock(mutex_);
    results_.push_back(std::move(r));
    running_ = false;
    progress_ = {};
    idle_.notify_all();
  }
}

LiveResult IllustrationWorker::run(const LiveRequest& q) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = [this](const std::string& stage, double f) {
    std::lock_guard lock(mutex_);
    progress_.stage = stage;
    progress_.fraction = f;
  };
  if (!q.segmentation) throw Error("no segmentation to illustrate");
  const Segmentation& seg = *q.segmentation;
  LiveResult r;
  switch (q.kind) {
    case LiveRequest::Kind::Preview: {
      r.style = q.style;
      r.style.gbuffer.size_px = q.preview_px;
      r.camera = illustration_camera(q.view, r.style, q.preview_px, q.frame_segments ? &seg : nullptr);
      // The panels of the last preview are reusable only if this run follows it in the cache: a cancelled or
      // failed run (or a gallery) in between may have remade stages those panels do not show.
      std::vector<PanelImage> previous = std::move(last_panels_);
      last_panels_.clear();
      const Illustration& ill = preview_cache_.update(volume_, seg, q.segmentation_version, r.camera, r.style, report, &cancel_);
      r.stats = preview_cache_.last_run();
      r.pipeline_seconds = seconds_since(t0);
      r.drawing = ill.drawing;
      report("pictures", 0);
      if (ill.drawing.polarity != last_polarity_) previous.clear();
      r.panels = panel_images(ill, q.preview_px, seg, r.style, &r.legend, &previous, &r.stats);
      last_panels_ = r.panels;
      last_polarity_ = ill.drawing.polarity;
      break;
    }
    case LiveRequest::Kind::Export: {
      r.style = q.style;
      // The camera as the saved session will hold it (through its JSON form, which normalises the rotation), so
      // the export is `siv render --session` of that session pixel for pixel: the outline's fitting and
      // clean-up make discrete choices that a 1e-16 difference in the camera can flip.
      const Camera framed =
          illustration_camera(q.view, r.style, r.style.gbuffer.size_px, q.frame_segments ? &seg : nullptr);
      r.camera = camera_from_json(camera_to_json(framed));
      const Illustration& ill = export_cache_.update(volume_, seg, q.segmentation_version, r.camera, r.style, report, &cancel_);
      r.stats = export_cache_.last_run();
      r.drawing = ill.drawing;
      render::RenderOptions o;
      o.png_dpi = r.style.page.raster_dpi;
      for (const auto& path : q.outputs) {
        if (cancel_) throw Cancelled();
        report("writing " + path.filename().string(), 0);
        render::write_drawing(r.drawing, path, o);
        r.written.push_back(path);
      }
      r.panels.push_back({"Final", drawing_image(r.drawing, q.preview_px)});
      break;
    }
    case LiveRequest::Kind::Gallery: {
      r.style = q.style;
      r.style.gbuffer.size_px = q.preview_px;
      r.camera = illustration_camera(q.view, r.style, q.preview_px, q.frame_segments ? &seg : nullptr);
      // One ray cast (the preview's, usually cached already) for every variation.
      last_panels_.clear();  // the cache may move on here: the next preview remakes its panels
      const GBuffers gbuffers = preview_cache_.update(volume_, seg, q.segmentation_version, r.camera, r.style, report, &cancel_).gbuffers;
      const std::vector<StyleVariant> variants = style_variants(r.style, seg.label_count);
      std::vector<Drawing> drawings;
      std::vector<std::vector<std::uint8_t>> small;
      render::RenderOptions thumb;
      thumb.png_dpi = 30;
      for (std::size_t i = 0; i < variants.size(); ++i) {
        if (cancel_) throw Cancelled();
        report("variations", static_cast<double>(i) / static_cast<double>(variants.size()));
        Illustration ill = illustrate(gbuffers, seg, r.camera, variants[i].style);
        small.push_back(render::render_grey(ill.drawing, thumb).grey);
        drawings.push_back(std::move(ill.drawing));
      }
      const auto picks = pick_most_different(small, static_cast<std::size_t>(std::max(1, q.gallery_count)));
      for (std::size_t k = 0; k < picks.size(); ++k) {
        if (cancel_) throw Cancelled();
        report("pictures", static_cast<double>(k) / static_cast<double>(picks.size()));
        r.gallery.push_back({variants[picks[k]].caption, variants[picks[k]].style, drawing_image(drawings[picks[k]], 320)});
      }
      break;
    }
  }
  r.seconds = seconds_since(t0);
  return r;
}

}  // namespace siv::viewer
