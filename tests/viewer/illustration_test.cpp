// The viewer's illustration mode end to end under Xvfb: techniques switched on and off in the matrix and a
// parameter moved change the preview; the exported file equals `siv render` of the session the viewer saved
// (pixel for pixel), on a phantom and on the sample CT in the style of the thesis's figure 7.2; the gallery
// offers different pictures and adopting one changes the style; bad edits fail naming the key. Plus the
// style edits themselves, without a window.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>

#include "illustration_job.h"
#include "io/file_io.h"
#include "support/test_volumes.h"
#include "style/style.h"
#include "style_edit.h"
#include "support/raster_compare.h"
#include "viewer_support.h"

using namespace siv;
using namespace siv::test;

namespace {

// Pixels whose grey differs by more than 8 levels.
int differing(const GreyImage& a, const GreyImage& b) {
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  int n = 0;
  for (std::size_t i = 0; i < a.v.size(); ++i) n += std::abs(int(a.v[i]) - int(b.v[i])) > 8;
  return n;
}

int dark(const GreyImage& a) {
  int n = 0;
  for (auto v : a.v) n += v < 128;
  return n;
}

Style read_saved_style(const std::filesystem::path& session) {
  const auto j = nlohmann::json::parse(read_text_file(session));
  REQUIRE(j.contains("style"));
  return parse_style(j["style"], session);
}

// `siv render --session` of the session the viewer saved gives the viewer's exported PNG, pixel for pixel.
void check_same_as_siv_render(const std::filesystem::path& dir, const std::string& session, const GreyImage& exported) {
  const Run render = run(std::string(SIV_BINARY) + " render --session " + quoted(dir / session) + " -q -o " + quoted(dir / "cli.png"), dir);
  INFO(render.out << render.err);
  REQUIRE(render.status == 0);
  const GreyImage cli = read_png(dir / "cli.png");
  CHECK(cli.width == exported.width);
  CHECK(exported.v == cli.v);
}

}  // namespace

TEST_CASE("Style edits go through the strict reader and keep other labels as they were", "[model]") {
  Style s = read_style(resolve_style_path("engraving", preset_search_dirs()));
  REQUIRE(viewer::technique_on(s, 1, viewer::Technique::Copperplate));
  REQUIRE(viewer::technique_inherited(s, 1, viewer::Technique::Copperplate));
  // Off for label 1 only: label 2 keeps the default's copper plate.
  const Style off = viewer::set_technique(s, 1, viewer::Technique::Copperplate, false);
  CHECK_FALSE(viewer::technique_on(off, 1, viewer::Technique::Copperplate));
  CHECK(viewer::technique_on(off, 2, viewer::Technique::Copperplate));
  CHECK(viewer::technique_on(off, 1, viewer::Technique::Outline));  // still inherited
  // On again: the parameters it had.
  const Style on = viewer::set_technique(off, 1, viewer::Technique::Copperplate, true);
  CHECK(on.label_style(1).copperplate == s.label_style(1).copperplate);
  CHECK_FALSE(viewer::technique_inherited(on, 1, viewer::Technique::Copperplate));
  // A label's own parameters, switched off and on again with what technique_json gave before: back as they were.
  const Style own = viewer::set_style_value(s, "labels.1.copperplate.spacing_mm", 1.7);
  const nlohmann::json remembered = viewer::technique_json(own, 1, viewer::Technique::Copperplate);
  const Style own_off = viewer::set_technique(own, 1, viewer::Technique::Copperplate, false);
  CHECK(viewer::set_technique(own_off, 1, viewer::Technique::Copperplate, true, &remembered).label_style(1).copperplate->spacing_mm == 1.7);
  CHECK(viewer::set_technique(own_off, 1, viewer::Technique::Copperplate, true).label_style(1).copperplate->spacing_mm ==
        s.label_style(1).copperplate->spacing_mm);  // without it: labels.default's
  // Stippling was never on: it comes with its defaults.
  const Style dots = viewer::set_technique(s, 2, viewer::Technique::Stipple, true);
  CHECK(dots.label_style(2).stipple == StippleParams{});
  // A key of an inherited technique: copied to the label first, so label 2 is untouched.
  const Style wide = viewer::set_style_value(s, "labels.1.copperplate.spacing_mm", 1.5);
  CHECK(wide.label_style(1).copperplate->spacing_mm == 1.5);
  CHECK(wide.label_style(2).copperplate->spacing_mm == s.label_style(2).copperplate->spacing_mm);
  CHECK(viewer::set_style_value(s, "light.theta_deg", 30).light.theta_deg == 30);
  CHECK(viewer::set_style_value(s, "labels.1.copperplate.family.axis", "x").label_style(1).copperplate->family.axis == PlaneAxis::X);
  // Refusals name the key path.
  const auto refused = [&](const std::string& path, const nlohmann::json& v, const std::string& field) {
    try {
      (void)viewer::set_style_value(s, path, v);
      FAIL("accepted " << path << " = " << v.dump());
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.field().find(field) != std::string::npos);
    }
  };
  refused("labels.1.copperplate.spacing_mm", -1, "labels.1.copperplate.spacing_mm");
  refused("light.theta_deg", "high", "light.theta_deg");
  refused("light.brightness", 1, "light");
  refused("labels.1.copperplate.family.axis", "w", "labels.1.copperplate.family.axis");
  refused("labels.0.outline.width_pt", 1, "labels");
  CHECK(viewer::parse_value_word("0.5") == nlohmann::json(0.5));
  CHECK(viewer::parse_value_word("true") == nlohmann::json(true));
  CHECK(viewer::parse_value_word("page") == nlohmann::json("page"));
}

