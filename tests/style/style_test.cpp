// Style files: round trips (hand-made and random styles), defaults for missing keys, every class of error
// naming the file and the key path, the merge of label entries over "labels.default", preset lookup, and
// the shipped default preset with its README.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "io/file_io.h"
#include "style/style.h"
#include "support/test_paths.h"

using namespace siv;
using json = nlohmann::json;

// Failed checks print styles as their JSON (STYLE.md habit 13).
namespace Catch {
template <>
struct StringMaker<siv::Style> {
  static std::string convert(const siv::Style& s) { return siv::style_to_json(s).dump(); }
};
template <>
struct StringMaker<siv::LabelStyle> {
  static std::string convert(const siv::LabelStyle& l) {
    std::ostringstream out;
    out << "{name \"" << l.name << "\", draw " << l.draw << ", shading ";
    if (l.shading)
      out << "{threshold " << l.shading->threshold << "}";
    else
      out << "off";
    out << ", inherits_shading " << l.inherits_shading << "}";
    return out.str();
  }
};
}  // namespace Catch

namespace {

// A label entry with shading and outline as given; hatching and stipple off, inherited like the outline.
LabelStyle make_label(std::string name, bool draw, std::optional<ShadingLabelParams> shading, bool inherits_shading,
                      std::optional<OutlineLabelParams> outline, bool inherits_outline) {
  LabelStyle l;
  l.name = std::move(name);
  l.draw = draw;
  l.shading = shading;
  l.inherits_shading = inherits_shading;
  l.outline = outline;
  l.inherits_outline = l.inherits_copperplate = l.inherits_hatching = l.inherits_stipple = inherits_outline;
  return l;
}

const std::filesystem::path kFile = "looks/test-style.json";

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::filesystem::path presets_dir() {
  return std::filesystem::path(SIV_SOURCE_DIR) / "share" / "presets";
}

// {"format": "siv-style"} with `value` set at the dotted key path (objects made on the way, also for
// numeric keys, which a JSON pointer would turn into array indices).
json with(const std::string& path, const json& value) {
  json j = {{"format", "siv-style"}};
  json* at = &j;
  std::istringstream keys(path);
  for (std::string key; std::getline(keys, key, '.');) at = &(*at)[key];
  *at = value;
  return j;
}

// The InputError that parse_style throws for `j`, or nullopt when it throws none.
std::optional<InputError> error_of(const json& j) {
  try {
    parse_style(j, kFile);
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// The error names the file and exactly this key path, and what() reads "FILE: PATH: ...".
void check_names(const json& j, const std::string& path) {
  INFO("style: " << j.dump());
  const std::optional<InputError> e = error_of(j);
  REQUIRE(e.has_value());
  INFO("what(): " << e->what());
  CHECK(e->file() == kFile);
  CHECK(e->field() == path);
  CHECK(std::string(e->what()).rfind(kFile.string() + ": " + path + ": ", 0) == 0);
}

std::string what_of(const json& j) {
  const std::optional<InputError> e = error_of(j);
  return e ? e->what() : "(no error)";
}

// A valid style with every field drawn at random inside its range (light.blur_sigma_px stays at its
// default: it is not part of the file).
Style random_style(Pcg32& rng) {
  Style s;
  s.page.width_mm = rng.uniform(20, 2000);
  s.page.height_mm = rng.uniform(20, 2000);
  s.page.margin_mm = rng.uniform(0, 9.9);
  s.page.raster_dpi = rng.uniform(10, 4800);
  s.background = rng.uniform() < 0.5 ? Polarity::BlackOnWhite : Polarity::WhiteOnBlack;
  s.gbuffer.size_px = 16 + static_cast<int>(rng.next_u32() % (16384 - 16 + 1));
  s.gbuffer.surface = rng.uniform() < 0.5 ? SurfaceMode::Subvoxel : SurfaceMode::Nearest;
  s.gbuffer.mask_sigma_voxels = rng.uniform(0, 3);
  s.gbuffer.normal_sigma_voxels = rng.uniform(0, 4);
  s.gbuffer.step_voxels = rng.uniform(0.05, 1);
  s.gbuffer.gradient = rng.uniform() < 0.5 ? GradientMethod::Regression : GradientMethod::CentralDifference;
  s.gbuffer.normals = rng.uniform() < 0.5 ? NormalSource::Mask : NormalSource::Volume;
  s.gbuffer.shape_slices = rng.uniform() < 0.5;
  s.light.theta_deg = rng.uniform(0, 180);
  s.light.phi_deg = rng.uniform(-360, 360);
  s.light.ambient = rng.uniform(0, 1);
  s.light.diffuse = rng.uniform(0, 1);
  s.light.specular = rng.uniform(0, 1);
  s.light.specular_exponent = rng.uniform(1, 100);
  s.light.value_weight = rng.uniform(0, 1);
  s.light_blur_sigma_mm = rng.uniform(0, 20);
  s.shading.shade_maximum = rng.uniform(0, 1);
  const auto random_label = [&](bool is_default) {
    LabelStyle l;
    if (!is_default && rng.uniform() < 0.5)
      l.name = "label " + std::to_string(rng.next_u32() % 1000) + " \xc3\xa9";
    l.draw = rng.uniform() < 0.8;
    const double t = rng.uniform();
    if (!is_default && t < 0.3)
      l.inherits_shading = true;
    else if (t < 0.8)
      l.shading = ShadingLabelParams{rng.uniform(0, 0.99)};
    return l;
  };
  if (rng.uniform() < 0.7) s.default_label = random_label(true);
  const int entries = static_cast<int>(rng.next_u32() % 6);
  for (int i = 0; i < entries; ++i)
    s.labels[1 + static_cast<int>(rng.next_u32() % 255)] = random_label(false);
  return s;
}

// Every key path of a JSON object, numbered labels written "labels.N".
void key_paths(const json& j, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& item : j.items()) {
    const bool is_label = prefix == "labels" && item.key() != "default";
    const std::string path = (prefix.empty() ? "" : prefix + ".") + (is_label ? "N" : item.key());
    if (item.value().is_object() && !item.value().empty())
      key_paths(item.value(), path, out);
    else
      out.insert(path);
  }
}

}  // namespace

TEST_CASE("A style written to JSON reads back equal", "[style]") {
  SECTION("the defaults") {
    const Style s;
    CHECK(parse_style(style_to_json(s)) == s);
  }
  SECTION("labels of every kind: inherited, off, own parameters, not drawn, named") {
    Style s;
    s.background = Polarity::WhiteOnBlack;
    s.default_label = make_label("", true, ShadingLabelParams{0.25}, false, std::nullopt, false);
    s.labels[1] = make_label("skull", true, std::nullopt, true, std::nullopt, false);
    s.labels[2] = make_label("brain", true, std::nullopt, false, std::nullopt, false);
    s.labels[3] = make_label("", false, ShadingLabelParams{0.5}, false, std::nullopt, false);
    s.labels[255] = make_label("last", true, ShadingLabelParams{0}, false, std::nullopt, false);
    const json j = style_to_json(s);
    CHECK(parse_style(j) == s);
    CHECK(parse_style(json::parse(j.dump())) == s);
    CHECK_FALSE(j["labels"]["1"].contains("shading"));  // inherited: left out
    CHECK(j["labels"]["2"]["shading"] == false);
  }
  SECTION("random valid styles, through JSON text") {
    Pcg32 rng = derive_stream(7, 1);
    for (int i = 0; i < 200; ++i) {
      const Style s = random_style(rng);
      const std::string text = style_to_json(s).dump(2);
      INFO(text);
      REQUIRE(parse_style(json::parse(text)) == s);
    }
  }
  SECTION("every key is written") {
    Style s;
    s.default_label = LabelStyle{};
    const json j = style_to_json(s);
    for (const char* key :
         {"format", "version", "page", "background", "gbuffer", "light", "shading", "labels"})
      CHECK(j.contains(key));
    CHECK(j["page"].size() == 5);
    CHECK(j["gbuffer"].size() == 9);
    CHECK(j["light"].size() == 15);
    CHECK(j["labels"]["default"].contains("draw"));
    CHECK(j["labels"]["default"].contains("shading"));
  }
}

TEST_CASE("Missing keys take the defaults", "[style]") {
  CHECK(parse_style(json{{"format", "siv-style"}}) == Style{});
  CHECK(parse_style(json{{"format", "siv-style"}, {"version", 1}}) == Style{});

  const Style partial = parse_style(json::parse(R"({"format": "siv-style", "page": {"width_mm": 200},
      "light": {"theta_deg": 45}, "labels": {"default": {}, "4": {}}})"));
  Style expected;
  expected.page.width_mm = 200;
  expected.light.theta_deg = 45;
  expected.default_label =
      make_label("", true, std::nullopt, false, std::nullopt, false);  // in the default, a missing technique is off
  expected.labels[4] = make_label("", true, std::nullopt, true, std::nullopt, true);  // in an entry, it is inherited
  CHECK(partial == expected);
  CHECK(parse_style(json::parse(R"({"format": "siv-style", "labels": {"default": {"shading": {}}}})"))
            .default_label->shading == ShadingLabelParams{});
}

TEST_CASE("Unknown keys are refused with their full key path", "[style]") {
  check_names(json::parse(R"({"format": "siv-style", "colour": "red"})"), "colour");
  check_names(with("page.widht_mm", 100), "page.widht_mm");
  check_names(with("gbuffer.size", 100), "gbuffer.size");
  check_names(with("light.blur_sigma_px", 1), "light.blur_sigma_px");  // the file gives it in mm
  check_names(with("shading.threshold", 0.1), "shading.threshold");    // a per-label key at the global level
  check_names(with("labels.3.shading.tresh", 0.1), "labels.3.shading.tresh");
  check_names(with("labels.3.engraving", false), "labels.3.engraving");
  check_names(with("labels.3.hatching.spacing", 1), "labels.3.hatching.spacing");
  check_names(with("labels.default.stipple.seed", 3), "labels.default.stipple.seed");  // the seed is global
  check_names(with("labels.default.name", "all"), "labels.default.name");  // a name belongs to one label

  // The message says which keys are allowed there.
  const std::string what = what_of(with("labels.3.shading.tresh", 0.1));
  CHECK(what.find("unknown key") != std::string::npos);
  CHECK(what.find("threshold") != std::string::npos);
  CHECK(what_of(with("page.widht_mm", 1)).find("width_mm, height_mm, margin_mm, raster_dpi") !=
        std::string::npos);
}

TEST_CASE("Wrong JSON types name the key path", "[style]") {
  check_names(with("page", 3), "page");
  check_names(with("page.width_mm", "120"), "page.width_mm");
  check_names(with("page.raster_dpi", nullptr), "page.raster_dpi");
  check_names(with("gbuffer.size_px", 1024.5), "gbuffer.size_px");
  check_names(with("gbuffer.size_px", 1024.0), "gbuffer.size_px");  // an integer key takes an integer
  check_names(with("gbuffer.surface", 0), "gbuffer.surface");
  check_names(with("light", json::array({90, 0})), "light");
  check_names(with("light.theta_deg", true), "light.theta_deg");
  check_names(with("background", false), "background");
  check_names(with("shading.shade_maximum", json::array()), "shading.shade_maximum");
  check_names(with("labels", json::array()), "labels");
  check_names(with("labels.2", true), "labels.2");
  check_names(with("labels.2.draw", "yes"), "labels.2.draw");
  check_names(with("labels.2.name", 7), "labels.2.name");
  check_names(with("labels.2.shading", true), "labels.2.shading");  // a technique is an object or false
  check_names(with("labels.2.shading", 0.5), "labels.2.shading");
  check_names(with("labels.default.shading", "on"), "labels.default.shading");
  check_names(with("labels.2.shading.threshold", "0.5"), "labels.2.shading.threshold");

  const std::optional<InputError> root = error_of(json::array({1, 2}));
  REQUIRE(root.has_value());
  CHECK(root->file() == kFile);
  CHECK(std::string(root->what()).find("object") != std::string::npos);
}

TEST_CASE("Numbers must be finite", "[style]") {
  // Values that JSON text cannot hold but a json built in code can.
  check_names(with("page.margin_mm", std::numeric_limits<double>::quiet_NaN()), "page.margin_mm");
  check_names(with("shading.shade_maximum", std::numeric_limits<double>::infinity()),
              "shading.shade_maximum");
  check_names(with("labels.9.shading.threshold", -std::numeric_limits<double>::infinity()),
              "labels.9.shading.threshold");
  CHECK(what_of(with("light.theta_deg", std::numeric_limits<double>::infinity())).find("finite") !=
        std::string::npos);

  // An overflowing literal: nlohmann 3.11 refuses it while parsing; should a version read it as
  // infinity instead, parse_style must refuse it.
  const std::string text = R"({"format": "siv-style", "light": {"theta_deg": 1e999}})";
  std::optional<json> parsed;
  try {
    parsed = json::parse(text);
  } catch (const json::out_of_range&) {
  }
  if (parsed) check_names(*parsed, "light.theta_deg");

  // read_style names the file and the key either way.
  const auto dir = test::scratch_dir("style_overflow");
  for (const auto& [body, path] : std::vector<std::pair<std::string, std::string>>{
           {text, "light.theta_deg"},
           {R"({"format": "siv-style", "labels": {"9": {"shading": {"threshold": -1e999}}}})",
            "labels.9.shading.threshold"}}) {
    write_text(dir / "overflow.json", body);
    try {
      read_style(dir / "overflow.json");
      FAIL("no error");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.file() == dir / "overflow.json");
      CHECK(e.field() == path);
      CHECK(std::string(e.what()).find("finite") != std::string::npos);
    }
  }
}

