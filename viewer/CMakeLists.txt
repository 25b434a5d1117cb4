# viewer/: the segmentation viewer, siv-viewer (GLFW + OpenGL 3.3 core + Dear ImGui). It uses src/ and render/;
# nothing uses it (STYLE.md habit 6). Debian's libimgui-dev has the GLFW/OpenGL3 backends compiled into
# libimgui.a (TOOLCHAIN.md), so there are no backend sources here.
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# The parts without GL (camera control, slicing, picking, classification, the document, scripts), which the
# tests can also link.
add_library(siv_viewer_model STATIC
  transfer_function.cpp
  view_camera.cpp
  slicing.cpp
  empty_space.cpp
  picking.cpp
  document.cpp
  script.cpp
  style_edit.cpp
  illustration_job.cpp
)
target_include_directories(siv_viewer_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(siv_viewer_model PUBLIC siv_core siv_render PRIVATE siv_warnings)

add_executable(siv-viewer
  main.cpp
  viewer_app.cpp
  panels.cpp
  illustration_ui.cpp
  volume_renderer.cpp
  gl_handles.cpp
)
target_include_directories(siv-viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/render)
target_link_libraries(siv-viewer PRIVATE siv_viewer_model siv_render siv_core siv_warnings CLI11::CLI11
  glfw PkgConfig::EPOXY PkgConfig::IMGUI OpenGL::OpenGL ${CMAKE_DL_LIBS})
target_compile_definitions(siv-viewer PRIVATE SIV_DEFAULT_VOLUME="${SIV_SHARE_DIR}/sample/cranium.nrrd")
