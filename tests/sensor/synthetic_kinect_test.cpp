// The synthetic Azure Kinect on lavapipe: depth through the WFOV calibration with its
// noise, the colour camera through its own distortion and extrinsic, ground truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "support/error_of.hpp"
#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"

namespace vkloco::sensor {
namespace {

using ::testing::HasSubstr;

const camera::Calibration& wfov() {
  static const camera::Calibration c =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  return c;
}

mesh::Model model_of(const test::Shape& shape, const Eigen::Vector4f& color) {
  mesh::Mesh m;
  m.name = "shape";
  m.positions = shape.positions;
  m.indices = shape.indices;
  m.material.base_color = color;
  mesh::compute_normals(m);
  return {{m}};
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

// The depth camera at the world origin looking along world +z: poses stay readable.
class SyntheticKinectTest : public test::GpuTest {
 protected:
  SyntheticKinect make(const SensorOptions& options = {}) {
    SyntheticKinect kinect = SyntheticKinect::create(context(), wfov(), options);
    // A 6 x 6 m wall 2 m ahead (facing the camera) and a 20 cm white cube at 1 m.
    wall_ = kinect.add_model(model_of(test::make_plane(6.0f, 30), {0.2f, 0.2f, 0.2f, 1.0f}));
    cube_ = kinect.add_model(model_of(test::make_box({0.2f, 0.2f, 0.2f}, 4), {1.0f, 1.0f, 1.0f, 1.0f}));
    return kinect;
  }
  std::vector<Placement> scene(const Eigen::Isometry3d& w_T_cube) const {
    return {{.model = wall_, .w_T_o = translation(0, 0, 2.0)}, {.model = cube_, .w_T_o = w_T_cube, .name = "cube"}};
  }
  std::uint32_t wall_ = 0;
  std::uint32_t cube_ = 0;
};

TEST_F(SyntheticKinectTest, DepthSeesWallAndCubeWithNoiseInsideTheDiscOnly) {
  SyntheticKinect kinect = make();
  const SensorFrame frame = kinect.capture(0, Eigen::Isometry3d::Identity(), scene(translation(0, 0, 1.0)));
  ASSERT_EQ(frame.depth.width, 512);
  const camera::RayTable rays(wfov().depth);
  const std::size_t centre = 256 * 512 + 256;
  EXPECT_NEAR(frame.exact_depth_m[centre], 0.9f, 1e-5f);  // the cube's front face
  EXPECT_NEAR(frame.depth.pixels[centre] * 0.001, 0.9, 0.006);
  std::size_t outside_disc_measured = 0, wall = 0;
  for (int v = 0; v < 512; ++v) {
    for (int u = 0; u < 512; ++u) {
      const std::size_t i = std::size_t(v * 512 + u);
      if (!rays.is_valid(u, v)) outside_disc_measured += frame.depth.pixels[i] != 0;
      wall += std::abs(frame.depth.pixels[i] - 2000) < 30;
    }
  }
  EXPECT_EQ(outside_disc_measured, 0u);
  EXPECT_GT(wall, 50000u);
}

TEST_F(SyntheticKinectTest, ObjectsBeyondTheRangeAreInvalid) {
  // No mixed pixels: those between cube and wall legitimately read in range.
  SyntheticKinect kinect = make({.noise = {.max_depth_m = 1.5, .mixed_pixel_probability = 0.0}, .color = false});
  const SensorFrame frame = kinect.capture(0, Eigen::Isometry3d::Identity(), scene(translation(0, 0, 1.0)));
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < frame.depth.pixels.size(); ++i) {
    if (frame.exact_depth_m[i] > 1.9f) beyond += frame.depth.pixels[i] != 0;
  }
  EXPECT_EQ(beyond, 0u);  // the wall at 2 m is out of range
  EXPECT_NE(frame.depth.pixels[256 * 512 + 256], 0);
}

TEST_F(SyntheticKinectTest, GroundTruthIsEachObjectInTheDepthCamera) {
  SyntheticKinect kinect = make({.color = false});
  Eigen::Isometry3d w_T_c = translation(0.1, -0.05, 0.2);
  w_T_c.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  const Eigen::Isometry3d w_T_cube = translation(0.05, 0.0, 1.1);
  const SensorFrame frame = kinect.capture(3, w_T_c, scene(w_T_cube));
  ASSERT_EQ(frame.objects.size(), 1u);  // the unnamed wall is scenery
  EXPECT_EQ(frame.objects[0].name, "cube");
  EXPECT_TRUE(frame.objects[0].c_T_o.isApprox(w_T_c.inverse() * w_T_cube, 1e-12));
  EXPECT_TRUE(frame.w_T_c.isApprox(w_T_c));
  EXPECT_FALSE(frame.rgb.has_value());
}

TEST_F(SyntheticKinectTest, SameSeedGivesIdenticalFramesOtherSeedDiffers) {
  const auto capture = [&](std::uint64_t seed) {
    SyntheticKinect kinect = make({.seed = seed});
    return kinect.capture(5, Eigen::Isometry3d::Identity(), scene(translation(0.1, 0, 1.2)));
  };
  const SensorFrame a = capture(11), b = capture(11), c = capture(12);
  EXPECT_EQ(a.depth.pixels, b.depth.pixels);
  EXPECT_EQ(a.rgb->pixels, b.rgb->pixels);
  EXPECT_NE(a.depth.pixels, c.depth.pixels);
}

// The centroid of the brightest pixels: the white cube's face lit head-on (its side faces,
// lit at grazing angles, only get the ambient share, sRGB 160).
Eigen::Vector2d bright_centroid(const io::ColorImage& rgb, std::size_t* count) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *count = 0;
  for (int v = 0; v < rgb.height; ++v) {
    for (int u = 0; u < rgb.width; ++u) {
      if (rgb.pixels[3 * std::size_t(v * rgb.width + u)] > 220) {
        sum += Eigen::Vector2d(u, v);
        ++*count;
      }
    }
  }
  return sum / double(std::max<std::size_t>(*count, 1));
}

TEST_F(SyntheticKinectTest, ColourCameraSeesTheObjectWhereTheExtrinsicSays) {
  // Off-centre, where the colour camera's distortion and the 6 deg tilt both matter.
  SyntheticKinect kinect = make({.light_w = {0.0, 0.0, -1.0}});  // light from the camera side
  const Eigen::Vector3d cube_c(0.35, 0.2, 1.2);
  const SensorFrame frame = kinect.capture(0, Eigen::Isometry3d::Identity(),
                                           scene(translation(cube_c.x(), cube_c.y(), cube_c.z())));
  ASSERT_TRUE(frame.rgb.has_value());
  ASSERT_EQ(frame.rgb->width, 1280);
  // The centre of the cube's front face, which is all the colour camera sees of it
  // (nearly head-on); the face is symmetric enough that its centroid is its centre's image
  // to within a pixel.
  const Eigen::Vector3d face_centre = *wfov().color_T_depth * (cube_c - Eigen::Vector3d(0, 0, 0.1));
  const camera::CameraModel<double> color_model(*wfov().color);
  const auto expected = color_model.project(face_centre);
  ASSERT_TRUE(expected.has_value());
  std::size_t count = 0;
  const Eigen::Vector2d centroid = bright_centroid(*frame.rgb, &count);
  EXPECT_GT(count, 5000u);
  EXPECT_NEAR(centroid.x(), expected->x(), 3.0);
  EXPECT_NEAR(centroid.y(), expected->y(), 3.0);
  // Without the extrinsic the cube would appear about 16 px (32 mm at 1.1 m) further left
  // and 60 px lower; the tolerance above tells the two apart.
}

TEST_F(SyntheticKinectTest, AnExposureOfOneInstantIsThatInstantsColourImage) {
  SyntheticKinect kinect = make();
  const auto cube = scene(translation(0.1, 0.0, 1.0));
  const SensorFrame instant = kinect.capture(0, Eigen::Isometry3d::Identity(), cube);
  const std::vector<ColorInstant> exposure{{.w_T_c = Eigen::Isometry3d::Identity(), .scene = cube}};
  const SensorFrame exposed = kinect.capture(0, Eigen::Isometry3d::Identity(), cube, exposure);
  ASSERT_TRUE(instant.rgb && exposed.rgb);
  EXPECT_EQ(instant.rgb->pixels, exposed.rgb->pixels);
  EXPECT_EQ(instant.depth.pixels, exposed.depth.pixels);
}

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

TEST_F(SyntheticKinectTest, AnExposureIsTheMeanInLinearLightOfItsInstantsAndLeavesTheDepthAlone) {
  SyntheticKinect kinect = make();
  // The cube moves 10 cm during the exposure: pixels it covers at one end only are its
  // white and the dark wall half each, in light (an 8-bit mean would be much darker).
  const auto start = scene(translation(0.0, 0.0, 1.0));
  const auto end = scene(translation(0.1, 0.0, 1.0));
  const SensorFrame a = kinect.capture(0, Eigen::Isometry3d::Identity(), start);
  const SensorFrame b = kinect.capture(0, Eigen::Isometry3d::Identity(), end);
  const std::vector<ColorInstant> exposure{{.w_T_c = Eigen::Isometry3d::Identity(), .scene = start},
                                           {.w_T_c = Eigen::Isometry3d::Identity(), .scene = end}};
  const SensorFrame blurred = kinect.capture(0, Eigen::Isometry3d::Identity(), start, exposure);
  EXPECT_EQ(blurred.depth.pixels, a.depth.pixels);
  ASSERT_TRUE(a.rgb && b.rgb && blurred.rgb);
  std::size_t differing = 0, worst = 0;
  for (std::size_t i = 0; i < blurred.rgb->pixels.size(); ++i) {
    const double mean = 0.5 * (srgb_to_linear(a.rgb->pixels[i] / 255.0) + srgb_to_linear(b.rgb->pixels[i] / 255.0));
    const auto expected = std::size_t(std::lround(255.0 * linear_to_srgb(mean)));
    worst = std::max(worst, std::size_t(std::abs(int(expected) - int(blurred.rgb->pixels[i]))));
    differing += a.rgb->pixels[i] != b.rgb->pixels[i] ? 1 : 0;
  }
  EXPECT_GT(differing, 10000u);  // the cube did move in the image
  EXPECT_LE(worst, 1u);
}

TEST_F(SyntheticKinectTest, AnExposureNeedsTheColourCamera) {
  SyntheticKinect kinect = make({.color = false});
  const auto cube = scene(translation(0.0, 0.0, 1.0));
  const std::vector<ColorInstant> exposure{{.w_T_c = Eigen::Isometry3d::Identity(), .scene = cube}};
  EXPECT_THAT(test::error_of([&] { kinect.capture(0, Eigen::Isometry3d::Identity(), cube, exposure); }),
              HasSubstr("a colour exposure was given to a synthetic Kinect without a colour camera"));
}

TEST_F(SyntheticKinectTest, ColourNeedsAColourCalibration) {
  camera::Calibration depth_only = wfov();
  depth_only.color.reset();
  depth_only.color_T_depth.reset();
  try {
    SyntheticKinect::create(context(), depth_only, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs a calibration with a color camera and color_T_depth"));
  }
  EXPECT_NO_THROW(SyntheticKinect::create(context(), depth_only, {.color = false}));
}

TEST_F(SyntheticKinectTest, UnknownModelHandleIsAnError) {
  SyntheticKinect kinect = make({.color = false});
  const std::vector<Placement> bad{{.model = 9}};
  EXPECT_THROW(kinect.capture(0, Eigen::Isometry3d::Identity(), bad), Error);
}

}  // namespace
}  // namespace vkloco::sensor