TEST_CASE("Values out of range name the key path", "[style]") {
  const std::vector<std::pair<std::string, json>> cases = {
      {"page.width_mm", 0},
      {"page.width_mm", 2000.5},
      {"page.height_mm", -10},
      {"page.margin_mm", -1},
      {"page.margin_mm", 60},  // 2 x 60 >= 120: no drawing area left
      {"page.raster_dpi", 9},
      {"page.raster_dpi", 4801},
      {"gbuffer.size_px", 15},
      {"gbuffer.size_px", 16385},
      {"gbuffer.size_px", -1},
      {"gbuffer.size_px", std::numeric_limits<std::uint64_t>::max()},
      {"gbuffer.mask_sigma_voxels", 3.5},
      {"gbuffer.normal_sigma_voxels", 4.5},
      {"gbuffer.step_voxels", 0},
      {"gbuffer.step_voxels", 1e-9},
      {"gbuffer.step_voxels", 0.049},
      {"gbuffer.step_voxels", 1.5},
      {"light.theta_deg", 181},
      {"light.theta_deg", -1},
      {"light.ambient", -0.1},
      {"light.specular_exponent", 0.5},
      {"light.value_weight", 1.01},
      {"light.blur_sigma_mm", 20.5},
      {"light.blur_sigma_mm", -0.1},
      {"shading.shade_maximum", 1.5},
      {"labels.2.shading.threshold", 1.0},  // 1 would divide by zero: 0..1, 1 excluded
      {"labels.2.shading.threshold", -0.1},
      {"labels.default.shading.threshold", 2},
  };
  for (const auto& [path, value] : cases) {
    INFO(path << " = " << value.dump());
    check_names(with(path, value), path);
  }
  // The limits themselves are in range.
  CHECK_NOTHROW(parse_style(with("page.width_mm", 2000)));
  CHECK_NOTHROW(parse_style(with("gbuffer.size_px", 16)));
  CHECK_NOTHROW(parse_style(with("gbuffer.size_px", 16384)));
  CHECK_NOTHROW(parse_style(with("page.margin_mm", 59.9)));
  CHECK_NOTHROW(parse_style(with("light.blur_sigma_mm", 0)));
  CHECK_NOTHROW(parse_style(with("labels.2.shading.threshold", 0.999)));
}

