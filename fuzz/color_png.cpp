// Fuzz target: read_color_png() on a sequence's colour PNG: every PNG kind (grey, palette,
// alpha, 1- to 16-bit), expanded to RGB or RGBA 8-bit.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "vkloco/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vkloco::fuzz::write_input("rgb.png", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    const vkloco::io::ColorImage image = vkloco::io::read_color_png(path);
    vkloco::fuzz::require(image.channels == 3 || image.channels == 4,
                          "a colour image with neither 3 nor 4 channels");
    vkloco::fuzz::require(image.width > 0 && image.height > 0 &&
                              image.pixels.size() == std::size_t(image.width) *
                                                         std::size_t(image.height) *
                                                         std::size_t(image.channels),
                          "a colour image whose byte count does not match its size");
  });
  return 0;
}