TEST_CASE("The worker runs previews in the background, keeps only the latest waiting one, and cancels", "[model]") {
  const auto [volume, seg] = test::two_touching_balls({48, 32, 32});
  const auto shared = std::make_shared<const Segmentation>(seg);
  Style style;
  style.default_label = LabelStyle{};
  style.default_label->shading = ShadingLabelParams{};
  style.default_label->outline = OutlineLabelParams{};
  viewer::LiveRequest q;
  q.style = style;
  q.view = default_camera(volume, seg, style);
  q.segmentation = shared;
  q.segmentation_version = 1;
  q.preview_px = 96;
  viewer::IllustrationWorker worker(volume);
  // Three previews at once: the first may already run; of the two waiting only the last is kept.
  std::vector<std::uint64_t> ids;
  for (double theta : {30.0, 60.0, 90.0}) {
    q.style.light.theta_deg = theta;
    ids.push_back(worker.submit(q));
  }
  worker.wait_idle();
  const auto results = worker.take_results();
  REQUIRE(!results.empty());
  CHECK(results.size() <= 2);
  CHECK(results.back().id == ids.back());
  CHECK(results.back().style.light.theta_deg == 90);
  CHECK(results.back().error.empty());
  CHECK(results.back().camera.width_px == 96);
  // The panels: final, label map, light, blurred light, three edge pictures, a picture per technique layer.
  std::vector<std::string> titles;
  for (const auto& p : results.back().panels) titles.push_back(p.title);
  CHECK(titles.size() == 7 + 4);
  CHECK(titles.front() == "Final");
  CHECK(std::find(titles.begin(), titles.end(), "left ball/outline") != titles.end());
  REQUIRE(results.back().legend.size() == 2);
  CHECK(results.back().legend[1].name == "right ball");
  // The same style again: nothing is remade.
  worker.submit(q);
  worker.wait_idle();
  const auto again = worker.take_results();
  REQUIRE(again.size() == 1);
  CHECK(again[0].stats.layers_made == 0);
  CHECK_FALSE(again[0].stats.cast);
  // A large export cancelled at once finishes as cancelled and writes nothing.
  const auto dir = scratch("worker_cancel");
  viewer::LiveRequest big = q;
  big.kind = viewer::LiveRequest::Kind::Export;
  big.style.gbuffer.size_px = 4096;
  big.outputs = {dir / "big.png"};
  // Every job cancel() stops or drops says so: the export and the preview queued behind it.
  const std::uint64_t big_id = worker.submit(big);
  const std::uint64_t behind_id = worker.submit(q);
  worker.cancel();
  worker.wait_idle();
  const auto cancelled = worker.take_results();
  REQUIRE(cancelled.size() == 2);
  for (const auto& r : cancelled) {
    CHECK(r.cancelled);
    CHECK((r.id == big_id || r.id == behind_id));
  }
  CHECK_FALSE(std::filesystem::exists(dir / "big.png"));
  // A gallery of a changed style runs through the preview's cache; the next preview must not show the panels
  // of the one before the gallery for the stages the gallery remade (the light, here).
  viewer::LiveRequest lit = q;
  lit.style.light.theta_deg = 40;
  viewer::LiveRequest gallery = lit;
  gallery.kind = viewer::LiveRequest::Kind::Gallery;
  gallery.gallery_count = 2;
  worker.submit(gallery);
  worker.wait_idle();
  worker.take_results();
  worker.submit(lit);
  worker.wait_idle();
  const auto after = worker.take_results();
  REQUIRE(after.size() == 1);
  viewer::IllustrationWorker fresh(volume);
  fresh.submit(lit);
  fresh.wait_idle();
  const auto truth = fresh.take_results();
  REQUIRE(truth.size() == 1);
  REQUIRE(after[0].panels.size() == truth[0].panels.size());
  for (std::size_t i = 0; i < truth[0].panels.size(); ++i) {
    INFO("panel " << truth[0].panels[i].title);
    CHECK(after[0].panels[i].image.rgba == truth[0].panels[i].image.rgba);
  }
  // A bad parameter comes back as an error naming the key, not a crash.
  viewer::LiveRequest bad = q;
  bad.style.default_label->outline->width_pt = -1;
  worker.submit(bad);
  worker.wait_idle();
  const auto failed = worker.take_results();
  REQUIRE(failed.size() == 1);
  CHECK(failed[0].error.find("outline") != std::string::npos);
}

