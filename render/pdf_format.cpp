// PDF for print: Cairo draws each Drawing layer on a page of its own; qpdf (libqpdf) then makes each of those
// pages a form XObject and draws them all on one page, each inside the marked content of its own optional
// content group, so Acrobat, pdf.js and Inkscape show one layer per Drawing layer ("skull/outline"). The
// paper (if painted) is drawn first, outside every layer. Every grey that Cairo 1.16 writes as RGB
// ("0.5 0.5 0.5 rg") is rewritten as DeviceGray ("0.5 g"), so prepress prints black ink, not four-colour black.
// Title, Subject and Creator come from the options; creation and modification dates are fixed, and qpdf's
// deterministic /ID keeps the bytes the same on every run.
#include <cairo-pdf.h>

// qpdf 11: no PointerHolder compatibility (std::shared_ptr throughout).
#define POINTERHOLDER_TRANSITION 4
#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFExc.hh>
#include <qpdf/QPDFObjectHandle.hh>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <qpdf/QPDFPageObjectHelper.hh>
#include <qpdf/QPDFTokenizer.hh>
#include <qpdf/QPDFWriter.hh>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "render/cairo_handles.h"
#include "render/formats.h"
#include "render/paint.h"

namespace siv::render {
namespace {

// Cairo 1.16 writes the dates without the "D:" that PDF date strings begin with ("(20000101000000Z)").
// Rewrite them in place to the same length, dropping the seconds ("(D:200001010000Z)"), so no offset moves.
void fix_dates(std::vector<std::byte>& bytes) {
  const std::string_view cairo_date = "(20000101000000Z)", pdf_date = "(D:200001010000Z)";
  auto* begin = reinterpret_cast<char*>(bytes.data());
  const std::string_view text(begin, bytes.size());
  for (std::size_t at = text.find(cairo_date); at != std::string_view::npos; at = text.find(cairo_date, at + 1))
    std::copy(pdf_date.begin(), pdf_date.end(), begin + at);
}

// Rewrites "r g b rg" / "r g b RG" with r = g = b as "r g" / "r G" (DeviceGray); everything else passes.
class GreyColourFilter : public QPDFObjectHandle::TokenFilter {
 public:
  void handleToken(QPDFTokenizer::Token const& token) override {
    const auto type = token.getType();
    if (type == QPDFTokenizer::tt_integer || type == QPDFTokenizer::tt_real) {
      pending_.push_back(token);
      return;
    }
    if (type == QPDFTokenizer::tt_space && !pending_.empty()) {
      pending_.push_back(token);
      return;
    }
    if (type == QPDFTokenizer::tt_word && (token.getValue() == "rg" || token.getValue() == "RG")) {
      std::vector<std::string> numbers;
      for (const auto& t : pending_)
        if (t.getType() != QPDFTokenizer::tt_space) numbers.push_back(t.getValue());
      if (numbers.size() >= 3) {
        const std::size_t n = numbers.size();
        const double r = std::stod(numbers[n - 3]), g = std::stod(numbers[n - 2]), b = std::stod(numbers[n - 1]);
        if (r == g && g == b) {
          // Numbers before the colour (other operands) pass through unchanged.
          std::size_t seen = 0;
          for (const auto& t : pending_) {
            if (t.getType() != QPDFTokenizer::tt_space && seen++ >= n - 3) break;
            write(t.getRawValue());
          }
          write(numbers[n - 3] + (token.getValue() == "rg" ? " g" : " G"));
          pending_.clear();
          return;
        }
      }
    }
    flush();
    writeToken(token);
  }
  void handleEOF() override { flush(); }

 private:
  void flush() {
    for (const auto& t : pending_) writeToken(t);
    pending_.clear();
  }
  std::vector<QPDFTokenizer::Token> pending_;
};

std::vector<std::byte> cairo_pages(const Drawing& d, const RenderOptions& o) {
  ByteSink sink;
  const PageSizePt page = page_size_pt(d);
  SurfacePtr surface(cairo_pdf_surface_create_for_stream(write_to_sink, &sink, page.width, page.height));
  check_surface(surface.get(), "PDF");
  cairo_pdf_surface_restrict_to_version(surface.get(), CAIRO_PDF_VERSION_1_5);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "SIV");
  if (!o.title.empty()) cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, o.title.c_str());
  if (!o.subject.empty())
    cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_SUBJECT, o.subject.c_str());
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_MOD_DATE, "2000-01-01T00:00:00Z");
  {
    ContextPtr cr = make_context(surface.get(), "PDF");
    // Cairo turns arcs into cubics within its tolerance (device units, here pt): 0.02 pt keeps the round caps
    // and joins as exact as the outlines (stroke_geometry.h).
    cairo_set_tolerance(cr.get(), std::min(0.02, o.tolerance_pt()));
    // Page 1: the paper (or nothing); page 1 + i: layer i.
    // Every page is shown explicitly: Cairo drops an empty last page at finish, but not a shown one.
    if (o.paint_paper) paint_paper(cr.get(), d);
    cairo_show_page(cr.get());
    for (std::size_t i = 0; i < d.layers.size(); ++i) {
      paint_layer(cr.get(), d, i, o);
      cairo_show_page(cr.get());
    }
    check_context(cr.get(), "PDF");
  }
  finish_surface(surface.get(), "PDF");
  fix_dates(sink.bytes);
  return std::move(sink.bytes);
}

