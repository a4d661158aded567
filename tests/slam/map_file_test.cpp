#include "vkloco/slam/map_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <thread>

#include "vkloco/error.hpp"

namespace vkloco::slam {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Azure Kinect WFOV 2x2 binned depth camera (assets/calibrations), with a centre of
// distortion that is not 0 so that every field is exercised.
camera::Intrinsics kinect_camera() {
  camera::Intrinsics camera;
  camera.width = 512;
  camera.height = 512;
  camera.fx = 252.32;
  camera.fy = 252.38;
  camera.cx = 256.62;
  camera.cy = 256.42;
  camera.k = {0.2846, -0.0129, -0.0004, 0.6254, 0.0082, -0.0046};
  camera.p1 = -0.0001;
  camera.p2 = 3.7e-5;
  camera.codx = 0.01;
  camera.cody = -0.02;
  camera.metric_radius = 1.737;
  return camera;
}

Descriptor descriptor_for(std::int64_t seed) {
  Descriptor descriptor;
  for (std::size_t i = 0; i < descriptor.size(); ++i) descriptor[i] = static_cast<std::uint8_t>(seed * 31 + i * 7);
  return descriptor;
}

Eigen::Isometry3d pose(double angle_rad, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(0.3, -0.9, 0.1).normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

Feature feature(float u, float v, float depth_m, PointId point, std::int64_t seed) {
  Feature f;
  f.uv_px = {u, v};
  f.xy = {(u - 256.0f) / 252.0f, (v - 256.0f) / 252.0f};
  f.depth_m = depth_m;
  f.octave = static_cast<std::int32_t>(seed % 8);
  f.angle_deg = 359.99f - static_cast<float>(seed);
  f.descriptor = descriptor_for(seed);
  f.point = point;
  return f;
}

// A small map with everything a map of format version 1 can hold: prior and temporary
// keyframes and points, features with and without points, links of every kind, metadata,
// and values whose bits a careless store changes (-0.0, subnormals, the largest float,
// non-terminating fractions). tests/data/maps/version1.vklm is this map: a change here
// needs that file's expectation kept (LoadsAVersion1MapWithAnEmptyEnrichment).
Map small_map() {
  Map map;
  map.camera = kinect_camera();
  const KeyframeId ids[] = {10, 11, 20, 100};
  for (std::size_t k = 0; k < std::size(ids); ++k) {
    Keyframe& keyframe = map.keyframes.emplace_back();
    keyframe.id = ids[k];
    keyframe.timestamp_s = 1234.56789 + static_cast<double>(k) / 3.0;
    keyframe.w_T_c = pose(0.1 * static_cast<double>(k), {0.5 * static_cast<double>(k), -0.0, 1.0 / 3.0});
    keyframe.layer = ids[k] == 100 ? Layer::temporary : Layer::prior;
  }
  map.keyframes[0].w_T_c.matrix()(0, 1) = -0.0;
  map.keyframes[0].features = {feature(10.5f, 20.25f, 1.5f, 0, 1), feature(-0.0f, 511.0f, 0.0f, kNoPoint, 2),
                               feature(std::numeric_limits<float>::denorm_min(), 1.0f / 3.0f, 2.0f, 1, 3)};
  map.keyframes[1].features = {feature(100.0f, 100.0f, std::numeric_limits<float>::max(), 1, 4)};
  map.keyframes[3].features = {feature(300.125f, 200.0f, 0.75f, std::int64_t{1} << 40, 5),
                               feature(1.0f, 2.0f, 0.0f, kNoPoint, 6)};

  map.points.push_back({0, {1.0, 2.0, 3.0}, descriptor_for(1), Layer::prior, 10});
  map.points.push_back({1, {-0.0, 1e-310, 0.1}, descriptor_for(3), Layer::prior, 11});
  map.points.push_back({std::int64_t{1} << 40, {4.0, 5.0, 6.0}, descriptor_for(5), Layer::temporary, 100});

  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity() * 1e4;
  information(0, 5) = information(5, 0) = -0.0;
  information(2, 3) = information(3, 2) = 1.0 / 7.0;
  map.links.push_back({10, 11, LinkKind::neighbour, pose(0.1, {0.5, 0, 0}), information});
  map.links.push_back({20, 10, LinkKind::loop, pose(-0.2, {-1.0, 0, 0}), information * 0.5});
  map.links.push_back({100, 20, LinkKind::layer, pose(0.0, {0, 0, 0}), Eigen::Matrix<double, 6, 6>::Identity()});

  map.metadata = {{"sequence", "lab/bobbin_01"},
                  {"empty", ""},
                  {"note", "quotes ' \" and a\nnewline, ünïcödé"},
                  {std::string("nul\0key", 7), std::string("a\0b", 3)}};
  return map;
}

Eigen::Matrix<double, 6, 6> covariance(double scale) {
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Identity() * scale;
  c(0, 4) = c(4, 0) = -scale / 3.0;
  c(2, 5) = c(5, 2) = -0.0;
  return c;
}

// Everything an enrichment can hold, with the same kind of awkward values as small_map():
// two machines, waypoints of every kind, a waypoint name that both machines use, a cloud
// with a subnormal, -0.0 and the largest float, and normals that are unit only as floats.
Enrichment full_enrichment() {
  Enrichment e;
  e.cloud.voxel_m = 0.02;
  const float third = 1.0f / 3.0f;
  e.cloud.points_w = {{1.0f, 2.0f, 0.0f},
                      {-0.0f, std::numeric_limits<float>::denorm_min(), third},
                      {std::numeric_limits<float>::max(), -1e-30f, 12.5f},
                      {0.1f, 0.2f, 0.3f},
                      {-4.0f, 5.0f, -6.0f}};
  e.cloud.normals_w = {{0.0f, 0.0f, 1.0f},
                       {0.6f, 0.8f, -0.0f},
                       Eigen::Vector3f(1.0f, 2.0f, 3.0f).normalized(),
                       {-0.0f, -1.0f, 0.0f},
                       Eigen::Vector3f(third, -third, third).normalized()};
  GroundPlane ground;
  ground.normal_w = Eigen::Vector3d(0.01, -0.02, 1.0).normalized();
  ground.offset_m = -0.0;
  ground.rms_m = 1.0 / 300.0;
  ground.inliers = std::int64_t{1} << 33;
  ground.gravity_angle_rad = 0.0223;
  e.ground = ground;
  e.machines.push_back({"unwinder", "assets/models/unwinder.glb", pose(0.7, {2.0, -1.0, 0.0}), 0.93, 0.0041,
                        covariance(1e-6)});
  e.machines.push_back({"pallet \"B\" ünï", "pallet.ply", pose(-1.0 / 3.0, {-0.0, 4.0, 1e-310}), 1.0, 0.0,
                        Eigen::Matrix<double, 6, 6>::Zero()});
  const auto waypoint = [&](std::string machine, std::string name, WaypointKind kind, double angle_rad) {
    const Machine& m = machine == "unwinder" ? e.machines[0] : e.machines[1];
    const Eigen::Isometry3d machine_T_waypoint = pose(angle_rad, {0.5, 0.0, 0.25 + angle_rad});
    return Waypoint{std::move(machine), std::move(name), kind, machine_T_waypoint,
                    m.map_T_machine * machine_T_waypoint, 0.005, 0.0175};
  };
  e.waypoints = {waypoint("unwinder", "approach", WaypointKind::approach, 0.1),
                 waypoint("pallet \"B\" ünï", "approach", WaypointKind::approach, 0.2),
                 waypoint("unwinder", "halfway", WaypointKind::milestone, -0.0),
                 waypoint("unwinder", "on the shaft", WaypointKind::insertion, 1.0 / 7.0)};
  e.waypoints[3].tolerance_m = 0.0;
  e.waypoints[3].tolerance_rad = 1e-3;
  return e;
}

// small_map() with full_enrichment().
Map enriched_map() {
  Map map = small_map();
  map.enrichment = full_enrichment();
  return map;
}

// `count` points on a helix of radius 3 m, 1.2 cm apart, with unit normals, for the size
// of a fused room's cloud; `seed` makes two such clouds differ everywhere.
DenseCloud helix_cloud(int count, int seed) {
  DenseCloud cloud;
  cloud.voxel_m = 0.02;
  for (int i = 0; i < count; ++i) {
    const double angle_rad = 0.004 * i + seed;
    const Eigen::Vector3d normal(std::cos(angle_rad), std::sin(angle_rad), 0.1 * seed);
    cloud.points_w.push_back((3.0 * normal + Eigen::Vector3d(0.0, 0.0, 1e-5 * i)).cast<float>());
    cloud.normals_w.push_back(normal.normalized().cast<float>());
  }
  return cloud;
}

// `keyframes` keyframes of `features` features each, a third of them with a point; `seed`
// makes two such maps differ everywhere.
Map large_map(int keyframes, int features, int seed) {
  Map map;
  map.camera = kinect_camera();
  for (int k = 0; k < keyframes; ++k) {
    Keyframe& keyframe = map.keyframes.emplace_back();
    keyframe.id = k;
    keyframe.timestamp_s = seed + 0.1 * k;
    keyframe.w_T_c = pose(0.01 * k + seed, {0.1 * k, 0.0, static_cast<double>(seed)});
    for (int i = 0; i < features; ++i) {
      const bool has_point = i % 3 == 0;
      const PointId point = has_point ? static_cast<PointId>(map.points.size()) : kNoPoint;
      const float u = static_cast<float>(i % 512);
      const float v = static_cast<float>(seed + i / 512);
      keyframe.features.push_back(feature(u, v, 1.0f + 0.001f * static_cast<float>(i), point, seed + i));
      if (!has_point) continue;
      map.points.push_back({point, {0.1 * i, 0.2 * k, static_cast<double>(seed)}, descriptor_for(i), Layer::prior, k});
    }
    if (k > 0) {
      map.links.push_back(
          {k - 1, k, LinkKind::neighbour, pose(0.01, {0.1, 0, 0}), Eigen::Matrix<double, 6, 6>::Identity()});
    }
  }
  return map;
}

std::string hex(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

template <typename Derived>
std::string hex(const Eigen::MatrixBase<Derived>& m) {
  std::string text;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) text.append(" ").append(hex(static_cast<double>(m(r, c))));
  }
  return text;
}

std::string hex(const Descriptor& descriptor) {
  std::string text = " ";
  for (const std::uint8_t byte : descriptor) {
    text += "0123456789abcdef"[byte >> 4];
    text += "0123456789abcdef"[byte & 15];
  }
  return text;
}

// The vector's floats, 32 bits each in hexadecimal: exact, and faster than "%a" for a
// cloud of 200 000 points.
std::string hex_bits(const Eigen::Vector3f& v) {
  std::string text;
  for (int i = 0; i < 3; ++i) {
    const auto word = std::bit_cast<std::uint32_t>(v[i]);
    text += ' ';
    for (int shift = 28; shift >= 0; shift -= 4) text += "0123456789abcdef"[(word >> shift) & 15];
  }
  return text;
}

std::string dump(const Enrichment& e) {
  std::string text = "cloud " + hex(e.cloud.voxel_m) + " " + std::to_string(e.cloud.points_w.size()) + " points " +
                     std::to_string(e.cloud.normals_w.size()) + " normals\n";
  for (std::size_t i = 0; i < e.cloud.points_w.size(); ++i) {
    const bool has_normal = i < e.cloud.normals_w.size();
    text += "  point" + hex_bits(e.cloud.points_w[i]) + (has_normal ? hex_bits(e.cloud.normals_w[i]) : "") + "\n";
  }
  if (e.ground) {
    text += "ground" + hex(e.ground->normal_w) + " " + hex(e.ground->offset_m) + " " + hex(e.ground->rms_m) + " " +
            std::to_string(e.ground->inliers) + " " +
            (e.ground->gravity_angle_rad ? hex(*e.ground->gravity_angle_rad) : "no gravity") + "\n";
  }
  for (const Machine& m : e.machines) {
    text += "machine " + m.name + " model " + m.model + hex(m.map_T_machine.matrix()) + " " + hex(m.fitness) + " " +
            hex(m.rmse_m) + hex(m.covariance) + "\n";
  }
  for (const Waypoint& w : e.waypoints) {
    text += "waypoint " + w.machine + " / " + w.name + " " + std::string(to_string(w.kind)) +
            hex(w.machine_T_waypoint.matrix()) + hex(w.map_T_waypoint.matrix()) + " " + hex(w.tolerance_m) + " " +
            hex(w.tolerance_rad) + "\n";
  }
  return text;
}

// Every value of `map`, one line per entry, doubles and floats in hexadecimal so that two
// dumps are equal exactly when the maps are equal bit for bit (-0.0 included).
std::string dump(const Map& map) {
  const camera::Intrinsics& c = map.camera;
  std::string text = "camera " + std::string(camera::to_string(c.model)) + " " + std::to_string(c.width) + "x" +
                     std::to_string(c.height);
  for (const double v : {c.fx, c.fy, c.cx, c.cy, c.k[0], c.k[1], c.k[2], c.k[3], c.k[4], c.k[5], c.p1, c.p2,
                         c.codx, c.cody, c.metric_radius}) {
    text.append(" ").append(hex(v));
  }
  text += "\n";
  for (const Keyframe& keyframe : map.keyframes) {
    text += "keyframe " + std::to_string(keyframe.id) + " " + hex(keyframe.timestamp_s) + " " +
            std::string(to_string(keyframe.layer)) + hex(keyframe.w_T_c.matrix()) + "\n";
    for (const Feature& f : keyframe.features) {
      text += "  feature" + hex(f.uv_px) + hex(f.xy) + " " + hex(f.depth_m) + " " + std::to_string(f.octave) + " " +
              hex(f.angle_deg) + hex(f.descriptor) + " point " + std::to_string(f.point) + "\n";
    }
  }
  for (const MapPoint& p : map.points) {
    text += "point " + std::to_string(p.id) + hex(p.position_w) + hex(p.descriptor) + " " +
            std::string(to_string(p.layer)) + " " + std::to_string(p.reference_keyframe) + "\n";
  }
  for (const Link& l : map.links) {
    text += "link " + std::to_string(l.from) + " " + std::to_string(l.to) + " " + std::string(to_string(l.kind)) +
            hex(l.from_T_to.matrix()) + hex(l.information) + "\n";
  }
  for (const auto& [key, value] : map.metadata) text += "metadata " + key + "=" + value + "\n";
  return text + dump(map.enrichment);
}

std::string read_bytes(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void overwrite_byte(const fs::path& path, std::size_t at, char byte) {
  std::fstream stream(path, std::ios::binary | std::ios::in | std::ios::out);
  stream.seekp(static_cast<std::streamoff>(at));
  stream.put(byte);
}

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
using Database = std::unique_ptr<sqlite3, DatabaseCloser>;

Database open_database(const fs::path& path, int flags) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  return Database(db);
}

// Runs `sql` on the SQLite file at `path`, as a user with the sqlite3 shell would.
void edit(const fs::path& path, const std::string& sql) {
  const Database db = open_database(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  char* message = nullptr;
  const int status = sqlite3_exec(db.get(), sql.c_str(), nullptr, nullptr, &message);
  const std::string reason = message ? message : "";
  sqlite3_free(message);
  ASSERT_EQ(status, SQLITE_OK) << sql << ": " << reason;
}

std::int64_t query_integer(const fs::path& path, const std::string& sql) {
  const Database db = open_database(path, SQLITE_OPEN_READONLY);
  sqlite3_stmt* raw = nullptr;
  sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &raw, nullptr);
  const std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> statement(raw, sqlite3_finalize);
  return sqlite3_step(raw) == SQLITE_ROW ? sqlite3_column_int64(raw, 0) : -1;
}

// The message of the vkloco::Error that `action` throws, or a test failure.
std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  ADD_FAILURE() << "no vkloco::Error was thrown";
  return "";
}

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Each test works in a folder of its own.
class MapFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::path(::testing::TempDir()) /
              ("vkloco_map_file_" + std::string(test->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  fs::path file(std::string_view name) const { return folder_ / name; }
  // enriched_map() saved as `name`.
  fs::path saved_map(std::string_view name = "map.vklm") const {
    save_map(enriched_map(), file(name));
    return file(name);
  }

  fs::path folder_;
};

TEST_F(MapFile, RoundTripIsBitExact) {
  const Map map = enriched_map();
  save_map(map, file("map.vklm"));
  EXPECT_EQ(dump(load_map(file("map.vklm"))), dump(map));
}

TEST_F(MapFile, RoundTripKeepsAnEmptyEnrichment) {
  save_map(small_map(), file("map.vklm"));
  const Map loaded = load_map(file("map.vklm"));
  EXPECT_EQ(dump(loaded), dump(small_map()));
  EXPECT_EQ(loaded.enrichment.cloud.voxel_m, 0.0);
  EXPECT_TRUE(loaded.enrichment.cloud.points_w.empty());
  EXPECT_FALSE(loaded.enrichment.ground.has_value());
  EXPECT_TRUE(loaded.enrichment.machines.empty());
  EXPECT_TRUE(loaded.enrichment.waypoints.empty());
  EXPECT_EQ(query_integer(file("map.vklm"), "SELECT count(*) FROM cloud WHERE point_count = 0"), 1);
  EXPECT_EQ(query_integer(file("map.vklm"), "SELECT count(*) FROM ground"), 0);
}

// A ground plane fitted without an IMU: no gravity angle, NULL in the file.
TEST_F(MapFile, RoundTripKeepsAGroundPlaneWithoutGravity) {
  Map map = enriched_map();
  map.enrichment.ground->gravity_angle_rad.reset();
  save_map(map, file("map.vklm"));
  EXPECT_EQ(query_integer(file("map.vklm"), "SELECT count(*) FROM ground WHERE gravity_angle_rad IS NULL"), 1);
  EXPECT_EQ(dump(load_map(file("map.vklm"))), dump(map));
}

// The size of a fused room's cloud (some 200 000 points at 2 cm).
TEST_F(MapFile, RoundTripKeepsA200000PointCloudBitExactly) {
  Map map = small_map();
  map.enrichment.cloud = helix_cloud(200000, 1);
  save_map(map, file("map.vklm"));
  const Map loaded = load_map(file("map.vklm"));
  ASSERT_EQ(loaded.enrichment.cloud.points_w.size(), 200000u);
  EXPECT_EQ(dump(loaded.enrichment), dump(map.enrichment));
}

// The file was written by the last writer of version 1 (tests/data/maps/README.md).
TEST_F(MapFile, LoadsAVersion1MapWithAnEmptyEnrichment) {
  const fs::path version1 = fs::path(VKLOCO_TEST_DATA_DIR) / "maps" / "version1.vklm";
  ASSERT_EQ(query_integer(version1, "PRAGMA user_version"), 1);
  const Map map = load_map(version1);
  EXPECT_EQ(dump(map), dump(small_map()));
  EXPECT_TRUE(map.enrichment.cloud.points_w.empty());
  EXPECT_FALSE(map.enrichment.ground.has_value());
  EXPECT_TRUE(map.enrichment.machines.empty());
  // Saved again, it is a map of this version with the same content.
  save_map(map, file("map.vklm"));
  EXPECT_EQ(query_integer(file("map.vklm"), "PRAGMA user_version"), kMapFormatVersion);
  EXPECT_EQ(dump(load_map(file("map.vklm"))), dump(small_map()));
}

TEST_F(MapFile, RoundTripKeepsAMapWithoutKeyframes) {
  Map map;
  map.camera = kinect_camera();
  map.camera.model = camera::LensModel::pinhole;
  map.camera.k = {};
  map.camera.p1 = map.camera.p2 = map.camera.codx = map.camera.cody = map.camera.metric_radius = 0.0;
  save_map(map, file("map.vklm"));
  EXPECT_EQ(dump(load_map(file("map.vklm"))), dump(map));
}

// Issue 8's tests compare a prior map's bytes before and after a run.
TEST_F(MapFile, SavingTheSameMapGivesTheSameBytes) {
  const Map map = enriched_map();
  save_map(map, file("a.vklm"));
  save_map(map, file("b.vklm"));
  const std::string first = read_bytes(file("a.vklm"));
  EXPECT_EQ(read_bytes(file("b.vklm")), first);
  save_map(load_map(file("a.vklm")), file("a.vklm"));
  EXPECT_EQ(read_bytes(file("a.vklm")), first);
}

TEST_F(MapFile, FileIsMarkedAsAVklocoMapOfThisVersionWithItsMetadataReadable) {
  const fs::path path = saved_map();
  EXPECT_EQ(query_integer(path, "PRAGMA application_id"), 0x564B4C4D);  // "VKLM"
  EXPECT_EQ(query_integer(path, "PRAGMA user_version"), kMapFormatVersion);
  EXPECT_EQ(query_integer(path, "SELECT count(*) FROM metadata WHERE key = 'sequence' AND value = 'lab/bobbin_01'"), 1);
  EXPECT_EQ(query_integer(path, "SELECT count(*) FROM features WHERE point_id IS NULL"), 2);
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"map.vklm"});
}

