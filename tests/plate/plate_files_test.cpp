// A plate's files as the clients read them: the Cairo measure bounds each text's ink (so boxes that do not
// overlap are texts that do not), pdftotext finds the labels and the scale bar, pdffonts an embedded DejaVu
// Sans, and the annotation is a layer of its own in the PDF (an optional content group) and the SVG.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "plate/plate.h"
#include "plate_test_support.h"
#include "render/render.h"
#include "render/text_face.h"

using namespace siv;

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Plate small_plate() {
  PlateParams params;
  params.layout.width_mm = 120;
  const std::vector<PlatePanel> panels = {
      test::ellipse_panel(40, 30, 20, 15, 16, 11,
                          {{"skull", {10, 12}, Side::Left}, {"brain", {24, 18}, Side::Right}}),
      test::ellipse_panel(30, 30, 15, 15, 11, 11, {{"mandible", {20, 9}, Side::Right}})};
  return make_plate(panels, 0.25, params, render::measure_text);
}

}  // namespace

TEST_CASE("The Cairo measure bounds each text's ink in the picture", "[plate][files]") {
  for (const std::string text : {"skull", "brain", "Wg|AVAV", "maxillary sinus", "20 mm", "C"}) {
    for (const double size_pt : {5.0, 7.0, 12.0}) {
      Drawing d;
      d.width_mm = 76.2,
      d.height_mm = 12.7;  // whole pixels at 1200 dpi (a partly covered edge pixel is not paper)
      d.page_from_image = Affine2{};
      Layer layer;
      layer.name = "annotation";
      Text t;
      t.origin = {5, 10};
      t.size_pt = size_pt;
      t.utf8 = text;
      layer.texts.push_back(t);
      d.layers.push_back(layer);
      const TextMetrics m = render::measure_text(text, size_pt);
      render::RenderOptions o;
      o.png_dpi = 1200;
      const render::GreyImage img = render::render_grey(d, o);
      const double px_per_mm = 1200 / 25.4;
      double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          if (img.grey[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                       static_cast<std::size_t>(x)] >= 250)
            continue;
          x0 = std::min(x0, x / px_per_mm), x1 = std::max(x1, (x + 1) / px_per_mm);
          y0 = std::min(y0, y / px_per_mm), y1 = std::max(y1, (y + 1) / px_per_mm);
        }
      INFO(text << " at " << size_pt << " pt: ink [" << x0 << ", " << x1 << "] x [" << y0 << ", " << y1
                << "], measured width " << m.width_mm << ", ascent " << m.ascent_mm << ", descent "
                << m.descent_mm);
      const double slack = 2 / px_per_mm;  // antialiasing
      CHECK(x0 >= 5 - slack);
      CHECK(x1 <= 5 + m.width_mm + slack);
      CHECK(y0 >= 10 - m.ascent_mm - slack);
      CHECK(y1 <= 10 + m.descent_mm + slack);
      CHECK(x1 - x0 >= 0.7 * m.width_mm);  // the measure is not wildly generous either
    }
  }
}

