#pragma once
// Each subcommand registers itself on the CLI11 app and returns what main() runs.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "vkloco/sensor/synthetic_kinect.hpp"

namespace vkloco::cli {

using Run = std::function<int()>;

// Options every subcommand shares.
struct GlobalOptions {
  std::string device;  // --device: index or name substring
  bool json = false;   // --json: machine-readable output on stdout
};

void add_devices_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_selfcheck_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_calibration_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_bench_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_track_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_synth_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_view_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_eval_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_slam_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_import_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_map_command(CLI::App& app, const GlobalOptions& global, Run& run);
void add_mission_command(CLI::App& app, const GlobalOptions& global, Run& run);
// `vkloco bench slam`, a subcommand of `bench`.
void add_bench_slam_command(CLI::App& bench, const GlobalOptions& global, Run& run);

// --depth-source of synth and mission: render or raycast; vkloco::Error otherwise.
sensor::DepthSource parse_depth_source(const std::string& name);

}  // namespace vkloco::cli
