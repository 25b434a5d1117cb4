// Style edits through the style's JSON and the strict reader.
#include "style_edit.h"

#include <algorithm>
#include <charconv>
#include <map>

#include "core/error.h"

namespace siv::viewer {
namespace {

using json = nlohmann::json;

bool has(const LabelStyle& ls, Technique t) {
  switch (t) {
    case Technique::Shading: return ls.shading.has_value();
    case Technique::Outline: return ls.outline.has_value();
    case Technique::Copperplate: return ls.copperplate.has_value();
    case Technique::Hatching: return ls.hatching.has_value();
    case Technique::Stipple: return ls.stipple.has_value();
  }
  return false;
}

bool inherits(const LabelStyle& ls, Technique t) {
  switch (t) {
    case Technique::Shading: return ls.inherits_shading;
    case Technique::Outline: return ls.inherits_outline;
    case Technique::Copperplate: return ls.inherits_copperplate;
    case Technique::Hatching: return ls.inherits_hatching;
    case Technique::Stipple: return ls.inherits_stipple;
  }
  return false;
}

// A label's technique object as the style file writes it (null when the label has none).
json technique_object(const LabelStyle& ls, Technique t) {
  Style s;
  s.labels[1] = ls;
  return style_to_json(s)["labels"]["1"][technique_key(t)];
}

// The technique's default parameters as the style file writes them.
json fresh_technique_json(Technique t) {
  LabelStyle ls;
  switch (t) {
    case Technique::Shading: ls.shading = ShadingLabelParams{}; break;
    case Technique::Outline: ls.outline = OutlineLabelParams{}; break;
    case Technique::Copperplate: ls.copperplate = CopperplateParams{}; break;
    case Technique::Hatching: ls.hatching = HatchingParams{}; break;
    case Technique::Stipple: ls.stipple = StippleParams{}; break;
  }
  return technique_object(ls, t);
}

void check_label(int label) {
  if (label < 1 || label > 255) throw InputError("", "labels", "interest labels lie in 1..255, not " + std::to_string(label));
}

// Makes labels.N.T in `j` the label's own copy of its effective parameters (when it inherits them).
void own_technique(json& j, const Style& style, int label, Technique t) {
  json& entry = j["labels"][std::to_string(label)];
  if (entry.is_null()) entry = json::object();
  if (entry.contains(technique_key(t))) return;
  const json current = technique_json(style, label, t);
  entry[technique_key(t)] = current.is_null() ? json(false) : current;
}

}  // namespace

const char* technique_key(Technique t) {
  switch (t) {
    case Technique::Shading: return "shading";
    case Technique::Outline: return "outline";
    case Technique::Copperplate: return "copperplate";
    case Technique::Hatching: return "hatching";
    case Technique::Stipple: return "stipple";
  }
  return "shading";
}

const char* technique_title(Technique t) {
  switch (t) {
    case Technique::Shading: return "Shading";
    case Technique::Outline: return "Outline";
    case Technique::Copperplate: return "Copper plate";
    case Technique::Hatching: return "Hatching";
    case Technique::Stipple: return "Stippling";
  }
  return "Shading";
}

std::optional<Technique> technique_from_key(std::string_view key) {
  for (Technique t : kTechniques)
    if (key == technique_key(t)) return t;
  return std::nullopt;
}

bool technique_on(const Style& style, int label, Technique t) {
  const LabelStyle ls = style.label_style(label);
  return ls.draw && has(ls, t);
}

bool technique_inherited(const Style& style, int label, Technique t) {
  const auto it = style.labels.find(label);
  return it == style.labels.end() || inherits(it->second, t);
}

json technique_json(const Style& style, int label, Technique t) {
  check_label(label);
  const LabelStyle ls = style.label_style(label);
  if (!has(ls, t)) return nullptr;
  return technique_object(ls, t);
}

Style set_technique(const Style& style, int label, Technique t, bool on, const json* remembered) {
  check_label(label);
  json j = style_to_json(style);
  json& entry = j["labels"][std::to_string(label)];
  if (entry.is_null()) entry = json::object();
  if (on) {
    // Its own parameters if it has them, else those labels.default gives (what it showed before it was
    // switched off, when it inherited), else the technique's defaults.
    json current = technique_json(style, label, t);
    if (current.is_null() && remembered && remembered->is_object()) current = *remembered;
    if (current.is_null() && style.default_label && has(*style.default_label, t)) current = technique_object(*style.default_label, t);
    entry[technique_key(t)] = current.is_null() ? fresh_technique_json(t) : current;
    entry["draw"] = true;
  } else {
    entry[technique_key(t)] = false;
  }
  return parse_style(j);
}

Style set_style_value(const Style& style, std::string_view path, const json& value) {
  json j = style_to_json(style);
  std::vector<std::string> keys;
  for (std::size_t b = 0; b <= path.size();) {
    const std::size_t e = std::min(path.find('.', b), path.size());
    keys.emplace_back(path.substr(b, e - b));
    b = e + 1;
  }
  const std::string where(path);
  if (keys.empty() || keys.front().empty()) throw InputError("", where, "name a key (e.g. light.theta_deg)");
  // labels.N.TECHNIQUE...: the label's own copy first.
  if (keys.size() >= 3 && keys[0] == "labels" && keys[1] != "default") {
    int label = 0;
    const auto [p, ec] = std::from_chars(keys[1].data(), keys[1].data() + keys[1].size(), label);
    if (ec != std::errc() || p != keys[1].data() + keys[1].size()) throw InputError("", where, "labels are numbers 1..255 or \"default\"");
    check_label(label);
    if (const auto t = technique_from_key(keys[2])) own_technique(j, style, label, *t);
  }
  json* node = &j;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    json& next = (*node)[keys[i]];
    if (next.is_null()) next = json::object();
    if (!next.is_object()) throw InputError("", where, "\"" + keys[i] + "\" holds no keys (it is " + std::string(next.type_name()) + ")");
    node = &next;
  }
  (*node)[keys.back()] = value;
  return parse_style(j);
}

json parse_value_word(std::string_view word) {
  const json v = json::parse(word, nullptr, false);
  if (!v.is_discarded()) return v;
  return std::string(word);
}

const std::vector<std::string>& enum_choices(std::string_view key) {
  static const std::map<std::string, std::vector<std::string>, std::less<>> table = {
      {"surface", {"isosurface", "subvoxel", "nearest"}},
      {"gradient", {"regression", "central_difference"}},
      {"normals", {"mask", "volume"}},
      {"orientation", {"static", "normal", "curvature"}},
      {"axis", {"x", "y", "z", "view"}},
      {"spacing_mode", {"world", "page"}},
      {"dominance", {"depth", "normal"}},
      {"background", {"white", "black"}},
  };
  static const std::vector<std::string> none;
  const auto it = table.find(key);
  return it == table.end() ? none : it->second;
}

std::vector<LabelRow> label_rows(const Style& style, const Segmentation& segmentation) {
  std::vector<int> used;
  for (const Segment& s : segmentation.segments)
    if (s.interest_label >= 1 && s.interest_label <= 255 && std::find(used.begin(), used.end(), s.interest_label) == used.end())
      used.push_back(s.interest_label);
  std::sort(used.begin(), used.end());
  std::vector<LabelRow> rows;
  for (int l : used) {
    std::string name = style.label_style(l).name;
    if (name.empty())
      for (const Segment& s : segmentation.segments)
        if (s.interest_label == l) name += (name.empty() ? "" : "+") + s.name;
    rows.push_back({l, name});
  }
  return rows;
}

}  // namespace siv::viewer
