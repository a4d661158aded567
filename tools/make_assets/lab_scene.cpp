#include <numbers>

#include "mesh_builder.hpp"
#include "models.hpp"
#include "textures.hpp"

namespace vkloco::assets {

namespace {

constexpr float kHalfLength = 6.0f;  // x
constexpr float kHalfWidth = 5.0f;   // y
constexpr float kWallHeight = 3.0f;
constexpr float kWallThickness = 0.10f;

mesh::Material textured(std::shared_ptr<const mesh::Texture> texture) {
  mesh::Material material;
  material.texture = std::move(texture);
  return material;
}

mesh::Mesh make_floor() {
  MeshBuilder floor("floor", textured(blob_texture(512, 260, 1)));
  floor.set_uv_tile_m(2.0f);
  floor.add_box_between({-kHalfLength, -kHalfWidth, -0.05f}, {kHalfLength, kHalfWidth, 0.0f});
  return floor.build();
}

mesh::Mesh make_walls() {
  MeshBuilder walls("walls", textured(random_checker_texture(512, 16, 2)));
  walls.set_uv_tile_m(2.5f);
  const float x = kHalfLength, y = kHalfWidth, t = kWallThickness, h = kWallHeight;
  walls.add_box_between({-x - t, -y - t, 0.0f}, {x + t, -y, h});
  walls.add_box_between({-x - t, y, 0.0f}, {x + t, y + t, h});
  walls.add_box_between({-x - t, -y, 0.0f}, {-x, y, h});
  walls.add_box_between({x, -y, 0.0f}, {x + t, y, h});
  return walls.build();
}

mesh::Mesh make_pillars() {
  MeshBuilder pillars("pillars", textured(random_checker_texture(256, 8, 3)));
  pillars.set_uv_tile_m(1.0f);
  for (const float px : {-3.0f, 3.0f}) {
    for (const float py : {-2.5f, 2.5f}) pillars.add_box_between({px - 0.2f, py - 0.2f, 0.0f}, {px + 0.2f, py + 0.2f, kWallHeight});
  }
  return pillars.build();
}

// Posters 1.0 x 1.4 m, 5 mm in front of the walls, each with its own pattern.
std::vector<mesh::Mesh> make_posters() {
  struct Placement {
    Vector3f centre;
    Vector3f outward;  // into the room
  };
  const Placement placements[] = {
      {{-3.5f, kHalfWidth, 1.6f}, -Vector3f::UnitY()}, {{0.5f, kHalfWidth, 1.6f}, -Vector3f::UnitY()},
      {{4.0f, kHalfWidth, 1.6f}, -Vector3f::UnitY()},  {{-2.0f, -kHalfWidth, 1.6f}, Vector3f::UnitY()},
      {{2.5f, -kHalfWidth, 1.6f}, Vector3f::UnitY()},  {{-kHalfLength, 1.5f, 1.6f}, Vector3f::UnitX()},
      {{kHalfLength, -1.5f, 1.6f}, -Vector3f::UnitX()}, {{kHalfLength, 2.5f, 1.6f}, -Vector3f::UnitX()}};
  std::vector<mesh::Mesh> posters;
  std::uint32_t seed = 100;
  for (const Placement& p : placements) {
    const bool blobs = seed % 2 == 0;
    MeshBuilder poster("poster_" + std::to_string(posters.size()),
                       textured(blobs ? blob_texture(512, 220, seed) : random_checker_texture(512, 12, seed)));
    ++seed;
    // Right and up as seen from the room; UV v = 0 at the top edge.
    const Vector3f right = Vector3f::UnitZ().cross(p.outward);
    const Vector3f up = Vector3f::UnitZ();
    const Vector3f c = p.centre + 0.005f * p.outward;
    poster.add_textured_quad({c - 0.5f * right + 0.7f * up, c + 0.5f * right + 0.7f * up,
                              c + 0.5f * right - 0.7f * up, c - 0.5f * right - 0.7f * up},
                             p.outward);
    posters.push_back(poster.build());
  }
  return posters;
}

struct Shelving {
  mesh::Mesh frames;
  mesh::Mesh boxes;
};

// Three steel shelving units along the walls, their boards filled with cardboard boxes of
// random sizes.
Shelving make_shelves() {
  MeshBuilder frames("shelves", paint(0.30f, 0.35f, 0.60f));
  MeshBuilder boxes("stored_boxes", paint(0.75f, 0.55f, 0.35f));
  SeededRandom random(4);
  const Vector3f origins[] = {{-5.0f, 4.45f, 0.0f}, {-1.5f, 4.45f, 0.0f}, {1.5f, -4.45f, 0.0f}};
  for (const Vector3f& o : origins) {
    for (const float dx : {-0.9f, 0.9f}) {
      for (const float dy : {-0.25f, 0.25f}) {
        frames.add_box_between(o + Vector3f(dx - 0.025f, dy - 0.025f, 0.0f), o + Vector3f(dx + 0.025f, dy + 0.025f, 2.0f));
      }
    }
    for (const float z : {0.10f, 0.60f, 1.10f, 1.60f}) {
      frames.add_box_between(o + Vector3f(-0.92f, -0.27f, z), o + Vector3f(0.92f, 0.27f, z + 0.03f));
      float x = -0.85f;
      while (true) {
        const Vector3f size(random.uniform(0.15f, 0.45f), random.uniform(0.2f, 0.45f), random.uniform(0.1f, 0.4f));
        if (x + size.x() > 0.85f) break;
        boxes.add_box_between(o + Vector3f(x, -size.y() / 2.0f, z + 0.03f),
                              o + Vector3f(x + size.x(), size.y() / 2.0f, z + 0.03f + size.z()));
        x += size.x() + random.uniform(0.02f, 0.12f);
      }
    }
  }
  return {frames.build(), boxes.build()};
}

}  // namespace

mesh::Model make_lab_scene() {
  mesh::Model model;
  model.meshes.push_back(make_floor());
  model.meshes.push_back(make_walls());
  model.meshes.push_back(make_pillars());
  Shelving shelving = make_shelves();
  model.meshes.push_back(std::move(shelving.frames));
  model.meshes.push_back(std::move(shelving.boxes));
  for (mesh::Mesh& poster : make_posters()) model.meshes.push_back(std::move(poster));
  return model;
}

}  // namespace vkloco::assets