TEST_F(MapFile, LoadingAMissingFileNamesIt) {
  EXPECT_THAT(error_of([&] { load_map(file("nowhere.vklm")); }), HasSubstr("nowhere.vklm: no such map file"));
}

TEST_F(MapFile, LoadingAPngOrATextFileSaysItIsNotAnSqliteFile) {
  write_bytes(file("image.png"), std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16) + std::string(200, '\x42'));
  write_bytes(file("notes.txt"), "keyframes: 3\nthis is not a map, but it is long enough to look like a header...\n");
  for (const char* name : {"image.png", "notes.txt"}) {
    EXPECT_THAT(error_of([&] { load_map(file(name)); }),
                HasSubstr(std::string(name) + ": is not an SQLite file, so not a vkloco map"));
  }
}

TEST_F(MapFile, LoadingAnotherSqliteFileSaysItIsNotAVklocoMap) {
  edit(file("other.db"), "CREATE TABLE keyframes (id INTEGER); INSERT INTO keyframes VALUES (1);");
  EXPECT_THAT(error_of([&] { load_map(file("other.db")); }),
              HasSubstr("other.db: is an SQLite file but not a vkloco map (application_id 0x00000000"));
  write_bytes(file("empty.vklm"), "");
  EXPECT_THAT(error_of([&] { load_map(file("empty.vklm")); }), HasSubstr("not a vkloco map"));
}

