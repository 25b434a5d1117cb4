// Classification (thesis 5.2.4): four piecewise-linear functions of intensity for red, green, blue and
// opacity, each a polyline through five points that the user drags in small graphs, or opacity as the
// power function alpha = V^e (Ebert and Rheingans); CT window presets. Evaluated into a lookup table that
// the slicer's fragment shader reads after trilinear interpolation of the intensity (post-classification).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

namespace siv::viewer {

inline constexpr int kTfPoints = 5;  // points per function

struct TfPoint {
  float x = 0;  // intensity, 0..1 across [TransferFunction::lo_value, hi_value]; ascending within a function
  float y = 0;  // the channel's value there, 0..1
};

enum class TfChannel { Red = 0, Green = 1, Blue = 2, Alpha = 3 };

struct TransferFunction {
  double lo_value = 0, hi_value = 1;  // volume units (HU) that x = 0 and x = 1 stand for; lo < hi
  std::array<std::array<TfPoint, kTfPoints>, 4> channels{};  // red, green, blue, alpha; constant outside [0, 1]
  bool use_power_alpha = false;  // alpha = V^e instead of the alpha polyline, V = x clamped to [0, 1]
  float power_exponent = 2;      // e > 0
  float power_scale = 1;         // the power function's maximum opacity, 0..1
  friend bool operator==(const TransferFunction&, const TransferFunction&) = default;
};

enum class TfPreset { Ramps, Bone, SoftTissue };
std::string_view preset_name(TfPreset p);  // "ramps", "bone", "soft-tissue"
std::optional<TfPreset> preset_from_name(std::string_view name);

// The thesis's initial state (linear ramps over the volume's range) or a CT window: bone (W 1000 / L 700,
// 200..1200 HU, ivory), soft tissue (W 400 / L 40, -160..240 HU, faint red skin and flesh). `lo`..`hi` is the
// volume's value range; the graphs span it.
TransferFunction make_preset(TfPreset preset, double lo, double hi);

// Keeps every function's points ascending in x and inside [0, 1] after a drag (point `moved` of `channel`
// wins against its neighbours).
void tidy(TransferFunction& tf, TfChannel channel, int moved);

// Red, green, blue, alpha at a value in volume units (alpha per reference sample distance).
std::array<float, 4> evaluate(const TransferFunction& tf, double value);
float opacity(const TransferFunction& tf, double value);

// `size` entries over [lo_value, hi_value]; alpha corrected for slices `step_ratio` reference distances
// apart: 1 - (1 - alpha)^step_ratio. Not premultiplied.
std::vector<std::array<float, 4>> tf_table(const TransferFunction& tf, int size, double step_ratio);

// "bone 200..1200" style summary for the status line and failed checks.
std::string to_string(const TransferFunction& tf);

}  // namespace siv::viewer