TEST_CASE("Enum names are checked and mapped", "[style]") {
  check_names(with("background", "grey"), "background");
  check_names(with("gbuffer.surface", "smooth"), "gbuffer.surface");
  check_names(with("gbuffer.gradient", "sobel"), "gbuffer.gradient");
  check_names(with("gbuffer.normals", "Mask"), "gbuffer.normals");
  check_names(with("gbuffer.slice_interpolation", "cubic"), "gbuffer.slice_interpolation");
  CHECK(parse_style(with("gbuffer.slice_interpolation", "shape")).gbuffer.shape_slices);
  CHECK_FALSE(parse_style(with("gbuffer.slice_interpolation", "linear")).gbuffer.shape_slices);
  CHECK(what_of(with("gbuffer.gradient", "sobel")).find("\"regression\", \"central_difference\"") !=
        std::string::npos);
  CHECK(what_of(with("background", "grey")).find("\"white\", \"black\"") != std::string::npos);

  CHECK(parse_style(with("background", "white")).background == Polarity::BlackOnWhite);
  CHECK(parse_style(with("background", "black")).background == Polarity::WhiteOnBlack);
  CHECK(parse_style(with("gbuffer.surface", "nearest")).gbuffer.surface == SurfaceMode::Nearest);
  CHECK(parse_style(with("gbuffer.gradient", "central_difference")).gbuffer.gradient ==
        GradientMethod::CentralDifference);
  CHECK(parse_style(with("gbuffer.normals", "volume")).gbuffer.normals == NormalSource::Volume);
}

