#include "png_encoder.hpp"

#include <png.h>

#include <algorithm>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

void append_to_vector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void flush_nothing(png_structp) {}

// Throwing from libpng's error callback would unwind through its C frames, so the
// callback jumps back to write_png's setjmp and encode_png throws.
void raise_png_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }

bool is_opaque(const Texture& texture) {
  for (std::size_t i = 3; i < texture.rgba.size(); i += 4) {
    if (texture.rgba[i] != 255) return false;
  }
  return true;
}

// The libpng calls, apart from encode_png's C++ objects: a longjmp back to the setjmp here
// must not skip destructors or clobber locals. False on a libpng error.
bool write_png(png_structp png, png_infop info, const Texture& texture, const std::vector<std::uint8_t>& rows,
               int color_type, std::vector<std::uint8_t>* out) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_set_write_fn(png, out, append_to_vector, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(texture.width), static_cast<png_uint_32>(texture.height), 8,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  const std::size_t row_bytes = rows.size() / static_cast<std::size_t>(texture.height);
  for (int y = 0; y < texture.height; ++y) png_write_row(png, rows.data() + static_cast<std::size_t>(y) * row_bytes);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Texture& texture) {
  const bool opaque = is_opaque(texture);
  const int channels = opaque ? 3 : 4;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(texture.width) * texture.height * channels);
  for (std::size_t t = 0; t < rows.size() / channels; ++t) {
    std::copy_n(texture.rgba.begin() + static_cast<std::ptrdiff_t>(t * 4), channels,
                rows.begin() + static_cast<std::ptrdiff_t>(t * channels));
  }
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, raise_png_error, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  const bool written = info != nullptr &&
                       write_png(png, info, texture, rows, opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, &out);
  png_destroy_write_struct(&png, &info);
  if (!written) {
    throw Error("cannot encode a " + std::to_string(texture.width) + "x" + std::to_string(texture.height) +
                " texture as PNG");
  }
  return out;
}

}  // namespace vkloco::mesh
