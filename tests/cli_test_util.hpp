// Running the built `tessera` program (TESSERA_CLI_PATH) from the tests, as a
// user runs it from a shell.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#ifndef TESSERA_CLI_PATH
#error "TESSERA_CLI_PATH must name the built tessera program"
#endif

namespace tessera::test {

struct CliResult {
  int exitCode = -1;   // the program's exit status; 128 + signal when a signal ended it
  std::string output;  // what the command line printed to stdout (add "2>&1" for stderr too)
};

// `s` as one single-quoted shell word.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tessera <args>` through /bin/sh (so `args` may hold redirections), in
// directory `dir` when it is not empty.
inline CliResult runCli(const std::string& args, const std::string& dir = "") {
  std::string command = shellQuote(TESSERA_CLI_PATH) + " " + args;
  if (!dir.empty()) command = "cd " + shellQuote(dir) + " && " + command;
  CliResult result;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed: " << command;
    return result;
  }
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace tessera::test
