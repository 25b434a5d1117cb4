# siv_core: the SIV library. No Cairo, no OpenGL, no GLFW (STYLE.md habit 6; tests/core/dependency_test checks).
add_library(siv_core STATIC
  core/array3.cpp
  core/byte_order.cpp
  core/error.cpp
  core/warnings.cpp
  core/checks.cpp
  core/scalar_type.cpp
  io/compression.cpp
  io/file_io.cpp
  io/output_transaction.cpp
  io/read_options.cpp
  io/text_fields.cpp
  io/json_reader.cpp
  io/nrrd_header.cpp
  io/nrrd_read.cpp
  io/nrrd_write.cpp
  io/raw.cpp
  io/nifti.cpp
  io/metaimage.cpp
  io/slice_sequence.cpp
  io/dicom.cpp
  io/dicom_codestream.cpp
  io/dicom_files.cpp
  io/dicom_lengths.cpp
  io/volume_io.cpp
  phantom/phantoms.cpp
  drawing/drawing.cpp
  drawing/drawing_bounds.cpp
  drawing/drawing_dump.cpp
  drawing/layer_image.cpp
  drawing/compose.cpp
  io/itksnap_labels.cpp
  io/seg_nrrd.cpp
  io/segmentation_file.cpp
  segment/edit_history.cpp
  segment/region.cpp
  segment/region_grow.cpp
  segment/segmentation.cpp
  session/replay.cpp
  session/session.cpp
  volume/volume.cpp
  camera/camera.cpp
  gbuffer/gbuffers.cpp
  gbuffer/gradient.cpp
  gbuffer/raycast.cpp
  gbuffer/fill_holes.cpp
  light/light_map.cpp
  light/tone_curve.cpp
  light/ambient_occlusion.cpp
  npr/silhouette.cpp
  npr/shading.cpp
  npr/outline.cpp
  npr/label_region.cpp
  npr/placement_checks.cpp
  npr/hatching.cpp
  npr/stipple.cpp
  npr/copperplate.cpp
  style/style.cpp
  illustrate/illustrate.cpp
  illustrate/illustration_cache.cpp
  illustrate/gallery.cpp
  plate/page_box.cpp
  plate/text_metrics.cpp
  plate/scale_bar.cpp
  plate/label_anchor.cpp
  plate/label_layout.cpp
  plate/plate_layout.cpp
  plate/plate_views.cpp
  plate/plate.cpp
  plate/plate_pipeline.cpp
  lines/edge_chain.cpp
  lines/canny.cpp
  lines/hausdorff.cpp
  lines/bezier_fit.cpp
  lines/waviness.cpp
  lines/line_cleanup.cpp
  lines/curve_smoothing.cpp
)
target_include_directories(siv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Where preset_search_dirs() finds the source tree's presets (style/style.cpp).
set_source_files_properties(style/style.cpp PROPERTIES COMPILE_DEFINITIONS "SIV_SOURCE_SHARE_DIR=\"${SIV_SHARE_DIR}\"")
target_link_libraries(siv_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE siv_warnings ZLIB::ZLIB BZip2::BZip2 PNG::PNG TIFF::TIFF)
# DICOM (issue 22) through GDCM. Only io/dicom_files.cpp sees its headers (as system headers, so -Werror does not
# judge them); LINK_ONLY keeps its include folder off every other source. Debian's GDCMTargets.cmake lists
# the gdcm command-line tools it lacks (libgdcm-tools) as STATUS lines: hidden here.
set(siv_saved_log_level "${CMAKE_MESSAGE_LOG_LEVEL}")
set(CMAKE_MESSAGE_LOG_LEVEL NOTICE)
find_package(GDCM 3.0 REQUIRED)
set(CMAKE_MESSAGE_LOG_LEVEL "${siv_saved_log_level}")
set_source_files_properties(io/dicom_files.cpp PROPERTIES COMPILE_OPTIONS "-isystem;${GDCM_INCLUDE_DIRS}")
target_link_libraries(siv_core PRIVATE $<LINK_ONLY:gdcmMSFF> $<LINK_ONLY:gdcmDSED> $<LINK_ONLY:gdcmCommon>)
