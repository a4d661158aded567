// vkloco: perception for humanoid loco-manipulation of large objects.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "printable_text.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/driver_memory.hpp"

namespace {

void set_up_logging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("vkloco");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%^%l%$] %v");
  spdlog::set_level(spdlog::level::from_str(level));
}

// Global options (--device, --json, ...) may follow the subcommands too.
void allow_global_options_anywhere(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    sub->fallthrough();
    allow_global_options_anywhere(*sub);
  }
}

}  // namespace

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  CLI::App app{"vkloco: dense wide-angle model tracking on Vulkan, object masking for RGB-D "
               "SLAM and task-level control for humanoid loco-manipulation"};
  vkloco::cli::GlobalOptions global;
  std::string log_level = "warn";
  app.add_option("--device", global.device,
                 "GPU to use: index or name substring (default: VKLOCO_DEVICE, else the first "
                 "discrete GPU, else integrated, else CPU)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_flag("--json", global.json, "machine-readable JSON on stdout");
  vkloco::cli::Run run;
  vkloco::cli::add_devices_command(app, global, run);
  vkloco::cli::add_selfcheck_command(app, global, run);
  vkloco::cli::add_calibration_command(app, global, run);
  vkloco::cli::add_bench_command(app, global, run);
  vkloco::cli::add_track_command(app, global, run);
  vkloco::cli::add_synth_command(app, global, run);
  vkloco::cli::add_view_command(app, global, run);
  vkloco::cli::add_eval_command(app, global, run);
  vkloco::cli::add_slam_command(app, global, run);
  vkloco::cli::add_import_command(app, global, run);
  vkloco::cli::add_map_command(app, global, run);
  vkloco::cli::add_mission_command(app, global, run);
  allow_global_options_anywhere(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!run) {
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    std::fprintf(stderr, "vkloco: error: a subcommand is required (%s); see vkloco --help\n", names.c_str());
    return 2;
  }
  set_up_logging(log_level);
  try {
    return run();
  } catch (const vkloco::Error& e) {
    std::fprintf(stderr, "vkloco: error: %s\n", vkloco::cli::printable_text(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkloco: internal error: %s\n", vkloco::cli::printable_text(e.what()).c_str());
    return 3;
  }
}
