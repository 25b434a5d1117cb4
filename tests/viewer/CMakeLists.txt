# The viewer's tests: the parts without GL in one Catch2 run, and siv-viewer end to end under Xvfb (Mesa's
# llvmpipe). They never skip. Mesa leaves a 112-byte LeakSanitizer "leak" that no suppression matches
# (TOOLCHAIN.md section 4), hence detect_leaks=0 for them.
add_executable(siv_viewer_tests
  model_test.cpp
  viewer_test.cpp
  illustration_test.cpp
  dicom_viewer_test.cpp
  viewer_support.cpp
  ${PROJECT_SOURCE_DIR}/tests/render/support/raster_compare.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/test_volumes.cpp
)
target_include_directories(siv_viewer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(siv_viewer_tests PRIVATE siv_viewer_model siv_core siv_warnings Catch2::Catch2WithMain PNG::PNG)
target_compile_definitions(siv_viewer_tests PRIVATE
  SIV_VIEWER_BINARY="$<TARGET_FILE:siv-viewer>"
  SIV_BINARY="$<TARGET_FILE:siv>"
  SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd"
  SIV_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
  SIV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIV_VIEWER_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(siv_viewer_tests siv-viewer siv)

add_test(NAME "viewer: model" COMMAND siv_viewer_tests "[model]")
set(siv_xvfb xvfb-run -a -s "-screen 0 1280x1024x24")
foreach(tag click grow session golden errors illustrate dicom)
  add_test(NAME "viewer: ${tag}" COMMAND ${siv_xvfb} $<TARGET_FILE:siv_viewer_tests> "[${tag}]")
  set_tests_properties("viewer: ${tag}" PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" TIMEOUT 300)
endforeach()
