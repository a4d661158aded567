// Fuzz target: load_model() on a binary glTF (.glb): its chunks,
// KHR_draco_mesh_compression decoded by Draco, the Draco index accessor workaround,
// embedded PNG textures.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "model_checks.hpp"
#include "vkloco/mesh/load_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vkloco::fuzz::write_input("input.glb", data, size);
  vkloco::fuzz::returns_or_throws_error(
      [&] { vkloco::fuzz::require_valid(vkloco::mesh::load_model(path)); });
  return 0;
}