TEST_CASE("Label keys are default or a plain label number 1 to 255", "[style]") {
  for (const char* key : {"0", "256", "01", "x", "+3", "-1", "1.0", " 1", "1e2", "", "1000", "Default"}) {
    INFO("key \"" << key << "\"");
    json j = {{"format", "siv-style"}, {"labels", {{key, json::object()}}}};
    check_names(j, std::string("labels.") + key);
  }
  const Style s =
      parse_style(json::parse(R"({"format": "siv-style", "labels": {"1": {}, "42": {}, "255": {}}})"));
  CHECK(s.labels.size() == 3);
  CHECK(s.labels.count(1) == 1);
  CHECK(s.labels.count(42) == 1);
  CHECK(s.labels.count(255) == 1);
}

TEST_CASE("Label names are non-empty without control characters", "[style]") {
  check_names(with("labels.3.name", ""), "labels.3.name");
  check_names(with("labels.3.name", "skull\nbone"), "labels.3.name");
  check_names(with("labels.3.name", "a\tb"), "labels.3.name");
  CHECK(parse_style(with("labels.3.name", "Schädel 1")).labels.at(3).name == "Schädel 1");
}

TEST_CASE("Format and version are checked", "[style]") {
  check_names(json::object(), "format");
  check_names(json{{"version", 1}}, "format");
  check_names(json{{"format", "siv-session"}}, "format");
  check_names(json{{"format", 1}}, "format");
  check_names(json{{"format", "siv-style"}, {"version", 2}}, "version");
  check_names(json{{"format", "siv-style"}, {"version", 0}}, "version");
  check_names(json{{"format", "siv-style"}, {"version", -1}}, "version");
  check_names(json{{"format", "siv-style"}, {"version", "1"}}, "version");
  check_names(json{{"format", "siv-style"}, {"version", 1.0}}, "version");
  CHECK(what_of(json{{"format", "siv-style"}, {"version", 2}}).find("newer") != std::string::npos);
  CHECK_NOTHROW(parse_style(json::parse(R"({"format": "siv-style", "version": 1})")));
}

