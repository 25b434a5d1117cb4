# libFuzzer targets, one per reader and one for the command line (clang only): configure with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DSIV_BUILD_FUZZ=ON
# and run tools/fuzz.sh build-fuzz SECONDS. Seed inputs live in fuzz/corpus/<reader>/; those the readers'
# own sample files do not give are written by make_fuzz_seeds (not built by default).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SIV_BUILD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
endif()
foreach(reader nrrd nifti metaimage slices seg_nrrd itksnap_labels json raw nrrd_header_length dicom)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE siv_core siv_warnings)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
# The command line in-process (cli/run_siv.h): every subcommand over a tiny volume in a scratch folder.
add_executable(fuzz_cli fuzz_cli.cpp)
target_link_libraries(fuzz_cli PRIVATE siv_cli siv_core siv_render siv_warnings CLI11::CLI11)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
add_executable(make_fuzz_seeds EXCLUDE_FROM_ALL make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE siv_core siv_warnings)
