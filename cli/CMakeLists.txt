# siv: the command line, the thinnest layer over siv_core and render/. Everything but main() lives in the
# library siv_cli, which the fuzz target fuzz_cli (fuzz/fuzz_cli.cpp) runs in-process.
add_library(siv_cli STATIC
  run_siv.cpp
  info_command.cpp
  convert_command.cpp
  segment_command.cpp
  volume_options.cpp
  cli_files.cpp
  progress.cpp
  buffer_dump.cpp
  render_command.cpp
  render_inputs.cpp
  gallery_command.cpp
  plate_command.cpp
)
target_include_directories(siv_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(siv_cli PUBLIC siv_core siv_render CLI11::CLI11 PRIVATE siv_warnings)
target_compile_definitions(siv_cli PRIVATE SIV_VERSION="${PROJECT_VERSION}" SIV_DEFAULT_VOLUME="${SIV_SHARE_DIR}/sample/cranium.nrrd" SIV_SOURCE_SHARE_DIR="${SIV_SHARE_DIR}")

add_executable(siv main.cpp)
target_link_libraries(siv PRIVATE siv_cli siv_warnings)