TEST_CASE("Switching techniques and moving a parameter change the preview; the export equals siv render of the saved session",
          "[viewer][gl][illustrate]") {
  const auto dir = scratch("illustrate_ball");
  const auto ball = write_ball(dir);
  const std::string d = dir.string() + "/";
  const std::string script = "load " + ball.string() + "\nsize 400 400\nview anterior\nrotate x -20\nseed 32 32 16\ntolerance 100\n"
                             "grow-new ball\nlabel 1\nmode illustrate\nstyle default\nset gbuffer.size_px 300\npreview-size 200\n"
                             "screenshot " + d + "shaded.png\n"
                             "technique 1 copperplate on\nscreenshot " + d + "copper.png\n"
                             "set labels.1.copperplate.spacing_mm 2.5\nscreenshot " + d + "sparse.png\n"
                             "technique 1 shading off\nlight 50 30\nscreenshot " + d + "lines.png\n"
                             "panel Labels\nscreenshot " + d + "labels.png\npanel Final\n"
                             "export " + d + "viewer.png\nexport " + d + "viewer.pdf\nsave-session " + d + "ball.session.json\n";
  const Run r = siv::test::viewer(dir, script);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("exported") != std::string::npos);
  // Each preview line reports what was made again: a technique's parameter never casts rays again.
  CHECK(std::regex_search(r.out, std::regex("preview \\d+ x \\d+: \\d+ ms \\(ray cast")));
  CHECK(std::regex_search(r.out, std::regex("preview \\d+ x \\d+: \\d+ ms \\(1 layers made")));

  const GreyImage shaded = read_png(dir / "shaded.png"), copper = read_png(dir / "copper.png"), sparse = read_png(dir / "sparse.png"),
                  lines = read_png(dir / "lines.png");
  CHECK(shaded.width == 200);
  CHECK(differing(shaded, copper) > 500);  // copper-plate lines over the shading
  CHECK(differing(copper, sparse) > 300);  // wider spacing, fewer lines
  CHECK(dark(copper) > dark(sparse));
  CHECK(differing(sparse, lines) > 1000);  // the wash gone
  // The label map: the ball in label 1's colour at the centre, no-hit grey in the corner.
  const auto labels_rgb = read_png(dir / "labels.png");
  CHECK(labels_rgb.at(labels_rgb.width / 2, labels_rgb.height / 2) != labels_rgb.at(2, 2));

  // The session holds the camera and the style as exported; siv render of it draws the same picture.
  const Style saved = read_saved_style(dir / "ball.session.json");
  CHECK(saved.gbuffer.size_px == 300);
  CHECK_FALSE(saved.label_style(1).shading.has_value());
  REQUIRE(saved.label_style(1).copperplate.has_value());
  CHECK(saved.label_style(1).copperplate->spacing_mm == 2.5);
  CHECK(saved.light.theta_deg == 50);
  const GreyImage exported = read_png(dir / "viewer.png");
  check_same_as_siv_render(dir, "ball.session.json", exported);
  CHECK(dark(exported) > 200);
  CHECK(read_text_file(dir / "viewer.pdf").rfind("%PDF", 0) == 0);
}

