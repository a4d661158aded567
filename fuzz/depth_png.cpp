// Fuzz target: read_depth_png() on a sequence's 16-bit depth PNG: libpng's chunks and
// inflate, the kind check (16-bit grey only) and the header's size against the file's.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "vkloco/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vkloco::fuzz::write_input("depth.png", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    const vkloco::io::DepthImage image = vkloco::io::read_depth_png(path);
    vkloco::fuzz::require(image.width > 0 && image.height > 0 &&
                              image.pixels.size() == std::size_t(image.width) * std::size_t(image.height),
                          "a depth image whose pixel count does not match its size");
  });
  return 0;
}
