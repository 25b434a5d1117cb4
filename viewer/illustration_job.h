// The illustration mode's background work (thesis 6.2.2; issue 10 "render in the background; a progress
// indicator; cancel"): one worker thread runs the pipeline with an IllustrationCache, so a style change
// reuses the G-buffers and only the touched layers are made again, and turns the result into the panels'
// pictures. It also exports at the style's full size (its own cache, so the preview's stays warm) and makes
// galleries. No GL here: the window thread takes finished results and uploads them.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "camera/camera.h"
#include "drawing/drawing.h"
#include "illustrate/illustration_cache.h"
#include "segment/segmentation.h"
#include "style/style.h"
#include "volume/volume.h"

namespace siv::viewer {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // rows top down, 4 bytes a pixel
};

// One intermediate picture (thesis figure 6.2's dialogs): the final image, the interest-label map, the light
// map raw and blurred, the edges, and each technique's own image.
struct PanelImage {
  std::string title;
  RgbaImage image;
};

struct LegendEntry {
  int label = 0;
  std::string name;
  std::array<std::uint8_t, 3> colour{};
};

// A label's colour in the label map: well apart for neighbouring labels.
std::array<std::uint8_t, 3> label_colour(int label);

// The camera of the illustration of a view: the G-buffer follows the page's drawing area with its longer
// side `longest_px`. With `frame_on`, the view's direction and projection frame the segments the style draws
// (as `siv render --view` does; the view's own zoom and pan are left out), else the view's whole visible
// area fits inside the page (orthographic extent or perspective field of view widened as needed).
Camera illustration_camera(const Camera& view, const Style& style, int longest_px, const Segmentation* frame_on = nullptr);

// The panels of an illustration, the final one rendered from `drawing` with its longer side `final_px`.
// With `previous` (the panels of the run before, same size) and `run` (what that cache run remade), the
// pictures of stages that were not remade are taken from `previous` instead of being converted again.
std::vector<PanelImage> panel_images(const Illustration& illustration, int final_px, const Segmentation& segmentation,
                                     const Style& style, std::vector<LegendEntry>* legend = nullptr,
                                     const std::vector<PanelImage>* previous = nullptr, const CacheRunStats* run = nullptr);
// The drawing rendered as it prints (paper and ink), its longer side `longest_px`.
RgbaImage drawing_image(const Drawing& drawing, int longest_px);

struct LiveRequest {
  enum class Kind { Preview, Export, Gallery };
  Kind kind = Kind::Preview;
  Style style;
  Camera view;  // the viewer's camera; the job sizes it (illustration_camera)
  std::shared_ptr<const Segmentation> segmentation;
  std::uint64_t segmentation_version = 0;
  int preview_px = 512;  // Preview and Gallery: the G-buffer's longer side
  bool frame_segments = true;  // illustration_camera's frame_on
  std::vector<std::filesystem::path> outputs;  // Export: each in its format (by extension), written atomically
  int gallery_count = 9;
};

struct GalleryPick {
  std::string caption;
  Style style;
  RgbaImage image;
};

struct LiveResult {
  LiveRequest::Kind kind = LiveRequest::Kind::Preview;
  std::uint64_t id = 0;  // submit()'s
  bool cancelled = false;
  std::string error;     // empty when it worked
  Style style;           // as drawn (the G-buffer size it was drawn at)
  Camera camera;         // as drawn
  Drawing drawing;
  std::vector<PanelImage> panels;  // Preview and Export
  std::vector<LegendEntry> legend;
  CacheRunStats stats;
  double seconds = 0;              // from the job's start to the panels being ready
  double pipeline_seconds = 0;     // of which the pipeline (the cache's update)
  std::vector<GalleryPick> gallery;
  std::vector<std::filesystem::path> written;
};

struct JobProgress {
  bool busy = false;
  LiveRequest::Kind kind = LiveRequest::Kind::Preview;
  std::string stage;
  double fraction = 0;
};

class IllustrationWorker {
 public:
  // `volume` must stay unchanged while the worker lives (destroy the worker before loading another).
  explicit IllustrationWorker(const Volume& volume);
  ~IllustrationWorker();  // cancels what runs and joins
  IllustrationWorker(const IllustrationWorker&) = delete;
  IllustrationWorker& operator=(const IllustrationWorker&) = delete;

  // Queues the request and returns its id. A new preview replaces a preview still waiting (only the latest
  // matters while a slider moves); exports and galleries queue in order.
  std::uint64_t submit(LiveRequest request);
  // Stops the running job (it finishes with cancelled = true) and drops the waiting ones.
  void cancel();
  // The finished results in order since the last call.
  std::vector<LiveResult> take_results();
  JobProgress progress() const;
  bool busy() const;  // running or waiting
  // Blocks until nothing is running or waiting (scripted runs).
  void wait_idle();

 private:
  void loop();
  LiveResult run(const LiveRequest& r);

  const Volume& volume_;
  IllustrationCache preview_cache_, export_cache_;
  std::vector<PanelImage> last_panels_;  // the last preview's, for panel_images' reuse
  Polarity last_polarity_ = Polarity::BlackOnWhite;  // ... and its paper (the ink pictures follow it)
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::pair<std::uint64_t, LiveRequest>> queue_;
  std::vector<LiveResult> results_;
  std::uint64_t next_id_ = 1;
  bool running_ = false, quit_ = false;
  JobProgress progress_;
  std::atomic<bool> cancel_{false};
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace siv::viewer
