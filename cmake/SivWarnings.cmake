# One warnings target that every SIV target links (STYLE.md, "The build").
add_library(siv_warnings INTERFACE)
target_compile_options(siv_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough -Wformat=2
  # GCC 12 reports false -Wrestrict overlaps inside std::string's operator+ at -O2 (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(SIV_WERROR)
  target_compile_options(siv_warnings INTERFACE -Werror)
endif()
if(SIV_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # ASan's instrumentation misleads GCC 12's flow analysis into false -Wmaybe-uninitialized reports inside
  # libstdc++ (std::regex, std::optional); the normal build keeps the warning.
  target_compile_options(siv_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
