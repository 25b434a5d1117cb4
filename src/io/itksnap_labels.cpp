// Plain labelmaps with ITK-SNAP's label description file (format as ITK-SNAP's ColorLabelTable writes it),
// plus SIV's interest labels and parents in "# SIV:" comment lines.
#include "io/itksnap_labels.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "core/error.h"
#include "io/file_io.h"
#include "io/text_fields.h"
#include "io/volume_io.h"
#include "segment/segment_index.h"

namespace siv {
namespace {

constexpr std::string_view kSivPrefix = "# SIV:";

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

std::string float_text(float v) {
  if (v == 0) return "0";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

int to_byte(float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

// One label line in ITK-SNAP's column layout.
std::string label_line(int index, const std::array<int, 3>& rgb, const std::string& alpha, int vis, int mesh,
                       const std::string& name) {
  return "  " + pad_left(std::to_string(index), 3) + "   " + pad_left(std::to_string(rgb[0]), 3) + "  " +
         pad_left(std::to_string(rgb[1]), 3) + "  " + pad_left(std::to_string(rgb[2]), 3) + "  " + pad_left(alpha, 7) +
         "  " + std::to_string(vis) + "  " + std::to_string(mesh) + "    \"" + name + "\"\n";
}

// Converts any integer (or integral float) voxel array to label values 0..65535.
template <class T>
Array3<std::uint16_t> to_labels(const Array3<T>& a, const std::filesystem::path& file) {
  Array3<std::uint16_t> out(a.size(), 0);
  const auto in = a.data();
  auto o = out.data();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const T v = in[i];
    bool ok;
    if constexpr (std::is_floating_point_v<T>)
      ok = v >= 0 && v <= 65535 && std::floor(v) == v;
    else if constexpr (std::is_signed_v<T>)
      ok = v >= 0 && static_cast<std::int64_t>(v) <= 65535;
    else
      ok = static_cast<std::uint64_t>(v) <= 65535;
    if (!ok) {
      const Size3 n = a.size();
      const auto idx = static_cast<std::int64_t>(i);
      throw InputError(file, "data",
                       "voxel " + to_string(Index3{idx % n.x, (idx / n.x) % n.y, idx / (n.x * n.y)}) + " holds " +
                           std::to_string(static_cast<double>(v)) + "; a labelmap holds whole label values in 0..65535");
    }
    o[i] = static_cast<std::uint16_t>(v);
  }
  return out;
}

std::int64_t int_in(std::string_view word, std::int64_t lo, std::int64_t hi, const std::filesystem::path& file,
                    const std::string& field, const char* what) {
  const std::int64_t v = parse_int(word, {file, field});
  if (v < lo || v > hi)
    throw InputError(file, field, std::string(what) + " must lie in " + std::to_string(lo) + ".." + std::to_string(hi) +
                                      ", found " + std::to_string(v));
  return v;
}

// Whether a '#' comment (trimmed) is meant as one of SIV's lines though not written "# SIV:": "#SIV:",
// "# siv:", "#  SIV :", or "# SIV segment=2 ..." (the colon missing). SIV's own heading "# SIV interest
// labels and ..." is an ordinary comment.
bool looks_like_siv_line(std::string_view t) {
  std::string_view r = trim(t.substr(1));
  if (r.size() < 3 || to_lower(r.substr(0, 3)) != "siv") return false;
  r = r.substr(3);
  if (!r.empty() && !std::isspace(static_cast<unsigned char>(r.front())) && r.front() != ':') return false;
  r = trim(r);
  if (!r.empty() && r.front() == ':') return true;
  const auto words = split_whitespace(r);
  if (words.empty()) return false;
  const std::string key = to_lower(words[0].substr(0, words[0].find('=')));
  return words[0].find('=') != std::string_view::npos &&
         (key == "segment" || key == "label_count" || key == "interest_label" || key == "parent");
}

}  // namespace

std::filesystem::path labelmap_description_path(const std::filesystem::path& labelmap) {
  const std::string s = labelmap.string();
  const std::string lower = to_lower(s);
  for (const std::string_view ext : {".nii.gz", ".nrrd", ".nii", ".nhdr", ".mha"})
    if (lower.size() >= ext.size() && lower.compare(lower.size() - ext.size(), ext.size(), ext) == 0)
      return s.substr(0, s.size() - ext.size()) + "_labels.txt";
  return s + "_labels.txt";
}

std::string itksnap_description_text(const Segmentation& s, const std::filesystem::path& file) {
  std::string out =
      "################################################\n"
      "# ITK-SnAP Label Description File\n"
      "# File format: \n"
      "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
      "# Fields: \n"
      "#    IDX:   Zero-based index \n"
      "#    -R-:   Red color component (0..255)\n"
      "#    -G-:   Green color component (0..255)\n"
      "#    -B-:   Blue color component (0..255)\n"
      "#    -A-:   Label transparency (0.00 .. 1.00)\n"
      "#    VIS:   Label visibility (0 or 1)\n"
      "#    IDX:   Label mesh visibility (0 or 1)\n"
      "#  LABEL:   Label description \n"
      "################################################\n";
  out += label_line(0, {0, 0, 0}, "0", 0, 0, "Clear Label");
  std::vector<const Segment*> by_id;
  for (const Segment& seg : s.segments) by_id.push_back(&seg);
  std::sort(by_id.begin(), by_id.end(), [](const Segment* a, const Segment* b) { return a->id < b->id; });
  for (const Segment* seg : by_id) {
    if (seg->name.find('"') != std::string::npos)
      throw InputError(file, "segment " + std::to_string(seg->id),
                       "the name \"" + seg->name + "\" holds '\"', which ITK-SNAP's label file cannot hold");
    const auto& c = seg->colour_rgba;
    out += label_line(seg->id, {to_byte(c[0]), to_byte(c[1]), to_byte(c[2])}, float_text(c[3]), 1, 1, seg->name);
  }
  out += "# SIV interest labels and segment parents (ITK-SNAP skips these comment lines):\n";
  out += std::string(kSivPrefix) + " label_count=" + std::to_string(s.label_count) + "\n";
  for (const Segment* seg : by_id)
    out += std::string(kSivPrefix) + " segment=" + std::to_string(seg->id) + " interest_label=" +
           std::to_string(seg->interest_label) + " parent=" + std::to_string(seg->parent) + "\n";
  return out;
}

ItksnapDescription parse_itksnap_description(std::string_view text, const std::filesystem::path& file) {
  ItksnapDescription d;
  std::set<int> indices, extra_indices;
  std::size_t pos = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte order mark (Windows editors)
  for (int line_no = 1; pos < text.size(); ++line_no) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string field = "line " + std::to_string(line_no);
    const std::string_view t = trim(line);
    if (t.empty()) continue;

    // SIV's comment lines: "# SIV: key=value ..."
    if (t.substr(0, kSivPrefix.size()) == kSivPrefix) {
      std::map<std::string, std::string> kv;
      for (const auto word : split_whitespace(t.substr(kSivPrefix.size()))) {
        const std::size_t eq = word.find('=');
        if (eq == std::string_view::npos || eq == 0)
          throw InputError(file, field, "expected key=value after \"# SIV:\", found \"" + std::string(word) + "\"");
        if (!kv.emplace(std::string(word.substr(0, eq)), std::string(word.substr(eq + 1))).second)
          throw InputError(file, field, "key \"" + std::string(word.substr(0, eq)) + "\" is repeated");
      }
      if (kv.count("label_count")) {
        if (kv.size() != 1) throw InputError(file, field, "label_count stands alone on its line");
        if (d.label_count) throw InputError(file, field, "label_count is given twice");
        d.label_count = static_cast<int>(int_in(kv["label_count"], 1, kMaxLabelCount, file, field, "label_count"));
        continue;
      }
      if (!kv.count("segment")) throw InputError(file, field, "an SIV line needs segment=<index> or label_count=<count>");
      ItksnapDescription::Extra e;
      e.line = line_no;
      e.index = static_cast<std::uint16_t>(int_in(kv["segment"], 1, 65535, file, field, "segment"));
      if (!extra_indices.insert(e.index).second)
        throw InputError(file, field, "segment " + std::to_string(e.index) + " has a second SIV line");
      for (const auto& [k, v] : kv) {
        if (k == "segment") continue;
        if (k == "interest_label")
          e.interest_label = static_cast<int>(int_in(v, 1, kMaxLabelCount, file, field, "interest_label"));
        else if (k == "parent")
          e.parent = static_cast<std::uint16_t>(int_in(v, 0, 65535, file, field, "parent"));
        else
          throw InputError(file, field, "unknown SIV key \"" + k + "\" (SIV knows segment, interest_label, parent, label_count)");
      }
      d.extras.push_back(e);
      continue;
    }
    if (t.front() == '#' && looks_like_siv_line(t))
      throw InputError(file, field,
                       "an SIV line is written \"# SIV: key=value ...\" (as SIV writes it), found \"" + std::string(t) + "\"");
    if (t.front() == '#') continue;

    // A label line: IDX R G B A VIS MSH "LABEL"
    std::string_view rest = t;
    std::vector<std::string_view> words;
    for (int w = 0; w < 7; ++w) {
      std::size_t b = 0;
      while (b < rest.size() && std::isspace(static_cast<unsigned char>(rest[b]))) ++b;
      std::size_t e = b;
      while (e < rest.size() && !std::isspace(static_cast<unsigned char>(rest[e])) && rest[e] != '"') ++e;
      if (e == b)
        throw InputError(file, field,
                         "expected 7 numbers (IDX R G B A VIS MSH) and a quoted label, found " + std::to_string(w) + " numbers");
      words.push_back(rest.substr(b, e - b));
      rest = rest.substr(e);
    }
    rest = trim(rest);
    if (rest.empty() || rest.front() != '"')
      throw InputError(file, field, "expected the label in double quotes after the 7 numbers");
    const std::size_t close = rest.find('"', 1);
    if (close == std::string_view::npos) throw InputError(file, field, "the label's closing '\"' is missing");
    if (!trim(rest.substr(close + 1)).empty())
      throw InputError(file, field, "unexpected text after the label: \"" + std::string(trim(rest.substr(close + 1))) + "\"");
    ItksnapLabel l;
    l.index = static_cast<std::uint16_t>(int_in(words[0], 0, 65535, file, field, "IDX"));
    for (int c = 0; c < 3; ++c)
      l.rgb[static_cast<std::size_t>(c)] =
          static_cast<int>(int_in(words[static_cast<std::size_t>(c) + 1], 0, 255, file, field, c == 0 ? "-R-" : c == 1 ? "-G-" : "-B-"));
    const double a = parse_double(words[4], {file, field});
    if (a < 0 || a > 1) throw InputError(file, field, "-A- (opacity) must lie in 0..1, found " + std::string(words[4]));
    l.alpha = static_cast<float>(a);
    l.visible = int_in(words[5], 0, 1, file, field, "VIS") == 1;
    l.mesh_visible = int_in(words[6], 0, 1, file, field, "MSH") == 1;
    l.name = std::string(rest.substr(1, close - 1));
    if (std::any_of(l.name.begin(), l.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
      throw InputError(file, field, "the label \"" + l.name + "\" holds a control character (a tab, ...)");
    if (!indices.insert(l.index).second) throw InputError(file, field, "label " + std::to_string(l.index) + " is described twice");
    d.labels.push_back(std::move(l));
  }
  return d;
}

void write_labelmap(const Segmentation& s, const std::filesystem::path& volume_path,
                    const std::filesystem::path& description_path) {
  check_segmentation(s, description_path);
  const std::string text = itksnap_description_text(s, description_path);
  Volume v;
  v.voxels = s.labels;
  v.spacing_mm = s.spacing_mm;
  v.origin_mm = s.origin_mm;
  v.direction = s.direction;
  write_volume(v, volume_path);
  std::vector<std::byte> bytes;
  append_text(bytes, text);
  write_file_atomic(description_path, bytes);
}

Segmentation read_labelmap(const std::filesystem::path& volume_path, const std::optional<std::filesystem::path>& description_path,
                           const ReadOptions& options, LabelmapReadReport* report_out) {
  VolumeReadParams params;
  params.options = options;
  const Volume v = read_volume(volume_path, params);
  Segmentation labels;
  labels.labels = visit_voxels(v, [&](const auto& a) { return to_labels(a, volume_path); });
  labels.spacing_mm = v.spacing_mm;
  labels.origin_mm = v.origin_mm;
  labels.direction = v.direction;
  return describe_labelmap(std::move(labels), volume_path, description_path, report_out);
}

Segmentation describe_labelmap(Segmentation labelmap, const std::filesystem::path& volume_path,
                               const std::optional<std::filesystem::path>& description_path, LabelmapReadReport* report_out) {
  LabelmapReadReport report;
  Segmentation out;
  out.labels = std::move(labelmap.labels);
  out.spacing_mm = labelmap.spacing_mm;
  out.origin_mm = labelmap.origin_mm;
  out.direction = labelmap.direction;

  // The described labels
  std::map<std::uint16_t, int> line_of;  // for error messages about parents
  SegmentIndex table;                    // of out.segments: the names and ids taken so far
  if (description_path) {
    const std::filesystem::path& file = *description_path;
    const ItksnapDescription d = parse_itksnap_description(read_text_file(file), file);
    if (d.label_count) out.label_count = *d.label_count;
    std::map<std::uint16_t, const ItksnapDescription::Extra*> extra_of;
    for (const auto& e : d.extras) extra_of[e.index] = &e;
    std::set<std::uint16_t> described;
    for (const ItksnapLabel& l : d.labels)
      if (l.index > 0) described.insert(l.index);
    for (const auto& e : d.extras) {
      if (!described.count(e.index))
        throw InputError(file, "line " + std::to_string(e.line), "segment " + std::to_string(e.index) + " has no label line");
      if (e.interest_label && *e.interest_label > out.label_count)
        throw InputError(file, "line " + std::to_string(e.line),
                         "interest_label must lie in 1.." + std::to_string(out.label_count) + ", found " + std::to_string(*e.interest_label));
      if (e.parent && *e.parent != 0 && !described.count(*e.parent))
        throw InputError(file, "line " + std::to_string(e.line), "parent " + std::to_string(*e.parent) + " has no label line");
    }
    for (const ItksnapLabel& l : d.labels) {
      if (l.index == 0) continue;
      Segment seg;
      seg.id = l.index;
      const std::string wanted = l.name.empty() ? "Label " + std::to_string(l.index) : l.name;
      check_segment_name(wanted, file, "label " + std::to_string(l.index));
      seg.name = unique_segment_name(table, wanted);
      if (seg.name != wanted)
        report.warnings.push_back("label " + std::to_string(l.index) + ": the name \"" + wanted + "\" is taken; renamed \"" + seg.name + "\"");
      seg.colour_rgba = {static_cast<float>(l.rgb[0]) / 255.0f, static_cast<float>(l.rgb[1]) / 255.0f,
                         static_cast<float>(l.rgb[2]) / 255.0f, l.alpha};
      if (const auto it = extra_of.find(l.index); it != extra_of.end()) {
        if (it->second->interest_label) seg.interest_label = *it->second->interest_label;
        if (it->second->parent) seg.parent = *it->second->parent;
        line_of[l.index] = it->second->line;
      }
      out.segments.push_back(std::move(seg));
      table.appended(out.segments.back(), out.segments.size() - 1);
    }
    const std::vector<bool> loops = parent_loops(out.segments);  // one walk for all, not one per segment
    for (std::size_t i = 0; i < out.segments.size(); ++i)
      if (loops[i])
        throw InputError(file, "line " + std::to_string(line_of[out.segments[i].id]),
                         "the parents make segment " + std::to_string(out.segments[i].id) + " its own ancestor");
  }

  // Values the description does not name
  std::vector<std::int64_t> counts(65536, 0);
  for (const std::uint16_t x : out.labels.data()) ++counts[x];
  std::int64_t undescribed = 0;
  for (std::size_t value = 1; value < counts.size(); ++value) {
    if (!counts[value] || table.position(static_cast<std::uint16_t>(value)) >= 0) continue;
    Segment seg;
    seg.id = static_cast<std::uint16_t>(value);
    seg.name = unique_segment_name(table, "Segment_" + std::to_string(value));
    seg.colour_rgba = default_colour(seg.id);
    out.segments.push_back(std::move(seg));
    table.appended(out.segments.back(), out.segments.size() - 1);
    ++undescribed;
  }
  if (undescribed && description_path)
    report.warnings.push_back(std::to_string(undescribed) + " label values in " + volume_path.string() +
                              " have no line in the description; they became segments \"Segment_<value>\"");
  check_segmentation(out, description_path ? *description_path : volume_path);
  if (report_out) *report_out = std::move(report);
  return out;
}

}  // namespace siv
