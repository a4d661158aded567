// vkloco-make-assets: writes the procedural CAD models of assets/models (see its README).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>

#include "models.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/write_gltf.hpp"

namespace {

void write_asset(const std::filesystem::path& out, const std::string& file, const vkloco::mesh::Model& model,
                 const vkloco::mesh::GltfWriteOptions& options = {}) {
  const std::filesystem::path path = out / file;
  vkloco::mesh::write_gltf(model, path, options);
  std::printf("%-20s %7zu triangles %9ju bytes\n", file.c_str(), vkloco::mesh::triangle_count(model),
              static_cast<std::uintmax_t>(std::filesystem::file_size(path)));
}

int make_assets(const std::filesystem::path& out, const vkloco::assets::BobbinOptions& bobbin_options) {
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error) throw vkloco::Error("--out " + out.string() + ": cannot create the folder: " + error.message());
  const vkloco::mesh::Model bobbin = vkloco::assets::make_bobbin(bobbin_options);
  write_asset(out, "bobbin.glb", bobbin);
  write_asset(out, "bobbin_draco.glb", bobbin, {.draco = true, .draco_position_tolerance_m = 1e-4});
  write_asset(out, "unwinder.glb", vkloco::assets::make_unwinder());
  write_asset(out, "wheelbarrow.glb", vkloco::assets::make_wheelbarrow());
  write_asset(out, "fuselage.glb", vkloco::assets::make_fuselage());
  write_asset(out, "blocks.glb", vkloco::assets::make_blocks());
  write_asset(out, "lab.glb", vkloco::assets::make_lab_scene());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vkloco-make-assets: writes vkloco's procedural CAD models (metres, glTF binary)"};
  std::filesystem::path out;
  vkloco::assets::BobbinOptions bobbin;
  app.add_option("--out", out, "folder to write the .glb files to (e.g. assets/models)")->required();
  app.add_option("--spokes", bobbin.spokes, "spokes per bobbin rim")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return make_assets(out, bobbin);
  } catch (const vkloco::Error& e) {
    std::fprintf(stderr, "vkloco-make-assets: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkloco-make-assets: internal error: %s\n", e.what());
    return 3;
  }
}
