// Session files (JSON): reading with exhaustive validation (every error names the JSON path), and writing
// with a fixed key order and paths relative to the session's folder.
#include "session/session.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.h"
#include "io/file_io.h"
#include "io/json_reader.h"

namespace siv {
namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kFormat = "siv-session";
constexpr int kVersion = 1;

// ---------------------------------------------------------------------------------------------------------
// Reading helpers for the session's own values (the generic ones are JsonReader's).

struct Reader : JsonReader {
  std::string segment_name(const json& v, const std::string& path) const {
    const std::string s = string(v, path);
    check_segment_name(s, file, path);
    return s;
  }
  Rgba colour(const json& v, const std::string& path) const {
    array(v, path);
    if (v.size() != 3 && v.size() != 4) fail(path, "must hold 3 or 4 numbers (red, green, blue[, opacity]), found " + std::to_string(v.size()));
    Rgba c{1, 1, 1, 1};
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      const double d = number(v[i], p);
      if (d < 0 || d > 1) fail(p, "colour components lie in [0, 1], found " + std::to_string(d));
      c[i] = static_cast<float>(d);
    }
    return c;
  }
  int interest_label(const json& v, const std::string& path) const {
    return static_cast<int>(integer(v, path, 1, kMaxLabelCount));
  }
};

GrowOp read_grow(const Reader& r, const json& o, const std::string& path) {
  r.only_keys(o, path, {"op", "seed", "tolerance", "range", "connectivity", "clip", "segment", "mode"});
  GrowOp g;
  const json& seed = r.array(r.required(o, path, "seed"), path + ".seed");
  if (seed.size() != 3) r.fail(path + ".seed", "must hold 3 voxel indices (x, y, z), found " + std::to_string(seed.size()));
  std::int64_t* xyz[3] = {&g.seed.x, &g.seed.y, &g.seed.z};
  for (std::size_t i = 0; i < 3; ++i)
    *xyz[i] = r.integer(seed[i], path + ".seed[" + std::to_string(i) + "]", 0, std::numeric_limits<std::int32_t>::max());
  const json* tol = r.optional(o, "tolerance");
  const json* range = r.optional(o, "range");
  if (!tol && !range) r.fail(path + ".tolerance", "required key is missing (give \"tolerance\" or \"range\")");
  if (tol && range) r.fail(path + ".range", "give \"tolerance\" or \"range\", not both");
  if (tol) {
    g.tolerance = r.number(*tol, path + ".tolerance");
    if (*g.tolerance < 0) r.fail(path + ".tolerance", "must be >= 0");
  } else {
    r.array(*range, path + ".range");
    if (range->size() != 2) r.fail(path + ".range", "must hold 2 numbers (low, high), found " + std::to_string(range->size()));
    const double lo = r.number((*range)[0], path + ".range[0]"), hi = r.number((*range)[1], path + ".range[1]");
    if (lo > hi) r.fail(path + ".range", "low must not exceed high");
    g.range = std::array<double, 2>{lo, hi};
  }
  if (const json* c = r.optional(o, "connectivity")) {
    g.connectivity = static_cast<int>(r.integer(*c, path + ".connectivity", 0, 26));
    if (g.connectivity != 6 && g.connectivity != 26) r.fail(path + ".connectivity", "must be 6 or 26, found " + std::to_string(g.connectivity));
  }
  if (const json* c = r.optional(o, "clip")) {
    const std::string cp = path + ".clip";
    r.expect_object(*c, cp);
    r.only_keys(*c, cp, {"normal", "d"});
    const json& n = r.array(r.required(*c, cp, "normal"), cp + ".normal");
    if (n.size() != 3) r.fail(cp + ".normal", "must hold 3 numbers, found " + std::to_string(n.size()));
    ClipPlane plane;
    for (int i = 0; i < 3; ++i) plane.normal[i] = r.number(n[static_cast<std::size_t>(i)], cp + ".normal[" + std::to_string(i) + "]");
    if (plane.normal.norm() == 0) r.fail(cp + ".normal", "must not be the zero vector");
    plane.d = r.number(r.required(*c, cp, "d"), cp + ".d");
    g.clip = plane;
  }
  g.segment = r.segment_name(r.required(o, path, "segment"), path + ".segment");
  if (const json* m = r.optional(o, "mode")) {
    const std::string mode = r.string(*m, path + ".mode");
    if (mode == "add") g.mode = GrowMode::Add;
    else if (mode == "remove") g.mode = GrowMode::Remove;
    else if (mode == "new") g.mode = GrowMode::New;
    else r.fail(path + ".mode", "must be \"add\", \"remove\" or \"new\", found \"" + mode + "\"");
  }
  return g;
}

