#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"

namespace vkloco::mesh {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::mesh_data;

struct BrokenFile {
  const char* file;
  const char* problem;  // a part of the message that says what is wrong
};

void PrintTo(const BrokenFile& broken, std::ostream* out) { *out << broken.file; }

class LoadModelError : public ::testing::TestWithParam<BrokenFile> {};

TEST_P(LoadModelError, NamesTheFileAndTheProblem) {
  const std::filesystem::path path = mesh_data(GetParam().file);
  EXPECT_THAT([&] { load_model(path); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(path.string()), HasSubstr(GetParam().problem))));
}

INSTANTIATE_TEST_SUITE_P(
    BrokenFiles, LoadModelError,
    ::testing::Values(BrokenFile{"does_not_exist.glb", "no such model file"},
                      BrokenFile{"model.stl", "unknown model format '.stl'"},
                      BrokenFile{"empty.gltf", "the model is empty"},
                      BrokenFile{"not_json.gltf", "not a valid glTF 2.0 file"},
                      BrokenFile{"points.gltf", "primitive mode POINTS (0) is not supported"},
                      BrokenFile{"index_out_of_range.gltf", "index 7 of triangle 0 is out of range"},
                      BrokenFile{"nan_vertex.gltf", "NaN or inf position at vertex 2"},
                      BrokenFile{"broken_draco.glb", "the Draco buffer does not decode"},
                      BrokenFile{"bad_index.obj", "vertex index 4 is out of range"},
                      BrokenFile{"bad_number.obj", ":2: cannot read 'zero' as a number"},
                      BrokenFile{"bad_index.ply", "face 0 index 9 is out of range"},
                      BrokenFile{"nan_vertex.ply", "NaN or inf position at vertex 2"},
                      BrokenFile{"truncated_le.ply", "the PLY data ends early, in element 'vertex' 1"}),
    [](const ::testing::TestParamInfo<BrokenFile>& param_info) {
      std::string name = param_info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(LoadModel, RejectsAFolderAsAnUnreadableFile) {
  testing::ScratchFolder folder;
  const std::filesystem::path directory = folder.path() / "folder.obj";
  std::filesystem::create_directory(directory);
  EXPECT_THAT([&] { load_model(directory); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("folder.obj"), HasSubstr("not a regular file"))));
}

TEST(LoadModel, RejectsAPrimitiveWithoutPosition) {
  testing::ScratchFolder folder;
  const std::filesystem::path path = folder.path() / "no_position.gltf";
  std::ofstream(path) << R"({"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {}}]}],
                           "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  EXPECT_THAT([&] { load_model(path); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(path.string()), HasSubstr("no POSITION"))));
}

}  // namespace
}  // namespace vkloco::mesh
