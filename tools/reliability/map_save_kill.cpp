// vkloco-map-save-kill: interrupted map saves (issue 12, item 5). A child process saves a
// map over the previous one and is killed with SIGKILL at a random moment, uniform over
// 0 .. 1.2 save times, so that most kills land inside the save (SQLite writing the
// temporary, its fsync, the rename) and some after it. After each kill the normal reader,
// load_map(), must read the file, and it must be exactly the previous map or the new one.
// A last save, not killed, must then remove the temporaries the killed ones left. Prints a
// table and one JSON line; exits 1 when any kill left something else, or a temporary stays.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/slam/map_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vkloco;
using Clock = std::chrono::steady_clock;

struct Options {
  int saves = 200;
  int keyframes = 200;
  int features_per_keyframe = 500;
  int cloud_points = 100000;
  unsigned seed = 1;
  fs::path folder;
};

// A map of `keyframes` x `features_per_keyframe` features (a third with a map point), a
// neighbour link per keyframe and a dense cloud; `generation` changes every value, so that
// two generations never load alike.
slam::Map make_map(const Options& o, int generation) {
  slam::Map map;
  map.camera.model = camera::LensModel::pinhole;
  map.camera.width = map.camera.height = 512;
  map.camera.fx = map.camera.fy = 252.3;
  map.camera.cx = map.camera.cy = 255.5;
  const float shift = 0.001f * static_cast<float>(generation);
  for (int k = 0; k < o.keyframes; ++k) {
    slam::Keyframe& keyframe = map.keyframes.emplace_back();
    keyframe.id = k;
    keyframe.timestamp_s = 0.1 * k + 1e-3 * generation;
    keyframe.w_T_c.translation() = Eigen::Vector3d(0.01 * k, 1e-3 * generation, 1.0);
    for (int i = 0; i < o.features_per_keyframe; ++i) {
      slam::Feature& f = keyframe.features.emplace_back();
      f.uv_px = {static_cast<float>(i % 512) + shift, static_cast<float>(i / 512) + 0.5f};
      f.xy = (f.uv_px - Eigen::Vector2f(255.5f, 255.5f)) / 252.3f;
      f.depth_m = 1.0f + 0.001f * static_cast<float>(i) + shift;
      f.octave = i % 8;
      f.angle_deg = 0.36f * static_cast<float>(i);
      for (std::size_t b = 0; b < f.descriptor.size(); ++b) {
        f.descriptor[b] = static_cast<std::uint8_t>(i * 7 + k + static_cast<int>(b) + generation);
      }
      if (i % 3 != 0) continue;
      f.point = static_cast<slam::PointId>(map.points.size());
      map.points.push_back({f.point, {0.1 * i, 0.2 * k, 1.0 + 1e-3 * generation}, f.descriptor, slam::Layer::prior, k});
    }
    if (k > 0) {
      map.links.push_back({k - 1, k, slam::LinkKind::neighbour, Eigen::Isometry3d::Identity(),
                           Eigen::Matrix<double, 6, 6>::Identity()});
    }
  }
  map.metadata["generation"] = std::to_string(generation);
  slam::DenseCloud& cloud = map.enrichment.cloud;
  if (o.cloud_points > 0) cloud.voxel_m = 0.01;
  for (int i = 0; i < o.cloud_points; ++i) {
    const float t = 0.001f * static_cast<float>(i);
    cloud.points_w.emplace_back(std::cos(t), std::sin(t), 0.0001f * static_cast<float>(i) + shift);
    cloud.normals_w.emplace_back(std::cos(t), std::sin(t), 0.0f);
  }
  return map;
}

// FNV-1a over every value the maps of make_map() differ in: equal hashes of two loads of
// them mean equal maps.
class Hash {
 public:
  template <typename T>
  void add(const T& value) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
    for (std::size_t i = 0; i < sizeof(T); ++i) value_ = (value_ ^ bytes[i]) * 1099511628211ull;
  }
  std::uint64_t value() const { return value_; }

 private:
  std::uint64_t value_ = 14695981039346656037ull;
};