TEST_CASE("read_style names the file for unreadable files, syntax errors and bad values", "[style]") {
  const auto dir = test::scratch_dir("style_read");

  SECTION("a missing file is an IoError") {
    CHECK_THROWS_AS(read_style(dir / "missing.json"), IoError);
  }

  SECTION("a syntax error gives the file, the line and the column") {
    const auto path = dir / "broken.json";
    write_text(path, "{\n  \"format\": \"siv-style\",\n  \"page\": {\"width_mm\": 100,}\n}\n");
    try {
      read_style(path);
      FAIL("no error");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.file() == path);
      CHECK(std::string(e.what()).find(path.string()) != std::string::npos);
      CHECK(std::string(e.what()).find("line 3") != std::string::npos);
      CHECK(std::string(e.what()).find("column") != std::string::npos);
    }
  }

  SECTION("a repeated key is refused with its path") {
    const auto path = dir / "twice.json";
    write_text(
        path,
        R"({"format": "siv-style", "labels": {"2": {"shading": {"threshold": 0.1, "threshold": 0.2}}}})");
    try {
      read_style(path);
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.file() == path);
      CHECK(e.field() == "labels.2.shading.threshold");
    }
  }

  SECTION("a bad value names the file it came from") {
    const auto path = dir / "range.json";
    write_text(path, R"({"format": "siv-style", "light": {"value_weight": 3}})");
    try {
      read_style(path);
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.file() == path);
      CHECK(e.field() == "light.value_weight");
    }
  }

  SECTION("a good file reads back what was written") {
    Style s;
    s.default_label = make_label("", true, ShadingLabelParams{0.3}, false, std::nullopt, false);
    s.labels[7] = make_label("jaw", true, std::nullopt, true, std::nullopt, false);
    const auto path = dir / "good.json";
    write_text(path, style_to_json(s).dump(2));
    CHECK(read_style(path) == s);
  }
}

TEST_CASE("A label entry overrides the default technique by technique", "[style]") {
  const Style s = parse_style(json::parse(R"({"format": "siv-style", "labels": {
      "default": {"shading": {"threshold": 0.2}},
      "3": {"name": "skull"},
      "4": {"shading": false},
      "5": {"shading": {"threshold": 0.5}},
      "6": {"name": "jaw", "draw": false}}})"));

  SECTION("a missing technique is inherited, false turns it off, an object replaces it") {
    CHECK(s.label_style(3).shading == ShadingLabelParams{0.2});
    CHECK(s.label_style(4).shading == std::nullopt);
    CHECK(s.label_style(5).shading == ShadingLabelParams{0.5});
    CHECK(s.label_style(3).is_drawn());
    CHECK_FALSE(s.label_style(4).is_drawn());
    CHECK(s.label_style(5).is_drawn());
  }
  SECTION("draw false leaves the label out") {
    CHECK_FALSE(s.label_style(6).is_drawn());
    CHECK(s.label_style(6).name == "jaw");
  }
  SECTION("names come from the entry, else empty; merged styles never say inherit") {
    CHECK(s.label_style(3).name == "skull");
    CHECK(s.label_style(5).name.empty());
    CHECK(s.label_style(7).name.empty());
    for (int label = 0; label <= 256; ++label) CHECK_FALSE(s.label_style(label).inherits_shading);
  }
  SECTION("an unlisted label gets the default") {
    CHECK(s.label_style(7) == make_label("", true, ShadingLabelParams{0.2}, false, std::nullopt, false));
    CHECK(s.label_style(255).is_drawn());
  }
  SECTION("labels outside 1..255 are never drawn") {
    CHECK_FALSE(s.label_style(0).is_drawn());
    CHECK_FALSE(s.label_style(256).is_drawn());
    CHECK_FALSE(s.label_style(-3).is_drawn());
  }
  SECTION("without a default, only listed labels with a technique are drawn, and inheriting gives nothing") {
    const Style t = parse_style(
        json::parse(R"({"format": "siv-style", "labels": {"2": {"shading": {}}, "3": {"name": "skull"}}})"));
    CHECK(t.label_style(2).is_drawn());
    CHECK_FALSE(t.label_style(3).is_drawn());
    CHECK_FALSE(t.label_style(1).is_drawn());
  }
  SECTION("a default with draw false draws only the listed labels, which still inherit its techniques") {
    const Style t = parse_style(json::parse(
        R"({"format": "siv-style", "labels": {"default": {"draw": false, "shading": {"threshold": 0.4}}, "8": {}}})"));
    CHECK_FALSE(t.label_style(1).is_drawn());
    CHECK(t.label_style(8).is_drawn());
    CHECK(t.label_style(8).shading == ShadingLabelParams{0.4});
  }
}

TEST_CASE("drawn_labels lists the labels that have a technique", "[style]") {
  const Style s = parse_style(json::parse(R"({"format": "siv-style", "labels": {
      "default": {"shading": {}}, "2": {"shading": false}, "4": {"draw": false}, "200": {}}})"));
  CHECK(s.drawn_labels(5) == std::vector<int>{1, 3, 5});
  CHECK(s.drawn_labels(0).empty());
  CHECK(s.drawn_labels(-1).empty());
  const std::vector<int> all = s.drawn_labels(1000);  // clamped to the 255 labels there can be
  CHECK(all.size() == 253);
  CHECK(all.back() == 255);
  CHECK(std::is_sorted(all.begin(), all.end()));
  // The property: a label is listed exactly when its merged style is drawn.
  for (int label = 1; label <= 255; ++label)
    CHECK(std::count(all.begin(), all.end(), label) == (s.label_style(label).is_drawn() ? 1 : 0));

  const Style none = parse_style(json{{"format", "siv-style"}});
  CHECK(none.drawn_labels(255).empty());
}

