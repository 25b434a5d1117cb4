// The pipeline with memory (thesis 6.2.2: "only what a change touches is recomputed"): it keeps every stage's
// result with the inputs that made it, and on the next run recomputes a stage only when one of its inputs
// differs. A style change reuses the G-buffers; a light change recomputes the light map and the layers that
// read it but not the edges; one label's copper-plate spacing recomputes that one layer. Every run gives the
// Drawing that illustrate() would give for the same inputs: illustrate() itself runs through this class.
//
// Keys are compared by value (the parameter structs' operator==), except the segmentation, which is too big
// to compare each time: the caller passes a version number that must change whenever the segmentation does.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "illustrate/illustrate.h"

namespace siv {

// What the last run did, for the viewer's status line and the latency benchmark.
struct CacheRunStats {
  bool cast = false;     // ray cast again
  bool lit = false;      // light map computed again
  bool edges = false;    // outline edges detected again
  int layers_made = 0;   // technique layers computed
  int layers_reused = 0; // technique layers taken from the cache
  std::vector<std::string> made;  // the names of the layers computed ("skull/copperplate"), drawn or empty
};

class IllustrationCache {
 public:
  // Brings the illustration up to date with these inputs and returns it (valid until the next call). The
  // segmentation must match the volume; `segmentation_version` must change whenever it does. `cancel`
  // (optional) is polled between stages and inside the ray cast: once it is true the run throws Cancelled;
  // the stages finished before it stay cached.
  // Throws InputError for bad parameters, as illustrate() does.
  const Illustration& update(const Volume& volume, const Segmentation& segmentation, std::uint64_t segmentation_version,
                             const Camera& camera, const Style& style, const StageProgressFn& progress = {},
                             const std::atomic<bool>* cancel = nullptr);

  // The same over G-buffers cast elsewhere (the camera's size; Error otherwise). They replace the cached ones,
  // so the next update() with a volume casts again.
  const Illustration& update(GBuffers gbuffers, const Segmentation& segmentation, const Camera& camera, const Style& style,
                             const StageProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr);

  const CacheRunStats& last_run() const { return stats_; }
  // The illustration the last run left: complete after an update() that returned, partial (the stages done
  // before it stopped) after one that threw Cancelled or an error; empty before any.
  const Illustration& current() const { return result_; }
  // Moves the current illustration out and forgets everything (for one-shot runs).
  Illustration take();
  bool has_gbuffers() const { return gbuffer_key_.has_value() || adopted_; }
  void clear();  // forget everything

  // One technique layer's memo: the inputs it was made from (Key) and what came out (no layer when it had
  // nothing to draw). Public only so the .cpp's helpers can name it.
  template <class Key>
  struct Memo {
    using KeyType = Key;
    std::optional<Key> key;
    std::optional<Layer> layer;
    std::optional<Image<float>> image;
  };

 private:
  struct GBufferKey {
    Camera camera;
    std::uint64_t segmentation_version = 0;
    GBufferStyle gbuffer;
    std::vector<int> drawn;
    friend bool operator==(const GBufferKey&, const GBufferKey&) = default;
  };
  struct LightKey {
    std::uint64_t gbuffers = 0;  // generation
    LightParams light;
    Camera camera;
    friend bool operator==(const LightKey&, const LightKey&) = default;
  };
  struct EdgeKey {
    std::uint64_t gbuffers = 0;
    OutlineGlobalParams outline;
    friend bool operator==(const EdgeKey& a, const EdgeKey& b) { return a.gbuffers == b.gbuffers && a.outline == b.outline; }
  };
  // What every technique layer depends on besides its own parameters.
  struct LayerBase {
    std::uint64_t gbuffers = 0, light = 0, edges = 0;
    double page_mm_per_px = 0;
    std::string name;
    friend bool operator==(const LayerBase&, const LayerBase&) = default;
  };
  template <class Params>
  struct LayerKey {
    LayerBase base;
    Params params;
    friend bool operator==(const LayerKey&, const LayerKey&) = default;
  };
  struct ShadingKey {
    LayerBase base;
    ShadingLabelParams params;
    ShadingGlobalParams global;
    friend bool operator==(const ShadingKey&, const ShadingKey&) = default;
  };
  struct OutlineKey {
    LayerBase base;
    OutlineLabelParams params;
    OutlineGlobalParams global;
    std::uint64_t seed = 0;
    friend bool operator==(const OutlineKey& a, const OutlineKey& b) {
      return a.base == b.base && a.params == b.params && a.global == b.global && a.seed == b.seed;
    }
  };

  const Illustration& run(const Segmentation& segmentation, const Camera& camera, const Style& style,
                          const StageProgressFn& progress, const std::atomic<bool>* cancel);

  Illustration result_;
  std::optional<GBufferKey> gbuffer_key_;
  bool adopted_ = false;  // result_.gbuffers came from update(GBuffers, ...)
  std::uint64_t generation_ = 0;  // counts every recomputed stage; a stage's generation names its result
  std::uint64_t gbuffer_gen_ = 0, light_gen_ = 0, edge_gen_ = 0;
  std::optional<LightKey> light_key_;
  std::optional<EdgeKey> edge_key_;
  std::map<int, Memo<ShadingKey>> shading_;
  std::map<int, Memo<LayerKey<CopperplateParams>>> copperplate_;
  std::map<int, Memo<LayerKey<HatchingParams>>> hatching_;
  std::map<int, Memo<LayerKey<StippleParams>>> stipple_;
  std::map<int, Memo<OutlineKey>> outline_;
  CacheRunStats stats_;
};

}  // namespace siv