std::uint64_t content_hash(const slam::Map& map) {
  Hash hash;
  for (const slam::Keyframe& keyframe : map.keyframes) {
    hash.add(keyframe.id);
    hash.add(keyframe.timestamp_s);
    hash.add(keyframe.w_T_c.matrix().eval());
    for (const slam::Feature& f : keyframe.features) {
      hash.add(f.uv_px.eval());
      hash.add(f.xy.eval());
      hash.add(f.depth_m);
      hash.add(f.octave);
      hash.add(f.angle_deg);
      hash.add(f.descriptor);
      hash.add(f.point);
    }
  }
  for (const slam::MapPoint& point : map.points) {
    hash.add(point.id);
    hash.add(point.position_w.eval());
    hash.add(point.descriptor);
    hash.add(point.reference_keyframe);
  }
  for (const slam::Link& link : map.links) {
    hash.add(link.from);
    hash.add(link.to);
    hash.add(link.from_T_to.matrix().eval());
  }
  for (const auto& [key, value] : map.metadata) {
    for (const char c : key + "=" + value) hash.add(c);
  }
  for (const Eigen::Vector3f& p : map.enrichment.cloud.points_w) hash.add(p.eval());
  for (const Eigen::Vector3f& n : map.enrichment.cloud.normals_w) hash.add(n.eval());
  hash.add(map.keyframes.size());
  hash.add(map.points.size());
  hash.add(map.enrichment.cloud.points_w.size());
  return hash.value();
}

