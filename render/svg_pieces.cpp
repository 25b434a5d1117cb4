// Cairo SVG documents parsed with pugixml; id renaming and our own document's skeleton (svg_pieces.h).
#include "render/svg_pieces.h"

#include <cairo-svg.h>

#include <charconv>
#include <cstring>
#include <map>

#include "core/error.h"
#include "render/cairo_handles.h"

namespace siv::render {
namespace {

// Collects pugixml's output.
struct StringWriter : pugi::xml_writer {
  std::string text;
  void write(const void* data, std::size_t size) override {
    text.append(static_cast<const char*>(data), size);
  }
};

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

}  // namespace

std::string svg_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

CairoSvg paint_cairo_svg(const PageSizePt& page, const std::function<void(cairo_t*)>& paint,
                         const std::string& what) {
  ByteSink sink;
  SurfacePtr surface(cairo_svg_surface_create_for_stream(write_to_sink, &sink, page.width, page.height));
  check_surface(surface.get(), what);
  cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
  {
    ContextPtr cr = make_context(surface.get(), what);
    // A page-filling path first, dropped below: Cairo's paginated surfaces add every operation's box to a
    // region (the analysis before replay), which costs the region's size per operation when the boxes are
    // many small separate ones (25,156 stipple dots: 27 s against 2.8 s batched, ASan build); once the region
    // is the whole page, each addition is a containment test.
    cairo_rectangle(cr.get(), 0, 0, page.width, page.height);
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_fill(cr.get());
    paint(cr.get());
    check_context(cr.get(), what);
  }
  finish_surface(surface.get(), what);

  CairoSvg svg;
  svg.doc = std::make_unique<pugi::xml_document>();
  const pugi::xml_parse_result parsed =
      svg.doc->load_buffer(sink.bytes.data(), sink.bytes.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) throw Error(what + ": Cairo's SVG does not parse: " + parsed.description());
  const pugi::xml_node root = svg.doc->child("svg");
  if (!root) throw Error(what + ": Cairo's SVG has no <svg> root");
  // Cairo 1.16: <svg> holds <defs> (glyphs, clip paths, images) and one root group.
  pugi::xml_node group;
  for (pugi::xml_node child : root.children()) {
    const std::string_view name = child.name();
    if (child.type() == pugi::node_element && name == "defs" && !svg.defs) {
      svg.defs = child;
    } else if (child.type() == pugi::node_element && name == "g" && !group &&
               starts_with(child.attribute("id").value(), "surface") && child.first_attribute() &&
               !child.first_attribute().next_attribute()) {
      group = child;
    } else {
      throw Error(what + ": unexpected <" + std::string(name) + "> in Cairo's SVG");
    }
  }
  for (pugi::xml_node child : group.children()) {
    if (child.type() != pugi::node_element) throw Error(what + ": unexpected text in Cairo's SVG root group");
    svg.body.push_back(child);
  }
  // The page-filling path: Cairo writes it as <path d="M 0 0 L …">, or as <rect x="0" y="0" …> when it covers
  // the whole surface (whole-point page sizes: Cairo turns the fill into a paint).
  const pugi::xml_node first = svg.body.empty() ? pugi::xml_node() : svg.body.front();
  const bool is_page =
      (std::string_view(first.name()) == "path" && starts_with(first.attribute("d").value(), "M 0 0 ")) ||
      (std::string_view(first.name()) == "rect" && std::string_view(first.attribute("x").value()) == "0" &&
       std::string_view(first.attribute("y").value()) == "0");
  if (!is_page) throw Error(what + ": Cairo's SVG lacks the page-filling path drawn first");
  svg.body.erase(svg.body.begin());
  return svg;
}

void rename_ids(const CairoSvg& svg, const std::string& prefix, int& next) {
  std::map<std::string, std::string> names;
  auto renamed = [&](const std::string& old_name) -> const std::string& {
    auto [it, inserted] = names.emplace(old_name, std::string());
    if (inserted) it->second = prefix + std::to_string(next++);
    return it->second;
  };
  auto visit = [&](pugi::xml_node node) {
    for (pugi::xml_attribute a : node.attributes()) {
      const std::string_view name = a.name();
      const std::string value = a.value();
      if (name == "id") {
        a.set_value(renamed(value).c_str());
      } else if ((name == "xlink:href" || name == "href") && starts_with(value, "#")) {
        a.set_value(("#" + renamed(value.substr(1))).c_str());
      } else if (value.find("url(#") != std::string::npos) {
        std::string out;
        std::size_t i = 0;
        for (std::size_t at = value.find("url(#"); at != std::string::npos; at = value.find("url(#", i)) {
          const std::size_t end = value.find(')', at);
          if (end == std::string::npos) break;
          out += value.substr(i, at + 5 - i) + renamed(value.substr(at + 5, end - at - 5));
          i = end;
        }
        out += value.substr(i);
        a.set_value(out.c_str());
      }
    }
  };
  // Document order: the defs, then the body (the root group's own id is not ours to keep).
  auto walk = [&](auto&& self, pugi::xml_node node) -> void {
    visit(node);
    for (pugi::xml_node child : node.children())
      if (child.type() == pugi::node_element) self(self, child);
  };
  if (svg.defs) walk(walk, svg.defs);
  for (pugi::xml_node e : svg.body) walk(walk, e);
}

std::string xml_id_slug(std::string_view name) {
  std::string slug;
  bool gap = false;
  for (char c : name) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum) {
      gap = true;
      continue;
    }
    if (gap && !slug.empty()) slug += '-';
    gap = false;
    slug += c;
  }
  const bool letter_first =
      !slug.empty() && ((slug[0] >= 'a' && slug[0] <= 'z') || (slug[0] >= 'A' && slug[0] <= 'Z'));
  if (!letter_first) slug = slug.empty() ? "layer" : "layer-" + slug;
  return slug;
}