TEST_CASE("resolve_style_path takes a file path or a preset name", "[style]") {
  const auto dir = test::scratch_dir("style_resolve");
  std::filesystem::create_directories(dir / "first");
  std::filesystem::create_directories(dir / "second");
  write_text(dir / "first" / "ink.json", "{}");
  write_text(dir / "second" / "ink.json", "{}");
  write_text(dir / "second" / "wash.json", "{}");
  write_text(dir / "second" / "README.md", "not a preset");
  write_text(dir / "mine.json", "{}");
  const std::vector<std::filesystem::path> dirs = {dir / "first", dir / "second", dir / "absent"};

  CHECK(preset_names(dirs) == std::vector<std::string>{"ink", "wash"});
  CHECK(preset_names({}).empty());

  SECTION("a preset is looked up in each folder in turn") {
    CHECK(resolve_style_path("ink", dirs) == dir / "first" / "ink.json");
    CHECK(resolve_style_path("wash", dirs) == dir / "second" / "wash.json");
  }
  SECTION("an existing file is taken as it is") {
    CHECK(resolve_style_path((dir / "mine.json").string(), dirs) == dir / "mine.json");
    CHECK(resolve_style_path((dir / "second" / "ink.json").string(), dirs) == dir / "second" / "ink.json");
  }
  SECTION("an unknown name lists the presets") {
    for (const std::string& name :
         std::vector<std::string>{"copperplate", "ink.json", (dir / "nothing.json").string(), ""}) {
      INFO("name \"" << name << "\"");
      try {
        resolve_style_path(name, dirs);
        FAIL("no error");
      } catch (const InputError& e) {
        INFO(e.what());
        CHECK(e.field() == "style");
        const std::string what = e.what();
        CHECK(what.find("ink, wash") != std::string::npos);
      }
    }
  }
  SECTION("with no presets the message says where it looked") {
    try {
      resolve_style_path("ink", {dir / "absent"});
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find((dir / "absent").string()) != std::string::npos);
    }
  }
}

TEST_CASE("The default preset parses and has the documented look", "[style]") {
  const std::filesystem::path path = resolve_style_path("default", {presets_dir()});
  CHECK(path == presets_dir() / "default.json");
  const Style s = read_style(path);
  CHECK(s.background == Polarity::BlackOnWhite);
  CHECK(s.page.width_mm == 120);
  CHECK(s.page.height_mm == 120);
  CHECK(s.page.margin_mm == 5);
  CHECK(s.page.raster_dpi == 300);
  CHECK(s.gbuffer.size_px == 2048);
  CHECK(s.gbuffer.surface == SurfaceMode::Isosurface);
  CHECK(s.gbuffer.normals == NormalSource::Mask);
  CHECK(s.gbuffer.shape_slices);  // the sample CT's 1.5 mm slices leave no treads in the shading
  // Light from the upper left, in front: the illustrator's convention (the thesis's raking default (90, 0)
  // leaves half of a skull in flat shadow).
  CHECK(s.light.theta_deg == 60);
  CHECK(s.light.phi_deg == 35);
  CHECK(s.shading.shade_maximum == Approx(0.85).margin(0.05));
  // Greyscale shading and outlines whose width follows the light on every label.
  CHECK(s.drawn_labels(255).size() == 255);
  for (int label = 1; label <= 255; ++label) {
    CHECK(s.label_style(label).shading == ShadingLabelParams{0});
    REQUIRE(s.label_style(label).outline.has_value());
    CHECK(s.label_style(label).outline->width_from_light);
  }
  CHECK(s.outline.silhouettes);
  CHECK(s.outline.depth_edges);
  CHECK(s.outline.normal_edges);
  CHECK(parse_style(style_to_json(s)) == s);
}

TEST_CASE("The presets README documents every key of the style format", "[style]") {
  const std::string readme = read_text_file(presets_dir() / "README.md");
  Style s;
  s.default_label = LabelStyle{};
  s.labels[1] = make_label("skull", true, ShadingLabelParams{}, false, OutlineLabelParams{}, false);
  s.labels[1].copperplate = CopperplateParams{};
  s.labels[1].copperplate->cross_family = PlaneFamily{};
  s.labels[1].hatching = HatchingParams{};
  s.labels[1].stipple = StippleParams{};
  s.labels[1].inherits_copperplate = s.labels[1].inherits_hatching = s.labels[1].inherits_stipple = false;
  std::set<std::string> paths;
  key_paths(style_to_json(s), "", paths);
  CHECK(paths.count("labels.N.shading.threshold") == 1);
  CHECK(paths.count("labels.N.outline.width_pt") == 1);
  CHECK(paths.count("labels.N.copperplate.family.axis") == 1);
  CHECK(paths.count("labels.N.copperplate.cross_family.axis") == 1);
  CHECK(paths.count("labels.N.copperplate.line.width_pt") == 1);
  CHECK(paths.count("labels.N.hatching.cross_below") == 1);
  CHECK(paths.count("labels.N.stipple.relaxation_iterations") == 1);
  for (const std::string& p : paths) {
    INFO("key " << p);
    CHECK(readme.find("`" + p + "`") != std::string::npos);
  }
  for (const std::string& name : preset_names({presets_dir()})) {
    INFO("preset " << name);
    CHECK(readme.find("`" + name + "`") != std::string::npos);
  }
}

