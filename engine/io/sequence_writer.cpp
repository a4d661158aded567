#include <algorithm>

#include "vkloco/files/files.hpp"
#include "text_lines.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/sequence.hpp"

namespace vkloco::io {
namespace {

namespace fs = std::filesystem;

// What a sequence folder consists of: the only entries that overwriting removes.
const std::vector<std::string>& sequence_entries() {
  static const std::vector<std::string> entries{"calibration.json", "depth.txt", "rgb.txt",
                                                "groundtruth.txt", "objects.txt", "imu.txt", "depth",
                                                "rgb"};
  return entries;
}

void create_folder(const fs::path& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw Error(path.string() + ": cannot create the output folder: " + error.message());
}

bool is_non_empty_folder(const fs::path& folder) {
  std::error_code error;
  return fs::is_directory(folder, error) && !fs::is_empty(folder, error);
}

void prepare_folder(const fs::path& folder, bool overwrite) {
  std::error_code error;
  if (fs::exists(folder, error) && !fs::is_directory(folder, error)) {
    throw Error(folder.string() + ": the output exists and is not a folder");
  }
  if (is_non_empty_folder(folder)) {
    if (!overwrite) throw Error(folder.string() + ": the output folder is not empty; refusing to overwrite it");
    for (const std::string& entry : sequence_entries()) {
      fs::remove_all(folder / entry, error);
      if (error) throw Error((folder / entry).string() + ": cannot remove it: " + error.message());
    }
  }
  create_folder(folder);
  create_folder(folder / "depth");
}

std::string image_list_text(const std::vector<ImageEntry>& entries, const std::string& what) {
  std::string text = "# " + what + "\n# timestamp filename\n";
  for (const ImageEntry& e : entries) text += timestamp_text(e.timestamp_s) + " " + e.path.string() + "\n";
  return text;
}

template <class Image>
void check_size(const Image& image, const camera::Intrinsics& camera, const char* name) {
  if (image.width != camera.width || image.height != camera.height) {
    throw Error(std::string("a ") + name + " image of " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " does not fit the calibration's " +
                std::to_string(camera.width) + "x" + std::to_string(camera.height) + " camera");
  }
}

}  // namespace

SequenceWriter::SequenceWriter(fs::path folder, camera::Calibration calibration,
                               SequenceWriterOptions options)
    : folder_(std::move(folder)), calibration_(std::move(calibration)), options_(options) {}

SequenceWriter SequenceWriter::create(const fs::path& folder, const camera::Calibration& calibration,
                                      const SequenceWriterOptions& options) {
  prepare_folder(folder, options.overwrite);
  SequenceWriter writer(folder, calibration, options);
  camera::write_calibration(calibration, folder / "calibration.json");
  std::error_code error;
  writer.bytes_written_ += fs::file_size(folder / "calibration.json", error);
  return writer;
}

void SequenceWriter::write_file(const fs::path& relative, const std::string& bytes) {
  files::write_file_atomically(folder_ / relative, bytes);
  bytes_written_ += bytes.size();
}

void SequenceWriter::add_depth(double timestamp_s, const DepthImage& image) {
  check_size(image, calibration_.depth, "depth");
  const fs::path relative = fs::path("depth") / (timestamp_text(timestamp_s) + ".png");
  write_file(relative, encode_depth_png(image, options_.png_compression_level));
  depth_.push_back({timestamp_s, relative});
}

void SequenceWriter::add_rgb(double timestamp_s, const ColorImage& image) {
  if (calibration_.color) check_size(image, *calibration_.color, "colour");
  // Created with the first colour image, so that a depth-only sequence has no rgb/.
  if (rgb_.empty()) create_folder(folder_ / "rgb");
  const fs::path relative = fs::path("rgb") / (timestamp_text(timestamp_s) + ".png");
  write_file(relative, encode_color_png(image, options_.png_compression_level));
  rgb_.push_back({timestamp_s, relative});
}

void SequenceWriter::add_groundtruth(double timestamp_s, const Eigen::Isometry3d& w_T_c) {
  groundtruth_.push_back({timestamp_s, w_T_c});
}

void SequenceWriter::add_object(double timestamp_s, const std::string& name, const Eigen::Isometry3d& c_T_o) {
  objects_.push_back({timestamp_s, name, c_T_o});
}

void SequenceWriter::add_imu(const ImuSample& sample) { imu_.push_back(sample); }

void SequenceWriter::finish() {
  write_file("depth.txt", image_list_text(depth_, "depth maps"));
  if (!rgb_.empty()) write_file("rgb.txt", image_list_text(rgb_, "color images"));
  std::error_code error;
  if (!groundtruth_.empty()) {
    write_tum_trajectory(folder_ / "groundtruth.txt", groundtruth_, "ground truth: depth camera in world (w_T_c)");
    bytes_written_ += fs::file_size(folder_ / "groundtruth.txt", error);
  }
  if (!objects_.empty()) {
    write_object_poses(folder_ / "objects.txt", objects_);
    bytes_written_ += fs::file_size(folder_ / "objects.txt", error);
  }
  if (!imu_.empty()) {
    write_imu_samples(folder_ / "imu.txt", imu_);
    bytes_written_ += fs::file_size(folder_ / "imu.txt", error);
  }
}

}  // namespace vkloco::io
