// vkloco-bench-mapfile: wall-clock time of save_map and load_map for a map of 1000
// keyframes x 1000 features (a third of them with a map point), the size the map file is
// specified for, beside its peer: the features alone stored as one blob per keyframe, the
// layout the map file does not use (rows stay readable in the sqlite3 shell), written and
// read with the same SQLite settings, so that the price of rows is measured in each run.
// The files go to $TMPDIR (default /tmp).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "vkloco/slam/map_file.hpp"

namespace vkloco::slam {
namespace {

namespace fs = std::filesystem;

constexpr int kKeyframes = 1000;
constexpr int kFeaturesPerKeyframe = 1000;

Map large_map() {
  Map map;
  map.camera.model = camera::LensModel::pinhole;
  map.camera.width = map.camera.height = 512;
  map.camera.fx = map.camera.fy = 252.3;
  map.camera.cx = map.camera.cy = 255.5;
  for (int k = 0; k < kKeyframes; ++k) {
    Keyframe& keyframe = map.keyframes.emplace_back();
    keyframe.id = k;
    keyframe.timestamp_s = 0.1 * k;
    keyframe.w_T_c.translation() = Eigen::Vector3d(0.01 * k, 0.0, 1.0);
    for (int i = 0; i < kFeaturesPerKeyframe; ++i) {
      Feature& f = keyframe.features.emplace_back();
      f.uv_px = {static_cast<float>(i % 512) + 0.25f, static_cast<float>(i / 512) + 0.5f};
      f.xy = (f.uv_px - Eigen::Vector2f(255.5f, 255.5f)) / 252.3f;
      f.depth_m = 1.0f + 0.001f * static_cast<float>(i);
      f.octave = i % 8;
      f.angle_deg = 0.36f * static_cast<float>(i);
      for (std::size_t b = 0; b < f.descriptor.size(); ++b) f.descriptor[b] = static_cast<std::uint8_t>(i * 7 + k + b);
      if (i % 3 != 0) continue;
      f.point = static_cast<PointId>(map.points.size());
      map.points.push_back({f.point, {0.1 * i, 0.2 * k, 1.0}, f.descriptor, Layer::prior, k});
    }
    if (k > 0) {
      map.links.push_back({k - 1, k, LinkKind::neighbour, Eigen::Isometry3d::Identity(),
                           Eigen::Matrix<double, 6, 6>::Identity()});
    }
  }
  return map;
}

const Map& shared_map() {
  static const Map map = large_map();
  return map;
}

fs::path bench_file(const char* name) { return fs::temp_directory_path() / name; }

void save(benchmark::State& state) {
  const fs::path path = bench_file("vkloco_bench_map.vklm");
  for (auto _ : state) save_map(shared_map(), path);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove(path);
}

void load(benchmark::State& state) {
  const fs::path path = bench_file("vkloco_bench_map.vklm");
  save_map(shared_map(), path);
  for (auto _ : state) benchmark::DoNotOptimize(load_map(path));
  fs::remove(path);
}

// The peer: one row per keyframe holding its features packed, little-endian as the
// machine is.
struct PackedFeature {
  float u_px, v_px, x, y, depth_m;
  std::int32_t octave;
  float angle_deg;
  Descriptor descriptor;
  PointId point;
};

PackedFeature pack(const Feature& f) {
  return {f.uv_px.x(), f.uv_px.y(), f.xy.x(), f.xy.y(), f.depth_m, f.octave, f.angle_deg, f.descriptor, f.point};
}

Feature unpack(const PackedFeature& p) {
  Feature f;
  f.uv_px = {p.u_px, p.v_px};
  f.xy = {p.x, p.y};
  f.depth_m = p.depth_m;
  f.octave = p.octave;
  f.angle_deg = p.angle_deg;
  f.descriptor = p.descriptor;
  f.point = p.point;
  return f;
}

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using Database = std::unique_ptr<sqlite3, DatabaseCloser>;

Database open(const fs::path& path, int flags) {
  sqlite3* raw = nullptr;
  const int status = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Database db(raw);
  if (status != SQLITE_OK) throw std::runtime_error(path.string() + ": cannot open");
  return db;
}

void execute(sqlite3* db, const char* sql) {
  if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK) throw std::runtime_error(sqlite3_errmsg(db));
}

void save_blobs(const Map& map, const fs::path& path) {
  fs::remove(path);
  {
    const Database db = open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
    execute(db.get(), "PRAGMA page_size = 4096; PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; BEGIN;"
                      "CREATE TABLE features (keyframe_id INTEGER PRIMARY KEY, data BLOB NOT NULL) STRICT;");
    sqlite3_stmt* insert = nullptr;
    sqlite3_prepare_v2(db.get(), "INSERT INTO features VALUES (?, ?)", -1, &insert, nullptr);
    std::vector<PackedFeature> packed;
    for (const Keyframe& keyframe : map.keyframes) {
      packed.clear();
      for (const Feature& feature : keyframe.features) packed.push_back(pack(feature));
      sqlite3_bind_int64(insert, 1, keyframe.id);
      sqlite3_bind_blob64(insert, 2, packed.data(), packed.size() * sizeof(PackedFeature), SQLITE_STATIC);
      if (sqlite3_step(insert) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db.get()));
      sqlite3_reset(insert);
    }
    sqlite3_finalize(insert);
    execute(db.get(), "COMMIT;");
  }
  const int fd = ::open(path.c_str(), O_RDONLY);
  ::fsync(fd);
  ::close(fd);
}

std::vector<std::vector<Feature>> load_blobs(const fs::path& path) {
  const Database db = open(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
  execute(db.get(), "BEGIN; PRAGMA quick_check;");
  std::vector<std::vector<Feature>> features;
  sqlite3_stmt* select = nullptr;
  sqlite3_prepare_v2(db.get(), "SELECT data FROM features ORDER BY keyframe_id", -1, &select, nullptr);
  while (sqlite3_step(select) == SQLITE_ROW) {
    const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(select, 0));
    std::vector<PackedFeature> packed(bytes / sizeof(PackedFeature));
    std::memcpy(packed.data(), sqlite3_column_blob(select, 0), packed.size() * sizeof(PackedFeature));
    std::vector<Feature>& keyframe = features.emplace_back();
    keyframe.reserve(packed.size());
    for (const PackedFeature& p : packed) keyframe.push_back(unpack(p));
  }
  sqlite3_finalize(select);
  return features;
}

void save_peer(benchmark::State& state) {
  const fs::path path = bench_file("vkloco_bench_map_blobs.db");
  for (auto _ : state) save_blobs(shared_map(), path);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove(path);
}

void load_peer(benchmark::State& state) {
  const fs::path path = bench_file("vkloco_bench_map_blobs.db");
  save_blobs(shared_map(), path);
  for (auto _ : state) benchmark::DoNotOptimize(load_blobs(path));
  fs::remove(path);
}

// Each iteration takes seconds; three of each keep the whole run under a minute.
BENCHMARK(save)->Name("map_file/save/1000x1000")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(load)->Name("map_file/load/1000x1000")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(save_peer)->Name("blobs_peer/save/1000x1000")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(load_peer)->Name("blobs_peer/load/1000x1000")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace vkloco::slam

BENCHMARK_MAIN();
