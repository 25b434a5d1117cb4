# The Cairo backend's tests: their own executable, linking render/; they run the real clients (pdftoppm,
# rsvg-convert, gs, qpdf) and never skip when one is missing.
find_package(pugixml REQUIRED)  # the SVG tests read the files back
add_executable(siv_render_tests
  support/phantom_drawings.cpp
  support/raster_compare.cpp
  support/clients.cpp
  support/sample_ct_drawings.cpp
  stroke_geometry_test.cpp
  formats_test.cpp
  clients_test.cpp
  seams_test.cpp
  golden_test.cpp
  shading_render_test.cpp
  svg_objects_test.cpp
  plot_order_test.cpp
  plotter_test.cpp
  pdf_print_test.cpp
  ink_fidelity_test.cpp
)
target_include_directories(siv_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(siv_render_tests PRIVATE siv_render siv_core siv_warnings Catch2::Catch2WithMain PNG::PNG pugixml::pugixml)
target_compile_definitions(siv_render_tests PRIVATE
  SIV_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
  SIV_RENDER_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  SIV_SHARE_DIR="${SIV_SHARE_DIR}")
catch_discover_tests(siv_render_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TEST_PREFIX "render: ")
# Plotter mode on the command line (issue 18): exit codes, the report on stdout and stderr.
add_test(NAME "render: siv render --plotter" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plotter_cli_test.sh $<TARGET_FILE:siv> ${SIV_SHARE_DIR}/sample/cranium.nrrd)
