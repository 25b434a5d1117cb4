// The pipeline with memory: every run equals a fresh illustrate() of the same inputs, and a change recomputes
// only the stages it touches (a technique parameter: that layer; the light: the light map and the layers
// that read it, not the ray cast or the edges; the camera or the segmentation: everything). A set cancel
// flag stops a run with Cancelled and leaves the cache usable.
#include "illustrate/illustration_cache.h"

#include <catch2/catch.hpp>

#include "phantom/phantoms.h"
#include "support/test_volumes.h"

using namespace siv;

namespace {

std::pair<Volume, Segmentation> two_balls() { return test::two_touching_balls({48, 32, 32}); }

// Shading and outlines on both labels, copper plate on label 1, stippling on label 2 (and nothing on the
// labels the segmentation has room for but does not use, so every layer counted is one drawn).
Style every_technique() {
  Style s;
  s.page = {80, 60, 5, 100};
  s.gbuffer.size_px = 160;
  LabelStyle one;
  one.shading = ShadingLabelParams{0.1};
  one.outline = OutlineLabelParams{};
  LabelStyle two = one;
  one.copperplate = CopperplateParams{};
  two.stipple = StippleParams{};
  s.labels[1] = one;
  s.labels[2] = two;
  return s;
}

void check_same_as_fresh(const Illustration& cached, const Volume& volume, const Segmentation& seg, const Camera& cam,
                         const Style& style) {
  const Illustration fresh = illustrate(volume, seg, cam, style);
  CHECK(dump_drawing(cached.drawing) == dump_drawing(fresh.drawing));
  REQUIRE(cached.techniques.size() == fresh.techniques.size());
  for (std::size_t i = 0; i < fresh.techniques.size(); ++i) {
    CHECK(cached.techniques[i].name == fresh.techniques[i].name);
    CHECK(std::equal(cached.techniques[i].ink.pixels().begin(), cached.techniques[i].ink.pixels().end(),
                     fresh.techniques[i].ink.pixels().begin()));
  }
}

}  // namespace

