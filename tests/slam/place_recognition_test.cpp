#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vkloco/error.hpp"
#include "vkloco/io/trajectory.hpp"
#include "vkloco/slam/place_recognition.hpp"

namespace vkloco::slam {
namespace {

// ICL-NUIM living room 1, 211-frame cut (see its README.md); not in the repository.
const std::filesystem::path kIcl = VKLOCO_ICL_DIR;
constexpr int kKeyframeStride = 10;
constexpr int kFrames = 211;

cv::Mat read_grey(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "image/%05d.jpg", frame);
  return cv::imread((kIcl / name).string(), cv::IMREAD_GRAYSCALE);
}

std::vector<Descriptor> orb_descriptors(const cv::Mat& grey) {
  static const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  std::vector<Descriptor> out(static_cast<std::size_t>(descriptors.rows));
  for (int r = 0; r < descriptors.rows; ++r) {
    std::copy_n(descriptors.ptr<std::uint8_t>(r), 32, out[r].begin());
  }
  return out;
}

bool same_place(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d delta = a.inverse() * b;
  return delta.translation().norm() <= 0.3 &&
         Eigen::AngleAxisd(delta.rotation()).angle() <= 20.0 * M_PI / 180.0;
}

std::vector<KeyframeId> ids_of(const std::vector<PlaceCandidate>& candidates) {
  std::vector<KeyframeId> ids;
  for (const PlaceCandidate& c : candidates) ids.push_back(c.keyframe);
  return ids;
}

bool contains(const std::vector<KeyframeId>& ids, KeyframeId id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// Every 10th ICL frame a keyframe (id = frame number), one index shared by the tests
// that only query it.
class IclPlaces : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::is_directory(kIcl)) return;
    for (int f = 0; f < kFrames; f += kKeyframeStride) descriptors_[f] = orb_descriptors(read_grey(f));
    poses_ = io::read_redwood_log(kIcl / "open3d_trajectory.log");
    shared_ = std::make_unique<PlaceIndex>(keyframe_index());
  }
  static void TearDownTestSuite() { shared_.reset(); }

  void SetUp() override {
    if (!std::filesystem::is_directory(kIcl)) {
      GTEST_SKIP() << "ICL-NUIM data not found at " << kIcl << " (expected next to the repository)";
    }
    ASSERT_EQ(poses_.size(), static_cast<std::size_t>(kFrames));
  }

  static PlaceIndex keyframe_index() {
    PlaceIndex index;
    for (const auto& [frame, descriptors] : descriptors_) index.add(frame, descriptors);
    return index;
  }

  static std::map<KeyframeId, std::vector<Descriptor>> descriptors_;
  static std::vector<Eigen::Isometry3d> poses_;
  static std::unique_ptr<PlaceIndex> shared_;
};

std::map<KeyframeId, std::vector<Descriptor>> IclPlaces::descriptors_;
std::vector<Eigen::Isometry3d> IclPlaces::poses_;
std::unique_ptr<PlaceIndex> IclPlaces::shared_;

TEST_F(IclPlaces, AStoredImageComesBackFirst) {
  const PlaceIndex& index = *shared_;
  ASSERT_EQ(index.size(), descriptors_.size());
  for (const auto& [frame, descriptors] : descriptors_) {
    const std::vector<PlaceCandidate> candidates = index.query(descriptors, 1);
    ASSERT_EQ(candidates.size(), 1u);
    EXPECT_EQ(candidates[0].keyframe, frame);
  }
}

TEST_F(IclPlaces, TheNextFrameFindsItsKeyframeInTheTopThree) {
  const PlaceIndex& index = *shared_;
  for (int frame = 0; frame < kFrames; frame += 2 * kKeyframeStride) {
    EXPECT_TRUE(contains(ids_of(index.query(orb_descriptors(read_grey(frame + 1)), 3)), frame))
        << "frame " << frame + 1;
  }
}

TEST_F(IclPlaces, AViewRotatedByFiveDegreesAndBrightenedFindsItsKeyframeInTheTopThree) {
  const PlaceIndex& index = *shared_;
  for (int frame = 0; frame < kFrames; frame += 2 * kKeyframeStride) {
    const cv::Mat grey = read_grey(frame);
    const cv::Point2f centre(static_cast<float>(grey.cols) / 2.0f, static_cast<float>(grey.rows) / 2.0f);
    cv::Mat rotated, changed;
    cv::warpAffine(grey, rotated, cv::getRotationMatrix2D(centre, 5.0, 1.0), grey.size());
    rotated.convertTo(changed, -1, 1.0, 40.0);
    EXPECT_TRUE(contains(ids_of(index.query(orb_descriptors(changed), 3)), frame)) << "frame " << frame;
  }
}