Operation read_operation(const Reader& r, const json& o, const std::string& path) {
  r.expect_object(o, path);
  const std::string op = r.string(r.required(o, path, "op"), path + ".op");
  if (op == "grow") return read_grow(r, o, path);
  if (op == "create_segment") {
    r.only_keys(o, path, {"op", "name", "colour", "interest_label", "parent"});
    CreateSegmentOp c;
    c.name = r.segment_name(r.required(o, path, "name"), path + ".name");
    if (const json* v = r.optional(o, "colour")) c.colour = r.colour(*v, path + ".colour");
    if (const json* v = r.optional(o, "interest_label")) c.interest_label = r.interest_label(*v, path + ".interest_label");
    if (const json* v = r.optional(o, "parent")) {
      c.parent = r.string(*v, path + ".parent");
      if (!c.parent.empty()) check_segment_name(c.parent, r.file, path + ".parent");
    }
    return c;
  }
  if (op == "set_label") {
    r.only_keys(o, path, {"op", "segment", "interest_label"});
    return SetLabelOp{r.segment_name(r.required(o, path, "segment"), path + ".segment"),
                      r.interest_label(r.required(o, path, "interest_label"), path + ".interest_label")};
  }
  if (op == "set_colour") {
    r.only_keys(o, path, {"op", "segment", "colour"});
    return SetColourOp{r.segment_name(r.required(o, path, "segment"), path + ".segment"),
                       r.colour(r.required(o, path, "colour"), path + ".colour")};
  }
  if (op == "rename") {
    r.only_keys(o, path, {"op", "segment", "name"});
    return RenameOp{r.segment_name(r.required(o, path, "segment"), path + ".segment"),
                    r.segment_name(r.required(o, path, "name"), path + ".name")};
  }
  if (op == "set_parent") {
    r.only_keys(o, path, {"op", "segment", "parent"});
    SetParentOp p{r.segment_name(r.required(o, path, "segment"), path + ".segment"), r.string(r.required(o, path, "parent"), path + ".parent")};
    if (!p.parent.empty()) check_segment_name(p.parent, r.file, path + ".parent");
    return p;
  }
  if (op == "delete_segment") {
    r.only_keys(o, path, {"op", "segment"});
    return DeleteSegmentOp{r.segment_name(r.required(o, path, "segment"), path + ".segment")};
  }
  r.fail(path + ".op",
         "unknown operation \"" + op + "\" (SIV knows grow, create_segment, set_label, set_colour, rename, set_parent, delete_segment)");
}

// ---------------------------------------------------------------------------------------------------------
// Writing helpers

// The double whose shortest text is the float's shortest text (0.1f is written 0.1, not 0.100000001).
double tidy(float f) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  double d = 0;
  std::from_chars(buf, r.ptr, d);
  return d;
}

ordered_json colour_json(const Rgba& c) { return ordered_json::array({tidy(c[0]), tidy(c[1]), tidy(c[2]), tidy(c[3])}); }

std::string path_text(const std::filesystem::path& p, const std::filesystem::path& folder) {
  if (p.empty()) return "";
  std::error_code ec;
  const std::filesystem::path base = (folder.empty() ? std::filesystem::current_path(ec) : std::filesystem::absolute(folder, ec)).lexically_normal();
  const std::filesystem::path target = std::filesystem::absolute(p, ec).lexically_normal();
  const std::filesystem::path rel = target.lexically_relative(base);
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return target.generic_string();
}

