#pragma once
// vkloco-prof's subcommands register themselves on the CLI11 app, as vkloco's do.

#include <CLI/CLI.hpp>

#include "../vkloco/commands.hpp"

namespace vkloco::prof {

void add_run_command(CLI::App& app, const cli::GlobalOptions& global, cli::Run& run);
void add_compare_command(CLI::App& app, cli::Run& run);

}  // namespace vkloco::prof
