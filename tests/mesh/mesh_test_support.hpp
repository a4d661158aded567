#pragma once
// Shared by the mesh tests: where the test files are, small meshes built in code, and a
// scratch folder per test.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh::testing {

inline std::filesystem::path mesh_data(const std::string& name) {
  return std::filesystem::path(VKLOCO_TEST_DATA_DIR) / "meshes" / name;
}

// An axis-aligned box from `low` to `high` with shared corners (8 vertices, 12 triangles,
// closed and counter-clockwise from outside), normals pointing away from the centre.
inline Mesh closed_box(const Eigen::Vector3f& low, const Eigen::Vector3f& high) {
  Mesh box;
  box.name = "box";
  for (int i = 0; i < 8; ++i) {
    box.positions.emplace_back(i & 1 ? high.x() : low.x(), i & 2 ? high.y() : low.y(),
                               i & 4 ? high.z() : low.z());
  }
  box.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  compute_normals(box);
  return box;
}

// The sum of the triangles' areas.
inline double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

// A fresh, empty folder for one test, removed with it.
class ScratchFolder {
 public:
  ScratchFolder() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("vkloco_mesh_" + std::string(test->test_suite_name()) + "_" + test->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() { std::filesystem::remove_all(path_); }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace vkloco::mesh::testing