TEST_CASE("On the sample CT: skull in copper plate and outline, soft tissue as outline, as the thesis's figure 7.2",
          "[viewer][gl][illustrate]") {
  const auto dir = scratch("illustrate_ct");
  const std::string d = dir.string() + "/";
  const std::string script = "load " + std::string(SIV_SAMPLE_CT) + "\nsize 500 500\nview anterior\n"
                             "seed 64 128 54\nrange 300 3100\ngrow-new skull\nlabel 1\n"
                             "seed 150 100 54\ntolerance 8\ngrow-new brain\nlabel 2\n"
                             "mode illustrate\nstyle engraving\nset gbuffer.size_px 400\npreview-size 256\n"
                             "technique 2 copperplate off\ntechnique 2 outline on\nwait\n"
                             "gallery 4\nadopt 2\nwait\n"
                             "export " + d + "fig72.png\nsave-session " + d + "fig72.session.json\n";
  const Run r = siv::test::viewer(dir, script);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  // The gallery listed four different variations and one was adopted.
  CHECK(std::regex_search(r.out, std::regex("gallery 4: ")));
  CHECK(r.out.find("adopted ") != std::string::npos);
  const Style saved = read_saved_style(dir / "fig72.session.json");
  CHECK(saved.label_style(1).copperplate.has_value());
  CHECK(saved.label_style(1).outline.has_value());
  CHECK_FALSE(saved.label_style(2).copperplate.has_value());
  CHECK(saved.label_style(2).outline.has_value());
  const GreyImage exported = read_png(dir / "fig72.png");
  check_same_as_siv_render(dir, "fig72.session.json", exported);
  CHECK(dark(exported) > 2000);
}

TEST_CASE("Bad illustration edits fail naming the key, and exports never overwrite unasked", "[viewer][gl][errors]") {
  const auto dir = scratch("illustrate_errors");
  const auto ball = write_ball(dir);
  const std::string head = "load " + ball.string() + "\nsize 300 300\nseed 32 32 16\ntolerance 100\ngrow-new ball\nmode illustrate\n"
                           "set gbuffer.size_px 128\npreview-size 128\n";
  SECTION("a value out of range") {
    const Run r = siv::test::viewer(dir, head + "set labels.1.copperplate.spacing_mm -1\n");
    CHECK(r.status == 2);
    CHECK(r.err.find("labels.1.copperplate.spacing_mm") != std::string::npos);
    CHECK(r.err.find("line 9") != std::string::npos);
  }
  SECTION("an unknown technique is refused before anything runs") {
    const Run r = siv::test::viewer(dir, head + "technique 1 watercolour on\n");
    CHECK(r.status == 2);
    CHECK(r.err.find("line 9") != std::string::npos);
    CHECK(r.err.find("watercolour") != std::string::npos);
    CHECK(r.out.find("opened") == std::string::npos);
  }
  SECTION("an export onto an existing file") {
    const auto out = dir / "taken.svg";
    std::ofstream(out) << "mine";
    const Run r = siv::test::viewer(dir, head + "export " + out.string() + "\n");
    CHECK(r.status == 2);
    CHECK(r.err.find("already exists") != std::string::npos);
    CHECK(read_text_file(out) == "mine");
    const Run forced = siv::test::viewer(dir, head + "export " + out.string() + " force\n");
    INFO(forced.out << forced.err);
    CHECK(forced.status == 0);
    CHECK(read_text_file(out).find("<svg") != std::string::npos);
  }
}