ordered_json operation_json(const Operation& op) {
  ordered_json j;
  j["op"] = std::string(operation_name(op));
  std::visit(
      [&](const auto& o) {
        using T = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<T, GrowOp>) {
          j["seed"] = ordered_json::array({o.seed.x, o.seed.y, o.seed.z});
          if (o.tolerance) j["tolerance"] = *o.tolerance;
          if (o.range) j["range"] = ordered_json::array({(*o.range)[0], (*o.range)[1]});
          j["connectivity"] = o.connectivity;
          if (o.clip)
            j["clip"] = ordered_json{{"normal", ordered_json::array({o.clip->normal.x(), o.clip->normal.y(), o.clip->normal.z()})},
                                     {"d", o.clip->d}};
          j["segment"] = o.segment;
          j["mode"] = o.mode == GrowMode::Add ? "add" : o.mode == GrowMode::Remove ? "remove" : "new";
        } else if constexpr (std::is_same_v<T, CreateSegmentOp>) {
          j["name"] = o.name;
          if (o.colour) j["colour"] = colour_json(*o.colour);
          j["interest_label"] = o.interest_label;
          if (!o.parent.empty()) j["parent"] = o.parent;
        } else if constexpr (std::is_same_v<T, SetLabelOp>) {
          j["segment"] = o.segment;
          j["interest_label"] = o.interest_label;
        } else if constexpr (std::is_same_v<T, SetColourOp>) {
          j["segment"] = o.segment;
          j["colour"] = colour_json(o.colour);
        } else if constexpr (std::is_same_v<T, RenameOp>) {
          j["segment"] = o.segment;
          j["name"] = o.name;
        } else if constexpr (std::is_same_v<T, SetParentOp>) {
          j["segment"] = o.segment;
          j["parent"] = o.parent;
        } else {
          j["segment"] = o.segment;
        }
      },
      op);
  return j;
}

}  // namespace

std::string_view operation_name(const Operation& op) {
  static constexpr std::string_view names[] = {"grow",   "create_segment", "set_label",     "set_colour",
                                                "rename", "set_parent",     "delete_segment"};
  return names[op.index()];
}

bool operator==(const GrowOp& a, const GrowOp& b) {
  const bool same_clip = a.clip.has_value() == b.clip.has_value() &&
                         (!a.clip || (a.clip->normal == b.clip->normal && a.clip->d == b.clip->d));
  return a.seed == b.seed && a.tolerance == b.tolerance && a.range == b.range && a.connectivity == b.connectivity &&
         same_clip && a.segment == b.segment && a.mode == b.mode;
}

std::string to_string(const Operation& op) { return operation_json(op).dump(); }

void check_operation(const Operation& op, const std::filesystem::path& file, const std::string& where) {
  // The writer's view of the reader's rules: write the operation's JSON and read it back.
  std::string text;
  try {
    text = operation_json(op).dump();
  } catch (const json::type_error&) {  // nlohmann refuses strings that are not UTF-8
    throw InputError(file, where, "a segment name is not valid UTF-8 text, which a JSON session cannot hold");
  }
  read_operation(Reader{{file}}, json::parse(text), where);
}

