# Warnings every vkloco target compiles with.
add_library(vkloco_warnings INTERFACE)
target_compile_options(vkloco_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  # Designated initializers leave documented defaults out on purpose.
  -Wno-missing-field-initializers)
if(VKLOCO_WERROR)
  target_compile_options(vkloco_warnings INTERFACE -Werror)
endif()
