#pragma once
// The images of a sequence folder: 16-bit depth PNGs (uint16 units of the calibration's
// depth_scale, 0 = no measurement) and 8-bit RGB or RGBA colour PNGs.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vkloco::io {

// Row-major depth in units of depth_scale; 0 is "no measurement".
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> pixels;
};

// Row-major, interleaved 8-bit channels: 3 (RGB) or 4 (RGBA).
struct ColorImage {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::uint8_t> pixels;
};

// zlib level of written PNGs: 1 is several times faster than the default 6 and about 10 %
// larger on rendered frames, the better trade for recording.
inline constexpr int kFastPngCompression = 1;

// PNG files in memory; the same image and level always give the same bytes. Throws
// vkloco::Error when the pixel count does not match the size.
std::string encode_depth_png(const DepthImage& image, int compression_level = kFastPngCompression);
// A colour image as an 8-bit RGB PNG file's bytes; vkloco::Error when the pixel count
// does not match the size.
std::string encode_color_png(const ColorImage& image, int compression_level = kFastPngCompression);

// Atomic writes (a temporary file, then a rename); vkloco::Error naming the file.
void write_depth_png(const std::filesystem::path& path, const DepthImage& image,
                     int compression_level = kFastPngCompression);
// write_depth_png() for a colour image (8-bit RGB PNG).
void write_color_png(const std::filesystem::path& path, const ColorImage& image,
                     int compression_level = kFastPngCompression);

// Reads a 16-bit single-channel PNG; vkloco::Error naming the file when it is missing,
// malformed or of another kind (e.g. an 8-bit colour image).
DepthImage read_depth_png(const std::filesystem::path& path);

// Reads an 8-bit (or 16-bit, reduced to 8) colour or grey PNG as RGB, or RGBA when it has
// transparency; vkloco::Error naming the file when it is missing or malformed.
ColorImage read_color_png(const std::filesystem::path& path);

}  // namespace vkloco::io