TEST_CASE("Outline settings read, merge and round-trip, and their errors name the key", "[style]") {
  const json j = json::parse(R"({"format": "siv-style",
    "outline": {"depth": {"high": 3, "low": 1}, "normal_edges": false, "dominance": "normal", "fit_tolerance_px": 0.8},
    "labels": {"default": {"outline": {"width_from_light": true}}, "2": {"outline": false}, "3": {"shading": {}}}})");
  const Style s = parse_style(j);
  CHECK(s.outline.depth.high == 3);
  CHECK(s.outline.depth.low == 1);
  CHECK_FALSE(s.outline.normal_edges);
  CHECK(s.outline.dominance == EdgeDominance::Normal);
  CHECK(s.outline.fit.tolerance_px == 0.8);
  REQUIRE(s.label_style(1).outline);
  CHECK(s.label_style(1).outline->width_from_light);
  CHECK_FALSE(s.label_style(2).outline);       // turned off
  CHECK(s.label_style(3).outline);             // inherited beside its own shading
  CHECK(s.label_style(3).shading);
  CHECK(s.label_style(1).is_drawn());          // an outline alone draws a label
  CHECK(parse_style(style_to_json(s)) == s);

  check_names(with("outline.depth.hgh", 1), "outline.depth.hgh");
  check_names(with("outline.dominance", "silhouette"), "outline.dominance");
  check_names(with("outline.depth.low", 5), "outline.depth.high");  // low above the default high
  check_names(with("outline.hausdorff_px", -1), "outline.hausdorff_px");
  check_names(with("labels.1.outline.width_min_pt", 3), "labels.1.outline.width_min_pt");  // above max
  check_names(with("labels.1.outline.shade", 2), "labels.1.outline.shade");
  check_names(with("labels.1.outline", true), "labels.1.outline");
}

TEST_CASE("Outline settings in page mm read, round-trip, refuse their px twin and turn into px per size", "[style]") {
  const json j = json::parse(R"({"format": "siv-style",
    "outline": {"depth": {"sigma_mm": 0.08, "min_length_mm": 0.32, "junction_gap_mm": 0.16, "high": 12, "low": 5},
                "normal": {"sigma_mm": 0.11, "high_per_mm": 6.5, "low_per_mm": 2.8},
                "hausdorff_mm": 0.32, "fit_tolerance_mm": 0.032, "min_length_mm": 0.43}})");
  const Style s = parse_style(j);
  REQUIRE(s.outline.page.depth_sigma_mm);
  CHECK(*s.outline.page.depth_sigma_mm == 0.08);
  CHECK(*s.outline.page.normal_high_per_mm == 6.5);
  CHECK(*s.outline.page.hausdorff_mm == 0.32);
  CHECK(parse_style(style_to_json(s)) == s);
  CHECK(style_to_json(s)["outline"].contains("hausdorff_mm"));
  CHECK_FALSE(style_to_json(s)["outline"].contains("hausdorff_px"));

  // Twice the pixels per mm: twice the px lengths, half the per-px normal thresholds; the depth slopes stay.
  const OutlineGlobalParams a = in_pixels(s.outline, 0.1), b = in_pixels(s.outline, 0.05);
  CHECK(a.depth.sigma_px == Approx(0.8));
  CHECK(b.depth.sigma_px == Approx(1.6));
  CHECK(b.normal.high == Approx(0.5 * a.normal.high));
  CHECK(a.normal.high == Approx(0.65));
  CHECK(b.depth.high == a.depth.high);
  CHECK(b.hausdorff_px == Approx(2 * a.hausdorff_px));
  CHECK(b.fit.tolerance_px == Approx(0.64));
  CHECK(b.min_length_px == Approx(8.6));
  CHECK(a.page == OutlineGlobalParams::PageUnits{});
  // A style without page-mm keys is its own px form at every size.
  CHECK(in_pixels(parse_style(json::parse(R"({"format": "siv-style"})")).outline, 0.05) ==
        parse_style(json::parse(R"({"format": "siv-style"})")).outline);
  CHECK_THROWS_AS(in_pixels(s.outline, std::nan("")), InputError);

  const auto with_both = [](const std::string& k1, double v1, const std::string& k2, double v2) {
    json both = with(k1, v1);
    both.merge_patch(with(k2, v2));
    return both;
  };
  check_names(with_both("outline.hausdorff_mm", 0.3, "outline.hausdorff_px", 2), "outline.hausdorff_mm");
  check_names(with_both("outline.depth.sigma_mm", 0.1, "outline.depth.sigma_px", 1), "outline.depth.sigma_mm");
  check_names(with("outline.depth.high_per_mm", 3), "outline.depth.high_per_mm");  // depth thresholds are slopes
  check_names(with("outline.normal.high_per_mm", 3), "outline.normal.low_per_mm");  // the pair goes together
  check_names(with("outline.normal.sigma_mm", -1), "outline.normal.sigma_mm");
}

