// 16-bit depth and 8-bit colour PNGs with libpng's classic API: its simplified API treats
// 16-bit grey as linear light and converts it by the file's gamma, which would change
// depth values.
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <string>

#include "vkloco/files/files.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/image.hpp"

namespace vkloco::io {
namespace {

// libpng reports errors by calling back; the message is kept and control returns to the
// setjmp of the reading or writing function, which throws it as vkloco::Error.
struct PngErrorState {
  std::jmp_buf jump;
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  std::longjmp(state->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

struct MemoryReader {
  const std::string* bytes;
  std::size_t offset;
};

void read_from_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (reader->offset + count > reader->bytes->size()) png_error(png, "the file is truncated");
  std::memcpy(out, reader->bytes->data() + reader->offset, count);
  reader->offset += count;
}

void write_to_memory(png_structp png, png_bytep data, png_size_t count) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), count);
}

void flush_memory(png_structp) {}

// One encoding: rows of `bytes_per_row` from `pixels`, PNG colour type and bit depth given.
std::string encode(const void* pixels, int width, int height, std::size_t bytes_per_row,
                   int color_type, int bit_depth, int compression_level) {
  PngErrorState state;
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("cannot allocate a PNG encoder");
  }
  if (setjmp(state.jump)) {
    png_destroy_write_struct(&png, &info);
    throw Error(std::string("cannot encode the PNG: ") + state.message);
  }
  png_set_write_fn(png, &out, write_to_memory, flush_memory);
  png_set_compression_level(png, compression_level);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bit_depth, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  // PNG stores 16-bit samples big-endian; ours are host (little-endian) order.
  if (bit_depth == 16) png_set_swap(png);
  const auto* row = static_cast<const png_byte*>(pixels);
  for (int y = 0; y < height; ++y) png_write_row(png, row + std::size_t(y) * bytes_per_row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void check_size(int width, int height, std::size_t values, std::size_t per_pixel, const char* kind) {
  if (width <= 0 || height <= 0 || values != std::size_t(width) * std::size_t(height) * per_pixel) {
    throw Error(std::string("a ") + kind + " image of " + std::to_string(width) + "x" +
                std::to_string(height) + " needs " +
                std::to_string(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)) * per_pixel) +
                " values, got " + std::to_string(values));
  }
}

// What a decoded file holds after the transformations that were asked for.
struct Decoded {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bit_depth = 0;
  int file_color_type = 0;
  int file_bit_depth = 0;
  std::string pixels;
};

