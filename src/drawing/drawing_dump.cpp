// The canonical text dump of a Drawing and its parser (golden tests, debugging).
//
// Format "siv-drawing 1", one item per line, tokens separated by one space, numbers in the shortest decimal
// form that reads back to the same double (std::to_chars; -0 is written 0):
//   siv-drawing 1
//   page W_MM H_MM
//   page_from_image XX YX XY YY X0 Y0
//   polarity black-on-white | white-on-black
//   layer "NAME"                       (\" and \\ escaped)        then, in painting order:
//   raster W H u8|f32 smooth|nearest   image_from_raster XX YX XY YY X0 Y0   then H lines "row ..." (u8: 2 hex
//                                      digits per pixel, no spaces; f32: W numbers)
//   clip nonzero|evenodd N             then N lines "subpath polyline|bezier K X Y X Y ..." (K points)
//   stroke polyline|bezier N           then the nodes "node X Y WIDTH_PT SHADE", with "ctrl X1 Y1 X2 Y2" between
//                                      consecutive nodes of a bezier stroke
//   dot X Y RADIUS_PT SHADE
//   text X Y SIZE_PT SHADE "TEXT"      (escaped like layer names)
//   end
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "drawing/drawing.h"

namespace siv {
namespace {

// Writing
void put_number(std::string& out, double v) {
  if (v == 0) v = 0;  // -0 -> 0
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put(std::string& out, std::initializer_list<double> values) {
  for (double v : values) {
    out += ' ';
    put_number(out, v);
  }
}

void put_affine(std::string& out, const char* key, const Affine2& m) {
  out += key;
  put(out, {m.xx, m.yx, m.xy, m.yy, m.x0, m.y0});
  out += '\n';
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + '"';
}

const char* kind_name(CurveKind k) { return k == CurveKind::Bezier ? "bezier" : "polyline"; }

}  // namespace

std::string dump_drawing(const Drawing& d) {
  std::string out = "siv-drawing 1\npage";
  put(out, {d.width_mm, d.height_mm});
  out += '\n';
  put_affine(out, "page_from_image", d.page_from_image);
  out += d.polarity == Polarity::WhiteOnBlack ? "polarity white-on-black\n" : "polarity black-on-white\n";
  for (const Layer& layer : d.layers) {
    out += "layer " + quoted(layer.name) + '\n';
    if (layer.raster) {
      const Raster& r = *layer.raster;
      const bool is_u8 = std::holds_alternative<std::vector<std::uint8_t>>(r.shade);
      out += "raster " + std::to_string(r.width) + ' ' + std::to_string(r.height) + (is_u8 ? " u8 " : " f32 ") +
             (r.filter == RasterFilter::Nearest ? "nearest\n" : "smooth\n");
      put_affine(out, "image_from_raster", r.image_from_raster);
      static const char* hex = "0123456789abcdef";
      for (int y = 0; y < r.height; ++y) {
        out += "row";
        if (is_u8) {
          out += ' ';
          const auto& v = std::get<std::vector<std::uint8_t>>(r.shade);
          for (int x = 0; x < r.width; ++x) {
            const std::uint8_t b = v[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x)];
            out += hex[b >> 4];
            out += hex[b & 15];
          }
        } else {
          for (int x = 0; x < r.width; ++x) put(out, {r.at(x, y)});
        }
        out += '\n';
      }
      if (r.clip) {
        out += std::string("clip ") + (r.clip->rule == FillRule::EvenOdd ? "evenodd " : "nonzero ") +
               std::to_string(r.clip->subpaths.size()) + '\n';
        for (const auto& sp : r.clip->subpaths) {
          out += std::string("subpath ") + kind_name(sp.kind) + ' ' + std::to_string(sp.points.size());
          for (const auto& p : sp.points) put(out, {p.x(), p.y()});
          out += '\n';
        }
      }
    }
    for (const Stroke& s : layer.strokes) {
      out += std::string("stroke ") + kind_name(s.kind) + ' ' + std::to_string(s.nodes.size()) + '\n';
      for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        if (i > 0 && s.kind == CurveKind::Bezier && s.controls.size() >= 2 * i) {
          out += "ctrl";
          const auto &c1 = s.controls[2 * (i - 1)], &c2 = s.controls[2 * (i - 1) + 1];
          put(out, {c1.x(), c1.y(), c2.x(), c2.y()});
          out += '\n';
        }
        const StrokeNode& n = s.nodes[i];
        out += "node";
        put(out, {n.p.x(), n.p.y(), n.width_pt, n.shade});
        out += '\n';
      }
    }
    for (const Dot& dot : layer.dots) {
      out += "dot";
      put(out, {dot.centre.x(), dot.centre.y(), dot.radius_pt, dot.shade});
      out += '\n';
    }
    for (const Text& t : layer.texts) {
      out += "text";
      put(out, {t.origin.x(), t.origin.y(), t.size_pt, t.shade});
      out += ' ' + quoted(t.utf8) + '\n';
    }
  }
  out += "end\n";
  return out;
}

