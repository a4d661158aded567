#include <cmath>

#include "text_lines.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/sequence.hpp"

namespace vkloco::io {
namespace {

namespace fs = std::filesystem;

std::vector<ImageEntry> read_image_list(const fs::path& folder, const std::string& name) {
  const fs::path path = folder / name;
  const TextFile file = TextFile::read(path);
  std::vector<ImageEntry> entries;
  for (const TextLine& line : file.lines()) {
    file.require_fields(line, 2, "timestamp path");
    const double t = file.number(line, 0);
    if (!entries.empty() && !(t > entries.back().timestamp_s)) {
      file.fail(line, "timestamp " + line.fields[0] + " does not increase");
    }
    const fs::path image = line.fields[1];
    std::error_code error;
    if (image.is_absolute() || !fs::is_regular_file(folder / image, error)) {
      file.fail(line, "listed image " + line.fields[1] + " does not exist in " + folder.string());
    }
    entries.push_back({t, image});
  }
  return entries;
}

camera::Calibration sequence_calibration(const fs::path& folder, const SequenceReadOptions& options) {
  if (options.calibration) return *options.calibration;
  const fs::path path = folder / "calibration.json";
  std::error_code error;
  if (!fs::exists(path, error)) {
    throw Error(folder.string() + ": no calibration.json; a plain TUM dataset needs its camera "
                "calibration given by the caller");
  }
  return camera::read_calibration(path);
}

template <class Image>
void check_image_size(const Image& image, const camera::Intrinsics& camera, const fs::path& path,
                      const char* camera_name) {
  if (image.width != camera.width || image.height != camera.height) {
    throw Error(path.string() + ": the image is " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + ", the calibration's " + camera_name + " camera is " +
                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
}

}  // namespace

Sequence read_sequence(const fs::path& folder, const SequenceReadOptions& options) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw Error(folder.string() + ": no such sequence folder");
  if (!fs::exists(folder / "depth.txt", error)) {
    throw Error(folder.string() + ": not a sequence folder, depth.txt is missing");
  }
  Sequence sequence{.folder = folder, .calibration = sequence_calibration(folder, options)};
  sequence.depth = read_image_list(folder, "depth.txt");
  if (fs::exists(folder / "rgb.txt", error)) sequence.rgb = read_image_list(folder, "rgb.txt");
  if (fs::exists(folder / "groundtruth.txt", error)) {
    sequence.groundtruth = read_tum_trajectory(folder / "groundtruth.txt");
  }
  if (fs::exists(folder / "objects.txt", error)) sequence.objects = read_object_poses(folder / "objects.txt");
  if (fs::exists(folder / "imu.txt", error)) sequence.imu = read_imu_samples(folder / "imu.txt");
  return sequence;
}

DepthImage read_depth(const Sequence& sequence, std::size_t index) {
  const fs::path path = sequence.folder / sequence.depth.at(index).path;
  DepthImage image = read_depth_png(path);
  check_image_size(image, sequence.calibration.depth, path, "depth");
  return image;
}

ColorImage read_rgb(const Sequence& sequence, std::size_t index) {
  const fs::path path = sequence.folder / sequence.rgb.at(index).path;
  ColorImage image = read_color_png(path);
  if (sequence.calibration.color) check_image_size(image, *sequence.calibration.color, path, "colour");
  return image;
}

std::vector<FramePair> associate_frames(const Sequence& sequence, double max_difference_s) {
  std::vector<FramePair> pairs;
  std::vector<bool> used(sequence.rgb.size(), false);
  std::size_t next = 0;  // both lists increase, so the nearest rgb entry only moves forward
  for (std::size_t d = 0; d < sequence.depth.size(); ++d) {
    const double t = sequence.depth[d].timestamp_s;
    while (next + 1 < sequence.rgb.size() &&
           std::abs(sequence.rgb[next + 1].timestamp_s - t) <= std::abs(sequence.rgb[next].timestamp_s - t)) {
      ++next;
    }
    FramePair pair{.depth = d};
    if (next < sequence.rgb.size() && !used[next] &&
        std::abs(sequence.rgb[next].timestamp_s - t) <= max_difference_s) {
      pair.rgb = next;
      used[next] = true;
    }
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace vkloco::io