TEST_F(MapFile, LoadingATruncatedMapFails) {
  const std::string bytes = read_bytes(saved_map());
  for (const std::size_t size : {std::size_t{100}, std::size_t{4096}, std::size_t{5000}, bytes.size() / 2,
                                 bytes.size() - 4096, bytes.size() - 1}) {
    write_bytes(file("truncated.vklm"), bytes.substr(0, size));
    EXPECT_THAT(error_of([&] { load_map(file("truncated.vklm")); }), HasSubstr("truncated.vklm: ")) << size;
  }
}

// quick_check finds damaged pages but not a damaged number; the map's checksum does.
TEST_F(MapFile, LoadingAMapWithOneFlippedBitInANumberFails) {
  std::string bytes = read_bytes(saved_map());
  const double timestamp = enriched_map().keyframes[2].timestamp_s;
  std::string big_endian(8, '\0');  // SQLite stores doubles big-endian
  const auto bits = std::bit_cast<std::uint64_t>(timestamp);
  for (int i = 0; i < 8; ++i) big_endian[static_cast<std::size_t>(i)] = static_cast<char>(bits >> (56 - 8 * i));
  const std::size_t at = bytes.find(big_endian);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 7] ^= 1;
  write_bytes(file("flipped.vklm"), bytes);
  EXPECT_THAT(error_of([&] { load_map(file("flipped.vklm")); }),
              HasSubstr("flipped.vklm: the map is damaged: its values do not match their checksum"));
}

