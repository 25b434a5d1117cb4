# One warnings target that every SIV target links (STYLE.md, "The build").
add_library(siv_warnings INTERFACE)
target_compile_options(siv_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough -Wformat=2)
if(SIV_WERROR)
  target_compile_options(siv_warnings INTERFACE -Werror)
endif()
