// PDF layers and DeviceGray through libqpdf (pdf_layers.h). Compiled as C++17: qpdf 11's JSON.hh holds a
// std::vector of its own incomplete type, which clang 14 refuses under C++20's constexpr destructors.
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

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/pdf_layers.h"

namespace siv::render {
namespace {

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

// The pages made into one page with one optional content group per layer.
std::vector<std::byte> layered(const std::vector<std::byte>& cairo_pdf, const std::vector<std::string>& names) {
  QPDF pdf;
  pdf.setSuppressWarnings(true);
  pdf.processMemoryFile("cairo.pdf", reinterpret_cast<const char*>(cairo_pdf.data()), cairo_pdf.size());
  QPDFPageDocumentHelper pages_helper(pdf);
  std::vector<QPDFPageObjectHelper> pages = pages_helper.getAllPages();
  if (pages.size() != names.size() + 1)
    throw Error("PDF: Cairo wrote " + std::to_string(pages.size()) + " pages for " +
                std::to_string(names.size()) + " layers");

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
    ocg.replaceKey("/Name", QPDFObjectHandle::newUnicodeString(names[i - 1]));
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
  pdf.getRoot().replaceKey("/PageMode", QPDFObjectHandle::newName(names.empty() ? "/UseNone" : "/UseOC"));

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

std::vector<std::byte> layered_pdf(const std::vector<std::byte>& cairo_pdf, const std::vector<std::string>& names) {
  try {
    return layered(cairo_pdf, names);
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
