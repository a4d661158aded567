# Warnings every vkloco target compiles with.
add_library(vkloco_warnings INTERFACE)
target_compile_options(vkloco_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  # Designated initializers leave documented defaults out on purpose.
  -Wno-missing-field-initializers)
if(VKLOCO_WERROR)
  # GCC 12's optimizer-driven warnings report false positives inside libstdc++ at -O3
  # (e.g. -Wrestrict on std::string concatenation, GCC bug 105329): shown, not fatal.
  target_compile_options(vkloco_warnings INTERFACE -Werror
    -Wno-error=restrict -Wno-error=stringop-overflow -Wno-error=array-bounds
    -Wno-error=maybe-uninitialized)
endif()