// The cloud's blobs too: the lowest bit of point 3's x, which stays a finite number.
TEST_F(MapFile, LoadingAMapWithOneFlippedBitInTheCloudFails) {
  std::string bytes = read_bytes(saved_map());
  const Eigen::Vector3f point = enriched_map().enrichment.cloud.points_w[3];
  std::string little_endian(12, '\0');  // the blob's order
  for (int i = 0; i < 3; ++i) {
    const auto word = std::bit_cast<std::uint32_t>(point[i]);
    for (int b = 0; b < 4; ++b) little_endian[static_cast<std::size_t>(4 * i + b)] = static_cast<char>(word >> (8 * b));
  }
  const std::size_t at = bytes.find(little_endian);
  ASSERT_NE(at, std::string::npos);
  bytes[at] ^= 1;
  write_bytes(file("flipped.vklm"), bytes);
  EXPECT_THAT(error_of([&] { load_map(file("flipped.vklm")); }),
              HasSubstr("flipped.vklm: the map is damaged: its values do not match their checksum"));
}

// Each byte of SQLite's 100-byte file header and every 61st byte after it (a prime, so
// that the flips land at every kind of offset in the 4 KiB pages), inverted in turn: each
// load either fails with a vkloco::Error or, where the byte was unused space, gives the
// saved map unchanged.
TEST_F(MapFile, LoadingAByteFlippedMapFailsOrGivesTheSavedMap) {
  const fs::path path = saved_map();
  const std::string bytes = read_bytes(path);
  const std::string expected = dump(enriched_map());
  int failures = 0;
  for (std::size_t at = 0; at < bytes.size(); at += at < 100 ? 1 : 61) {
    // In place: rewriting the whole file per flip made ext4 flush it each time.
    overwrite_byte(path, at, static_cast<char>(~bytes[at]));
    try {
      EXPECT_EQ(dump(load_map(path)), expected) << "byte " << at;
    } catch (const Error& error) {
      EXPECT_THAT(error.what(), HasSubstr("map.vklm: "));
      ++failures;
    }
    overwrite_byte(path, at, bytes[at]);
  }
  EXPECT_GT(failures, 0);
}

