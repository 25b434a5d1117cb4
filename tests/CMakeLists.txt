# The test suite: one Catch2 executable, sources mirroring src/ (STYLE.md habit 11).
add_executable(siv_tests
  core/array3_test.cpp
  core/rng_test.cpp
  core/dependency_test.cpp
  io/compression_test.cpp
  io/file_io_test.cpp
  io/output_transaction_test.cpp
  io/nrrd_test.cpp
  io/nrrd_bad_input_test.cpp
  io/nifti_test.cpp
  io/metaimage_test.cpp
  io/slice_sequence_test.cpp
  io/volume_io_test.cpp
  io/dicom_test.cpp
  io/dicom_malformed_test.cpp
  io/sample_ct_test.cpp
  phantom/phantoms_test.cpp
  segment/edit_history_test.cpp
  segment/region_grow_test.cpp
  segment/segmentation_test.cpp
  io/seg_nrrd_test.cpp
  io/itksnap_labels_test.cpp
  session/session_test.cpp
  drawing/drawing_test.cpp
  drawing/drawing_bounds_test.cpp
  volume/volume_test.cpp
  camera/camera_test.cpp
  gbuffer/gradient_test.cpp
  gbuffer/raycast_test.cpp
  light/light_map_test.cpp
  light/tone_curve_test.cpp
  light/ambient_occlusion_test.cpp
  npr/silhouette_test.cpp
  npr/shading_test.cpp
  npr/outline_test.cpp
  npr/hatching_test.cpp
  npr/stipple_test.cpp
  npr/copperplate_test.cpp
  style/style_test.cpp
  illustrate/illustrate_test.cpp
  illustrate/illustration_cache_test.cpp
  illustrate/gallery_test.cpp
  lines/canny_test.cpp
  lines/hausdorff_test.cpp
  lines/bezier_fit_test.cpp
  lines/waviness_test.cpp
  lines/line_cleanup_test.cpp
  lines/curve_smoothing_test.cpp
  support/test_paths.cpp
  support/test_volumes.cpp
  support/test_gbuffers.cpp
)
target_include_directories(siv_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(siv_tests PRIVATE siv_core nlohmann_json::nlohmann_json siv_warnings Catch2::Catch2WithMain PNG::PNG TIFF::TIFF ZLIB::ZLIB)
target_compile_definitions(siv_tests PRIVATE
  SIV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SIV_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd"
  SIV_BINARY="$<TARGET_FILE:siv>")
catch_discover_tests(siv_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The Cairo backend's tests (their own executable: they link render/ and call the real clients).
add_subdirectory(render)

# Figure plates (issue 23): layout, scale bar, labels, and siv plate end to end.
add_subdirectory(plate)

# The segmentation viewer: its model, and siv-viewer end to end under Xvfb.
if(SIV_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()

# The command line, end to end (exit codes, messages, no partial output).
add_test(NAME cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:siv> ${SIV_SHARE_DIR}/sample/cranium.nrrd)
# Issue 16: outputs never inputs, races, signals, absurd headers and sizes, warnings (bounded RSS and time).
add_test(NAME cli_hostile_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_input_test.sh $<TARGET_FILE:siv> ${SIV_SHARE_DIR}/sample/cranium.nrrd)
# Issue 22: DICOM folders on the command line (fixtures by tools/make_dicom_series.py with Debian's pydicom).
add_test(NAME cli_dicom COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dicom_cli_test.sh $<TARGET_FILE:siv> ${SIV_SHARE_DIR}/sample/cranium.nrrd ${PROJECT_SOURCE_DIR})

# CTest names come from the test case names; brackets in a name break CMake's list handling in
# catch_discover_tests (every later test would fold into one), so refuse them at configure time.
file(GLOB_RECURSE siv_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${siv_test_sources})
  file(STRINGS ${source} bracketed REGEX "TEST_CASE\\(\"[^\"]*[][][^\"]*\"")
  if(bracketed)
    message(FATAL_ERROR "${source}: a TEST_CASE name holds '[' or ']', which breaks CTest discovery: ${bracketed}")
  endif()
endforeach()
