// vkloco mission: the closed-loop bobbin mission in the simulated world (issue 10, the
// README's main job): the robot, its head camera and the bobbin's physics simulated, the
// perception (tracker, mask, SLAM in the enriched map) and the controller real.
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

#include "assets.hpp"
#include "commands.hpp"
#include "map_metadata.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/mission/mission_report.hpp"
#include "vkloco/mission/mission_run.hpp"
#include "vkloco/slam/map_file.hpp"

namespace vkloco::cli {
namespace {

namespace fs = std::filesystem;

struct MissionOptions {
  std::string file = (assets_dir() / "missions" / "bobbin-insertion.json").string();
  std::string profile;  // the mission's own when empty
  std::uint64_t seed = 0;
  std::string out;
  std::string perception = "real";
  std::string map;
  std::string calibration = default_calibration();
  bool worn_bobbin = false;
  std::vector<double> inject_loss;  // start s, duration s
  std::optional<double> inject_device_lost_s;
  std::string record;
  std::string depth_source = "render";
  bool overwrite = false;
};

// Progress on stderr: the simulated time and the controller's state, redrawn on a terminal,
// one line per ten simulated seconds otherwise.
class MissionProgress {
 public:
  explicit MissionProgress(double limit_s) : limit_s_(limit_s), terminal_(::isatty(STDERR_FILENO) == 1) {}
  void tick(double time_s, const std::string& state) {
    if (terminal_) {
      std::fprintf(stderr, "\rmission: %6.1f / %.0f s simulated, %-40s", time_s, limit_s_, state.c_str());
    } else if (time_s >= next_line_s_) {
      std::fprintf(stderr, "mission: %.0f s simulated, %s\n", time_s, state.c_str());
      next_line_s_ += 10.0;
    }
  }
  ~MissionProgress() {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  double limit_s_;
  bool terminal_;
  double next_line_s_ = 0.0;
};

mission::PerceptionMode perception_mode(const std::string& name) {
  if (name == "real") return mission::PerceptionMode::real;
  if (name == "oracle") return mission::PerceptionMode::oracle;
  throw Error("--perception must be real or oracle, got '" + name + "'");
}

std::optional<mission::InjectedLoss> injected_loss(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  if (values.size() != 2 || !std::isfinite(values[0]) || !std::isfinite(values[1]) || values[0] < 0.0 ||
      !(values[1] > 0.0)) {
    throw Error("--inject-loss takes START,DURATION in simulated seconds, START >= 0 and DURATION > 0");
  }
  return mission::InjectedLoss{.start_s = values[0], .duration_s = values[1]};
}

void print_summary(const mission::MissionResult& r, const std::string& out) {
  const char* verdict = r.judged_on_insertion ? (r.inserted ? "INSERTED" : "NOT INSERTED")
                                              : (r.completed ? "COMPLETED" : "NOT COMPLETED");
  std::printf("mission: %s after %.1f s simulated (%.1f s wall, real-time factor %.2f)\n", verdict,
              r.mission_time_s, r.wall_time_s, r.wall_time_s > 0.0 ? r.mission_time_s / r.wall_time_s : 0.0);
  if (r.failure) std::printf("  failure: %s\n", r.failure->c_str());
  if (r.judged_on_insertion) {
    std::printf("  insertion error: lateral %+.1f cm (+-5), angle %+.2f deg (+-4.4), depth %+.1f cm\n",
                r.lateral_error_m * 100.0, r.angle_error_deg, r.depth_error_m * 100.0);
  }
  std::printf("  the object moved %+.3f m forward, %+.3f m left and turned %+.1f deg (its start's frame)\n",
              r.object_moved.x_m, r.object_moved.y_m, r.object_moved.yaw_rad * 180.0 / std::numbers::pi);
  std::printf("  re-grasps %d, stops on a lost estimate %d, collisions %zu\n", r.regrasps, r.stops_on_lost,
              r.collisions.size());
  if (r.gpu_faults > 0) std::printf("  frames the GPU failed: %d (their objects reported lost, the robot stopped)\n", r.gpu_faults);
  for (const std::string& c : r.collisions) std::printf("    collision at %s\n", c.c_str());
  std::string actions;
  for (const auto& [name, count] : r.actions) actions += (actions.empty() ? "" : ", ") + name + " " + std::to_string(count);
  std::printf("  actions: %s\n", actions.c_str());
  std::printf("  report: %s/index.html\n", out.c_str());
}

// The enriched map the missions localize in, built once by the enriched-map tools from a
// simulated hand-held walk of the lab (`vkloco synth --scenario lab-mission-map`, `vkloco map
// build`, `map register`, `map waypoints`: this program run as those commands) and kept in the
// cache folder: $VKLOCO_CACHE_DIR, else $XDG_CACHE_HOME/vkloco, else ~/.cache/vkloco.
// The whole walk (58 s): the unwinder from its three sides and the floor of the drawn starts.
constexpr int kLabMapFrames = 1740;

fs::path cache_folder() {
  if (const char* dir = std::getenv("VKLOCO_CACHE_DIR"); dir != nullptr && *dir != '\0') return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') return fs::path(xdg) / "vkloco";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') return fs::path(home) / ".cache" / "vkloco";
  throw Error("no cache folder for the lab's enriched map: set VKLOCO_CACHE_DIR, or pass --map");
}

std::string quoted(const fs::path& path) {
  std::string q = "'";
  for (const char c : path.string()) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void run_step(const std::string& what, const std::string& command) {
  std::fprintf(stderr, "mission: %s\n", what.c_str());
  if (std::system(command.c_str()) != 0) throw Error("building the lab's enriched map failed at: " + what);
}

fs::path cached_lab_map(const std::string& machine) {
  const fs::path folder = cache_folder();
  const fs::path map = folder / ("lab-mission-" + machine + "-" + std::to_string(kLabMapFrames) + "f.vklm");
  std::error_code error;
  if (fs::exists(map, error)) return map;
  fs::create_directories(folder, error);
  if (error) throw Error(folder.string() + ": cannot create the cache folder: " + error.message());
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw Error("cannot find this program's path to build the lab's map: " + error.message());
  const fs::path work = folder / (".build-" + std::to_string(::getpid()));
  fs::remove_all(work, error);
  std::fprintf(stderr, "mission: the lab's enriched map is built once (about 15 min on 2 cores) and cached in %s\n",
               map.string().c_str());
  const std::string vkloco = quoted(self) + " ";
  const fs::path& assets = assets_dir();
  run_step("a hand-held walk of the lab (vkloco synth --scenario lab-mission-map)",
           vkloco + "synth --scenario lab-mission-map --frames " + std::to_string(kLabMapFrames) + " --out " +
               quoted(work / "walk") + " >/dev/null");
  run_step("the map (vkloco map build)",
           vkloco + "map build --sequence " + quoted(work / "walk") + " --out " + quoted(work / "map.vklm") + " >/dev/null");
  run_step("the " + machine + " registered (vkloco map register)",
           vkloco + "map register --map " + quoted(work / "map.vklm") + " --model " +
               quoted(assets / "models" / (machine + ".glb")) + " --name " + machine + " >/dev/null");
  run_step("its waypoints (vkloco map waypoints)",
           vkloco + "map waypoints --map " + quoted(work / "map.vklm") + " --file " +
               quoted(assets / "waypoints" / (machine + ".json")) + " >/dev/null");
  fs::rename(work / "map.vklm", map, error);
  if (error) throw Error(map.string() + ": cannot store the built map: " + error.message());
  fs::remove_all(work, error);
  return map;
}

int run_mission_command(const MissionOptions& o, const GlobalOptions& global) {
  mission::MissionSetup setup;
  setup.mission = control::load_mission(o.file);
  setup.profile = control::find_robot_profile(o.profile.empty() ? setup.mission.profile : o.profile,
                                              (assets_dir() / "profiles").string());
  setup.seed = o.seed;
  setup.perception = perception_mode(o.perception);
  setup.worn_bobbin = o.worn_bobbin;
  setup.inject_loss = injected_loss(o.inject_loss);
  if (o.inject_device_lost_s) {
    if (!std::isfinite(*o.inject_device_lost_s) || *o.inject_device_lost_s < 0.0) {
      throw Error("--inject-device-lost takes a simulated time in seconds >= 0");
    }
    if (setup.perception != mission::PerceptionMode::real) {
      throw Error("--inject-device-lost loses the perception's GPU device, which only the real perception uses");
    }
    setup.inject_device_lost_s = o.inject_device_lost_s;
  }
  setup.record_folder = o.record;
  setup.depth_source = parse_depth_source(o.depth_source);
  if (setup.depth_source != sensor::DepthSource::gpu_render && setup.perception != mission::PerceptionMode::real) {
    throw Error("--depth-source makes the head camera's depth, which only the real perception renders");
  }
  if (!o.record.empty() && setup.perception != mission::PerceptionMode::real) {
    throw Error("--record writes the head camera's frames, which only the real perception renders");
  }
  setup.models_folder = (assets_dir() / "models").string();
  setup.machine_waypoints = (assets_dir() / "waypoints") / (setup.mission.machine.name + ".json");
  const fs::path map_file = !o.map.empty() ? fs::path(o.map)
                           : setup.perception == mission::PerceptionMode::real ? cached_lab_map(setup.mission.machine.name)
                                                                               : fs::path();
  if (!map_file.empty()) {
    setup.map = slam::load_map(map_file);
    const std::optional<Eigen::Isometry3d> lab_T_map = metadata_pose(*setup.map, kGroundTruthTMap);
    if (!lab_T_map) {
      throw Error(map_file.string() + ": the map has no " + std::string(kGroundTruthTMap) +
                  " (it was not built from a simulated walk of the lab, whose frame the mission's world needs)");
    }
    setup.lab_T_map = *lab_T_map;
  }
  const std::string out = o.out.empty() ? "mission-" + setup.mission.name + "-" + std::to_string(o.seed) : o.out;
  std::error_code error;
  if (!o.overwrite && fs::exists(fs::path(out) / "summary.json", error)) {
    throw Error(out + ": a mission report is there; choose another --out or pass --overwrite");
  }
  std::unique_ptr<gpu::Context> context;
  if (setup.perception == mission::PerceptionMode::real) {
    setup.calibration = camera::read_calibration(o.calibration);
    context = std::make_unique<gpu::Context>(gpu::Context::create({.device_selector = global.device}));
  }
  MissionProgress progress(setup.mission.time_limit_s);
  if (!global.json) setup.on_tick = [&progress](double t, const std::string& state) { progress.tick(t, state); };
  control::TickLog log;
  const mission::MissionResult result = mission::run_mission(context.get(), setup, log);
  mission::write_mission_report(out, result, setup, log, setup.map ? &*setup.map : nullptr);
  if (global.json) {
    std::printf("%s\n", mission::summary_json(result, setup).dump().c_str());
  } else {
    print_summary(result, out);
  }
  return result.succeeded() ? 0 : 4;
}

}  // namespace

void add_mission_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<MissionOptions>();
  CLI::App* cmd = app.add_subcommand("mission", "Run a loco-manipulation mission in the simulated lab (the main job)");
  cmd->footer(
      "The robot, its head camera and the bobbin's physics (MuJoCo) are simulated; perception and the controller\n"
      "are the real ones: each camera tick the head camera's RGB-D frame is rendered, the tracker follows the\n"
      "object, masks it out of the frame and the SLAM localizes the robot in the enriched map (--map); the FSM of\n"
      "task templates (Walk, WalkRelative, GraspObject, MoveObject, ReleaseObject) decides every action from\n"
      "those estimates. --perception oracle replaces perception by the ground truth plus noise (fast tests).\n"
      "An interactive mission (programming.mode \"interactive\") carries out its operator's actions instead,\n"
      "from its file, its command file or, with \"command_file\": \"-\", the standard input a line at a time.\n"
      "Writes DIR/summary.json, ticks.csv, the plots and index.html. Exit 0: inserted (an interactive mission:\n"
      "all its actions carried out); 4: not; 1: a user error.");
  cmd->add_option("file", o->file, "the mission (JSON, assets/missions/)")->capture_default_str();
  cmd->add_option("--profile", o->profile, "robot profile: hrp2kai, hrp5p or a JSON file (default: the mission's)");
  cmd->add_option("--seed", o->seed, "the start's draw, the floor's friction and the sensor's noise")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "report folder (default mission-NAME-SEED)");
  cmd->add_option("--perception", o->perception, "real or oracle")->capture_default_str();
  cmd->add_option("--map", o->map,
                  "the enriched map of the lab (default with the real perception: built once and cached)");
  cmd->add_option("--calibration", o->calibration, "the head camera's calibration.json")->capture_default_str();
  cmd->add_flag("--worn-bobbin", o->worn_bobbin, "one rim worn: the bobbin drifts sideways as it rolls");
  cmd->add_option("--inject-loss", o->inject_loss, "START,DURATION: the object's estimate lost for that time")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--inject-device-lost", o->inject_device_lost_s,
                  "SECONDS: the perception's GPU device lost at that simulated time (a test of its recovery)");
  cmd->add_option("--record", o->record,
                  "also write the head camera's frames and their ground truth there (a sequence folder)");
  cmd->add_option("--depth-source", o->depth_source,
                  "the head camera's depth (real perception): render, the GPU depth renderer the tracker also uses "
                  "(fast); raycast, CPU rays on the models as in their files, made independently of the tracker")
      ->capture_default_str();
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing report in --out");
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_mission_command(*o, global); }; });
}

}  // namespace vkloco::cli
