// vkloco-prof: where the milliseconds of a frame go, on the chosen device, and whether a
// change made them more.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "prof_commands.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/driver_memory.hpp"

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  CLI::App app{"vkloco-prof: GPU time per named region of vkloco's per-frame pipeline, and regressions between runs"};
  vkloco::cli::GlobalOptions global;
  app.add_option("--device", global.device,
                 "GPU to use: index or name substring (default: VKLOCO_DEVICE, else the first discrete GPU, "
                 "else integrated, else CPU)");
  vkloco::cli::Run run;
  vkloco::prof::add_run_command(app, global, run);
  vkloco::prof::add_compare_command(app, run);
  for (CLI::App* sub : app.get_subcommands({})) sub->fallthrough();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!run) {
    std::fprintf(stderr, "vkloco-prof: error: a subcommand is required (run, compare); see vkloco-prof --help\n");
    return 2;
  }
  auto logger = spdlog::stderr_color_mt("vkloco-prof");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%^%l%$] %v");
  spdlog::set_level(spdlog::level::warn);
  try {
    return run();
  } catch (const vkloco::Error& e) {
    std::fprintf(stderr, "vkloco-prof: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkloco-prof: internal error: %s\n", e.what());
    return 3;
  }
}