struct Edit {
  std::string name;
  std::string sql;
  std::string expected_error;
};

void PrintTo(const Edit& edit, std::ostream* out) { *out << edit.name; }

class MapFileEdit : public MapFile, public ::testing::WithParamInterface<Edit> {};

TEST_P(MapFileEdit, LoadingItFails) {
  const fs::path path = saved_map();
  edit(path, GetParam().sql);
  EXPECT_THAT(error_of([&] { load_map(path); }), HasSubstr("map.vklm: " + GetParam().expected_error));
}

INSTANTIATE_TEST_SUITE_P(
    MapFile, MapFileEdit,
    ::testing::Values(
        Edit{"WrongApplicationId", "PRAGMA application_id = 1", "is an SQLite file but not a vkloco map"},
        Edit{"NewerFormatVersion", "PRAGMA user_version = 3", "format version 3, this build reads up to 2"},
        // A version 1 file's checksum covers no enrichment, so the mark cannot hide it.
        Edit{"OlderFormatVersionMark", "PRAGMA user_version = 1",
             "the map is damaged: its values do not match their checksum"},
        Edit{"MissingTable", "DROP TABLE links", "is not a complete vkloco map: it has no table \"links\""},
        Edit{"MissingEnrichmentTable", "DROP TABLE waypoints",
             "is not a complete vkloco map: it has no table \"waypoints\""},
        Edit{"FeatureNamingAMissingPoint", "UPDATE features SET point_id = 999 WHERE keyframe_id = 10 AND idx = 0",
             "inconsistent map: keyframe 10's feature 0 observes point 999, which is not in the map"},
        Edit{"FeatureNamingAMissingKeyframe", "UPDATE features SET keyframe_id = 12 WHERE keyframe_id = 11",
             "inconsistent map: table features, row keyframe_id 12 idx 0, column keyframe_id names keyframe 12"},
        Edit{"LinkNamingAMissingKeyframe", "UPDATE links SET to_keyframe = 555 WHERE id = 1",
             "inconsistent map: link 1 (loop) names keyframe 555, which is not in the map"},
        Edit{"PointNamingAMissingKeyframe", "UPDATE points SET reference_keyframe_id = 7 WHERE id = 0",
             "inconsistent map: point 0's reference keyframe 7 is not in the map"},
        Edit{"ShortDescriptor", "UPDATE features SET descriptor = x'0102' WHERE keyframe_id = 11",
             "inconsistent map: table features, row keyframe_id 11 idx 0, column descriptor is 2 bytes, a "
             "descriptor has 32"},
        Edit{"UnknownCameraModel", "UPDATE camera SET model = 'fisheye'",
             "inconsistent map: table camera, column model names an unknown camera model \"fisheye\""},
        Edit{"UnknownLayer", "UPDATE keyframes SET layer = 'permanent' WHERE id = 20",
             "inconsistent map: table keyframes, row id 20, column layer names an unknown layer \"permanent\""},
        Edit{"UnknownLinkKind", "UPDATE links SET kind = 'teleport' WHERE id = 2",
             "inconsistent map: table links, row id 2, column kind names an unknown link kind \"teleport\""},
        Edit{"NonFinitePose", "UPDATE keyframes SET w_T_c_03 = 9e999 WHERE id = 11",
             "inconsistent map: keyframe 11's pose w_T_c is not finite"},
        Edit{"TextForANumber", "UPDATE points SET x_w = 'far' WHERE id = 1",
             "the map is damaged: table points, row id 1, column x_w holds text, not a number"},
        Edit{"EditedNumber", "UPDATE keyframes SET timestamp_s = timestamp_s + 1 WHERE id = 10",
             "the map is damaged: its values do not match their checksum"},
        // The enrichment's tables. The cloud has 5 points, 60 bytes a blob.
        Edit{"CutCloudBlob", "UPDATE cloud SET points_w = substr(points_w, 1, 20)",
             "inconsistent map: table cloud, column points_w is 20 bytes, where point_count 5 needs 5 x 12"},
        Edit{"LongerNormalsBlob", "UPDATE cloud SET normals_w = CAST(normals_w || x'0000803f' AS BLOB)",
             "inconsistent map: table cloud, column normals_w is 64 bytes, where point_count 5 needs 5 x 12"},
        Edit{"WrongPointCount", "UPDATE cloud SET point_count = 6",
             "inconsistent map: table cloud, column points_w is 60 bytes, where point_count 6 needs 6 x 12"},
        Edit{"NegativePointCount", "UPDATE cloud SET point_count = -5",
             "inconsistent map: table cloud, column points_w is 60 bytes, where point_count -5 needs -5 x 12"},
        Edit{"NoCloudRow", "DELETE FROM cloud", "inconsistent map: table cloud has no row"},
        Edit{"NanNormal", "UPDATE cloud SET normals_w = CAST(x'0000c07f' || substr(normals_w, 5) AS BLOB)",
             "inconsistent map: the cloud's normal 0 is not finite"},
        Edit{"NonUnitNormal", "UPDATE cloud SET normals_w = CAST(x'00000040' || substr(normals_w, 5) AS BLOB)",
             "inconsistent map: the cloud's normal 0 is not a unit vector (its length is 2.23606798)"},
        Edit{"InfinitePoint",
             "UPDATE cloud SET points_w = CAST(substr(points_w, 1, 12) || x'0000807f' || substr(points_w, 17) AS BLOB)",
             "inconsistent map: the cloud's point 1 is not finite"},
        Edit{"SecondGroundRow", "INSERT INTO ground SELECT * FROM ground",
             "inconsistent map: table ground has more than one row"},
        Edit{"NonUnitGroundNormal", "UPDATE ground SET normal_x_w = 0.5",
             "inconsistent map: the ground plane's normal_w is not a unit vector (its length is 1.11"},
        Edit{"TextForAGroundNumber", "UPDATE ground SET offset_m = 'low'",
             "the map is damaged: table ground, column offset_m holds text, not a number"},
        Edit{"GravityAngleOutOfRange", "UPDATE ground SET gravity_angle_rad = -0.1",
             "inconsistent map: the ground plane's gravity_angle_rad -0.1 is not an angle in [0, pi]"},
        Edit{"SkippedMachine", "UPDATE machines SET id = 5 WHERE id = 1",
             "inconsistent map: table machines, row id 5 name pallet \"B\" ünï, column id skips a machine: 1 "
             "machines come before it"},
        Edit{"NonFiniteMachinePose", "UPDATE machines SET map_T_machine_13 = -9e999 WHERE id = 0",
             "inconsistent map: machine 0 (\"unwinder\")'s pose map_T_machine is not finite"},
        Edit{"FitnessAboveOne", "UPDATE machines SET fitness = 1.5 WHERE id = 0",
             "inconsistent map: machine 0 (\"unwinder\")'s fitness 1.5 is not in [0, 1]"},
        // UNIQUE (name) refuses a second machine of a name; a table rebuilt without it does not.
        Edit{"DuplicateMachineName",
             "ALTER TABLE machines RENAME TO unchecked; CREATE TABLE machines AS SELECT * FROM unchecked; "
             "DROP TABLE unchecked; UPDATE machines SET name = 'unwinder' WHERE id = 1",
             "inconsistent map: machine 1 (\"unwinder\") has the name of machine 0"},
        Edit{"WaypointNamingAMissingMachine", "UPDATE waypoints SET machine = 'press' WHERE id = 2",
             "inconsistent map: waypoint 2 (\"halfway\" of machine \"press\") names a machine that is not in the "
             "map"},
        Edit{"DuplicateWaypoint",
             "ALTER TABLE waypoints RENAME TO unchecked; CREATE TABLE waypoints AS SELECT * FROM unchecked; "
             "DROP TABLE unchecked; UPDATE waypoints SET name = 'approach' WHERE id = 2",
             "inconsistent map: waypoint 2 (\"approach\" of machine \"unwinder\") has the name of waypoint 0 of "
             "the same machine"},
        Edit{"UnknownWaypointKind", "UPDATE waypoints SET kind = 'detour' WHERE id = 3",
             "inconsistent map: table waypoints, row id 3 machine unwinder name on the shaft, column kind names an "
             "unknown waypoint kind \"detour\""},
        Edit{"NegativeTolerance", "UPDATE waypoints SET tolerance_m = -0.005 WHERE id = 1",
             "inconsistent map: waypoint 1 (\"approach\" of machine \"pallet \"B\" ünï\")'s tolerance_m -0.005 is "
             "not a distance (finite, >= 0)"},
        Edit{"NonFiniteWaypointPose", "UPDATE waypoints SET map_T_waypoint_23 = 9e999 WHERE id = 0",
             "inconsistent map: waypoint 0 (\"approach\" of machine \"unwinder\")'s pose map_T_waypoint is not "
             "finite"}),
    [](const ::testing::TestParamInfo<Edit>& edit_info) { return edit_info.param.name; });

