// Fuzz target: load_map() on the bytes of a map file (an SQLite database): SQLite's own
// checks of a damaged file, then the map's identity, schema, rows, consistency and
// checksum. A mutated page mostly fails SQLite's integrity check or the checksum; what
// gets through exercises the row readers on values no save_map() writes.

#include <cstddef>
#include <cstdint>
#include <set>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/slam/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using vkloco::fuzz::require;
  namespace slam = vkloco::slam;
  const auto path = vkloco::fuzz::write_input("map.vklm", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    const slam::Map map = slam::load_map(path);
    vkloco::fuzz::require_valid(map.camera, "the map's camera");
    std::set<slam::KeyframeId> keyframes;
    std::set<slam::PointId> points;
    for (const slam::MapPoint& point : map.points) {
      require(points.empty() || point.id > *points.rbegin(), "map points out of id order");
      require(vkloco::fuzz::all_finite(point.position_w), "a map point that is not finite");
      points.insert(point.id);
    }
    for (const slam::Keyframe& keyframe : map.keyframes) {
      require(keyframes.empty() || keyframe.id > *keyframes.rbegin(), "keyframes out of id order");
      require(vkloco::fuzz::all_finite(keyframe.w_T_c.matrix()), "a keyframe pose that is not finite");
      for (const slam::Feature& feature : keyframe.features) {
        require(feature.point == slam::kNoPoint || points.contains(feature.point),
                "a feature observing a point that is not in the map");
      }
      keyframes.insert(keyframe.id);
    }
    for (const slam::Link& link : map.links) {
      require(keyframes.contains(link.from) && keyframes.contains(link.to),
              "a link between keyframes that are not in the map");
    }
    const slam::DenseCloud& cloud = map.enrichment.cloud;
    require(cloud.points_w.size() == cloud.normals_w.size(), "a cloud with a normal count other than its points'");
  });
  return 0;
}
