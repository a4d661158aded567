#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_folder.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/image.hpp"

namespace vkloco::io {
namespace {

using ::testing::HasSubstr;
using test::error_of;
using test::TempFolderTest;

class Png : public TempFolderTest {};

DepthImage ramp_depth(int width, int height) {
  DepthImage image{.width = width, .height = height};
  for (int i = 0; i < width * height; ++i) image.pixels.push_back(std::uint16_t(i * 257 % 65536));
  return image;
}

TEST_F(Png, DepthRoundTripKeepsEverySixteenBitValue) {
  DepthImage image = ramp_depth(37, 11);
  image.pixels[0] = 0;
  image.pixels[1] = 65535;
  write_depth_png(folder() / "d.png", image);
  const DepthImage back = read_depth_png(folder() / "d.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST_F(Png, ColorRoundTripRgbAndRgba) {
  for (int channels : {3, 4}) {
    ColorImage image{.width = 5, .height = 3, .channels = channels};
    for (int i = 0; i < 5 * 3 * channels; ++i) image.pixels.push_back(std::uint8_t(i * 13));
    if (channels == 4) image.pixels[3] = 7;  // not opaque, so the alpha channel stays
    write_color_png(folder() / "c.png", image);
    const ColorImage back = read_color_png(folder() / "c.png");
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, image.pixels);
  }
}

TEST_F(Png, EncodingIsDeterministic) {
  const DepthImage image = ramp_depth(64, 64);
  EXPECT_EQ(encode_depth_png(image), encode_depth_png(image));
}

TEST_F(Png, ReadingAColourImageAsDepthNamesTheFileAndTheKind) {
  ColorImage image{.width = 2, .height = 2, .channels = 3, .pixels = std::vector<std::uint8_t>(12, 9)};
  write_color_png(folder() / "rgb.png", image);
  EXPECT_THAT(error_of([&] { read_depth_png(folder() / "rgb.png"); }),
              HasSubstr("rgb.png: expected a 16-bit single-channel depth PNG, got 8-bit RGB"));
}

TEST_F(Png, ReadsAnAdam7InterlacedDepthImageIntoWholeRows) {
  // fuzz/corpus/depth_png/grey16_interlaced.png (fuzz/make_seeds.py): 5x4, 16-bit grey,
  // interlaced, pixel (x, y) = 500 + x * y.
  const std::string interlaced(
      "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x05\x00\x00"
      "\x00\x04\x10\x00\x00\x00\x01\x44\xcf\x46\x49\x00\x00\x00\x29\x49\x44\x41\x54\x78\xda\x63"
      "\x60\xfc\xc2\x00\x43\x8c\x3f\x18\xff\x80\x28\x20\xfb\x1b\xe3\x2f\x10\xeb\x2b\x90\xf1\x9d"
      "\xf1\x07\x88\xf9\x9d\xf1\x17\xe3\x5f\x26\x06\x00\xac\x6c\x12\x62\xb4\x76\xa6\x23\x00\x00"
      "\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
      98);
  const DepthImage image = read_depth_png(write_text("interlaced.png", interlaced));
  ASSERT_EQ(image.width, 5);
  ASSERT_EQ(image.height, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 5; ++x) EXPECT_EQ(image.pixels[std::size_t(y * 5 + x)], 500 + x * y) << x << ", " << y;
  }
}

TEST_F(Png, MissingTruncatedAndForeignFilesAreErrors) {
  EXPECT_THAT(error_of([&] { read_depth_png(folder() / "none.png"); }), HasSubstr("none.png: no such file"));
  write_text("text.png", "this is not a PNG");
  EXPECT_THAT(error_of([&] { read_color_png(folder() / "text.png"); }), HasSubstr("text.png: not a PNG file"));
  const std::string bytes = encode_depth_png(ramp_depth(64, 64));
  write_text("cut.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(error_of([&] { read_depth_png(folder() / "cut.png"); }), HasSubstr("cut.png: malformed PNG"));
}

TEST_F(Png, WrongPixelCountIsAnErrorAndWritesNothing) {
  DepthImage image = ramp_depth(4, 4);
  image.pixels.pop_back();
  EXPECT_THAT(error_of([&] { write_depth_png(folder() / "bad.png", image); }),
              HasSubstr("bad.png: a depth image of 4x4 needs 16 values, got 15"));
  EXPECT_FALSE(std::filesystem::exists(folder() / "bad.png"));
  ColorImage two_channels{.width = 1, .height = 1, .channels = 2, .pixels = {1, 2}};
  EXPECT_THAT(error_of([&] { encode_color_png(two_channels); }), HasSubstr("3 (RGB) or 4 (RGBA) channels, got 2"));
}

TEST_F(Png, WritingIntoAMissingFolderNamesTheFile) {
  EXPECT_THAT(error_of([&] { write_depth_png(folder() / "no" / "d.png", ramp_depth(2, 2)); }),
              HasSubstr("d.png: cannot create a file in"));
}

TEST_F(Png, AnAtomicWriteLeavesNoTemporaryBehind) {
  write_depth_png(folder() / "d.png", ramp_depth(8, 8));
  write_depth_png(folder() / "d.png", ramp_depth(8, 8));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder())) ++files;
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace vkloco::io
