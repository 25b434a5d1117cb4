# Figure plates (issue 23): the pure geometry (boxes, scale bar, anchors, label columns, layout), the plate on
# phantoms through the pipeline, the files as the clients read them (pdftotext, pdffonts), and `siv plate` end
# to end. Their own executable: they link render/ for the font measure and the files.
add_executable(siv_plate_tests
  plate_test_support.cpp
  page_box_test.cpp
  scale_bar_test.cpp
  label_anchor_test.cpp
  label_layout_test.cpp
  plate_layout_test.cpp
  plate_phantom_test.cpp
  plate_files_test.cpp
)
target_include_directories(siv_plate_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(siv_plate_tests PRIVATE siv_render siv_core siv_warnings Catch2::Catch2WithMain)
target_compile_definitions(siv_plate_tests PRIVATE
  SIV_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
  SIV_PLATE_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
catch_discover_tests(siv_plate_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TEST_PREFIX "plate: ")
# The issue's command on the sample CT: a 175 mm page whose PDF holds the labels and the scale bar's text in an
# embedded font, and an SVG whose annotation is a layer of its own.
add_test(NAME "plate: siv plate on the sample CT" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plate_cli_test.sh $<TARGET_FILE:siv> ${SIV_SHARE_DIR}/sample/cranium.nrrd)