TEST_F(MapFile, SavingAnInconsistentMapFailsAndKeepsThePreviousMap) {
  const fs::path path = saved_map();
  const std::string before = read_bytes(path);
  Map map = small_map();
  map.keyframes[1].features[0].point = 999;
  EXPECT_THAT(error_of([&] { save_map(map, path); }),
              HasSubstr("map.vklm: cannot save the map: keyframe 11's feature 0 observes point 999"));
  map = small_map();
  map.links[0].from_T_to.matrix()(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of([&] { save_map(map, path); }), HasSubstr("link 0 (neighbour)'s pose from_T_to is not finite"));
  map = small_map();
  std::swap(map.keyframes[0], map.keyframes[1]);
  EXPECT_THAT(error_of([&] { save_map(map, path); }), HasSubstr("keyframes are not in increasing id order"));
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"map.vklm"});
}

struct Fault {
  std::string name;
  std::function<void(Enrichment&)> apply;
  std::string expected_error;
};

void PrintTo(const Fault& fault, std::ostream* out) { *out << fault.name; }

class MapFileEnrichmentFault : public MapFile, public ::testing::WithParamInterface<Fault> {};

// Each rule a save checks before it writes, so that it never writes a file that a load
// refuses.
TEST_P(MapFileEnrichmentFault, SavingItFailsAndKeepsThePreviousMap) {
  const fs::path path = saved_map();
  const std::string before = read_bytes(path);
  Map map = enriched_map();
  GetParam().apply(map.enrichment);
  EXPECT_THAT(error_of([&] { save_map(map, path); }),
              HasSubstr("map.vklm: cannot save the map: " + GetParam().expected_error));
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"map.vklm"});
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    MapFile, MapFileEnrichmentFault,
    ::testing::Values(
        Fault{"FewerNormalsThanPoints", [](Enrichment& e) { e.cloud.normals_w.pop_back(); },
              "the cloud has 5 points but 4 normals"},
        Fault{"NoVoxelSize", [](Enrichment& e) { e.cloud.voxel_m = 0.0; },
              "the cloud has 5 points but voxel_m 0, an empty cloud's"},
        Fault{"NegativeVoxelSize", [](Enrichment& e) { e.cloud.voxel_m = -0.02; },
              "the cloud's voxel_m -0.02 is not a size (finite, >= 0)"},
        Fault{"NanPoint", [](Enrichment& e) { e.cloud.points_w[4].y() = std::numeric_limits<float>::quiet_NaN(); },
              "the cloud's point 4 is not finite"},
        Fault{"InfiniteNormal",
              [](Enrichment& e) { e.cloud.normals_w[2].z() = std::numeric_limits<float>::infinity(); },
              "the cloud's normal 2 is not finite"},
        Fault{"ZeroNormal", [](Enrichment& e) { e.cloud.normals_w[1].setZero(); },
              "the cloud's normal 1 is not a unit vector (its length is 0)"},
        Fault{"NanGroundNormal", [](Enrichment& e) { e.ground->normal_w.x() = kNan; },
              "the ground plane's normal_w is not finite"},
        Fault{"NonUnitGroundNormal", [](Enrichment& e) { e.ground->normal_w *= 0.999; },
              "the ground plane's normal_w is not a unit vector (its length is 0.999)"},
        Fault{"InfiniteGroundOffset", [](Enrichment& e) { e.ground->offset_m = -kInfinity; },
              "the ground plane's offset_m is not finite"},
        Fault{"NegativeGroundRms", [](Enrichment& e) { e.ground->rms_m = -0.001; },
              "the ground plane's rms_m -0.001 is not a distance (finite, >= 0)"},
        Fault{"NegativeInliers", [](Enrichment& e) { e.ground->inliers = -1; },
              "the ground plane's inliers -1 is negative"},
        Fault{"NanGravityAngle", [](Enrichment& e) { e.ground->gravity_angle_rad = kNan; },
              "the ground plane's gravity_angle_rad nan is not an angle in [0, pi]"},
        Fault{"MachineWithoutName", [](Enrichment& e) { e.machines[1].name.clear(); }, "machine 1 has an empty name"},
        Fault{"DuplicateMachineName", [](Enrichment& e) { e.machines.push_back(e.machines[0]); },
              "machine 2 (\"unwinder\") has the name of machine 0"},
        Fault{"NanMachinePose", [](Enrichment& e) { e.machines[1].map_T_machine.matrix()(2, 1) = kNan; },
              "machine 1 (\"pallet \"B\" ünï\")'s pose map_T_machine is not finite"},
        Fault{"NanFitness", [](Enrichment& e) { e.machines[0].fitness = kNan; },
              "machine 0 (\"unwinder\")'s fitness nan is not in [0, 1]"},
        Fault{"NegativeRmse", [](Enrichment& e) { e.machines[0].rmse_m = -1e-3; },
              "machine 0 (\"unwinder\")'s rmse_m -0.001 is not a distance (finite, >= 0)"},
        Fault{"InfiniteCovariance", [](Enrichment& e) { e.machines[0].covariance(3, 3) = kInfinity; },
              "machine 0 (\"unwinder\")'s covariance is not finite"},
        Fault{"WaypointNamingAMissingMachine", [](Enrichment& e) { e.machines.pop_back(); },
              "waypoint 1 (\"approach\" of machine \"pallet \"B\" ünï\") names a machine that is not in the map"},
        Fault{"DuplicateWaypoint", [](Enrichment& e) { e.waypoints.push_back(e.waypoints[2]); },
              "waypoint 4 (\"halfway\" of machine \"unwinder\") has the name of waypoint 2 of the same machine"},
        Fault{"WaypointWithoutName", [](Enrichment& e) { e.waypoints[3].name.clear(); },
              "waypoint 3 (\"\" of machine \"unwinder\") has an empty name"},
        Fault{"NanMachineTWaypoint", [](Enrichment& e) { e.waypoints[0].machine_T_waypoint.matrix()(0, 3) = kNan; },
              "waypoint 0 (\"approach\" of machine \"unwinder\")'s pose machine_T_waypoint is not finite"},
        Fault{"InfiniteMapTWaypoint", [](Enrichment& e) { e.waypoints[2].map_T_waypoint.matrix()(1, 1) = kInfinity; },
              "waypoint 2 (\"halfway\" of machine \"unwinder\")'s pose map_T_waypoint is not finite"},
        Fault{"NegativeDistanceTolerance", [](Enrichment& e) { e.waypoints[3].tolerance_m = -0.001; },
              "waypoint 3 (\"on the shaft\" of machine \"unwinder\")'s tolerance_m -0.001 is not a distance"},
        Fault{"NegativeAngleTolerance", [](Enrichment& e) { e.waypoints[3].tolerance_rad = -0.0175; },
              "waypoint 3 (\"on the shaft\" of machine \"unwinder\")'s tolerance_rad -0.0175 is not an angle"},
        Fault{"NanAngleTolerance", [](Enrichment& e) { e.waypoints[0].tolerance_rad = kNan; },
              "waypoint 0 (\"approach\" of machine \"unwinder\")'s tolerance_rad nan is not an angle"}),
    [](const ::testing::TestParamInfo<Fault>& fault_info) { return fault_info.param.name; });