// Decodes; `for_depth` keeps the samples as they are, otherwise palettes and grey expand
// to RGB, transparency to alpha and 16-bit samples reduce to 8.
Decoded decode(const std::string& bytes, bool for_depth) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw Error("not a PNG file");
  }
  PngErrorState state;
  MemoryReader reader{&bytes, 0};
  Decoded decoded;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw Error("cannot allocate a PNG decoder");
  }
  if (setjmp(state.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error(std::string("malformed PNG: ") + state.message);
  }
  png_set_read_fn(png, &reader, read_from_memory);
  png_read_info(png, info);
  decoded.file_color_type = png_get_color_type(png, info);
  decoded.file_bit_depth = png_get_bit_depth(png, info);
  // Deflate expands at most 1032-fold, so a header whose rows (each with its filter byte)
  // need more than that of the whole file lies: refused before its size is allocated (a
  // 69-byte file asked for 20 GB; found by fuzz/depth_png.cpp).
  constexpr std::uint64_t kMaxDeflateRatio = 1032;
  const std::uint64_t width = png_get_image_width(png, info);
  const std::uint64_t height = png_get_image_height(png, info);
  const std::uint64_t file_row_bytes =
      (width * png_get_channels(png, info) * std::uint64_t(decoded.file_bit_depth) + 7) / 8 + 1;
  if (file_row_bytes * height > kMaxDeflateRatio * bytes.size()) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error("the header's " + std::to_string(width) + "x" + std::to_string(height) +
                " image cannot be held by a file of " + std::to_string(bytes.size()) +
                " bytes; the file is truncated or damaged");
  }
  if (for_depth) {
    if (decoded.file_bit_depth == 16) png_set_swap(png);
  } else {
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
  }
  // An Adam7-interlaced file is read in 7 passes over the rows, each filling in its pixels
  // (libpng's "sparkle" mode); any other in one.
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  decoded.width = int(png_get_image_width(png, info));
  decoded.height = int(png_get_image_height(png, info));
  decoded.channels = png_get_channels(png, info);
  decoded.bit_depth = png_get_bit_depth(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  decoded.pixels.resize(row_bytes * std::size_t(decoded.height));
  for (int pass = 0; pass < passes; ++pass) {
    for (int y = 0; y < decoded.height; ++y) {
      png_read_row(png, reinterpret_cast<png_bytep>(decoded.pixels.data() + std::size_t(y) * row_bytes), nullptr);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return decoded;
}

std::string describe_kind(const Decoded& d) {
  const char* kind = "grey";
  switch (d.file_color_type) {
    case PNG_COLOR_TYPE_GRAY_ALPHA: kind = "grey+alpha"; break;
    case PNG_COLOR_TYPE_RGB: kind = "RGB"; break;
    case PNG_COLOR_TYPE_RGB_ALPHA: kind = "RGBA"; break;
    case PNG_COLOR_TYPE_PALETTE: kind = "palette"; break;
    default: break;
  }
  return std::to_string(d.file_bit_depth) + "-bit " + kind;
}

template <class F>
auto naming_file(const std::filesystem::path& path, F&& body) {
  try {
    return body();
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
}

}  // namespace

std::string encode_depth_png(const DepthImage& image, int compression_level) {
  check_size(image.width, image.height, image.pixels.size(), 1, "depth");
  return encode(image.pixels.data(), image.width, image.height, std::size_t(image.width) * 2,
                PNG_COLOR_TYPE_GRAY, 16, compression_level);
}

std::string encode_color_png(const ColorImage& image, int compression_level) {
  if (image.channels != 3 && image.channels != 4) {
    throw Error("a colour image has 3 (RGB) or 4 (RGBA) channels, got " + std::to_string(image.channels));
  }
  check_size(image.width, image.height, image.pixels.size(), std::size_t(image.channels), "colour");
  return encode(image.pixels.data(), image.width, image.height,
                std::size_t(image.width) * std::size_t(image.channels),
                image.channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, 8, compression_level);
}

void write_depth_png(const std::filesystem::path& path, const DepthImage& image, int compression_level) {
  // Encoding errors get the file's name; write errors already carry it.
  const std::string bytes = naming_file(path, [&] { return encode_depth_png(image, compression_level); });
  files::write_file_atomically(path, bytes);
}

void write_color_png(const std::filesystem::path& path, const ColorImage& image, int compression_level) {
  const std::string bytes = naming_file(path, [&] { return encode_color_png(image, compression_level); });
  files::write_file_atomically(path, bytes);
}

DepthImage read_depth_png(const std::filesystem::path& path) {
  const std::string bytes = files::read_file_bytes(path);
  return naming_file(path, [&] {
    const Decoded d = decode(bytes, true);
    if (d.file_color_type != PNG_COLOR_TYPE_GRAY || d.file_bit_depth != 16) {
      throw Error("expected a 16-bit single-channel depth PNG, got " + describe_kind(d));
    }
    DepthImage image{.width = d.width, .height = d.height};
    image.pixels.resize(std::size_t(d.width) * std::size_t(d.height));
    std::memcpy(image.pixels.data(), d.pixels.data(), image.pixels.size() * 2);
    return image;
  });
}

ColorImage read_color_png(const std::filesystem::path& path) {
  const std::string bytes = files::read_file_bytes(path);
  return naming_file(path, [&] {
    const Decoded d = decode(bytes, false);
    ColorImage image{.width = d.width, .height = d.height, .channels = d.channels};
    image.pixels.assign(d.pixels.begin(), d.pixels.end());
    return image;
  });
}

}  // namespace vkloco::io
