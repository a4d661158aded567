// Fuzz target: read_sequence() and associate_frames() on a sequence folder's depth.txt and
// rgb.txt. The input is depth.txt, then, after a line "%% rgb.txt", rgb.txt (without that
// line the sequence is depth-only). The folder holds a valid calibration.json and the
// images depth/1.png ... depth/3.png and rgb/1.png ... rgb/3.png (empty: read_sequence
// only checks that listed images exist), so that lists naming them get past that check.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "vkloco/io/sequence.hpp"

namespace {

namespace fs = std::filesystem;
using vkloco::fuzz::require;

constexpr std::string_view kRgbSeparator = "%% rgb.txt\n";

constexpr std::string_view kCalibration = R"({
  "depth_scale": 0.001,
  "depth": {"model": "pinhole", "width": 640, "height": 480,
            "fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5}
})";

void write_text(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) vkloco::fuzz::fail("cannot write " + path.string());
}

// The folder with the calibration and the images, made once per process.
const fs::path& sequence_folder() {
  static const fs::path folder = [] {
    const fs::path path = vkloco::fuzz::scratch_folder() / "sequence";
    fs::create_directories(path / "depth");
    fs::create_directories(path / "rgb");
    write_text(path / "calibration.json", kCalibration);
    for (const char* name : {"1.png", "2.png", "3.png"}) {
      write_text(path / "depth" / name, "");
      write_text(path / "rgb" / name, "");
    }
    return path;
  }();
  return folder;
}

void require_increasing(const std::vector<vkloco::io::ImageEntry>& entries) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    require(std::isfinite(entries[i].timestamp_s), "a timestamp that is not finite");
    require(i == 0 || entries[i].timestamp_s > entries[i - 1].timestamp_s, "timestamps that do not increase");
    require(!entries[i].path.is_absolute(), "an absolute image path");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& folder = sequence_folder();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t separator = input.find(kRgbSeparator);
  write_text(folder / "depth.txt", input.substr(0, separator));
  std::error_code ignored;
  if (separator == std::string_view::npos) {
    fs::remove(folder / "rgb.txt", ignored);
  } else {
    write_text(folder / "rgb.txt", input.substr(separator + kRgbSeparator.size()));
  }
  vkloco::fuzz::returns_or_throws_error([&] {
    const vkloco::io::Sequence sequence = vkloco::io::read_sequence(folder);
    require_increasing(sequence.depth);
    require_increasing(sequence.rgb);
    constexpr double kMaxDifference = 0.02;
    const auto pairs = vkloco::io::associate_frames(sequence, kMaxDifference);
    require(pairs.size() == sequence.depth.size(), "not one pair per depth frame");
    std::vector<bool> used(sequence.rgb.size(), false);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      require(pairs[i].depth == i, "pairs out of depth order");
      if (!pairs[i].rgb) continue;
      const std::size_t rgb = *pairs[i].rgb;
      require(rgb < sequence.rgb.size() && !used[rgb], "an rgb frame out of range or paired twice");
      require(std::abs(sequence.rgb[rgb].timestamp_s - sequence.depth[i].timestamp_s) <= kMaxDifference,
              "a pair further apart than the tolerance");
      used[rgb] = true;
    }
  });
  return 0;
}
