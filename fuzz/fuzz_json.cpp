// libFuzzer target for SIV's JSON files, through parse_json_strict (src/io/json_reader): a style
// (parse_style), a session (read_session, then the camera and style it holds) or a camera
// (camera_from_json). Any text must be read or refused with a siv::Error, and what is read, written back,
// must read back the same.
// Input: byte 0 picks the reader (0 style, 1 session, 2 camera, modulo 3), the rest is the JSON text.
// Seeds: fuzz/corpus/json, the presets and examples with a selector byte in front (make_fuzz_seeds.cpp).
#include <cmath>
#include <string>

#include "camera/camera.h"
#include "fuzz_input.h"
#include "io/json_reader.h"
#include "session/session.h"
#include "style/style.h"

namespace {

void fuzz_style(const nlohmann::json& json, const std::filesystem::path& file) {
  siv::Style style;
  if (!siv::fuzz::returns_or_throws_error([&] { style = siv::parse_style(json, file); })) return;
  try {
    if (!(siv::parse_style(siv::style_to_json(style), file) == style)) __builtin_trap();  // style.h promises equality
  } catch (const siv::Error&) {
    __builtin_trap();  // SIV wrote a style it cannot read
  }
}

bool nearly_equal(double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); }

void fuzz_camera(const nlohmann::json& json, const std::filesystem::path& file) {
  siv::Camera c;
  if (!siv::fuzz::returns_or_throws_error([&] { c = siv::camera_from_json(json, file); })) return;
  siv::Camera d;
  try {
    d = siv::camera_from_json(siv::camera_to_json(c), file);
  } catch (const siv::Error&) {
    __builtin_trap();  // SIV wrote a camera it cannot read
  }
  // The rotation may be renormalised once more, so numbers compare within rounding.
  const bool same = c.projection == d.projection && c.width_px == d.width_px && c.height_px == d.height_px &&
                    nearly_equal(c.extent_mm, d.extent_mm) && nearly_equal(c.fov_deg, d.fov_deg) && nearly_equal(c.distance_mm, d.distance_mm) &&
                    c.centre_mm.isApprox(d.centre_mm, 1e-12) && std::abs(std::abs(c.world_from_camera.dot(d.world_from_camera)) - 1) <= 1e-12;
  if (!same) __builtin_trap();
}

void fuzz_session(const std::uint8_t* text, std::size_t size) {
  static const auto path = siv::fuzz::scratch_folder() / "input.session.json";
  static const auto back = siv::fuzz::scratch_folder() / "back.session.json";
  if (!siv::fuzz::write_input(path, text, size)) return;
  siv::Session s;
  if (!siv::fuzz::returns_or_throws_error([&] { s = siv::read_session(path); })) return;
  if (s.camera.is_object()) fuzz_camera(s.camera, path);
  if (s.style.is_object()) fuzz_style(s.style, path);

  // Written back beside it, it reads back the same
  const std::string again = siv::session_json_text(s, back.parent_path());
  if (!siv::fuzz::write_input(back, reinterpret_cast<const std::uint8_t*>(again.data()), again.size())) return;
  try {
    if (!(siv::read_session(back) == s)) __builtin_trap();
  } catch (const siv::Error&) {
    __builtin_trap();  // SIV wrote a session it cannot read
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 3;
  if (which == 1) {
    fuzz_session(data + 1, size - 1);
    return 0;
  }
  const std::filesystem::path file = which == 0 ? "input.style.json" : "input.camera.json";
  nlohmann::json json;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (!siv::fuzz::returns_or_throws_error([&] { json = siv::parse_json_strict(text, file); })) return 0;
  if (which == 0)
    fuzz_style(json, file);
  else
    fuzz_camera(json, file);
  return 0;
}
