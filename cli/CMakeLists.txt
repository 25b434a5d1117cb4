# siv: the command line, the thinnest layer over siv_core and render/.
add_executable(siv
  main.cpp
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
)
target_include_directories(siv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(siv PRIVATE siv_core siv_render siv_warnings CLI11::CLI11)
target_compile_definitions(siv PRIVATE SIV_VERSION="${PROJECT_VERSION}" SIV_DEFAULT_VOLUME="${SIV_SHARE_DIR}/sample/cranium.nrrd" SIV_SOURCE_SHARE_DIR="${SIV_SHARE_DIR}")
