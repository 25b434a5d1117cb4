// PDF for print (issue 18): one optional content group per Drawing layer (read back by qpdf), greys as
// DeviceGray and never RGB, Title/Subject/Creator in the document information (read back by pdfinfo).
#include <catch2/catch.hpp>
#include <regex>
#include <string>

#include "io/file_io.h"
#include "render/render.h"
#include "support/clients.h"
#include "support/phantom_drawings.h"
#include "support/sample_ct_drawings.h"

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The PDF uncompressed by qpdf (QDF form: one object per block, streams as text).
std::string qdf_text(const std::filesystem::path& pdf) {
  const auto qdf = pdf.parent_path() / (pdf.stem().string() + ".qdf.pdf");
  const auto r = siv::test::run_command("qpdf --qdf --object-streams=disable " + siv::test::quote(pdf) + " " +
                                        siv::test::quote(qdf));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto bytes = siv::read_file(qdf);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace

TEST_CASE("PDF has one optional content group per layer, in order, and paints each layer inside it", "[render][pdf]") {
  const auto dir = siv::test::render_scratch("pdf_layers");
  auto d = siv::test::skull_phantom();
  d.layers.push_back({"empty (and odd) name", {}, {}, {}, {}});
  siv::render::write_drawing(d, dir / "skull.pdf");
  const auto check = siv::test::run_command("qpdf --check " + siv::test::quote(dir / "skull.pdf"));
  INFO(check.output);
  CHECK(check.exit_code == 0);
  const std::string text = qdf_text(dir / "skull.pdf");
  CHECK(count(text, "/Type /OCG") == d.layers.size());
  CHECK(count(text, "/OCProperties") == 1);
  CHECK(count(text, " BDC ") == d.layers.size());
  CHECK(count(text, "EMC") == d.layers.size());
  // The OCG names are the layer names, in the order of the layers (QDF writes the objects in that order).
  std::size_t at = 0;
  for (const auto& layer : d.layers) {
    std::string escaped;
    for (char c : layer.name) {
      if (c == '(' || c == ')' || c == '\\') escaped += '\\';
      escaped += c;
    }
    const std::size_t found = text.find("/Name (" + escaped + ")", at);
    INFO(layer.name);
    REQUIRE(found != std::string::npos);
    at = found;
  }
  const auto pages = siv::test::run_command("pdfinfo " + siv::test::quote(dir / "skull.pdf"));
  CHECK(std::regex_search(pages.output, std::regex(R"(Pages:\s+1\n)")));
}

TEST_CASE("PDF greys are DeviceGray, never RGB", "[render][pdf]") {
  const auto dir = siv::test::render_scratch("pdf_grey");
  for (const auto polarity : {siv::Polarity::BlackOnWhite, siv::Polarity::WhiteOnBlack}) {
    const auto path = dir / (polarity == siv::Polarity::BlackOnWhite ? "bw.pdf" : "wb.pdf");
    siv::render::write_drawing(siv::test::skull_phantom(polarity), path);
    const std::string text = qdf_text(path);
    const std::regex rgb(R"((^|\s)[-+.0-9]+\s+[-+.0-9]+\s+[-+.0-9]+\s+(rg|RG)(\s|$))");
    CHECK_FALSE(std::regex_search(text, rgb));
    const std::regex grey(R"((^|\s)[.0-9]+\s+(g|G)(\s|$))");
    CHECK(std::regex_search(text, grey));
    CHECK(count(text, "/DeviceRGB") == 0);
    CHECK(count(text, "/ColorSpace /DeviceGray") >= 1);  // the shading raster
  }
}

TEST_CASE("PDF carries Title, Subject and Creator", "[render][pdf]") {
  const auto dir = siv::test::render_scratch("pdf_info");
  siv::render::RenderOptions o;
  o.title = "cranium, anterior (outline)";
  o.subject = "cranium.nrrd";
  siv::render::write_drawing(siv::test::skull_phantom(), dir / "skull.pdf", o);
  const auto info = siv::test::run_command("pdfinfo " + siv::test::quote(dir / "skull.pdf"));
  INFO(info.output);
  CHECK(std::regex_search(info.output, std::regex(R"(Title:\s+cranium, anterior \(outline\)\n)")));
  CHECK(std::regex_search(info.output, std::regex(R"(Subject:\s+cranium\.nrrd\n)")));
  CHECK(std::regex_search(info.output, std::regex(R"(Creator:\s+SIV\n)")));
  // The same drawing and options give the same bytes (qpdf's deterministic /ID).
  CHECK(siv::render::render_drawing(siv::test::skull_phantom(), siv::render::Format::Pdf, o) ==
        siv::read_file(dir / "skull.pdf"));
}

TEST_CASE("The outline preset's varying-width strokes reach the PDF as cubic Beziers", "[render][pdf][sample_ct]") {
  const auto dir = siv::test::render_scratch("pdf_beziers");
  const siv::Drawing d = siv::test::sample_ct_drawing("outline", 1024);
  std::size_t centre_nodes = 0, strokes = 0;
  for (const auto& layer : d.layers)
    for (const auto& s : layer.strokes) {
      centre_nodes += s.nodes.size();
      ++strokes;
    }
  REQUIRE(strokes > 20);
  siv::render::write_drawing(d, dir / "outline.pdf");
  const std::string text = qdf_text(dir / "outline.pdf");
  auto ops = [&](const char* op) {
    const std::regex re(std::string(R"((?:^|\s))") + op + R"((?=\s))");
    return static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
  };
  const std::size_t moves = ops("m"), lines = ops("l"), curves = ops("c");
  const std::size_t nodes = moves + lines + curves;
  INFO("strokes " << strokes << ", centre-line nodes " << centre_nodes << "; PDF: " << moves << " m, " << lines
                  << " l, " << curves << " c");
  WARN("outline preset at 1024 px: " << strokes << " strokes, " << centre_nodes << " centre nodes -> " << moves
                                     << " m, " << lines << " l, " << curves << " c (" << double(nodes) / centre_nodes
                                     << "x)");
  CHECK(curves >= lines);           // at least half of the segments are cubics
  CHECK(nodes <= 3 * centre_nodes);  // at most 3x the centre lines' nodes
}