// Relocalization: with the query's own stretch of the trajectory excluded, the place is
// still found where the camera came back to it (frames 30-90 revisit the same corner).
TEST_F(IclPlaces, ARevisitedPlaceIsFoundWithTheNeighboursExcluded) {
  const PlaceIndex& index = *shared_;
  for (int frame : {42, 61, 83}) {
    std::vector<KeyframeId> neighbours;
    for (const auto& entry : descriptors_) {
      if (std::abs(entry.first - frame) <= 15) neighbours.push_back(entry.first);
    }
    const std::vector<KeyframeId> found = ids_of(index.query(orb_descriptors(read_grey(frame)), 3, neighbours));
    ASSERT_FALSE(found.empty());
    EXPECT_TRUE(same_place(poses_[found[0]], poses_[frame])) << "frame " << frame << " got " << found[0];
    for (KeyframeId id : found) EXPECT_FALSE(contains(neighbours, id));
  }
}

TEST_F(IclPlaces, ExcludedKeyframesNeverComeBack) {
  const PlaceIndex& index = *shared_;
  const std::vector<Descriptor>& query = descriptors_.at(100);
  const std::vector<KeyframeId> best = ids_of(index.query(query, 10));
  ASSERT_EQ(best.size(), 10u);
  const std::vector<KeyframeId> rest = ids_of(index.query(query, descriptors_.size(), best));
  EXPECT_EQ(rest.size(), descriptors_.size() - best.size());
  for (KeyframeId id : best) EXPECT_FALSE(contains(rest, id));

  std::vector<KeyframeId> all;
  for (const auto& entry : descriptors_) all.push_back(entry.first);
  EXPECT_TRUE(index.query(query, 10, all).empty());
}

TEST_F(IclPlaces, ARemovedKeyframeNeverComesBack) {
  PlaceIndex index = keyframe_index();
  const std::vector<KeyframeId> removed = {100, 110, 12345};  // the last one is unknown
  index.remove(removed);
  EXPECT_EQ(index.size(), descriptors_.size() - 2);
  for (KeyframeId id : {100, 110}) {
    const std::vector<KeyframeId> found = ids_of(index.query(descriptors_.at(id), index.size()));
    EXPECT_EQ(found.size(), index.size());
    EXPECT_FALSE(contains(found, 100));
    EXPECT_FALSE(contains(found, 110));
  }
  index.add(100, descriptors_.at(100));  // a removed id is free again
  EXPECT_EQ(index.query(descriptors_.at(100), 1).at(0).keyframe, 100);
}

TEST_F(IclPlaces, IdenticalInputsGiveIdenticalResults) {
  const PlaceIndex& a = *shared_;
  const PlaceIndex b = keyframe_index();
  const std::vector<Descriptor> query = orb_descriptors(read_grey(57));
  const std::vector<PlaceCandidate> first = a.query(query, 20);
  ASSERT_EQ(first.size(), 20u);
  for (const std::vector<PlaceCandidate>& again : {a.query(query, 20), b.query(query, 20)}) {
    ASSERT_EQ(again.size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(again[i].keyframe, first[i].keyframe);
      EXPECT_EQ(again[i].score, first[i].score);  // bit for bit
    }
  }
  for (std::size_t i = 1; i < first.size(); ++i) EXPECT_GE(first[i - 1].score, first[i].score);
}

TEST_F(IclPlaces, AOneKeyframeIndexReturnsIt) {
  PlaceIndex index;
  index.add(7, descriptors_.at(0));
  const std::vector<PlaceCandidate> found = index.query(descriptors_.at(0), 5);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].keyframe, 7);
  EXPECT_GT(found[0].score, 0.0);
}

TEST(PlaceIndex, EmptyIndexOrEmptyQueryGivesNothing) {
  PlaceIndex index;
  std::vector<Descriptor> descriptors(50);
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    for (std::size_t b = 0; b < 32; ++b) descriptors[i][b] = static_cast<std::uint8_t>(i * 37 + b * 11);
  }
  EXPECT_EQ(index.size(), 0u);
  EXPECT_TRUE(index.query(descriptors, 5).empty());
  index.add(1, descriptors);
  EXPECT_TRUE(index.query({}, 5).empty());
  EXPECT_TRUE(index.query(descriptors, 0).empty());
  EXPECT_EQ(index.query(descriptors, 5).size(), 1u);
}

TEST(PlaceIndex, ADuplicateIdIsAnError) {
  PlaceIndex index;
  const std::vector<Descriptor> descriptors(3);
  index.add(4, descriptors);
  EXPECT_THROW(index.add(4, descriptors), Error);
  EXPECT_EQ(index.size(), 1u);
}

TEST(PlaceIndex, BadOptionsAreAnError) {
  EXPECT_THROW(PlaceIndex(PlaceIndexOptions{.branching = 1}), Error);
  EXPECT_THROW(PlaceIndex(PlaceIndexOptions{.depth = 0}), Error);
}

}  // namespace
}  // namespace vkloco::slam
