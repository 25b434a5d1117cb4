# render/: turns a Drawing into PNG, PDF, SVG, PS and EPS through Cairo; sees nothing but the Drawing.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg cairo-ps cairo-png)
pkg_check_modules(QPDF REQUIRED IMPORTED_TARGET libqpdf)  # PDF layers and DeviceGray (pdf_format.cpp)
find_package(pugixml REQUIRED)  # the SVG document's structure (svg_format.cpp, plot_svg.cpp)

add_library(siv_render STATIC
  render.cpp
  cairo_handles.cpp
  paint.cpp
  text_face.cpp
  stroke_geometry.cpp
  png_encode.cpp
  png_format.cpp
  pdf_format.cpp
  pdf_layers.cpp
  svg_format.cpp
  svg_pieces.cpp
  plot_order.cpp
  plot_svg.cpp
  ps_format.cpp
  eps_format.cpp
)
target_include_directories(siv_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(siv_render PUBLIC siv_core PkgConfig::CAIRO PRIVATE siv_warnings PNG::PNG pugixml::pugixml PkgConfig::QPDF)
# qpdf 11's headers do not compile as C++20 with clang 14 (a vector of an incomplete type in JSON.hh): the one file
# that includes them is C++17.
set_source_files_properties(pdf_layers.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