TEST_CASE("The cache recomputes only what a change touches and always equals a fresh run", "[illustrate][cache]") {
  const auto [volume, seg] = two_balls();
  Style style = every_technique();
  Camera cam = default_camera(volume, seg, style, ViewPreset::Anterior);
  IllustrationCache cache;

  const Illustration& first = cache.update(volume, seg, 1, cam, style);
  CHECK(cache.last_run().cast);
  CHECK(cache.last_run().lit);
  CHECK(cache.last_run().edges);
  const int layers = cache.last_run().layers_made;
  CHECK(layers == 6);  // 2 shading + 1 copper plate + 1 stipple + 2 outline
  CHECK(cache.last_run().layers_reused == 0);
  check_same_as_fresh(first, volume, seg, cam, style);

  SECTION("nothing changed: nothing is recomputed") {
    cache.update(volume, seg, 1, cam, style);
    CHECK_FALSE(cache.last_run().cast);
    CHECK_FALSE(cache.last_run().lit);
    CHECK_FALSE(cache.last_run().edges);
    CHECK(cache.last_run().layers_made == 0);
    CHECK(cache.last_run().layers_reused == layers);
  }
  SECTION("one label's copper-plate spacing: that layer only") {
    style.labels[1].copperplate->spacing_mm *= 1.5;
    const Illustration& ill = cache.update(volume, seg, 1, cam, style);
    CHECK_FALSE(cache.last_run().cast);
    CHECK_FALSE(cache.last_run().lit);
    CHECK(cache.last_run().layers_made == 1);
    CHECK(cache.last_run().layers_reused == layers - 1);
    check_same_as_fresh(ill, volume, seg, cam, style);
  }
  SECTION("the light: the light map and every layer, but neither rays nor edges") {
    style.light.theta_deg = 40;
    const Illustration& ill = cache.update(volume, seg, 1, cam, style);
    CHECK_FALSE(cache.last_run().cast);
    CHECK(cache.last_run().lit);
    CHECK_FALSE(cache.last_run().edges);
    CHECK(cache.last_run().layers_made == layers);
    check_same_as_fresh(ill, volume, seg, cam, style);
  }
  SECTION("a global outline parameter: the edges and the outline layers") {
    style.outline.depth_jump_percent *= 2;
    const Illustration& ill = cache.update(volume, seg, 1, cam, style);
    CHECK_FALSE(cache.last_run().cast);
    CHECK_FALSE(cache.last_run().lit);
    CHECK(cache.last_run().edges);
    CHECK(cache.last_run().layers_made == 2);
    check_same_as_fresh(ill, volume, seg, cam, style);
  }
  SECTION("switching a technique off and on again reuses the memo") {
    style.labels[2].stipple.reset();
    const Illustration& off = cache.update(volume, seg, 1, cam, style);
    CHECK(cache.last_run().layers_made == 0);
    CHECK(off.drawing.layers.size() == static_cast<std::size_t>(layers - 1));
    check_same_as_fresh(off, volume, seg, cam, style);
    style.labels[2].stipple = StippleParams{};
    cache.update(volume, seg, 1, cam, style);
    CHECK(cache.last_run().layers_made == 0);
    CHECK(cache.last_run().layers_reused == layers);
  }
  SECTION("the camera or the segmentation version: everything again") {
    cam.extent_mm *= 1.1;
    const Illustration& ill = cache.update(volume, seg, 1, cam, style);
    CHECK(cache.last_run().cast);
    CHECK(cache.last_run().layers_made == layers);
    check_same_as_fresh(ill, volume, seg, cam, style);
    cache.update(volume, seg, 2, cam, style);
    CHECK(cache.last_run().cast);
  }
  SECTION("the seed: the seeded layers (copper plate is unseeded but takes it), not the shading") {
    style.seed = 7;
    const Illustration& ill = cache.update(volume, seg, 1, cam, style);
    CHECK_FALSE(cache.last_run().cast);
    CHECK(cache.last_run().layers_made == 4);  // copper plate, stipple and the two outlines
    check_same_as_fresh(ill, volume, seg, cam, style);
  }
}

TEST_CASE("A set cancel flag stops the run with Cancelled and the cache stays usable", "[illustrate][cache]") {
  const auto [volume, seg] = two_balls();
  const Style style = every_technique();
  const Camera cam = default_camera(volume, seg, style, ViewPreset::Anterior);
  IllustrationCache cache;
  std::atomic<bool> cancel{true};
  CHECK_THROWS_AS(cache.update(volume, seg, 1, cam, style, {}, &cancel), Cancelled);
  // Cancelled inside the ray cast: its threads stop taking rows.
  std::atomic<bool> late{false};
  int calls = 0;
  const StageProgressFn stop_while_casting = [&](const std::string& stage, double) {
    if (stage == "ray casting" && ++calls == 1) late = true;
  };
  CHECK_THROWS_AS(cache.update(volume, seg, 1, cam, style, stop_while_casting, &late), Cancelled);
  cancel = false;
  const Illustration& ill = cache.update(volume, seg, 1, cam, style, {}, &cancel);
  CHECK(cache.last_run().cast);
  check_same_as_fresh(ill, volume, seg, cam, style);
}

TEST_CASE("Bad technique parameters still name the label's key path through the cache", "[illustrate][cache]") {
  const auto [volume, seg] = two_balls();
  Style style = every_technique();
  const Camera cam = default_camera(volume, seg, style, ViewPreset::Anterior);
  IllustrationCache cache;
  cache.update(volume, seg, 1, cam, style);
  style.labels[2].stipple->spacing_mm = -1;
  try {
    cache.update(volume, seg, 1, cam, style);
    FAIL("a negative stipple spacing was accepted");
  } catch (const InputError& e) {
    CHECK(e.field().rfind("labels.2.stipple", 0) == 0);
  }
  // The failed layer is not cached as done: fixing it makes it again.
  style.labels[2].stipple->spacing_mm = 0.5;
  cache.update(volume, seg, 1, cam, style);
  CHECK(cache.last_run().layers_made == 1);
}