// Saves `map` over `path` in a child process, which is killed `delay` after the fork
// unless it finished before; true when the kill interrupted it.
bool save_in_child_and_kill(const slam::Map& map, const fs::path& path, Clock::duration delay) {
  const pid_t child = ::fork();
  if (child < 0) throw Error("cannot fork the saving process");
  if (child == 0) {
    try {
      slam::save_map(map, path);
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  // Polled every 0.1 ms, so that a save that finishes early ends the wait (the timed saves
  // wait "forever") and a kill lands within 0.1 ms of its moment.
  const auto deadline = Clock::now() + delay;
  int status = 0;
  pid_t ended = 0;
  while (ended == 0 && Clock::now() < deadline) {
    ended = ::waitpid(child, &status, WNOHANG);
    if (ended == 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  if (ended == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    throw Error(path.string() + ": the child's save failed (exit " + std::to_string(WEXITSTATUS(status)) + ")");
  }
  return WIFSIGNALED(status);
}

// What a kill left at the map's path.
enum class Outcome { previous, next, damaged };

Outcome check_map(const fs::path& path, std::uint64_t previous, std::uint64_t next, std::string& reason) {
  try {
    const std::uint64_t loaded = content_hash(slam::load_map(path));
    if (loaded == previous) return Outcome::previous;
    if (loaded == next) return Outcome::next;
    reason = "the map loads but is neither the previous map nor the new one";
  } catch (const Error& error) {
    reason = error.what();
  }
  return Outcome::damaged;
}

// Hidden temporaries of killed saves beside the map; any other file is a failure.
int count_leftovers(const fs::path& path, std::vector<std::string>& strangers) {
  int leftovers = 0;
  const std::string prefix = "." + path.filename().string() + ".tmp";
  for (const fs::directory_entry& entry : fs::directory_iterator(path.parent_path())) {
    const std::string name = entry.path().filename();
    if (name == path.filename()) continue;
    if (name.rfind(prefix, 0) == 0) {
      ++leftovers;
    } else {
      strangers.push_back(name);
    }
  }
  return leftovers;
}

int count_option(const char* text, std::string_view option) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0 || value > 100000000) {
    throw Error(std::string(option) + " must be a count >= 0, got '" + text + "'");
  }
  return static_cast<int>(value);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view option = argv[i];
    if (i + 1 >= argc) throw Error(std::string(option) + " needs a value");
    const char* value = argv[++i];
    if (option == "--saves") {
      o.saves = count_option(value, option);
    } else if (option == "--keyframes") {
      o.keyframes = count_option(value, option);
    } else if (option == "--features") {
      o.features_per_keyframe = count_option(value, option);
    } else if (option == "--cloud-points") {
      o.cloud_points = count_option(value, option);
    } else if (option == "--seed") {
      o.seed = static_cast<unsigned>(count_option(value, option));
    } else if (option == "--folder") {
      o.folder = value;
    } else {
      throw Error("unknown option " + std::string(option) +
                  "; expected --saves, --keyframes, --features, --cloud-points, --seed, --folder");
    }
  }
  if (o.folder.empty()) throw Error("--folder FOLDER is required (it is emptied and filled with the map)");
  if (o.keyframes < 1) throw Error("--keyframes must be at least 1");
  return o;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

int run(const Options& o) {
  fs::remove_all(o.folder);
  fs::create_directories(o.folder);
  const fs::path path = o.folder / "map.vklm";
  // Two generations alternate: the save of one is interrupted over the other.
  const slam::Map maps[] = {make_map(o, 0), make_map(o, 1)};
  const std::uint64_t hashes[] = {content_hash(maps[0]), content_hash(maps[1])};

  // Timed as the loop runs them, in a child (a fork's copy-on-write faults make its save
  // slower than the parent's), with a kill that comes too late to interrupt.
  slam::save_map(maps[0], path);
  std::vector<double> save_ms;
  for (int i = 1; i <= 3; ++i) {
    const auto start = Clock::now();
    save_in_child_and_kill(maps[i % 2], path, std::chrono::hours(1));
    save_ms.push_back(ms(Clock::now() - start));
  }
  std::sort(save_ms.begin(), save_ms.end());
  const double save_time_ms = save_ms[1];
  const double file_mb = static_cast<double>(fs::file_size(path)) / 1e6;
  int on_disk = 1;  // the last of the timed saves

  std::mt19937 random(o.seed);
  std::uniform_real_distribution<double> fraction(0.0, 1.2);
  int kept_previous = 0, replaced = 0, damaged = 0, interrupted = 0;
  const auto loop_start = Clock::now();
  for (int s = 0; s < o.saves; ++s) {
    const int next = 1 - on_disk;
    const auto delay = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double, std::milli>(fraction(random) * save_time_ms));
    if (save_in_child_and_kill(maps[next], path, delay)) ++interrupted;
    std::string reason;
    switch (check_map(path, hashes[on_disk], hashes[next], reason)) {
      case Outcome::previous: ++kept_previous; break;
      case Outcome::next: ++replaced; on_disk = next; break;
      case Outcome::damaged:
        ++damaged;
        std::fprintf(stderr, "save %d, killed after %.1f ms: %s\n", s, ms(delay), reason.c_str());
        slam::save_map(maps[on_disk], path);
        break;
    }
  }
  const double loop_s = ms(Clock::now() - loop_start) / 1000.0;
  std::vector<std::string> strangers;
  const int leftovers = count_leftovers(path, strangers);
  // A save that completes removes what the killed ones left.
  slam::save_map(maps[on_disk], path);
  std::vector<std::string> same_strangers;
  const int leftovers_after_save = count_leftovers(path, same_strangers);
  for (const std::string& name : strangers) std::fprintf(stderr, "unexpected file beside the map: %s\n", name.c_str());

  const int readable = o.saves - damaged;
  std::printf("map: %d keyframes x %d features, %d cloud points, %.1f MB, save %.0f ms in a child process (median of 3)\n",
              o.keyframes, o.features_per_keyframe, o.cloud_points, file_mb, save_time_ms);
  std::printf("kills: %d saves, %d interrupted by the kill, %d finished before it\n", o.saves, interrupted,
              o.saves - interrupted);
  std::printf("after the kill: %d/%d readable and whole (%d the previous map, %d the new one), %d damaged\n",
              readable, o.saves, kept_previous, replaced, damaged);
  std::printf("hidden temporaries of killed saves beside the map: %d after the loop, %d after one more save; "
              "loop %.1f s\n", leftovers, leftovers_after_save, loop_s);
  std::printf("{\"saves\":%d,\"interrupted\":%d,\"readable\":%d,\"previous\":%d,\"new\":%d,\"damaged\":%d,"
              "\"leftover_temporaries\":%d,\"leftover_after_save\":%d,\"file_mb\":%.2f,\"save_ms\":%.1f,"
              "\"loop_s\":%.1f}\n",
              o.saves, interrupted, readable, kept_previous, replaced, damaged, leftovers, leftovers_after_save, file_mb,
              save_time_ms, loop_s);
  fs::remove_all(o.folder);
  return damaged == 0 && strangers.empty() && leftovers_after_save == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const Error& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