TEST_CASE("Hatching and stippling settings read, merge and round-trip, and their errors name the key", "[style]") {
  const json j = json::parse(R"({"format": "siv-style", "seed": 42,
    "labels": {"default": {"hatching": {"spacing_mm": 0.9, "orientation": "curvature", "foreshorten": true}},
               "2": {"hatching": false, "stipple": {"spacing_mm": 0.3, "radius_from_tone": true, "relaxation_iterations": 3}},
               "3": {"shading": {}}}})");
  const Style s = parse_style(j);
  CHECK(s.seed == 42);
  REQUIRE(s.label_style(1).hatching);
  CHECK(s.label_style(1).hatching->spacing_mm == 0.9);
  CHECK(s.label_style(1).hatching->orientation == HatchOrientation::Curvature);
  CHECK(s.label_style(1).hatching->foreshorten);
  CHECK_FALSE(s.label_style(1).stipple);
  CHECK_FALSE(s.label_style(2).hatching);  // turned off
  REQUIRE(s.label_style(2).stipple);
  CHECK(s.label_style(2).stipple->spacing_mm == 0.3);
  CHECK(s.label_style(2).stipple->radius_from_tone);
  CHECK(s.label_style(2).stipple->relaxation_iterations == 3);
  CHECK(s.label_style(3).hatching);  // inherited beside its own shading
  CHECK(s.label_style(3).is_drawn());
  CHECK(parse_style(style_to_json(s)) == s);

  check_names(with("labels.default.hatching.orientation", "diagonal"), "labels.default.hatching.orientation");
  check_names(with("labels.1.hatching.tone_low", 0.9), "labels.1.hatching.tone_low");  // above tone_high 0.8
  check_names(with("labels.1.stipple.spacing_mm", -1), "labels.1.stipple.spacing_mm");
  check_names(with("labels.1.stipple.relaxation_iterations", 2.5), "labels.1.stipple.relaxation_iterations");
  check_names(with("labels.1.stipple", true), "labels.1.stipple");
  check_names(with("seed", -1), "seed");
  check_names(with("seed", 0.5), "seed");
}

TEST_CASE("Copper-plate settings read, merge and round-trip, and their errors name the key", "[style]") {
  const json j = json::parse(R"({"format": "siv-style",
    "labels": {"default": {"copperplate": {"family": {"axis": "x", "tilt_deg": 30}, "spacing_mode": "world",
                                           "spacing_mm": 2, "line": {"width_pt": 0.5, "wave_amplitude_mm": 0.1}}},
               "2": {"copperplate": {"cross_family": {"axis": "view", "rotation_wxyz": [0.7071067811865476, 0, 0.7071067811865476, 0]}}},
               "3": {"copperplate": false, "outline": {}}}})");
  const Style s = parse_style(j);
  REQUIRE(s.label_style(1).copperplate);
  const CopperplateParams c = *s.label_style(1).copperplate;
  CHECK(c.family.axis == PlaneAxis::X);
  CHECK(c.family.tilt_deg == 30);
  CHECK(c.family.azimuth_deg == 90);  // the default
  CHECK(c.spacing_mode == SpacingMode::World);
  CHECK(c.spacing_mm == 2);
  CHECK(c.line.width_pt == 0.5);
  CHECK(c.line.wave_amplitude_mm == 0.1);
  CHECK(c.line.width_from_light);  // the copper-plate line's own default, not the outline's
  CHECK(c.line.width_max_pt == CopperplateParams{}.line.width_max_pt);
  REQUIRE(s.label_style(2).copperplate);  // its own entry replaces the default's whole
  CHECK(s.label_style(2).copperplate->family.axis == PlaneAxis::Z);
  REQUIRE(s.label_style(2).copperplate->cross_family);
  CHECK(s.label_style(2).copperplate->cross_family->axis == PlaneAxis::View);
  CHECK_FALSE(s.label_style(3).copperplate);
  CHECK(s.label_style(3).is_drawn());
  CHECK(parse_style(style_to_json(s)) == s);

  check_names(with("labels.1.copperplate.family.axis", "w"), "labels.1.copperplate.family.axis");
  check_names(with("labels.1.copperplate.family.rotation_wxyz", json::array({1, 1, 0, 0})),
              "labels.1.copperplate.family.rotation_wxyz");
  check_names(with("labels.1.copperplate.spacing_mm", 0), "labels.1.copperplate.spacing_mm");
  check_names(with("labels.1.copperplate.spacing_mode", "screen"), "labels.1.copperplate.spacing_mode");
  check_names(with("labels.1.copperplate.line.width_pt", -1), "labels.1.copperplate.line.width_pt");
  check_names(with("labels.1.copperplate.line", 1), "labels.1.copperplate.line");
  check_names(with("labels.1.copperplate.highlight_cutoff", 2), "labels.1.copperplate.highlight_cutoff");
}

TEST_CASE("Every preset and example style reads, draws something and round-trips", "[style]") {
  std::vector<std::filesystem::path> files;
  for (const std::string& name : preset_names({presets_dir()})) files.push_back(presets_dir() / (name + ".json"));
  for (const auto& entry : std::filesystem::directory_iterator(presets_dir().parent_path() / "examples"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  CHECK(files.size() >= 9);
  for (const std::filesystem::path& file : files) {
    INFO("style " << file.string());
    const Style s = read_style(file);
    CHECK(!s.drawn_labels(2).empty());
    CHECK(parse_style(style_to_json(s)) == s);
  }
}
