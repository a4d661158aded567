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

// A small map with everything a map can hold: prior and temporary keyframes and points,
// features with and without points, links of every kind, metadata, and values whose bits a
// careless store changes (-0.0, subnormals, the largest float, non-terminating fractions).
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
  return text;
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
  // small_map() saved as `name`.
  fs::path saved_small_map(std::string_view name = "map.vklm") const {
    save_map(small_map(), file(name));
    return file(name);
  }

  fs::path folder_;
};

TEST_F(MapFile, RoundTripIsBitExact) {
  const Map map = small_map();
  save_map(map, file("map.vklm"));
  EXPECT_EQ(dump(load_map(file("map.vklm"))), dump(map));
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
  const Map map = small_map();
  save_map(map, file("a.vklm"));
  save_map(map, file("b.vklm"));
  const std::string first = read_bytes(file("a.vklm"));
  EXPECT_EQ(read_bytes(file("b.vklm")), first);
  save_map(load_map(file("a.vklm")), file("a.vklm"));
  EXPECT_EQ(read_bytes(file("a.vklm")), first);
}

TEST_F(MapFile, FileIsMarkedAsAVklocoMapOfThisVersionWithItsMetadataReadable) {
  const fs::path path = saved_small_map();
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
  const std::string bytes = read_bytes(saved_small_map());
  for (const std::size_t size : {std::size_t{100}, std::size_t{4096}, std::size_t{5000}, bytes.size() / 2,
                                 bytes.size() - 4096, bytes.size() - 1}) {
    write_bytes(file("truncated.vklm"), bytes.substr(0, size));
    EXPECT_THAT(error_of([&] { load_map(file("truncated.vklm")); }), HasSubstr("truncated.vklm: ")) << size;
  }
}

// quick_check finds damaged pages but not a damaged number; the map's checksum does.
TEST_F(MapFile, LoadingAMapWithOneFlippedBitInANumberFails) {
  std::string bytes = read_bytes(saved_small_map());
  const double timestamp = small_map().keyframes[2].timestamp_s;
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

// Each byte of SQLite's 100-byte file header and every 61st byte after it (a prime, so
// that the flips land at every kind of offset in the 4 KiB pages), inverted in turn: each
// load either fails with a vkloco::Error or, where the byte was unused space, gives the
// saved map unchanged.
TEST_F(MapFile, LoadingAByteFlippedMapFailsOrGivesTheSavedMap) {
  const fs::path path = saved_small_map();
  const std::string bytes = read_bytes(path);
  const std::string expected = dump(small_map());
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
  const fs::path path = saved_small_map();
  edit(path, GetParam().sql);
  EXPECT_THAT(error_of([&] { load_map(path); }), HasSubstr("map.vklm: " + GetParam().expected_error));
}

INSTANTIATE_TEST_SUITE_P(
    MapFile, MapFileEdit,
    ::testing::Values(
        Edit{"WrongApplicationId", "PRAGMA application_id = 1", "is an SQLite file but not a vkloco map"},
        Edit{"NewerFormatVersion", "PRAGMA user_version = 7", "format version 7, this build reads up to 1"},
        Edit{"MissingTable", "DROP TABLE links", "is not a complete vkloco map: it has no table \"links\""},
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
             "the map is damaged: its values do not match their checksum"}),
    [](const ::testing::TestParamInfo<Edit>& edit_info) { return edit_info.param.name; });

TEST_F(MapFile, SavingAnInconsistentMapFailsAndKeepsThePreviousMap) {
  const fs::path path = saved_small_map();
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
// killed save left behind is a hidden temporary, not the map.
TEST_F(MapFile, AKilledSaveLeavesThePreviousMapWhole) {
  const Map maps[] = {large_map(10, 1000, 1), large_map(10, 1000, 2)};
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
      fs::remove(file(name));
    }
  }
  EXPECT_TRUE(interrupted_a_save) << "no kill landed inside a save";
}

}  // namespace
}  // namespace vkloco::slam