Session read_session(const std::filesystem::path& path) {
  const json root = parse_json_strict(read_text_file(path, max_json_bytes(), "JSON"), path);
  const Reader r{{path}};
  r.expect_object(root, "");
  r.only_keys(root, "", {"format", "version", "volume", "series", "segmentation", "operations", "camera", "style"});

  const std::string format = r.string(r.required(root, "", "format"), "format");
  if (format != kFormat) r.fail("format", "must be \"" + std::string(kFormat) + "\", found \"" + format + "\"");
  const json& version = r.required(root, "", "version");
  if (!version.is_number_integer()) r.fail("version", std::string("must be an integer, found ") + Reader::type_name(version));
  if (version.get<std::int64_t>() != kVersion)
    r.fail("version", "SIV reads session version " + std::to_string(kVersion) + ", found " + std::to_string(version.get<std::int64_t>()) +
                          (version.get<std::int64_t>() > kVersion ? " (written by a newer SIV?)" : ""));

  const std::filesystem::path folder = path.parent_path();
  // Relative paths are relative to the session's folder, wherever siv runs.
  auto resolve = [&](const std::string& text, const std::string& key) {
    if (text.find('\0') != std::string::npos) r.fail(key, "the path holds a NUL character");
    const std::filesystem::path p(text);
    return p.is_absolute() || folder.empty() ? p.lexically_normal() : (folder / p).lexically_normal();
  };
  Session s;
  const std::string volume = r.string(r.required(root, "", "volume"), "volume");
  if (volume.empty()) r.fail("volume", "must name the volume file");
  s.volume = resolve(volume, "volume");
  if (const json* series = r.optional(root, "series")) s.series = r.string(*series, "series");
  if (const json* seg = r.optional(root, "segmentation")) {
    const std::string text = r.string(*seg, "segmentation");
    if (!text.empty()) s.segmentation = resolve(text, "segmentation");
  }
  if (const json* ops = r.optional(root, "operations")) {
    r.array(*ops, "operations");
    for (std::size_t i = 0; i < ops->size(); ++i)
      s.operations.push_back(read_operation(r, (*ops)[i], "operations[" + std::to_string(i) + "]"));
  }
  if (const json* v = r.optional(root, "camera")) {
    if (!v->is_object() && !v->is_null()) r.fail("camera", std::string("must be an object or null, found ") + Reader::type_name(*v));
    s.camera = *v;
  }
  if (const json* v = r.optional(root, "style")) {
    if (!v->is_object() && !v->is_null() && !v->is_string())
      r.fail("style", std::string("must be an object, a preset's name or null, found ") + Reader::type_name(*v));
    s.style = *v;
    if (v->is_string()) {
      // A style file (not a preset's name) is found beside the session, like the volume.
      const std::string text = v->get<std::string>();
      const bool is_path = text.find('/') != std::string::npos || (text.size() > 5 && text.ends_with(".json"));
      if (is_path) s.style = resolve(text, "style").string();
      else if (text.find('\0') != std::string::npos) r.fail("style", "the name holds a NUL character");
    }
  }
  return s;
}

std::string session_json_text(const Session& s, const std::filesystem::path& folder) {
  ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["volume"] = path_text(s.volume, folder);
  if (!s.series.empty()) j["series"] = s.series;  // only for DICOM folders: other sessions stay as they were
  j["segmentation"] = path_text(s.segmentation, folder);
  j["operations"] = ordered_json::array();
  for (const Operation& op : s.operations) j["operations"].push_back(operation_json(op));
  j["camera"] = s.camera.is_null() ? ordered_json() : ordered_json::parse(s.camera.dump());
  j["style"] = s.style.is_null() ? ordered_json() : ordered_json::parse(s.style.dump());
  try {
    return j.dump(2) + "\n";
  } catch (const ordered_json::type_error&) {  // a path that is not UTF-8: legal on Linux, not in JSON
    throw InputError("", "volume", "the volume's or segmentation's path is not valid UTF-8 text, which a JSON "
                                       "session cannot hold; rename the file");
  }
}

void write_session(const Session& s, const std::filesystem::path& path) {
  if (s.volume.empty()) throw InputError(path, "volume", "a session needs the volume's path");
  for (std::size_t i = 0; i < s.operations.size(); ++i) check_operation(s.operations[i], path, "operations[" + std::to_string(i) + "]");
  if (!s.camera.is_null() && !s.camera.is_object()) throw InputError(path, "camera", "must be an object or null");
  if (!s.style.is_null() && !s.style.is_object() && !s.style.is_string())
    throw InputError(path, "style", "must be an object, a preset's name or null");
  std::vector<std::byte> bytes;
  try {
    append_text(bytes, session_json_text(s, path.parent_path()));
  } catch (const InputError& e) {
    throw InputError(path, e.field(), e.message());
  }
  write_file_atomic(path, bytes);
}

// The scripted segmentation of the sample CT: the skull (bone, 300..3100 HU) and the brain (soft tissue
// grown from a seed inside the skull).
std::vector<Operation> sample_ct_demo_operations() {
  std::vector<Operation> ops;
  ops.push_back(CreateSegmentOp{"skull", Rgba{0.93f, 0.89f, 0.78f, 1}, 1, ""});
  GrowOp skull;
  skull.seed = {64, 128, 54};
  skull.range = std::array<double, 2>{300, 3100};
  skull.segment = "skull";
  ops.push_back(skull);
  ops.push_back(CreateSegmentOp{"brain", Rgba{0.80f, 0.55f, 0.55f, 1}, 2, ""});
  GrowOp brain;
  brain.seed = {150, 100, 54};
  brain.tolerance = 8;
  brain.segment = "brain";
  ops.push_back(brain);
  return ops;
}

}  // namespace siv
