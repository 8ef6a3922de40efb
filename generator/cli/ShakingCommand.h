// The `arches-generator shake` subcommand: options, presets, files, checkpoints and progress
// around the library's runShaking (kept out of main.cpp so the front end stays a dispatcher).
#pragma once

#include <CLI/CLI.hpp>

namespace arches::generator::cli {

struct ShakingCommand;

// Registers `shake` on the app; the returned handle owns the option values.
ShakingCommand* addShakingCommand(CLI::App& app);
bool parsed(const ShakingCommand* command);
// Runs the parsed command; returns the process exit code (errors are logged, not thrown).
int runShakingCommand(ShakingCommand* command);

}  // namespace arches::generator::cli
