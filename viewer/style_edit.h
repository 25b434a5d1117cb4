// Editing a style from the illustration mode's panels and scripts (thesis 6.2.1, the command centre): the
// technique x interest-label matrix and single keys. Every edit goes through the style's JSON and back
// through the strict reader (style.h), so the viewer can set exactly what a style file can hold, and a bad
// value is refused with the same message `siv render --style` would give, naming the key path.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "segment/segmentation.h"
#include "style/style.h"

namespace siv::viewer {

// The techniques in the matrix's column order (the order illustrate() draws them, outline last on top is
// kept by the pipeline regardless).
enum class Technique { Shading, Outline, Copperplate, Hatching, Stipple };
inline constexpr std::array<Technique, 5> kTechniques{Technique::Shading, Technique::Outline, Technique::Copperplate,
                                                      Technique::Hatching, Technique::Stipple};
const char* technique_key(Technique t);    // the style file's key: "shading", "outline", "copperplate", ...
const char* technique_title(Technique t);  // for people: "Shading", "Outline", "Copper plate", "Hatching", "Stippling"
std::optional<Technique> technique_from_key(std::string_view key);

// Whether label N (1..255) gets the technique in the merged style.
bool technique_on(const Style& style, int label, Technique t);
// Whether label N's technique comes from "labels.default" (its own entry does not name it).
bool technique_inherited(const Style& style, int label, Technique t);

// The style with the technique switched on or off for label N, in the label's own entry (created if
// missing; its other techniques keep inheriting). Switched on, it takes `remembered` (the technique's object
// as technique_json gave it before it was switched off) when given, else labels.default's parameters, else
// the technique's defaults. The label's "draw" is set to true when on.
Style set_technique(const Style& style, int label, Technique t, bool on, const nlohmann::json* remembered = nullptr);

// The effective parameters of label N's technique as JSON (the style file's object), or null when off.
nlohmann::json technique_json(const Style& style, int label, Technique t);

// The style with one key set: `path` is dotted from the top ("light.theta_deg",
// "labels.1.copperplate.spacing_mm", "labels.2.copperplate.family.tilt_deg"). An inherited technique is
// first copied into the label's own entry, so editing one label never changes another. The result is read
// strictly: InputError (field = the key path) for an unknown key, a wrong type or a value out of range.
Style set_style_value(const Style& style, std::string_view path, const nlohmann::json& value);

// A script or text-field word as JSON: a number, true/false, null, a JSON array/object/string, else the
// word itself as a string ("page").
nlohmann::json parse_value_word(std::string_view word);

// The choices of an enumerated key, by its last name ("surface", "orientation", "axis", "spacing_mode",
// "background", ...); empty when the key is not an enumeration.
const std::vector<std::string>& enum_choices(std::string_view key);

// The interest labels the segmentation uses (1..255, ascending), with a name for each: the style's label
// name, else the segments carrying it joined by "+".
struct LabelRow {
  int label = 0;
  std::string name;
};
std::vector<LabelRow> label_rows(const Style& style, const Segmentation& segmentation);

}  // namespace siv::viewer
