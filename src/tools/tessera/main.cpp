// tessera: the command-line front end of the renderer.
#include <cstdio>
#include <exception>

#include <tessera/core/error.hpp>

#include "tools/tessera/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tessera: a complete real-time 3D graphics pipeline on the CPU"};
  app.require_subcommand(1);
  int exitCode = 0;
  tessera::cli::addRenderCommand(app, exitCode);
  tessera::cli::addDiffCommand(app, exitCode);
  tessera::cli::addBenchCommand(app, exitCode);
  tessera::cli::addInfoCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const tessera::Error& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: error: %s\n", e.what());
    return 2;
  }
  return exitCode;
}