void append_object(pugi::xml_node parent, std::span<const pugi::xml_node> elements, const std::string& id) {
  if (elements.empty()) return;
  if (elements.size() == 1 && !elements[0].attribute("id")) {
    pugi::xml_node copy = parent.append_copy(elements[0]);
    copy.prepend_attribute("id").set_value(id.c_str());
    return;
  }
  pugi::xml_node g = parent.append_child("g");
  g.append_attribute("id").set_value(id.c_str());
  for (const pugi::xml_node& e : elements) g.append_copy(e);
}

pugi::xml_node begin_svg_document(pugi::xml_document& out, const Drawing& d) {
  pugi::xml_node decl = out.append_child(pugi::node_declaration);
  decl.append_attribute("version").set_value("1.0");
  decl.append_attribute("encoding").set_value("UTF-8");
  pugi::xml_node svg = out.append_child("svg");
  svg.append_attribute("xmlns").set_value("http://www.w3.org/2000/svg");
  svg.append_attribute("xmlns:xlink").set_value("http://www.w3.org/1999/xlink");
  svg.append_attribute("xmlns:inkscape").set_value("http://www.inkscape.org/namespaces/inkscape");
  svg.append_attribute("width").set_value((svg_number(d.width_mm) + "mm").c_str());
  svg.append_attribute("height").set_value((svg_number(d.height_mm) + "mm").c_str());
  const PageSizePt page = page_size_pt(d);
  svg.append_attribute("viewBox").set_value(
      ("0 0 " + svg_number(page.width) + " " + svg_number(page.height)).c_str());
  svg.append_attribute("version").set_value("1.1");
  return svg;
}

pugi::xml_node append_inkscape_layer(pugi::xml_node parent, const std::string& id, const std::string& label) {
  pugi::xml_node g = parent.append_child("g");
  g.append_attribute("inkscape:groupmode").set_value("layer");
  g.append_attribute("id").set_value(id.c_str());
  g.append_attribute("inkscape:label").set_value(label.c_str());
  return g;
}

void append_defs(pugi::xml_node defs, const CairoSvg& svg) {
  if (!svg.defs) return;
  for (pugi::xml_node child : svg.defs.children()) defs.append_copy(child);
}

std::vector<std::byte> save_svg(const pugi::xml_document& doc) {
  StringWriter w;
  doc.save(w, "", pugi::format_indent, pugi::encoding_utf8);
  std::vector<std::byte> out(w.text.size());
  std::memcpy(out.data(), w.text.data(), w.text.size());
  return out;
}

}  // namespace siv::render
