#pragma once
// RGB-D sequence folders (DESIGN.md, "Data formats"; TUM RGB-D compatible): calibration.json,
// depth.txt and rgb.txt (`timestamp path`), depth/*.png (16-bit), rgb/*.png, and optional
// groundtruth.txt (camera in world), objects.txt (each object in the depth camera) and
// imu.txt (io/imu.hpp). A folder without rgb.txt is a depth-only sequence; a plain TUM
// dataset, which has no calibration.json, loads with the calibration given by the caller.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/imu.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::io {

// One line of depth.txt or rgb.txt.
struct ImageEntry {
  double timestamp_s = 0.0;
  std::filesystem::path path;  // relative to the sequence folder, as written in the list
};

// An opened sequence folder: its calibration and its frame lists (the images are read on
// demand).
struct Sequence {
  std::filesystem::path folder;
  camera::Calibration calibration;
  std::vector<ImageEntry> depth;
  std::vector<ImageEntry> rgb;  // empty for a depth-only sequence
  std::vector<StampedPose> groundtruth;  // w_T_c, empty without groundtruth.txt
  std::vector<StampedObjectPose> objects;  // c_T_o, empty without objects.txt
  std::vector<ImuSample> imu;  // in the frame of calibration.imu_T_depth, empty without imu.txt
};

// How read_sequence() opens a folder.
struct SequenceReadOptions {
  // Used instead of the folder's calibration.json; required for plain TUM datasets, which
  // have none (TUM's depth_scale is 1/5000).
  std::optional<camera::Calibration> calibration;
};

// Reads the lists and trajectories and checks that every listed image exists. Throws
// vkloco::Error naming the file (and line) for a missing folder, depth.txt or calibration,
// a malformed line (NaN included), a listed image that does not exist, or a timestamp that
// does not increase.
Sequence read_sequence(const std::filesystem::path& folder, const SequenceReadOptions& options = {});

// The depth or colour image of entry `index`; vkloco::Error naming the file when it cannot
// be read or its size differs from the calibration's camera.
DepthImage read_depth(const Sequence& sequence, std::size_t index);
// Colour frame `index` of rgb.txt, as read_depth() reads depth.
ColorImage read_rgb(const Sequence& sequence, std::size_t index);

// A depth frame and the colour frame nearest in time, if one is within the tolerance.
struct FramePair {
  std::size_t depth = 0;
  std::optional<std::size_t> rgb;
};

// Pairs every depth entry with the nearest rgb entry within `max_difference_s` (TUM's
// associate.py uses 0.02 s), each rgb entry used at most once.
std::vector<FramePair> associate_frames(const Sequence& sequence, double max_difference_s = 0.02);

// How a SequenceWriter starts a folder.
struct SequenceWriterOptions {
  // Replace the sequence in a non-empty folder: its calibration.json, lists, trajectories,
  // imu.txt and depth/ and rgb/ folders are removed first; other files stay. Without it a
  // non-empty folder is an error.
  bool overwrite = false;
  int png_compression_level = kFastPngCompression;
};

// Writes a sequence folder frame by frame: images go to their files at once (atomically),
// the lists, trajectories and IMU samples on finish(). Not thread-safe; one frame at a time.
class SequenceWriter {
 public:
  // Creates the folder (and depth/, rgb/) and writes calibration.json. Throws vkloco::Error
  // naming the folder when it cannot be created or written, or when it is not empty and
  // options.overwrite is false.
  static SequenceWriter create(const std::filesystem::path& folder,
                               const camera::Calibration& calibration,
                               const SequenceWriterOptions& options = {});

  // Adds an image; its size must match the calibration's camera (vkloco::Error).
  void add_depth(double timestamp_s, const DepthImage& image);
  // Adds a colour image; its size must match the calibration's colour camera
  // (vkloco::Error).
  void add_rgb(double timestamp_s, const ColorImage& image);
  // The depth camera in the world at `timestamp_s`, for groundtruth.txt.
  void add_groundtruth(double timestamp_s, const Eigen::Isometry3d& w_T_c);
  // Object `name` in the depth camera at `timestamp_s`, for objects.txt.
  void add_object(double timestamp_s, const std::string& name, const Eigen::Isometry3d& c_T_o);
  // A sample of the IMU whose pose is the calibration's imu_T_depth.
  void add_imu(const ImuSample& sample);

  // Writes depth.txt, rgb.txt (when colour was added), groundtruth.txt and objects.txt
  // (when poses were added) and imu.txt (when samples were added), each atomically.
  void finish();

  // The folder being written.
  const std::filesystem::path& folder() const { return folder_; }
  // Bytes of all files written so far.
  std::uintmax_t bytes_written() const { return bytes_written_; }

 private:
  SequenceWriter(std::filesystem::path folder, camera::Calibration calibration,
                 SequenceWriterOptions options);
  void write_file(const std::filesystem::path& relative, const std::string& bytes);

  std::filesystem::path folder_;
  camera::Calibration calibration_;
  SequenceWriterOptions options_;
  std::vector<ImageEntry> depth_;
  std::vector<ImageEntry> rgb_;
  std::vector<StampedPose> groundtruth_;
  std::vector<StampedObjectPose> objects_;
  std::vector<ImuSample> imu_;
  std::uintmax_t bytes_written_ = 0;
};

}  // namespace vkloco::io