TEST_CASE(
    "PDF: pdftotext finds the labels and the scale bar, pdffonts the embedded font, the annotation its own "
    "OCG",
    "[plate][files]") {
  const Plate plate = small_plate();
  REQUIRE(plate.bar);
  const std::filesystem::path dir = test::plate_scratch("files");
  const std::filesystem::path pdf = dir / "plate.pdf", svg = dir / "plate.svg";
  render::write_drawing(plate.drawing, pdf);
  render::write_drawing(plate.drawing, svg);
  const test::ClientResult text = test::run_client("pdftotext " + pdf.string() + " -");
  REQUIRE(text.exit_code == 0);
  for (const std::string& word :
       std::vector<std::string>{"skull", "brain", "mandible", "A", "B", plate.bar->label})
    CHECK(text.output.find(word) != std::string::npos);
  CHECK(plate.bar->label.find(" mm") != std::string::npos);
  const test::ClientResult fonts = test::run_client("pdffonts " + pdf.string());
  REQUIRE(fonts.exit_code == 0);
  INFO(fonts.output);
  CHECK(fonts.output.find("DejaVuSans") != std::string::npos);
  // Every font line says "yes" under emb (the first of the yes/no columns).
  std::istringstream lines(fonts.output);
  std::string line;
  int font_lines = 0;
  while (std::getline(lines, line)) {
    if (line.find("DejaVu") == std::string::npos) continue;
    ++font_lines;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    REQUIRE(w.size() >= 6);
    CHECK(w[w.size() - 5] == "yes");  // emb sub uni object ID: emb is fifth from the end
  }
  CHECK(font_lines >= 1);
  const test::ClientResult qdf = test::run_client("qpdf --qdf --object-streams=disable " + pdf.string() +
                                                  " " + (dir / "plate.qdf.pdf").string());
  CHECK((qdf.exit_code == 0 || qdf.exit_code == 3));
  const std::string q = read_text(dir / "plate.qdf.pdf");
  CHECK(q.find("/OCProperties") != std::string::npos);
  CHECK(q.find("/Name (annotation)") != std::string::npos);
  CHECK(q.find("/Name (A/shape/outline)") != std::string::npos);
  // SVG: the annotation is an Inkscape layer.
  const std::string s = read_text(svg);
  CHECK(s.find("inkscape:groupmode=\"layer\"") != std::string::npos);
  CHECK(s.find("inkscape:label=\"annotation\"") != std::string::npos);
}

TEST_CASE("The scale bar is exact in the PDF too: poppler's picture of it", "[plate][files]") {
  const Plate plate = small_plate();
  REQUIRE(plate.bar);
  const std::filesystem::path dir = test::plate_scratch("bar_pdf");
  Drawing only_bar = plate.drawing;  // the bar alone: its stroke, no text, no panels
  only_bar.layers = {plate.drawing.layers.back()};
  only_bar.layers[0].strokes = {only_bar.layers[0].strokes.back()};
  only_bar.layers[0].dots.clear();
  only_bar.layers[0].texts.clear();
  render::write_drawing(only_bar, dir / "bar.pdf");
  // 2400 dpi over a strip around the bar's centre line.
  const double dpi = 2400, px_per_mm = dpi / 25.4;
  const Box& b = plate.bar->bar;
  const int x = static_cast<int>((b.x0 - 2) * px_per_mm), w = static_cast<int>((b.width() + 4) * px_per_mm);
  const int y = static_cast<int>(std::floor(0.5 * (b.y0 + b.y1) * px_per_mm));
  const test::ClientResult r = test::run_client("pdftoppm -r 2400 -gray -x " + std::to_string(x) + " -y " +
                                                std::to_string(y) + " -W " + std::to_string(w) + " -H 1 " +
                                                (dir / "bar.pdf").string() + " " + (dir / "bar").string());
  REQUIRE(r.exit_code == 0);
  std::filesystem::path pgm;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".pgm") pgm = e.path();
  REQUIRE(!pgm.empty());
  // A binary PGM: "P5\n<w> <h>\n255\n" then the row.
  std::ifstream in(pgm, std::ios::binary);
  std::string magic;
  int pw = 0, ph = 0, maxval = 0;
  in >> magic >> pw >> ph >> maxval;
  in.get();
  REQUIRE(magic == "P5");
  REQUIRE(ph == 1);
  std::vector<unsigned char> row(static_cast<std::size_t>(pw));
  in.read(reinterpret_cast<char*>(row.data()), pw);
  double ink_px = 0;
  for (const unsigned char g : row) ink_px += (255 - g) / 255.0;
  const double measured = ink_px / px_per_mm;
  INFO("poppler: " << measured << " mm for " << plate.bar->page_length_mm << " mm");
  CHECK(std::abs(measured - plate.bar->page_length_mm) <= 1e-3 * plate.bar->page_length_mm);
}
