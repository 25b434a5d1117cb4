// Classification functions: presets, evaluation and the opacity-corrected lookup table.
#include "transfer_function.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace siv::viewer {
namespace {

using Polyline = std::array<TfPoint, kTfPoints>;

Polyline ramp(float x0, float x1, float y0, float y1) {
  // Five points: flat y0 up to x0, linear to y1 at x1, flat after; the inner points sit on the ramp.
  Polyline p{};
  p[0] = {0, y0};
  for (int i = 1; i < kTfPoints - 1; ++i) {
    const float t = static_cast<float>(i - 1) / static_cast<float>(kTfPoints - 3);
    p[static_cast<std::size_t>(i)] = {x0 + t * (x1 - x0), y0 + t * (y1 - y0)};
  }
  p[kTfPoints - 1] = {1, y1};
  return p;
}

float eval_polyline(const Polyline& p, float x) {
  if (x <= p[0].x) return p[0].y;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (x <= p[i].x) {
      const float w = p[i].x - p[i - 1].x;
      const float t = w > 0 ? (x - p[i - 1].x) / w : 1.0f;
      return p[i - 1].y + t * (p[i].y - p[i - 1].y);
    }
  }
  return p.back().y;
}

float x_of(const TransferFunction& tf, double value) {
  return static_cast<float>((value - tf.lo_value) / (tf.hi_value - tf.lo_value));
}

}  // namespace

std::string_view preset_name(TfPreset p) {
  switch (p) {
    case TfPreset::Ramps: return "ramps";
    case TfPreset::Bone: return "bone";
    case TfPreset::SoftTissue: return "soft-tissue";
  }
  return "?";
}

std::optional<TfPreset> preset_from_name(std::string_view name) {
  for (TfPreset p : {TfPreset::Ramps, TfPreset::Bone, TfPreset::SoftTissue})
    if (name == preset_name(p)) return p;
  return std::nullopt;
}

TransferFunction make_preset(TfPreset preset, double lo, double hi) {
  TransferFunction tf;
  tf.lo_value = lo;
  tf.hi_value = hi > lo ? hi : lo + 1;
  const auto x = [&](double v) { return std::clamp(static_cast<float>((v - tf.lo_value) / (tf.hi_value - tf.lo_value)), 0.0f, 1.0f); };
  auto& c = tf.channels;
  switch (preset) {
    case TfPreset::Ramps:
      for (auto& ch : c) ch = ramp(0, 1, 0, 1);
      c[3] = ramp(0, 1, 0, 0.25f);
      break;
    case TfPreset::Bone:  // W 1000, L 700: 200..1200 HU
      c[0] = ramp(x(200), x(1200), 0.75f, 1.0f);
      c[1] = ramp(x(200), x(1200), 0.62f, 0.98f);
      c[2] = ramp(x(200), x(1200), 0.45f, 0.92f);
      c[3] = ramp(x(200), x(1200), 0.0f, 0.3f);
      break;
    case TfPreset::SoftTissue:  // W 400, L 40: -160..240 HU
      c[0] = ramp(x(-160), x(240), 0.80f, 1.0f);
      c[1] = ramp(x(-160), x(240), 0.45f, 0.85f);
      c[2] = ramp(x(-160), x(240), 0.35f, 0.75f);
      c[3] = ramp(x(-160), x(240), 0.0f, 0.08f);
      break;
  }
  return tf;
}

void tidy(TransferFunction& tf, TfChannel channel, int moved) {
  auto& p = tf.channels[static_cast<std::size_t>(channel)];
  const auto m = static_cast<std::size_t>(std::clamp(moved, 0, kTfPoints - 1));
  for (auto& q : p) q.y = std::clamp(q.y, 0.0f, 1.0f);
  p.front().x = 0;
  p.back().x = 1;
  if (m > 0 && m + 1 < p.size()) p[m].x = std::clamp(p[m].x, 0.0f, 1.0f);
  for (std::size_t i = m + 1; i < p.size(); ++i) p[i].x = std::max(p[i].x, p[i - 1].x);
  for (std::size_t i = m; i-- > 0;) p[i].x = std::min(p[i].x, p[i + 1].x);
  p.front().x = 0;
  p.back().x = 1;
}

std::array<float, 4> evaluate(const TransferFunction& tf, double value) {
  const float x = x_of(tf, value);
  std::array<float, 4> out{};
  for (std::size_t c = 0; c < 3; ++c) out[c] = eval_polyline(tf.channels[c], x);
  out[3] = opacity(tf, value);
  return out;
}

float opacity(const TransferFunction& tf, double value) {
  const float x = x_of(tf, value);
  if (tf.use_power_alpha) return tf.power_scale * std::pow(std::clamp(x, 0.0f, 1.0f), tf.power_exponent);
  return eval_polyline(tf.channels[3], x);
}

std::vector<std::array<float, 4>> tf_table(const TransferFunction& tf, int size, double step_ratio) {
  std::vector<std::array<float, 4>> t(static_cast<std::size_t>(std::max(size, 2)));
  const double n = static_cast<double>(t.size() - 1);
  for (std::size_t i = 0; i < t.size(); ++i) {
    auto c = evaluate(tf, tf.lo_value + (tf.hi_value - tf.lo_value) * static_cast<double>(i) / n);
    const double a = std::clamp(static_cast<double>(c[3]), 0.0, 1.0);
    c[3] = static_cast<float>(1 - std::pow(1 - a, step_ratio));
    t[i] = c;
  }
  return t;
}

std::string to_string(const TransferFunction& tf) {
  std::ostringstream s;
  s << "classification over " << tf.lo_value << ".." << tf.hi_value;
  if (tf.use_power_alpha) s << ", alpha = " << tf.power_scale << " V^" << tf.power_exponent;
  s << ", alpha points";
  for (const auto& p : tf.channels[3]) s << " (" << p.x << ", " << p.y << ")";
  return s.str();
}

}  // namespace siv::viewer