namespace {

// Reading: a line cursor that knows its line number for the messages.
class DumpReader {
 public:
  DumpReader(std::string_view text, const std::filesystem::path& source) : text_(text), source_(source) {}

  // Splits the next line into tokens (a quoted token keeps its spaces, escapes resolved). False at the end.
  bool next() {
    tokens_.clear();
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    const std::string_view line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    std::size_t i = 0;
    while (i < line.size()) {
      if (line[i] == ' ') {
        ++i;
        continue;
      }
      std::string tok;
      if (line[i] == '"') {
        ++i;
        bool closed = false;
        while (i < line.size()) {
          const char c = line[i++];
          if (c == '\\' && i < line.size()) {
            tok += line[i++];
          } else if (c == '"') {
            closed = true;
            break;
          } else {
            tok += c;
          }
        }
        if (!closed) fail("unterminated quoted name");
      } else {
        while (i < line.size() && line[i] != ' ') tok += line[i++];
      }
      tokens_.push_back(std::move(tok));
    }
    return true;
  }
  void expect_next(const char* what) {
    if (!next()) fail(std::string("unexpected end of the dump, wanted ") + what);
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(source_, "line " + std::to_string(line_), message);
  }
  const std::string& key() const {
    static const std::string none;
    return tokens_.empty() ? none : tokens_[0];
  }
  void expect(const char* k, std::size_t count) const {
    if (key() != k) fail(std::string("expected '") + k + "', found '" + key() + "'");
    if (tokens_.size() != count + 1)
      fail(std::string("'") + k + "' needs " + std::to_string(count) + " values, has " + std::to_string(tokens_.size() - 1));
  }
  const std::string& token(std::size_t i) const { return tokens_.at(i); }
  std::size_t size() const { return tokens_.size(); }

  double number(std::size_t i) const {
    const std::string& t = token(i);
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc{} || r.ptr != t.data() + t.size() || !std::isfinite(v)) fail("'" + t + "' is not a number");
    return v;
  }
  long integer(std::size_t i, long lo, long hi) const {
    const std::string& t = token(i);
    long v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc{} || r.ptr != t.data() + t.size() || v < lo || v > hi)
      fail("'" + t + "' is not a count in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  Affine2 affine(std::size_t i) const {
    return {number(i), number(i + 1), number(i + 2), number(i + 3), number(i + 4), number(i + 5)};
  }
  CurveKind kind(std::size_t i) const {
    if (token(i) == "polyline") return CurveKind::Polyline;
    if (token(i) == "bezier") return CurveKind::Bezier;
    fail("'" + token(i) + "' is neither polyline nor bezier");
  }

 private:
  std::string_view text_;
  const std::filesystem::path& source_;
  std::size_t pos_ = 0;
  int line_ = 0;
  std::vector<std::string> tokens_;
};

constexpr long kMaxCount = 100'000'000;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

Raster read_raster(DumpReader& in) {
  in.expect("raster", 4);
  Raster r;
  r.width = static_cast<int>(in.integer(1, 1, 1 << 20));
  r.height = static_cast<int>(in.integer(2, 1, 1 << 20));
  const bool is_u8 = in.token(3) == "u8";
  if (!is_u8 && in.token(3) != "f32") in.fail("raster type must be u8 or f32");
  if (in.token(4) == "nearest")
    r.filter = RasterFilter::Nearest;
  else if (in.token(4) != "smooth")
    in.fail("raster filter must be smooth or nearest");
  in.expect_next("image_from_raster");
  in.expect("image_from_raster", 6);
  r.image_from_raster = in.affine(1);
  const auto w = static_cast<std::size_t>(r.width);
  std::vector<std::uint8_t> u8;
  std::vector<float> f32;
  for (int y = 0; y < r.height; ++y) {
    in.expect_next("row");
    if (is_u8) {
      in.expect("row", 1);
      const std::string& t = in.token(1);
      if (t.size() != 2 * w) in.fail("a u8 row needs " + std::to_string(2 * w) + " hex digits");
      for (std::size_t x = 0; x < w; ++x) {
        const int hi = hex_digit(t[2 * x]), lo = hex_digit(t[2 * x + 1]);
        if (hi < 0 || lo < 0) in.fail("bad hex digit in a u8 row");
        u8.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
      }
    } else {
      in.expect("row", w);
      for (std::size_t x = 0; x < w; ++x) f32.push_back(static_cast<float>(in.number(x + 1)));
    }
  }
  if (is_u8)
    r.shade = std::move(u8);
  else
    r.shade = std::move(f32);
  return r;
}

