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
