// The subcommands of the `tessera` program. Each add*Command registers one
// subcommand on `app`; when it runs, its callback stores the process exit code
// in `exitCode` (0 success, 1 a check failed, 2 bad input or an error).
#pragma once

#include <CLI/CLI.hpp>

namespace tessera::cli {

void addRenderCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addInfoCommand(CLI::App& app, int& exitCode);

}  // namespace tessera::cli
