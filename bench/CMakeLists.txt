# Benchmarks (Google Benchmark). Run: build/bench/siv_bench [--benchmark_filter=...]
add_executable(siv_bench read_bench.cpp)
target_link_libraries(siv_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
target_compile_definitions(siv_bench PRIVATE SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd")

# Region growing on the sample CT against a queue BFS and, when found, ITK's ConnectedThresholdImageFilter.
# ITK (Debian: libinsighttoolkit5-dev) is optional and used by this benchmark only; its headers are SYSTEM so
# that our warnings do not fire inside them.
add_executable(siv_grow_bench region_grow_bench.cpp)
target_link_libraries(siv_grow_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
target_compile_definitions(siv_grow_bench PRIVATE SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd")
find_package(ITK QUIET COMPONENTS ITKCommon ITKRegionGrowing)
if(ITK_FOUND)
  message(STATUS "siv_grow_bench: comparing with ITK ${ITK_VERSION}")
  target_include_directories(siv_grow_bench SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(siv_grow_bench PRIVATE ${ITK_LIBRARIES})
  target_compile_definitions(siv_grow_bench PRIVATE SIV_HAVE_ITK)
else()
  message(STATUS "siv_grow_bench: ITK not found (libinsighttoolkit5-dev), benchmarking without it")
endif()

# Writing Drawings to every format (render/).
add_executable(siv_drawing_bench drawing_bench.cpp)
target_link_libraries(siv_drawing_bench PRIVATE siv_core siv_render siv_warnings benchmark::benchmark)

# Gradient estimation, the light map and its Gaussian blur (src/gbuffer/gradient, src/light/light_map).
add_executable(siv_light_bench light_bench.cpp)
target_link_libraries(siv_light_bench PRIVATE siv_core siv_warnings benchmark::benchmark)

# The G-buffer ray caster on the sample CT's skull: isosurface and mask modes, empty-space skipping against brute force.
add_executable(siv_gbuffer_bench gbuffer_bench.cpp)
target_link_libraries(siv_gbuffer_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
target_compile_definitions(siv_gbuffer_bench PRIVATE SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd")

# Sub-pixel Canny chains (src/lines/canny) on depth- and normal-like images and, when found, OpenCV's cv::Canny
# on the same depth image. OpenCV (Debian: libopencv-dev) is optional and used by this benchmark only; SYSTEM
# headers so that our warnings do not fire inside them.
add_executable(siv_canny_bench canny_bench.cpp)
target_link_libraries(siv_canny_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  message(STATUS "siv_canny_bench: comparing with OpenCV ${OpenCV_VERSION}")
  target_include_directories(siv_canny_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(siv_canny_bench PRIVATE ${OpenCV_LIBS})
  target_compile_definitions(siv_canny_bench PRIVATE SIV_HAVE_OPENCV)
else()
  message(STATUS "siv_canny_bench: OpenCV not found (libopencv-dev), benchmarking without it")
endif()

# Schneider Bézier fitting of noisy edge chains (src/lines/bezier_fit): 1000 chains of 200 points, points per second.
add_executable(siv_bezier_bench bezier_bench.cpp)
target_link_libraries(siv_bezier_bench PRIVATE siv_core siv_warnings benchmark::benchmark)

# Hausdorff distance (grid against brute force) and duplicate-edge removal (src/lines/hausdorff).
add_executable(siv_hausdorff_bench hausdorff_bench.cpp)
target_link_libraries(siv_hausdorff_bench PRIVATE siv_core siv_warnings benchmark::benchmark)

# Short hatching and stippling (src/npr/hatching, src/npr/stipple): 10 000 / 100 000 strokes, 100 000 / 1 000 000 dots, time per primitive.
add_executable(siv_hatching_bench hatching_bench.cpp)
target_link_libraries(siv_hatching_bench PRIVATE siv_core siv_warnings benchmark::benchmark)

# Copper-plate lines (src/npr/copperplate): the one-pass contour extractor against one plane at a time, 512^2 ..
# 2048^2 with 20, 100 and 500 planes; prints the ratios.
add_executable(siv_copperplate_bench copperplate_bench.cpp)
target_link_libraries(siv_copperplate_bench PRIVATE siv_core siv_warnings benchmark::benchmark)

# Segment tables and operation lists that grow (issue 16): 4000 / 16000 / 65535 segment creates and .seg.nrrd
# writes and reads, 100k / 200k / 400k replayed and session-read edits; prints each one's ratio to linear.
add_executable(siv_segment_table_bench segment_table_bench.cpp)
target_link_libraries(siv_segment_table_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
