# Benchmarks (Google Benchmark). Run: build/bench/siv_bench [--benchmark_filter=...]
add_executable(siv_bench read_bench.cpp)
target_link_libraries(siv_bench PRIVATE siv_core siv_warnings benchmark::benchmark)
target_compile_definitions(siv_bench PRIVATE SIV_SAMPLE_CT="${SIV_SHARE_DIR}/sample/cranium.nrrd")