TEST_F(MapFile, SavingIntoAMissingFolderFails) {
  EXPECT_THAT(error_of([&] { save_map(small_map(), file("missing/map.vklm")); }),
              HasSubstr("missing/map.vklm: cannot save the map: the folder " + file("missing").string() +
                        " does not exist"));
}

TEST_F(MapFile, AFailedReplaceLeavesNoTemporary) {
  fs::create_directory(file("map.vklm"));
  fs::create_directory(file("map.vklm") / "inside");
  EXPECT_THAT(error_of([&] { save_map(small_map(), file("map.vklm")); }),
              HasSubstr("map.vklm: cannot replace the map"));
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"map.vklm"});
}

// A child saves two maps in turn over one path and is killed (SIGKILL) at moments spread
// over its saves; after each kill the path holds one of the two maps, whole, and what the
// killed save left behind is a hidden temporary, not the map. The maps carry a full
// enrichment with a cloud of 100 000 points, so that kills land in its tables too.
TEST_F(MapFile, AKilledSaveLeavesThePreviousMapWhole) {
  Map maps[] = {large_map(10, 1000, 1), large_map(10, 1000, 2)};
  for (int i = 0; i < 2; ++i) {
    maps[i].enrichment = full_enrichment();
    maps[i].enrichment.cloud = helix_cloud(100000, i + 1);
  }
  const std::string dumps[] = {dump(maps[0]), dump(maps[1])};
  const fs::path path = file("map.vklm");
  const auto start = std::chrono::steady_clock::now();
  save_map(maps[0], path);
  const auto save_time = std::chrono::steady_clock::now() - start;

  bool interrupted_a_save = false;
  for (const double saves_before_kill : {0.3, 0.9, 1.5, 2.2, 2.7}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        for (int i = 0; i < 1000; ++i) save_map(maps[i % 2 == 0 ? 1 : 0], path);
      } catch (...) {
        ::_exit(1);
      }
      ::_exit(0);
    }
    std::this_thread::sleep_for(save_time * saves_before_kill);
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status)) << "the child ended before the kill";

    const std::string loaded = dump(load_map(path));
    EXPECT_TRUE(loaded == dumps[0] || loaded == dumps[1]) << "killed after " << saves_before_kill << " saves";
    for (const std::string& name : names_in(folder_)) {
      if (name == "map.vklm") continue;
      EXPECT_EQ(name.rfind(".map.vklm.tmp", 0), 0u) << name;
      interrupted_a_save = true;
    }
  }
  EXPECT_TRUE(interrupted_a_save) << "no kill landed inside a save";
  // The next save removes what the killed ones left.
  save_map(maps[0], path);
  EXPECT_EQ(names_in(folder_), std::vector<std::string>{"map.vklm"});
}

// A temporary whose writer has ended is removed by the next save; one of a running
// process (this one) and other files stay.
TEST_F(MapFile, ASaveRemovesOnlyTheTemporariesOfEndedWriters) {
  const pid_t ended = ::fork();
  ASSERT_GE(ended, 0);
  if (ended == 0) ::_exit(0);
  ::waitpid(ended, nullptr, 0);
  const std::string stale = ".map.vklm.tmp" + std::to_string(ended) + "-0";
  const std::string running = ".map.vklm.tmp" + std::to_string(::getpid()) + "-999";
  for (const std::string& name : {stale, running, std::string(".other.vklm.tmp1-0"), std::string("notes.txt")}) {
    write_bytes(file(name), "x");
  }
  save_map(small_map(), file("map.vklm"));
  EXPECT_EQ(names_in(folder_), (std::vector<std::string>{".map.vklm.tmp" + std::to_string(::getpid()) + "-999",
                                                         ".other.vklm.tmp1-0", "map.vklm", "notes.txt"}));
}

}  // namespace
}  // namespace vkloco::slam