// The pages made into one page with one optional content group per layer.
std::vector<std::byte> layered(const Drawing& d, const std::vector<std::byte>& cairo_pdf) {
  QPDF pdf;
  pdf.setSuppressWarnings(true);
  pdf.processMemoryFile("cairo.pdf", reinterpret_cast<const char*>(cairo_pdf.data()), cairo_pdf.size());
  QPDFPageDocumentHelper pages_helper(pdf);
  std::vector<QPDFPageObjectHelper> pages = pages_helper.getAllPages();
  if (pages.size() != d.layers.size() + 1)
    throw Error("PDF: Cairo wrote " + std::to_string(pages.size()) + " pages for " +
                std::to_string(d.layers.size()) + " layers");

  auto filter = std::make_shared<GreyColourFilter>();
  QPDFObjectHandle xobjects = QPDFObjectHandle::newDictionary();
  QPDFObjectHandle properties = QPDFObjectHandle::newDictionary();
  QPDFObjectHandle ocgs = QPDFObjectHandle::newArray();
  std::string content = "q\n";
  // Cairo's transparency groups blend in RGB; the whole drawing is grey.
  auto grey_group = [](QPDFObjectHandle dict) {
    QPDFObjectHandle group = dict.getKey("/Group");
    if (group.isDictionary()) group.replaceKey("/CS", QPDFObjectHandle::newName("/DeviceGray"));
  };
  for (std::size_t i = 0; i < pages.size(); ++i) {
    QPDFObjectHandle form = pages[i].getFormXObjectForPage();
    form.addTokenFilter(filter);
    grey_group(form.getDict());
    const std::string name = "/Fx" + std::to_string(i);
    xobjects.replaceKey(name, form);
    if (i == 0) {
      content += name + " Do\n";
      continue;
    }
    QPDFObjectHandle ocg = pdf.makeIndirectObject(QPDFObjectHandle::newDictionary());
    ocg.replaceKey("/Type", QPDFObjectHandle::newName("/OCG"));
    ocg.replaceKey("/Name", QPDFObjectHandle::newUnicodeString(d.layers[i - 1].name));
    ocgs.appendItem(ocg);
    const std::string oc = "/oc" + std::to_string(i);
    properties.replaceKey(oc, ocg);
    content += "/OC " + oc + " BDC " + name + " Do EMC\n";
  }
  content += "Q\n";

  // A new page (the forms read their pages' contents when written, so those pages must stay as they are).
  QPDFPageObjectHelper page = pages[0].shallowCopyPage();
  QPDFObjectHandle resources = QPDFObjectHandle::newDictionary();
  resources.replaceKey("/XObject", xobjects);
  resources.replaceKey("/Properties", properties);
  page.getObjectHandle().replaceKey("/Resources", resources);
  page.getObjectHandle().replaceKey("/Contents", QPDFObjectHandle::newStream(&pdf, content));
  grey_group(page.getObjectHandle());
  pages_helper.addPage(page, false);
  for (auto& p : pages) pages_helper.removePage(p);

  QPDFObjectHandle config = QPDFObjectHandle::newDictionary();
  config.replaceKey("/Name", QPDFObjectHandle::newUnicodeString("Layers"));
  config.replaceKey("/Order", ocgs);
  config.replaceKey("/ON", ocgs);
  config.replaceKey("/OFF", QPDFObjectHandle::newArray());
  QPDFObjectHandle oc_properties = QPDFObjectHandle::newDictionary();
  oc_properties.replaceKey("/OCGs", ocgs);
  oc_properties.replaceKey("/D", config);
  pdf.getRoot().replaceKey("/OCProperties", oc_properties);
  pdf.getRoot().replaceKey("/PageMode", QPDFObjectHandle::newName(d.layers.empty() ? "/UseNone" : "/UseOC"));

  QPDFWriter writer(pdf);
  writer.setOutputMemory();
  writer.setDeterministicID(true);
  writer.setStreamDataMode(qpdf_s_compress);
  writer.setCompressStreams(true);
  writer.setObjectStreamMode(qpdf_o_disable);
  writer.setMinimumPDFVersion("1.5");
  writer.write();
  std::unique_ptr<Buffer> buffer(writer.getBuffer());
  std::vector<std::byte> out(buffer->getSize());
  std::memcpy(out.data(), buffer->getBuffer(), buffer->getSize());
  return out;
}

}  // namespace

std::vector<std::byte> render_pdf(const Drawing& d, const RenderOptions& o) {
  const std::vector<std::byte> pages = cairo_pages(d, o);
  try {
    return layered(d, pages);
  } catch (const Error&) {
    throw;
  } catch (const QPDFExc& e) {
    throw Error(std::string("PDF: qpdf: ") + e.what());
  } catch (const std::logic_error& e) {
    throw Error(std::string("PDF: qpdf: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw Error(std::string("PDF: qpdf: ") + e.what());
  }
}

}  // namespace siv::render