ClipPath read_clip(DumpReader& in) {
  in.expect("clip", 2);
  ClipPath c;
  if (in.token(1) == "evenodd")
    c.rule = FillRule::EvenOdd;
  else if (in.token(1) != "nonzero")
    in.fail("clip rule must be nonzero or evenodd");
  const long n = in.integer(2, 1, kMaxCount);
  for (long i = 0; i < n; ++i) {
    in.expect_next("subpath");
    if (in.key() != "subpath" || in.size() < 3) in.fail("expected 'subpath KIND COUNT X Y ...'");
    ClipSubpath sp;
    sp.kind = in.kind(1);
    const long k = in.integer(2, 1, kMaxCount);
    in.expect("subpath", 2 + 2 * static_cast<std::size_t>(k));
    for (long j = 0; j < k; ++j)
      sp.points.emplace_back(in.number(3 + 2 * static_cast<std::size_t>(j)), in.number(4 + 2 * static_cast<std::size_t>(j)));
    c.subpaths.push_back(std::move(sp));
  }
  return c;
}

Stroke read_stroke(DumpReader& in) {
  in.expect("stroke", 2);
  Stroke s;
  s.kind = in.kind(1);
  const long n = in.integer(2, 1, kMaxCount);
  for (long i = 0; i < n; ++i) {
    if (i > 0 && s.kind == CurveKind::Bezier) {
      in.expect_next("ctrl");
      in.expect("ctrl", 4);
      s.controls.emplace_back(in.number(1), in.number(2));
      s.controls.emplace_back(in.number(3), in.number(4));
    }
    in.expect_next("node");
    in.expect("node", 4);
    s.nodes.push_back({{in.number(1), in.number(2)}, in.number(3), in.number(4)});
  }
  return s;
}

}  // namespace

Drawing parse_drawing_dump(std::string_view text, const std::filesystem::path& source) {
  DumpReader in(text, source);
  Drawing d;
  in.expect_next("siv-drawing 1");
  in.expect("siv-drawing", 1);
  if (in.token(1) != "1") in.fail("unsupported dump version '" + in.token(1) + "'");
  in.expect_next("page");
  in.expect("page", 2);
  d.width_mm = in.number(1);
  d.height_mm = in.number(2);
  in.expect_next("page_from_image");
  in.expect("page_from_image", 6);
  d.page_from_image = in.affine(1);
  in.expect_next("polarity");
  in.expect("polarity", 1);
  if (in.token(1) == "white-on-black")
    d.polarity = Polarity::WhiteOnBlack;
  else if (in.token(1) != "black-on-white")
    in.fail("polarity must be black-on-white or white-on-black");

  bool ended = false;
  while (!ended) {
    in.expect_next("layer, an item or end");
    const std::string k = in.key();
    if (k == "end") {
      in.expect("end", 0);
      ended = true;
    } else if (k == "layer") {
      in.expect("layer", 1);
      d.layers.push_back({});
      d.layers.back().name = in.token(1);
    } else if (d.layers.empty()) {
      in.fail("'" + k + "' before the first layer");
    } else if (k == "raster") {
      Layer& l = d.layers.back();
      if (l.raster || !l.strokes.empty() || !l.dots.empty()) in.fail("a raster must come first in its layer, once");
      l.raster = read_raster(in);
    } else if (k == "clip") {
      Layer& l = d.layers.back();
      if (!l.raster || l.raster->clip || !l.strokes.empty() || !l.dots.empty())
        in.fail("a clip must follow its raster, once");
      l.raster->clip = read_clip(in);
    } else if (k == "stroke") {
      if (!d.layers.back().dots.empty() || !d.layers.back().texts.empty())
        in.fail("strokes must come before the dots and texts of a layer");
      d.layers.back().strokes.push_back(read_stroke(in));
    } else if (k == "text") {
      in.expect("text", 5);
      d.layers.back().texts.push_back({{in.number(1), in.number(2)}, in.number(3), in.number(4), in.token(5)});
    } else if (k == "dot") {
      if (!d.layers.back().texts.empty()) in.fail("dots must come before the texts of a layer");
      in.expect("dot", 4);
      d.layers.back().dots.push_back({{in.number(1), in.number(2)}, in.number(3), in.number(4)});
    } else {
      in.fail("unknown item '" + k + "'");
    }
  }
  while (in.next())
    if (in.size() != 0) in.fail("text after 'end'");
  validate(d, source);
  return d;
}

}  // namespace siv
