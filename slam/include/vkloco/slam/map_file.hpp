#pragma once
// Maps in one SQLite file (DESIGN.md, "Data formats"): keyframes with poses, features and
// descriptors, map points, links, metadata and the enrichment, with a format version. A
// save is one transaction on a new file that then replaces the old one by a rename, so
// that a save interrupted at any point leaves the previous map readable; a save removes
// the temporaries that killed saves left beside the map.
//
// The file, for tools that read it with SQLite: PRAGMA application_id 0x564B4C4D ("VKLM"),
// PRAGMA user_version the format version, and these STRICT tables:
//   camera     one row: model ("pinhole" or "brown_conrady"), width, height, fx, fy, cx,
//              cy, k1..k6, p1, p2, codx, cody, metric_radius
//   keyframes  id, timestamp_s, layer ("prior" or "temporary"), w_T_c_00..w_T_c_33
//              (the 4x4 matrix, row-major)
//   features   keyframe_id, idx, u_px, v_px, x, y, depth_m, octave, angle_deg, descriptor
//              (a 32-byte blob), point_id (NULL for none); in keyframe, then idx order
//   points     id, x_w, y_w, z_w, descriptor, layer, reference_keyframe_id
//   links      id (the place in Map::links), from_keyframe, to_keyframe, kind
//              ("neighbour", "loop" or "layer"), from_T_to_00..33, information_00..55
//   metadata   key, value: Map::metadata
// and, from format version 2 on, Map::enrichment's:
//   cloud      one row: voxel_m, point_count, points_w, normals_w (blobs of point_count
//              x, y, z little-endian float32 each, 12 bytes a point)
//   ground     no row, or one: normal_x_w, normal_y_w, normal_z_w, offset_m, rms_m,
//              inliers, gravity_angle_rad (NULL when unset)
//   machines   id (the place in Enrichment::machines), name (unique), model,
//              map_T_machine_00..33, fitness, rmse_m, covariance_00..55
//   waypoints  id (the place in the mission, Enrichment::waypoints), machine (a machine's
//              name), name ((machine, name) unique), kind ("approach", "milestone" or
//              "insertion"), machine_T_waypoint_00..33, map_T_waypoint_00..33,
//              tolerance_m, tolerance_rad
//   checksum   value: a 64-bit checksum of all the values above, so that a map changed
//              outside save_map() (a flipped bit, an edit in the sqlite3 shell) fails to load
// Every number is stored bit-exactly: as an 8-byte IEEE double (floats widened) in the
// columns, as the float's own 4 bytes in the cloud's blobs. A map is saved byte for byte
// the same each time (with the same SQLite version). A version-1 file has no enrichment
// tables and loads with an empty enrichment.

#include <filesystem>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// The format version this build writes; it reads this and every older version.
inline constexpr int kMapFormatVersion = 2;

// Writes `map` to `path`, replacing the file there, if any, atomically. Throws
// vkloco::Error naming the file when it cannot be written.
void save_map(const Map& map, const std::filesystem::path& path);

// Reads a map saved by save_map(). Throws vkloco::Error naming the file and the problem
// when it is missing, not an SQLite file, not a vkloco map, of a newer format version, or
// corrupted (a failed integrity check, a feature naming a missing point, a waypoint naming
// a missing machine, a cloud blob of the wrong length, ...).
Map load_map(const std::filesystem::path& path);

}  // namespace vkloco::slam
