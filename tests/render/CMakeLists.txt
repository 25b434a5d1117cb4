# The Cairo backend's tests: their own executable, linking render/; they run the real clients (pdftoppm,
# rsvg-convert, gs, qpdf) and never skip when one is missing.
add_executable(siv_render_tests
  support/phantom_drawings.cpp
  support/raster_compare.cpp
  support/clients.cpp
  stroke_geometry_test.cpp
  formats_test.cpp
  clients_test.cpp
  seams_test.cpp
  golden_test.cpp
  shading_render_test.cpp
  pdf_print_test.cpp
)
target_include_directories(siv_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(siv_render_tests PRIVATE siv_render siv_core siv_warnings Catch2::Catch2WithMain PNG::PNG)
target_compile_definitions(siv_render_tests PRIVATE
  SIV_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
  SIV_RENDER_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
catch_discover_tests(siv_render_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TEST_PREFIX "render: ")
